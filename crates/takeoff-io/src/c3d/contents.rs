//! What a C3D file holds ([`c3d_contents`], `takeoff convert --list`) and one plate of it
//! written as a CSV ([`convert_c3d_plate`], `takeoff convert --plate N --out FILE`).

use std::path::Path;

use serde::Serialize;

use super::{
    channels_of_type, open, parse_plate, plate_lab, vertical_impulse, C3dOptions, Layout,
    UNLOADED_MAX_N,
};
use crate::atomic::write_atomic;
use crate::contact::ContactOptions;
use crate::error::IoError;
use crate::file::{read_input, FileRole};
use crate::trial_csv::trial_csv_bytes;

/// Whether a plate carries a load, as [`c3d_contents`] finds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "load", rename_all = "snake_case")]
pub enum PlateLoad {
    /// The plate carries a load: its largest vertical force on the athlete, N.
    Carries {
        /// Largest vertical force, N (positive up, the force on the athlete).
        peak_vertical_n: f64,
    },
    /// Every force of the plate stays below [`UNLOADED_MAX_N`]: nobody stood on it.
    NoLoad {
        /// Largest |force| of the plate, N.
        peak_n: f64,
    },
    /// takeoff cannot read the plate: why, in the format's words.
    Unreadable {
        /// Why (a type takeoff does not read, a channel the file lacks).
        reason: String,
    },
}

/// One force plate of a C3D file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateSummary {
    /// The plate's number, from 1, as in `FORCE_PLATFORM`.
    pub number: usize,
    /// `FORCE_PLATFORM:TYPE` (0: not a whole number from 1 to 255).
    pub plate_type: u8,
    /// What the type's channels hold.
    pub layout: String,
    /// `FORCE_PLATFORM:CORNERS` in lab coordinates, m.
    pub corners_m: [[f64; 3]; 4],
    /// `FORCE_PLATFORM:CHANNEL`: the analog channels (from 1) the plate uses.
    pub channels: Vec<usize>,
    /// `ANALOG:LABELS` of those channels (empty where the file has none).
    pub labels: Vec<String>,
    /// Whether it carries a load.
    #[serde(flatten)]
    pub load: PlateLoad,
}

/// What a C3D file holds: its layout, its analog data and its force plates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct C3dContents {
    /// The processor format: `Intel`, `DEC` or `SGI/MIPS`.
    pub processor: String,
    /// `integer` or `floating point`.
    pub storage: String,
    /// Markers (3-D points) per frame.
    pub markers: usize,
    /// Frames per second of the markers (0: none given, an analog-only file).
    pub frame_rate_hz: f64,
    /// Frames read.
    pub frames: usize,
    /// Frames announced but missing (a file cut short).
    pub frames_missing: usize,
    /// Analog channels (`ANALOG:USED`).
    pub analog_channels: usize,
    /// Analog samples per second (`ANALOG:RATE`).
    pub analog_rate_hz: f64,
    /// Samples per analog channel.
    pub analog_samples: usize,
    /// `MANUFACTURER:COMPANY` and `SOFTWARE`, where the file names them.
    pub manufacturer: Option<String>,
    /// A body mass the file stores, kg, with the parameter it comes from.
    pub body_mass: Option<(f64, String)>,
    /// The force plates.
    pub plates: Vec<PlateSummary>,
    /// What the reader had to assume, and a file cut short.
    pub warnings: Vec<String>,
}

/// What each plate type's channels hold.
pub(super) fn layout_words(plate_type: u8) -> &'static str {
    match plate_type {
        1 => "Fx, Fy, Fz, COP x, COP y, Tz",
        2 => "Fx, Fy, Fz, Mx, My, Mz",
        3 => "Kistler fx12, fx34, fy14, fy23, fz1..fz4",
        4 => "6 channels through CAL_MATRIX",
        5 => "8 channels through CAL_MATRIX (not read)",
        6 => "12 channels through CAL_MATRIX (not read)",
        7 => "Kistler 8 channels through CAL_MATRIX (not read)",
        _ => "a type the C3D format does not define (not read)",
    }
}

/// The error's message without the file's name in front (the listing names it once).
fn without_path(path: &Path, e: &IoError) -> String {
    let text = e.to_string();
    let prefix = format!("{}: ", path.display());
    text.strip_prefix(&prefix).unwrap_or(&text).to_string()
}

/// What the C3D bytes hold (`path` for messages): layout, analog data, and per plate its
/// type, corners, channels and whether it carries a load.
///
/// A file is listed whenever it can be read at all: a plate takeoff cannot read is listed
/// with the reason ([`PlateLoad::Unreadable`]), a file with no plate with an empty list.
pub fn c3d_contents(path: &Path, bytes: &[u8]) -> Result<C3dContents, IoError> {
    let opened = open(path, bytes)?;
    let raw = &opened.raw;
    let frames = &opened.frames;
    let rate = frames.analog_rate_hz;
    let text = |g: &str, n: &str| {
        raw.get(g, n)
            .and_then(super::raw::Param::text)
            .filter(|t| !t.is_empty())
    };
    let manufacturer = match (
        text("MANUFACTURER", "COMPANY"),
        text("MANUFACTURER", "SOFTWARE"),
    ) {
        (Some(c), Some(s)) => Some(format!("{c}, {s}")),
        (a, b) => a.or(b),
    };
    let body_mass = raw
        .get("PROCESSING", "BODYMASS")
        .and_then(super::raw::Param::number)
        .filter(|m| *m > 0.0 && m.is_finite())
        .map(|m| {
            (
                (m as f32).to_string().parse::<f64>().unwrap_or(m),
                "the C3D parameter PROCESSING:BODYMASS".to_string(),
            )
        });
    let labels = raw
        .get("ANALOG", "LABELS")
        .and_then(super::raw::Param::strings)
        .unwrap_or_default();
    let layout_err = Layout::of(path, &opened).err();
    let plates = opened
        .plates
        .iter()
        .enumerate()
        .map(|(k, desc)| {
            let used = channels_of_type(desc.plate_type).unwrap_or(desc.channels.len());
            let channels: Vec<usize> = desc.channels.iter().take(used).copied().collect();
            let load = match (&layout_err, plate_lab(path, &opened, k)) {
                (Some(e), _) => PlateLoad::Unreadable {
                    reason: without_path(path, e),
                },
                (None, Err(e)) => PlateLoad::Unreadable {
                    reason: without_path(path, &e),
                },
                (None, Ok(lab)) => {
                    // Layout::of has checked the rate (10 Hz to 200 kHz): the impulse's
                    // sign is defined.
                    let sign = if vertical_impulse(&lab, rate) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    };
                    let peak = lab.force.iter().fold(0.0f64, |m, f| {
                        m.max(f.iter().fold(0.0f64, |a, v| a.max(v.abs())))
                    });
                    if peak < UNLOADED_MAX_N {
                        PlateLoad::NoLoad { peak_n: peak }
                    } else {
                        PlateLoad::Carries {
                            peak_vertical_n: lab
                                .force
                                .iter()
                                .map(|f| sign * f[lab.up])
                                .fold(f64::MIN, f64::max),
                        }
                    }
                }
            };
            PlateSummary {
                number: k + 1,
                plate_type: desc.plate_type,
                layout: layout_words(desc.plate_type).to_string(),
                corners_m: desc.corners,
                labels: channels
                    .iter()
                    .map(|&c| {
                        c.checked_sub(1)
                            .and_then(|i| labels.get(i))
                            .cloned()
                            .unwrap_or_default()
                    })
                    .collect(),
                channels,
                load,
            }
        })
        .collect();
    Ok(C3dContents {
        processor: raw.processor.name().to_string(),
        storage: if raw.is_float() {
            "floating point"
        } else {
            "integer"
        }
        .to_string(),
        markers: usize::from(raw.header.n_points),
        frame_rate_hz: raw.frame_rate(),
        frames: frames.frames_read,
        frames_missing: frames.frames_expected - frames.frames_read,
        analog_channels: frames.analog.len(),
        analog_rate_hz: rate,
        analog_samples: frames.analog.first().map_or(0, Vec::len),
        manufacturer,
        body_mass,
        plates,
        warnings: opened.warnings.iter().map(ToString::to_string).collect(),
    })
}

/// One plate of a C3D file written as a CSV by [`convert_c3d_plate`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct C3dConversion {
    /// The plate written, from 1.
    pub plate: usize,
    /// Its `FORCE_PLATFORM:TYPE`.
    pub plate_type: u8,
    /// Rows written (every analog sample of the plate, from the first).
    pub samples: usize,
    /// Samples per second.
    pub rate_hz: f64,
    /// Largest vertical force on the athlete, N.
    pub peak_vertical_n: f64,
    /// The contact found in the vertical force: touch-down and take-off, s.
    pub contact_s: Option<[f64; 2]>,
    /// Why no single contact was found, where none was.
    pub no_contact: Option<String>,
    /// Where the forces came from: the plate, the direction of travel and how each was
    /// chosen, and a body mass read from the file with its parameter.
    pub source: String,
    /// Warnings of the reading (a file cut short, a saturated plate).
    pub warnings: Vec<String>,
}

/// Writes plate `options.plate` of the C3D file `path` (or, without one, the plate with the
/// largest vertical impulse) to the CSV `out`, atomically: every analog sample from the
/// first, columns `time_s, fx_N, fy_N, fz_N, cop_x_m, cop_z_m` in the model's axes (fx
/// along the direction of travel, fy vertical up, fz lateral, + to the athlete's right;
/// the force on the athlete; the centre of pressure along travel and to the right, m, lab
/// coordinates), as [`super::parse_trial_c3d`] reads them. `overwrite` allows replacing an
/// existing `out`.
pub fn convert_c3d_plate(
    path: &Path,
    options: &C3dOptions,
    out: &Path,
    overwrite: bool,
) -> Result<C3dConversion, IoError> {
    let bytes = read_input(path, FileRole::C3dTrial)?;
    let (trial, plate) = parse_plate(path, &bytes, options)?;
    write_atomic(out, &trial_csv_bytes(&trial), overwrite)?;
    let (contact_s, no_contact) = match trial.detect_contact(&ContactOptions::default()) {
        Ok(c) => (Some([c.touchdown_s, c.takeoff_s]), None),
        Err(e) => (None, Some(e.to_string())),
    };
    Ok(C3dConversion {
        plate: plate.k + 1,
        plate_type: plate.plate_type,
        samples: trial.len(),
        rate_hz: trial.sample_rate_hz,
        peak_vertical_n: trial.fy_n.iter().copied().fold(f64::MIN, f64::max),
        contact_s,
        no_contact,
        source: trial.meta.source.clone().unwrap_or_default(),
        warnings: trial.warnings.iter().map(ToString::to_string).collect(),
    })
}
