//! Force-plate and file IO for takeoff: trial CSVs with JSON sidecars, squad manifests,
//! C3D import, contact detection and outputs that are never lost.
//!
//! A long-jump take-off is analysed from its ground-reaction force: the horizontal force
//! `fx` (positive in the running direction) and the vertical force `fy` (positive up) on
//! the athlete, sampled uniformly. This crate reads such records into a [`Trial`] in SI
//! units (N, s, kg, m) and finds the contact in them; it knows nothing of the model or the
//! fit.
//!
//! * [`read_trial`]: the one path from a file to a trial ready to fit ([`LoadedTrial`]): a
//!   `.csv` trial ([`trial_csv`] module) or one plate of a `.c3d` file ([`c3d`] module), its
//!   sidecar `NAME.json` ([`TrialMeta`], [`meta`] module), the overrides of a manifest row or
//!   of values given with the trial, the completeness and plausibility of the touch-down
//!   state, and the contact; all chosen by [`ReadOptions`] ([`read`] module).
//! * Other layouts: tab- or semicolon-separated text with a decimal comma and the lab's
//!   own column names ([`text`], [`columns`]: [`TextOptions`], [`ColumnMap`]), OpenSim
//!   `.mot`/`.sto` files ([`mot`]).
//! * [`load_arrays`]: the same from arrays in memory ([`TrialArrays`]: time, forces and the
//!   touch-down values), checked as a file is ([`memory`] module).
//! * [`read_trial_file`]: the file and its sidecar alone, as a [`Trial`] ([`trial`] module).
//! * [`detect_contact`] / [`Trial::detect_contact`]: touch-down and take-off from the
//!   vertical force with a noise-derived threshold and hysteresis ([`contact`] module).
//! * [`read_manifest`]: a squad's jumps, one row each, overriding sidecar metadata.
//! * [`validate_meta`]: plausibility of the metadata after all overrides are merged.
//! * [`write_atomic`], [`sha256_hex`]: outputs written via a temporary file, fsync and
//!   rename, refusing to replace a file unless asked.
//!
//! Every failure is an [`IoError`] whose message names the file, the line and the column
//! where it applies, and ends with what to do, in the words of the data (a program built on
//! this crate adds how to do it with its own options). Nothing read from a file can make
//! this crate panic.
//!
//! # Example
//!
//! ```
//! use takeoff_io::{read_trial, write_atomic, ReadOptions};
//! # let dir = tempfile::tempdir().unwrap();
//! # let path = dir.path().join("jump07.csv");
//! // A 1 kHz record: 50 ms flight, a 150 ms contact, 50 ms flight.
//! let mut csv = String::from("time_s,fx_N,fy_N\n");
//! for i in 0..250 {
//!     let t = i as f64 / 1000.0;
//!     let s = if (0.05..=0.2).contains(&t) { (std::f64::consts::PI * (t - 0.05) / 0.15).sin() } else { 0.0 };
//!     csv += &format!("{t},{},{}\n", -300.0 * s, 2500.0 * s);
//! }
//! write_atomic(&path, csv.as_bytes(), false).unwrap();
//! write_atomic(
//!     &path.with_extension("json"),
//!     br#"{"mass_kg": 72.0, "touchdown_velocity_m_s": [9.6, -0.3], "leg_length_m": 1.02}"#,
//!     false,
//! ).unwrap();
//!
//! // A value given with the trial completes the sidecar's; then everything is checked.
//! let mut options = ReadOptions::default();
//! options.overrides.meta.set("angle_of_attack_deg", "61").unwrap();
//! let trial = read_trial(&path, &options).unwrap();
//! assert_eq!(trial.touchdown.mass_kg, 72.0);
//! assert!((trial.contact.contact_time_s() - 0.150).abs() < 0.001);
//! ```
//!
//! # References
//!
//! * Seyfarth A, Friedrichs A, Wank V, Blickhan R (1999). Dynamics of the long jump.
//!   J Biomech 32:1259–1267 (the model the project builds on).
//! * The C3D file format user guide, c3d.org (header, parameters, FORCE_PLATFORM).

// Errors carry the file, line, column, values and a fix sentence, which makes `IoError` larger
// than clippy's 128-byte guideline. They are built once, on the cold path of a failed read,
// so their size costs nothing that matters; boxing them would only obscure the API.
#![allow(clippy::result_large_err)]

pub mod atomic;
pub mod c3d;
pub mod checks;
pub mod columns;
pub mod contact;
pub mod error;
pub mod file;
pub mod manifest;
pub mod memory;
pub mod meta;
pub mod mot;
pub mod read;
pub mod suggest;
pub mod text;
pub mod trial;
pub mod trial_csv;

pub use atomic::{sha256_hex, write_atomic};
pub use c3d::{
    c3d_contents, convert_c3d_plate, parse_trial_c3d, C3dContents, C3dConversion, C3dOptions,
    PlateLoad, PlateSummary, TravelDirection,
};
pub use checks::{check_braking, check_c3d_mass, check_flight, check_force_units, find_clipping};
pub use columns::{ColumnMap, ColumnMapError, ForceColumn, TimeColumn, TimeUnit};
pub use contact::{
    detect_contact, detect_contact_with_weight, Contact, ContactError, ContactOptions, NoiseSource,
    ZeroThreshold,
};
pub use error::{IoError, LayoutRemedy, Location};
pub use manifest::{parse_manifest, read_manifest, Manifest, ManifestRow};
pub use memory::{load_arrays, trial_of_arrays, TrialArrays};
pub use meta::{
    parse_sidecar, read_sidecar, sidecar_bytes, sidecar_path, validate_meta, write_sidecar,
    TouchdownSources, TrialMeta, ValueSource,
};
pub use mot::parse_trial_mot;
pub use read::{
    read_trial, read_trial_file, read_trial_file_as, LoadedTrial, MetaOverrides, ReadOptions,
    TouchdownState,
};
pub use text::{parse_trial_text, Delimiter, TextOptions};
pub use trial::{Channel, FlightSide, Trial, TrialWarning};
pub use trial_csv::{parse_trial_csv, trial_csv_bytes, write_trial_csv};
