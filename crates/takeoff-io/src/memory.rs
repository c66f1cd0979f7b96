//! Trials made in memory: arrays of time and forces (from numpy, ezc3d, Kinetics Toolkit
//! or a program of one's own) with their touch-down values, checked exactly as a trial
//! file is.
//!
//! The arrays are written as the trial CSV takeoff writes ([`crate::trial_csv_bytes`]:
//! every number as the shortest text that reads back to the same double) and read back by
//! the CSV reader, so every check of a file applies, word for word; the trial's
//! [`Trial::checksum`] is that text's. A trial file in that form (as `takeoff` and
//! [`crate::write_trial_csv`] write them, `fixtures/trials/demo.csv` among them) gives the
//! same checksum as its arrays.

use crate::error::IoError;
use crate::meta::TrialMeta;
use crate::read::{LoadedTrial, ReadOptions};
use crate::trial::{Trial, FX_COLUMN, FY_COLUMN, TIME_COLUMN};
use std::path::{Path, PathBuf};

/// A trial as arrays: what [`load_arrays`] reads.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrialArrays {
    /// The name the trial goes by in messages and documents (a file name it came from, or
    /// any label); no file is read.
    pub name: PathBuf,
    /// Sample times, s, strictly increasing and uniform.
    pub time_s: Vec<f64>,
    /// Horizontal ground-reaction force on the athlete, N, + in the running direction.
    pub fx_n: Vec<f64>,
    /// Vertical ground-reaction force on the athlete, N, + up.
    pub fy_n: Vec<f64>,
    /// The touch-down values and the rest of what a sidecar holds (mass_kg,
    /// touchdown_velocity_m_s, leg_length_m, angle_of_attack_deg, …): they count as the
    /// sidecar's.
    pub meta: TrialMeta,
}

impl TrialArrays {
    /// Arrays of time (s) and forces (N) named `name`, with no metadata yet.
    pub fn new(
        name: impl Into<PathBuf>,
        time_s: Vec<f64>,
        fx_n: Vec<f64>,
        fy_n: Vec<f64>,
    ) -> TrialArrays {
        TrialArrays {
            name: name.into(),
            time_s,
            fx_n,
            fy_n,
            meta: TrialMeta::default(),
        }
    }

    /// With the touch-down state: body mass (kg), c.g. velocity `[vx, vy]` (m/s, x
    /// forward, y up), leg length (m) and angle of attack (deg from the horizontal).
    pub fn with_touchdown(
        mut self,
        mass_kg: f64,
        velocity_m_s: [f64; 2],
        leg_length_m: f64,
        angle_of_attack_deg: f64,
    ) -> TrialArrays {
        self.meta.mass_kg = Some(mass_kg);
        self.meta.touchdown_velocity_m_s = Some(velocity_m_s);
        self.meta.leg_length_m = Some(leg_length_m);
        self.meta.angle_of_attack_deg = Some(angle_of_attack_deg);
        self
    }
}

/// The trial of `arrays`, its samples checked as a trial CSV's are, and its sidecar
/// values `arrays.meta` (step 1 of [`crate::read_trial`]).
///
/// Errors: arrays of different lengths ([`IoError::TimeUnits`], naming the column), and
/// everything [`crate::parse_trial_csv`] refuses (a value that is not finite, times that
/// are not increasing and uniform, too few samples, forces that are not in newtons for the
/// mass), where its "line N" is sample N − 1.
pub fn trial_of_arrays(arrays: &TrialArrays) -> Result<Trial, IoError> {
    let n = arrays.time_s.len();
    for (column, len) in [
        (FX_COLUMN, arrays.fx_n.len()),
        (FY_COLUMN, arrays.fy_n.len()),
    ] {
        if len != n {
            return Err(IoError::TimeUnits {
                at: crate::error::Location {
                    path: arrays.name.clone(),
                    line: None,
                    column: Some(column.to_string()),
                },
                problem: format!("{column} has {len} values but {TIME_COLUMN} has {n}"),
                fix: format!(
                    "give {TIME_COLUMN}, {FX_COLUMN} and {FY_COLUMN} as arrays of the same length"
                ),
            });
        }
    }
    let shell = Trial {
        path: arrays.name.clone(),
        time_s: arrays.time_s.clone(),
        fx_n: arrays.fx_n.clone(),
        fy_n: arrays.fy_n.clone(),
        extra: Vec::new(),
        sample_rate_hz: 0.0,
        meta: TrialMeta::default(),
        checksum: String::new(),
        warnings: Vec::new(),
    };
    let bytes = crate::trial_csv::trial_csv_bytes(&shell);
    let mut trial = crate::trial_csv::parse_trial_csv(name_or_default(&arrays.name), &bytes)?;
    trial.path = arrays.name.clone();
    trial.meta = arrays.meta.clone();
    crate::checks::check_with_mass(&trial)?;
    Ok(trial)
}

/// A trial ready to fit from arrays: [`trial_of_arrays`], then the overrides, the checks
/// and the contact of [`crate::read_trial`] with `options` (its C3D and text options do
/// not apply).
///
/// ```
/// use takeoff_io::{load_arrays, ReadOptions, TrialArrays, TrialMeta};
/// // A 1 kHz record: 50 ms flight, a 150 ms contact, 50 ms flight.
/// let time_s: Vec<f64> = (0..250).map(|i| i as f64 / 1000.0).collect();
/// let s = |t: f64| if (0.05..=0.2).contains(&t) { (std::f64::consts::PI * (t - 0.05) / 0.15).sin() } else { 0.0 };
/// let arrays = TrialArrays {
///     name: "jump07".into(),
///     fx_n: time_s.iter().map(|t| -300.0 * s(*t)).collect(),
///     fy_n: time_s.iter().map(|t| 2500.0 * s(*t)).collect(),
///     time_s,
///     meta: TrialMeta {
///         mass_kg: Some(72.0),
///         touchdown_velocity_m_s: Some([9.6, -0.3]),
///         leg_length_m: Some(1.02),
///         angle_of_attack_deg: Some(61.0),
///         ..TrialMeta::default()
///     },
/// };
/// let trial = load_arrays(&arrays, &ReadOptions::default()).unwrap();
/// assert!((trial.contact.contact_time_s() - 0.150).abs() < 0.001);
/// ```
pub fn load_arrays(arrays: &TrialArrays, options: &ReadOptions) -> Result<LoadedTrial, IoError> {
    LoadedTrial::from_trial(trial_of_arrays(arrays)?, options)
}

/// The name used while parsing: the CSV reader wants a path.
fn name_or_default(name: &Path) -> &Path {
    if name.as_os_str().is_empty() {
        Path::new("<arrays>")
    } else {
        name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arrays of one length make a trial with the arrays as given, its name and its
    /// metadata; a force array of another length is refused, naming the column and both
    /// lengths.
    #[test]
    fn arrays_of_one_length_make_a_trial_and_others_are_refused() {
        let time_s: Vec<f64> = (0..20).map(|i| f64::from(i) / 1000.0).collect();
        let fy: Vec<f64> = (0..20).map(|i| 100.0 * f64::from(i)).collect();
        let arrays = TrialArrays::new("jump07", time_s.clone(), vec![-5.0; 20], fy.clone())
            .with_touchdown(72.0, [9.6, -0.3], 1.02, 61.0);
        let t = trial_of_arrays(&arrays).unwrap();
        assert_eq!(t.path, Path::new("jump07"));
        assert_eq!((t.time_s.len(), t.fy_n[19], t.fx_n[3]), (20, 1900.0, -5.0));
        assert!(
            (t.sample_rate_hz - 1000.0).abs() < 1e-9,
            "{}",
            t.sample_rate_hz
        );
        assert_eq!(t.meta.mass_kg, Some(72.0));
        for (short_fx, column) in [(true, "fx_N"), (false, "fy_N")] {
            let mut bad = arrays.clone();
            if short_fx {
                bad.fx_n.pop();
            } else {
                bad.fy_n.pop();
            }
            let text = trial_of_arrays(&bad).unwrap_err().to_string();
            assert!(
                text.contains(&format!("{column} has 19 values but time_s has 20")),
                "{text}"
            );
        }
    }

    #[test]
    fn with_touchdown_sets_the_four_touchdown_values_and_keeps_the_arrays() {
        // Rule: `with_touchdown(mass, [vx, vy], leg, angle)` sets mass_kg,
        // touchdown_velocity_m_s, leg_length_m and angle_of_attack_deg to the values given,
        // and changes neither the name nor the arrays.
        // Source: by hand: the values given are the values set.
        let arrays = TrialArrays::new("jump07", vec![0.0, 0.001], vec![-1.0, -2.0], vec![3.0, 4.0])
            .with_touchdown(72.0, [9.6, -0.3], 1.02, 61.0);
        assert_eq!(
            arrays.meta,
            TrialMeta {
                mass_kg: Some(72.0),
                touchdown_velocity_m_s: Some([9.6, -0.3]),
                leg_length_m: Some(1.02),
                angle_of_attack_deg: Some(61.0),
                ..TrialMeta::default()
            },
            "the touch-down values must be the ones given, and nothing else set"
        );
        assert_eq!(
            (
                arrays.name.as_path(),
                &arrays.time_s[..],
                &arrays.fx_n[..],
                &arrays.fy_n[..]
            ),
            (
                Path::new("jump07"),
                &[0.0, 0.001][..],
                &[-1.0, -2.0][..],
                &[3.0, 4.0][..]
            ),
            "the name and the arrays are kept"
        );
    }
}
