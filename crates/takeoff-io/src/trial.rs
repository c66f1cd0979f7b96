//! A force-plate trial ([`Trial`]): uniformly sampled ground-reaction forces in SI units,
//! whatever file they came from.
//!
//! The column names of the CSV format ([`TIME_COLUMN`], [`FX_COLUMN`], [`FY_COLUMN`]) are also
//! the names of the channels of a trial read from C3D, so [`Trial::channel`] answers the same
//! way for both. Reading lives elsewhere: the CSV format in [`crate::trial_csv`], C3D in
//! [`crate::c3d`], the checks of the values in [`crate::checks`], and the one path from a file
//! to a trial ready to fit in [`crate::read`].

use std::path::PathBuf;

use crate::contact::{detect_contact, Contact, ContactOptions};
use crate::error::IoError;
use crate::meta::TrialMeta;

/// Name of the time column, s.
pub const TIME_COLUMN: &str = "time_s";
/// Name of the horizontal force column, N, + in the running direction.
pub const FX_COLUMN: &str = "fx_N";
/// Name of the vertical force column, N, + up.
pub const FY_COLUMN: &str = "fy_N";
/// The required columns.
pub const REQUIRED_COLUMNS: [&str; 3] = [TIME_COLUMN, FX_COLUMN, FY_COLUMN];
/// Fewest samples a trial may have.
pub const MIN_ROWS: usize = 10;
/// Standard gravity, m/s² (used to express forces in body weights).
pub const G: f64 = 9.80665;

/// One extra channel of a trial (a column other than time, fx and fy).
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The column name as in the header (units in the name, e.g. `fz_N`, `cop_x_m`).
    pub name: String,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// Something suspicious in a trial that does not stop the analysis.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TrialWarning {
    /// A force channel sits at its extreme value for several samples in a row: the
    /// amplifier or converter probably saturated, and the true peak is higher.
    Clipped {
        /// The channel (`fy_N`, `fx_N`).
        column: String,
        /// The value it is stuck at, N.
        value_n: f64,
        /// Time of the first sample of the run, s.
        start_s: f64,
        /// Samples in the run.
        samples: usize,
    },
    /// Less flight than [`crate::checks::MIN_FLIGHT_S`] on one side of the contact.
    ShortFlight {
        /// Which side.
        side: FlightSide,
        /// The flight recorded on that side, s.
        flight_s: f64,
        /// Its samples.
        samples: usize,
        /// The contact time found, s.
        contact_time_s: f64,
    },
    /// The contact touches the first or last sample of the record (accepted only with a
    /// given baseline): the touch-down or take-off is at or beyond the record's edge.
    ContactAtEdge {
        /// Which edge: `Before` the start, `After` the end.
        side: FlightSide,
        /// Time of that edge's sample, s.
        edge_s: f64,
        /// The contact time the record shows, s.
        contact_time_s: f64,
    },
    /// A C3D file's stored body mass disagrees with the weight the plate measured while
    /// the athlete stood on it ([`crate::checks::check_c3d_mass`]).
    C3dMass {
        /// The C3D's mass, kg (the one used).
        stored_kg: f64,
        /// The plate's weighing, kg (mean vertical force / g).
        plate_kg: f64,
        /// Start of the standing stretch, s.
        start_s: f64,
        /// Its duration, s.
        duration_s: f64,
    },
    /// A C3D file ends before the frames its header and parameters announce (its last
    /// block cut short): the frames present are read.
    C3dTruncated {
        /// Frames read.
        frames_read: usize,
        /// Frames announced.
        frames_expected: usize,
        /// The missing stretch, s (None when the file gives no frame rate).
        missing_s: Option<f64>,
    },
    /// What the C3D reader had to assume to read a file that deviates from the format (a
    /// processor byte of 0, a parameter section that ends without its terminator).
    C3dNote {
        /// The note, in the format's words.
        note: String,
    },
    /// The horizontal force pushes forward in the first half of the contact, where a
    /// take-off brakes: the x axis points against the direction of travel.
    ReversedFx {
        /// Mean `fx_N` over the first half of the contact, N.
        early_mean_n: f64,
        /// Mean `fx_N` over the second half, N.
        late_mean_n: f64,
    },
}

/// A side of the contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightSide {
    /// Before the touch-down.
    Before,
    /// After the take-off.
    After,
}

impl std::fmt::Display for TrialWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrialWarning::Clipped {
                column,
                value_n,
                start_s,
                samples,
            } => write!(
                f,
                "column {column} stays at its extreme {value_n} N for {samples} samples from {start_s} s: \
                 the force plate probably saturated, so the true force there is at or beyond \
                 {value_n} N: a fit treats these samples as censored (a residual only where \
                 the model is on this side of {value_n} N; `censored` in the result); \
                 record again with a larger amplifier range"
            ),
            TrialWarning::ShortFlight {
                side,
                flight_s,
                samples,
                contact_time_s,
            } => {
                let (side, event, edge) = match side {
                    FlightSide::Before => ("before", "touch-down", "started"),
                    FlightSide::After => ("after", "take-off", "stopped"),
                };
                write!(
                    f,
                    "only {:.1} ms ({samples} samples) of flight {side} the contact: the {event} \
                     may lie beyond the record (the plate may have been loaded when the recording \
                     {edge}), so the contact time of {:.1} ms may be short, and the baseline and \
                     the noise come from the other flight only; record at least {:.0} ms of flight \
                     on both sides",
                    flight_s * 1e3,
                    contact_time_s * 1e3,
                    crate::checks::MIN_FLIGHT_S * 1e3
                )
            }
            TrialWarning::ContactAtEdge {
                side,
                edge_s,
                contact_time_s,
            } => {
                let (event, edge, word) = match side {
                    FlightSide::Before => ("touch-down", "start", "before"),
                    FlightSide::After => ("take-off", "end", "after"),
                };
                write!(
                    f,

                    "the contact is cut off by the {edge} of the record (loaded at {edge_s} s, \
                     used with the given baseline): the {event} is at or {word} the record's \
                     {edge}, so the contact may be longer than the {:.1} ms the record shows, \
                     and the fit sees only the recorded part; record from before touch-down \
                     to after take-off for the whole contact",
                    contact_time_s * 1e3
                )
            }
            TrialWarning::C3dMass {
                stored_kg,
                plate_kg,
                start_s,
                duration_s,
            } => write!(
                f,

                "the C3D file stores a body mass of {stored_kg} kg, but the plate weighed \
                 {plate_kg:.1} kg while the athlete stood on it ({duration_s:.2} s from \
                 {start_s:.2} s; {:+.0}%): {stored_kg} kg, the C3D's, is used; if the athlete \
                 weighs {plate_kg:.1} kg, give mass_kg in the sidecar or with the trial \
                 (--set mass_kg={plate_kg:.1})",
                (plate_kg / stored_kg - 1.0) * 100.0
            ),
            TrialWarning::C3dTruncated {
                frames_read,
                frames_expected,
                missing_s,
            } => {
                let missing = frames_expected - frames_read;
                let seconds = missing_s.map_or_else(String::new, |s| format!(", {s:.3} s"));
                write!(
                    f,
                    "the C3D file ends {missing} frame{}{seconds} before the {frames_expected} \
                     frames its header announces (its last block is cut short): the \
                     {frames_read} frames present are read and the end of the record is \
                     missing; copy or export the file again for the whole record",
                    if missing == 1 { "" } else { "s" },
                )
            }
            TrialWarning::C3dNote { note } => f.write_str(note),
            TrialWarning::ReversedFx {
                early_mean_n,
                late_mean_n,
            } => write!(
                f,
                "fx_N pushes forward in the first half of the contact (mean {early_mean_n:+.0} N) \
                 and less so in the second (mean {late_mean_n:+.0} N), but a take-off brakes first: \
                 the horizontal axis probably points against the direction of travel; \
                 negate fx_N (for a C3D file, give the direction of travel)"
            ),
        }
    }
}

/// A force-plate trial: uniformly sampled ground-reaction forces on the athlete, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The data file it was read from.
    pub path: PathBuf,
    /// Sample times, s, strictly increasing and uniform.
    pub time_s: Vec<f64>,
    /// Horizontal ground-reaction force on the athlete, N, + in the running direction.
    pub fx_n: Vec<f64>,
    /// Vertical ground-reaction force on the athlete, N, + up.
    pub fy_n: Vec<f64>,
    /// Other channels, in file order.
    pub extra: Vec<Channel>,
    /// Sampling rate, Hz: (samples − 1) / (last time − first time).
    pub sample_rate_hz: f64,
    /// Metadata: the sidecar's (if any), for a C3D file also what the C3D holds.
    pub meta: TrialMeta,
    /// SHA-256 (hex) of the raw bytes of the data file.
    pub checksum: String,
    /// Suspicious things found while reading ([`TrialWarning`]); the CLI shows them.
    pub warnings: Vec<TrialWarning>,
}

impl Trial {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the trial has no samples (never true for a trial that was read).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The values of a channel by column name (`time_s`, `fx_N`, `fy_N` or an extra).
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        match name {
            TIME_COLUMN => Some(&self.time_s),
            FX_COLUMN => Some(&self.fx_n),
            FY_COLUMN => Some(&self.fy_n),
            _ => self
                .extra
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.values.as_slice()),
        }
    }

    /// Detects the contact in this trial's vertical force (see [`detect_contact`]).
    pub fn detect_contact(&self, options: &ContactOptions) -> Result<Contact, IoError> {
        detect_contact(&self.time_s, &self.fy_n, options).map_err(|source| IoError::Contact {
            path: self.path.clone(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial() -> Trial {
        Trial {
            path: PathBuf::from("plate/trial 1.csv"),
            time_s: vec![0.0, 0.001, 0.002],
            fx_n: vec![1.0, 2.0, 3.0],
            fy_n: vec![10.0, 20.0, 30.0],
            extra: vec![Channel {
                name: "fz_N".to_string(),
                values: vec![-1.0, -2.0, -3.0],
            }],
            sample_rate_hz: 1000.0,
            meta: TrialMeta::default(),
            checksum: String::new(),
            warnings: Vec::new(),
        }
    }

    /// Each column name answers with its own channel (the three required ones, an
    /// extra by its header name); another name with none.
    #[test]
    fn each_channel_by_its_column_name() {
        let t = trial();
        assert_eq!(t.channel("time_s"), Some(&[0.0, 0.001, 0.002][..]));
        assert_eq!(t.channel("fx_N"), Some(&[1.0, 2.0, 3.0][..]));
        assert_eq!(t.channel("fy_N"), Some(&[10.0, 20.0, 30.0][..]));
        assert_eq!(t.channel("fz_N"), Some(&[-1.0, -2.0, -3.0][..]));
        assert_eq!(t.channel("fy_n"), None);
        assert_eq!((t.len(), t.is_empty()), (3, false));
        let empty = Trial {
            time_s: Vec::new(),
            ..trial()
        };
        assert_eq!((empty.len(), empty.is_empty()), (0, true));
    }

    /// A contact that cannot be found names the trial's file (3 samples are too few).
    #[test]
    fn a_contact_error_names_the_file() {
        let e = trial()
            .detect_contact(&ContactOptions::default())
            .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("trial 1.csv"), "{text}");
        assert!(text.contains("only 3 samples"), "{text}");
    }
}
