//! Checks of a trial's values that do not stop at the file format: clipped (saturated)
//! forces, which are warnings ([`find_clipping`]), and forces that are not in newtons,
//! which are errors once the body mass is known ([`check_force_units`]).

use crate::contact::Contact;
use crate::error::IoError;
use crate::meta::limits;
use crate::trial::{FlightSide, Trial, TrialWarning, FX_COLUMN, FY_COLUMN, G};

/// Samples in a row at the extreme value that count as clipping.
pub const CLIP_RUN: usize = 3;
/// Extremes smaller than this (N) are never called clipped (flat zeros outside contact).
pub const CLIP_MIN_N: f64 = 50.0;

/// Runs of at least [`CLIP_RUN`] identical samples at a channel's maximum (for `fx_N` and
/// `fy_N`) or minimum (for `fx_N`), with |value| ≥ [`CLIP_MIN_N`].
pub fn find_clipping(trial: &Trial) -> Vec<TrialWarning> {
    let mut out = Vec::new();
    let mut scan = |name: &str, values: &[f64], high: bool| {
        let extreme = if high {
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        } else {
            values.iter().copied().fold(f64::INFINITY, f64::min)
        };
        if !extreme.is_finite() || extreme.abs() < CLIP_MIN_N {
            return;
        }
        let mut i = 0;
        while i < values.len() {
            if values[i] == extreme {
                let start = i;
                while i < values.len() && values[i] == extreme {
                    i += 1;
                }
                if i - start >= CLIP_RUN {
                    out.push(TrialWarning::Clipped {
                        column: name.to_string(),
                        value_n: extreme,
                        start_s: trial.time_s[start],
                        samples: i - start,
                    });
                    return;
                }
            } else {
                i += 1;
            }
        }
    };
    scan(FY_COLUMN, &trial.fy_n, true);
    scan(FX_COLUMN, &trial.fx_n, true);
    scan(FX_COLUMN, &trial.fx_n, false);
    out
}

/// The largest force (N, either axis) that [`find_impossible_force`] accepts when the body
/// mass is not known: 50 kN, above any take-off (a long-jump take-off peaks at about 5 kN,
/// 6–8 body weights; a drop jump from 1 m at about 10 body weights) for any body mass up to
/// [`crate::meta::limits::MASS_KG`]'s 200 kg at 25 body weights.
pub const MAX_FORCE_N: f64 = 50_000.0;
/// The largest force, in body weights, that [`find_impossible_force`] accepts when the body
/// mass is known: 100 BW, many times what a take-off reaches (below 15 BW).
pub const MAX_FORCE_BW: f64 = 100.0;
/// A single sample this many times larger (in magnitude) than both its neighbours is a spike
/// no force plate measures: a plate's signal is band-limited, so at any rate a real
/// sample is never fifty times both samples beside it.
pub const SPIKE_RATIO: f64 = 50.0;
/// Spikes smaller than this (N) are left to the contact detector (which ignores short
/// spikes in flight): they do not change a fit.
pub const SPIKE_MIN_N: f64 = 1000.0;

/// A force sample no force plate measures ([`find_impossible_force`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ImpossibleSample {
    /// The column: [`FX_COLUMN`] or [`FY_COLUMN`].
    pub column: &'static str,
    /// The sample's index.
    pub index: usize,
    /// Its value, N.
    pub value_n: f64,
    /// Why it is impossible, in words (what follows "N at t s").
    pub problem: String,
}

impl ImpossibleSample {
    /// The error for this sample at `at` (the file, and its line where known), at `time_s`.
    pub fn error(&self, at: crate::error::Location, time_s: f64) -> IoError {
        IoError::ImpossibleForce {
            at,
            value: force_words(self.value_n),
            time_s,
            problem: self.problem.clone(),
            fix: "remove the sample or interpolate it from its neighbours, and check the export (the units and scaling of the force channels)".to_string(),
        }
    }
}

/// A force in words: plain with one decimal below 1 MN, in scientific notation above.
pub(crate) fn force_words(v: f64) -> String {
    if v.abs() >= 1e6 {
        format!("{v:.3e}")
    } else {
        format!("{v:.1}")
    }
}

/// The first force sample (fy, then fx) that no force plate measures: above [`MAX_FORCE_N`]
/// (without a body weight) or [`MAX_FORCE_BW`] body weights (with `weight_n`, m·g), or a
/// single sample of at least [`SPIKE_MIN_N`] that is [`SPIKE_RATIO`] times both its
/// neighbours. `None` when every sample is plausible.
///
/// ```
/// use takeoff_io::checks::find_impossible_force;
/// let mut fy: Vec<f64> = (0..100).map(|i| 1500.0 * (i as f64 / 99.0 * 3.14).sin()).collect();
/// let fx = vec![0.0; 100];
/// assert!(find_impossible_force(&fx, &fy, None).is_none());
/// fy[50] = 1e16;
/// let bad = find_impossible_force(&fx, &fy, None).unwrap();
/// assert_eq!((bad.column, bad.index), ("fy_N", 50));
/// ```
pub fn find_impossible_force(
    fx: &[f64],
    fy: &[f64],
    weight_n: Option<f64>,
) -> Option<ImpossibleSample> {
    let ceiling = match weight_n {
        Some(w) if w.is_finite() && w > 0.0 => MAX_FORCE_BW * w,
        _ => MAX_FORCE_N,
    };
    let ceiling_words = match weight_n {
        Some(w) if w.is_finite() && w > 0.0 => {
            format!(
                "more than {MAX_FORCE_BW:.0} body weights ({:.0} N for {:.1} kg)",
                ceiling,
                w / G
            )
        }
        _ => format!("above {:.0} kN", MAX_FORCE_N / 1000.0),
    };
    for (column, values) in [(FY_COLUMN, fy), (FX_COLUMN, fx)] {
        for (i, &v) in values.iter().enumerate() {
            if v.abs() > ceiling {
                let bw = weight_n
                    .filter(|w| w.is_finite() && *w > 0.0)
                    .map(|w| format!(" {} body weights,", force_words(v / w)))
                    .unwrap_or_default();
                return Some(ImpossibleSample {
                    column,
                    index: i,
                    value_n: v,
                    problem: format!(
                        "is{bw} {ceiling_words}: no force plate measures that from a jump (a take-off peaks at 2–15 body weights, a few kN)"
                    ),
                });
            }
            if v.abs() < SPIKE_MIN_N {
                continue;
            }
            let before = i.checked_sub(1).map(|k| values[k]);
            let after = values.get(i + 1).copied();
            let neighbours: Vec<f64> = before.into_iter().chain(after).collect();
            let largest = neighbours.iter().fold(0.0f64, |m, n| m.max(n.abs()));
            if !neighbours.is_empty() && v.abs() > SPIKE_RATIO * largest {
                let around = match (before, after) {
                    (Some(b), Some(a)) => {
                        format!("{} N before, {} N after", force_words(b), force_words(a))
                    }
                    (Some(b), None) => {
                        format!("{} N before, the record's last sample", force_words(b))
                    }
                    (None, Some(a)) => {
                        format!("the record's first sample, {} N after", force_words(a))
                    }
                    (None, None) => String::new(),
                };
                return Some(ImpossibleSample {
                    column,
                    index: i,
                    value_n: v,
                    problem: format!(
                        "is more than {SPIKE_RATIO:.0} times its neighbours ({around}): a single sample no force plate measures (a spike or a transmission error)"
                    ),
                });
            }
        }
    }
    None
}

/// Below this many body weights, a peak vertical force is not a contact in newtons.
pub const MIN_PEAK_BW: f64 = 0.2;
/// Peak vertical forces of a real contact lie within this range of body weights.
const PLAUSIBLE_PEAK_BW: (f64, f64) = (0.5, 15.0);

/// Checks, using `trial.meta.mass_kg`, that the vertical force is in newtons.
///
/// A take-off's vertical force peaks at several body weights (m·g). If the peak of `fy_N`
/// is below [`MIN_PEAK_BW`] body weights, the values are not newtons; if they would be
/// plausible (0.5–15 BW) as kilonewtons or as body weights, the error says so and how to
/// convert. Does nothing without a mass.
pub fn check_force_units(trial: &Trial) -> Result<(), IoError> {
    match trial.meta.mass_kg {
        Some(mass) => check_force_units_with_mass(trial, mass),
        None => Ok(()),
    }
}

/// [`check_force_units`] with a body mass other than the trial's own (one given with the
/// trial). Does nothing for a mass that is not positive.
pub(crate) fn check_force_units_with_mass(trial: &Trial, mass: f64) -> Result<(), IoError> {
    if mass.is_nan() || mass <= 0.0 {
        return Ok(());
    }
    let weight = mass * G;
    let peak = trial.fy_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !peak.is_finite() || peak >= MIN_PEAK_BW * weight {
        return Ok(());
    }
    // A contact carried downwards is the force on the plate (the sign convention of
    // most plate software) rather than too small a unit: say that, not "kilonewtons".
    let low = trial.fy_n.iter().copied().fold(f64::INFINITY, f64::min);
    if -low >= MIN_PEAK_BW * weight {
        return Err(IoError::ForceSign {
            path: trial.path.clone(),
            column: FY_COLUMN.to_string(),
            extreme_n: low,
            extreme_bw: -low / weight,
            peak_n: peak,
            mass_kg: mass,
        });
    }
    let plausible = |newtons: f64| {
        let bw = newtons / weight;
        bw >= PLAUSIBLE_PEAK_BW.0 && bw <= PLAUSIBLE_PEAK_BW.1
    };
    if -low > peak && plausible(-low * 1000.0) {
        // Downwards and in kilonewtons: both, with the one factor that fixes both.
        return Err(IoError::ForceUnits {
            path: trial.path.clone(),
            column: FY_COLUMN.to_string(),
            peak,
            peak_bw: peak / weight,
            mass_kg: mass,
            fix: format!(
                "the values reach {low} downwards: they look like the force on the plate in \
                 kilonewtons; multiply {FY_COLUMN} by -1000 (a peak of {:.0} N = {:.1} body weights)",
                -low * 1000.0,
                -low * 1000.0 / weight
            ),
        });
    }
    let as_kn = plausible(peak * 1000.0);
    let as_bw = plausible(peak * weight);
    let kn = format!(
        "kilonewtons (× 1000 gives a peak of {:.0} N = {:.1} body weights)",
        peak * 1000.0,
        peak * 1000.0 / weight
    );
    let bw = format!(
        "body weights (× m·g = {weight:.1} N gives a peak of {:.0} N)",
        peak * weight
    );
    let fix = match (as_kn, as_bw) {
        (true, true) => {
            format!("they look like {kn} or {bw}; convert the force columns to newtons")
        }
        (true, false) => format!("they look like {kn}; convert the force columns to newtons"),
        (false, true) => format!("they look like {bw}; convert the force columns to newtons"),
        (false, false) => {
            "check that the file holds a contact and that the forces are in newtons".to_string()
        }
    };
    Err(IoError::ForceUnits {
        path: trial.path.clone(),
        column: FY_COLUMN.to_string(),
        peak,
        peak_bw: peak / weight,
        mass_kg: mass,
        fix,
    })
}

/// The share of a body weight the mean horizontal force of the contact's first half
/// must exceed, forwards, before [`check_braking`] calls the axis reversed: above the
/// noise of a quiet plate (about 1% BW) and far below the braking of a real take-off
/// (tens of percent of BW in the paper's Fig. 8A).
pub const REVERSED_FX_MIN_BW: f64 = 0.05;

/// Checks that the horizontal force brakes first. On the athlete, x forward, a
/// take-off's (and a running stance's) horizontal force is braking (negative) early in
/// the contact; it may turn to propulsion late. A record whose first half of the
/// contact pushes forward on average, by more than [`REVERSED_FX_MIN_BW`] body weights
/// and more than the second half does, has its x axis against the direction of travel:
/// the warning says so and how to fix it. `first..=last` are the contact's samples.
pub fn check_braking(
    trial: &Trial,
    first: usize,
    last: usize,
    mass_kg: f64,
) -> Option<TrialWarning> {
    if last <= first + 3 || last >= trial.fx_n.len() || mass_kg.is_nan() || mass_kg <= 0.0 {
        return None;
    }
    let mid = first + (last + 1 - first) / 2;
    let mean = |a: usize, b: usize| trial.fx_n[a..b].iter().sum::<f64>() / (b - a) as f64;
    let early = mean(first, mid);
    let late = mean(mid, last + 1);
    let weight = mass_kg * G;
    (early > REVERSED_FX_MIN_BW * weight && early > late).then_some(TrialWarning::ReversedFx {
        early_mean_n: early,
        late_mean_n: late,
    })
}

/// The share of a body weight the first half's mean forward force must exceed for
/// [`check_reversed_fx`] to refuse the trial: 0.2 BW, four times the warning's
/// [`REVERSED_FX_MIN_BW`]. Every one of the 172 real stances of `../shared/realdata` (jog,
/// sprint, treadmill, drop jump; `examples/input_checks.rs`) brakes in its first half, by
/// 0.12 BW or more, and the models cannot push forward before mid-stance (the leg points
/// back from the foot to the body until the body passes over it): a record above this
/// threshold is certainly against the direction of travel, and a fit to it would be
/// meaningless. Between the two thresholds the evidence is weaker (a quiet or oddly
/// filtered plate), so it stays a warning and the fit goes on.
pub const REVERSED_FX_ERROR_BW: f64 = 0.2;

/// Refuses a trial whose horizontal force pushes forward in the first half of the contact
/// by more than [`REVERSED_FX_ERROR_BW`] body weights (and more than in the second half):
/// [`IoError::ReversedFx`] with the fix. `first..=last` are the contact's samples.
pub fn check_reversed_fx(
    trial: &Trial,
    first: usize,
    last: usize,
    mass_kg: f64,
) -> Result<(), IoError> {
    let Some(TrialWarning::ReversedFx {
        early_mean_n,
        late_mean_n,
    }) = check_braking(trial, first, last, mass_kg)
    else {
        return Ok(());
    };
    let weight = mass_kg * G;
    if early_mean_n <= REVERSED_FX_ERROR_BW * weight {
        return Ok(());
    }
    let c3d = trial
        .path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    let fix = if c3d {
        "give the direction of travel the other way round (e.g. --travel=-y for +y), or negate fx_N"
            .to_string()
    } else {
        "negate fx_N (multiply the column by -1) so that x points in the running direction"
            .to_string()
    };
    Err(IoError::ReversedFx {
        path: trial.path.clone(),
        early_mean_n,
        late_mean_n,
        early_bw: early_mean_n / weight,
        fix,
    })
}

/// Flight shorter than this on either side of the contact is a warning
/// ([`check_flight`]): two of the contact detector's 10 ms baseline windows, the least
/// that shows the unloaded plate next to the contact.
pub const MIN_FLIGHT_S: f64 = 0.020;

/// Warns when the recording holds less than [`MIN_FLIGHT_S`] of flight before or
/// after `contact`: there the contact may have begun before the recording started (or
/// ended after it stopped), and the baseline and noise come from the other side only. A
/// contact that touches the record's first or last sample (used only with a given
/// baseline) gets the stronger warning [`TrialWarning::ContactAtEdge`] on that side.
pub fn check_flight(trial: &Trial, contact: &Contact) -> Vec<TrialWarning> {
    let (Some(&first), Some(&last)) = (trial.time_s.first(), trial.time_s.last()) else {
        return Vec::new();
    };
    let sides = [
        (
            FlightSide::Before,
            contact.touchdown_s - first,
            contact.i_touchdown,
            contact.cut_at_start,
            first,
        ),
        (
            FlightSide::After,
            last - contact.takeoff_s,
            trial.time_s.len().saturating_sub(contact.i_takeoff + 1),
            contact.cut_at_end,
            last,
        ),
    ];
    sides
        .into_iter()
        .filter(|(_, flight_s, _, cut, _)| *cut || *flight_s < MIN_FLIGHT_S)
        .map(|(side, flight_s, samples, cut, edge_s)| {
            if cut {
                TrialWarning::ContactAtEdge {
                    side,
                    edge_s,
                    contact_time_s: contact.contact_time_s(),
                }
            } else {
                TrialWarning::ShortFlight {
                    side,
                    flight_s: flight_s.max(0.0),
                    samples,
                    contact_time_s: contact.contact_time_s(),
                }
            }
        })
        .collect()
}

/// Least duration of a standing stretch for [`check_c3d_mass`], s.
pub const STANDING_MIN_S: f64 = 0.3;
/// Largest standard deviation of a standing stretch, as a share of its mean force.
pub const STANDING_MAX_CV: f64 = 0.03;
/// Least mean force of a standing stretch, as a share of the stored body weight.
pub const STANDING_MIN_BW: f64 = 0.5;
/// Largest disagreement of the stored mass and the plate's weighing before
/// [`check_c3d_mass`] warns, as a share of the stored mass.
pub const C3D_MASS_TOLERANCE: f64 = 0.05;

/// Holds a C3D file's stored body mass `stored_kg` to the weight the plate measured, where
/// the record has a standing part: a stretch of at least [`STANDING_MIN_S`] where `fy`
/// (N, sampled at `time`) is steady (SD below [`STANDING_MAX_CV`] of its mean) and above
/// [`STANDING_MIN_BW`] of the stored body weight. The steadiest such window of
/// [`STANDING_MIN_S`] and the windows that qualify next to it make the standing stretch;
/// its mean force / g is the plate's weighing. A disagreement larger than
/// [`C3D_MASS_TOLERANCE`] is a [`TrialWarning::C3dMass`]; no standing part, no verdict.
pub fn check_c3d_mass(time: &[f64], fy: &[f64], stored_kg: f64) -> Option<TrialWarning> {
    let n = fy.len();
    if n < 2 || time.len() != n || !(stored_kg > 0.0 && stored_kg.is_finite()) {
        return None;
    }
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let w = (STANDING_MIN_S / dt).ceil() as usize + 1;
    if w > n {
        return None;
    }
    // Prefix sums of f and f² give each window's mean and SD in O(1).
    let mut s1 = vec![0.0; n + 1];
    let mut s2 = vec![0.0; n + 1];
    for i in 0..n {
        s1[i + 1] = s1[i] + fy[i];
        s2[i + 1] = s2[i] + fy[i] * fy[i];
    }
    let stats = |a: usize, b: usize| {
        let k = (b - a) as f64;
        let mean = (s1[b] - s1[a]) / k;
        let var = ((s2[b] - s2[a]) - k * mean * mean) / (k - 1.0);
        (mean, var.max(0.0).sqrt())
    };
    let weight = stored_kg * G;
    let qualifies = |a: usize| {
        let (mean, sd) = stats(a, a + w);
        mean > STANDING_MIN_BW * weight && sd < STANDING_MAX_CV * mean
    };
    let cv = |a: usize| {
        let (mean, sd) = stats(a, a + w);
        sd / mean
    };
    let best = (0..=n - w)
        .filter(|&a| qualifies(a))
        .min_by(|&a, &b| cv(a).total_cmp(&cv(b)))?;
    let (mut lo, mut hi) = (best, best);
    while lo > 0 && qualifies(lo - 1) {
        lo -= 1;
    }
    while hi + w < n && qualifies(hi + 1) {
        hi += 1;
    }
    let (mean, _) = stats(lo, hi + w);
    let plate_kg = mean / G;
    ((plate_kg / stored_kg - 1.0).abs() > C3D_MASS_TOLERANCE).then_some(TrialWarning::C3dMass {
        stored_kg,
        plate_kg,
        start_s: time[lo],
        duration_s: time[hi + w - 1] - time[lo],
    })
}

/// Runs the checks that need the body mass, if it is known and plausible.
pub(crate) fn check_with_mass(trial: &Trial) -> Result<(), IoError> {
    match trial.meta.mass_kg {
        Some(m) if (limits::MASS_KG.0..=limits::MASS_KG.1).contains(&m) => {
            check_force_units(trial)?;
            check_force_ceiling(trial, m)
        }
        _ => Ok(()),
    }
}

/// [`find_impossible_force`] with the body weight of `mass_kg` (the readers ran it without);
/// the sample is named by its number and time (the line is the reader's).
pub(crate) fn check_force_ceiling(trial: &Trial, mass_kg: f64) -> Result<(), IoError> {
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Ok(());
    }
    match find_impossible_force(&trial.fx_n, &trial.fy_n, Some(mass_kg * G)) {
        Some(bad) => {
            let mut at = crate::error::Location::file(&trial.path);
            at.column = Some(format!("{}, sample {}", bad.column, bad.index + 1));
            Err(bad.error(at, trial.time_s.get(bad.index).copied().unwrap_or(f64::NAN)))
        }
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trial_csv::parse_trial_csv;
    use std::path::Path;

    fn parse(text: &str) -> Result<Trial, IoError> {
        parse_trial_csv(Path::new("jump07.csv"), text.as_bytes())
    }

    /// 12 rows at 1000 Hz, fy on a 700 N plateau (as `trial_csv`'s tests make them).
    fn csv(header: &str, rows: usize) -> String {
        let mut s = format!("{header}\n");
        for i in 0..rows {
            s += &format!("{},{},{}\n", i as f64 / 1000.0, 701 + i % 7, 702 + i % 7);
        }
        s
    }

    #[test]
    fn force_in_kilonewtons_or_body_weights_is_detected() {
        let mut t = parse(&csv("time_s,fx_N,fy_N", 12)).unwrap();
        t.meta.mass_kg = Some(70.0);
        check_force_units(&t).unwrap();
        // 2.4 kN peak: plausible as kN (3.5 BW) and as BW.
        t.fy_n = vec![2.4; 12];
        let err = check_force_units(&t).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.starts_with(
                "jump07.csv, column fy_N: the peak is 2.4, only 0.0035 body weights for 70 kg"
            ),
            "{msg}"
        );
        assert!(
            msg.contains(
                "kilonewtons (× 1000 gives a peak of 2400 N = 3.5 body weights) or body weights"
            ),
            "{msg}"
        );
        // 12 as kN would be 17 BW: only body weights fit.
        t.fy_n = vec![12.0; 12];
        let msg = check_force_units(&t).unwrap_err().to_string();
        assert!(
            msg.contains("they look like body weights (× m·g = 686.5 N gives a peak of 8238 N)"),
            "{msg}"
        );
        // 0.9 as BW is 0.9 BW, as kN 1.3 BW: both.
        t.fy_n = vec![0.0004; 12];
        let msg = check_force_units(&t).unwrap_err().to_string();
        assert!(msg.contains("check that the file holds a contact"), "{msg}");
        t.meta.mass_kg = None;
        check_force_units(&t).unwrap();
    }

    #[test]
    fn clipped_peak_is_a_warning() {
        let mut text = String::from("time_s,fx_N,fy_N\n");
        let fy = [
            0.0, 100.0, 900.0, 2000.0, 2000.0, 2000.0, 2000.0, 900.0, 100.0, 0.0, 0.0, 0.0,
        ];
        for (i, f) in fy.iter().enumerate() {
            text += &format!("{},{},{}\n", i as f64 * 0.001, 0.0, f);
        }
        let t = parse(&text).unwrap();
        assert_eq!(t.warnings.len(), 1);
        assert_eq!(
            t.warnings[0],
            TrialWarning::Clipped {
                column: "fy_N".into(),
                value_n: 2000.0,
                start_s: 0.003,
                samples: 4
            }
        );
        assert!(t.warnings[0]
            .to_string()
            .contains("the force plate probably saturated"));
        // Two equal samples at the peak are normal.
        let t = parse(&text.replacen("0.005,0,2000", "0.005,0,1999", 1).replacen(
            "0.006,0,2000",
            "0.006,0,1998",
            1,
        ))
        .unwrap();
        assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    }

    /// A 1 kHz stance of 200 samples: fy a half sine of 2000 N, fx `early` N over the
    /// first half and `late` N over the second, 20 quiet samples either side.
    fn stance(early: f64, late: f64, fy_sign: f64) -> Trial {
        let mut s = String::from("time_s,fx_N,fy_N\n");
        for i in 0..240 {
            let k = i as f64 - 20.0;
            let (fx, fy) = if (0.0..200.0).contains(&k) {
                let fy = 2000.0 * (std::f64::consts::PI * (k + 0.5) / 200.0).sin();
                (if k < 100.0 { early } else { late }, fy)
            } else {
                (0.0, 0.0)
            };
            s += &format!("{},{fx},{}\n", i as f64 / 1000.0, fy_sign * fy);
        }
        parse(&s).unwrap()
    }

    #[test]
    fn a_negative_vertical_force_is_called_force_on_the_plate() {
        let t = stance(-300.0, 100.0, -1.0);
        let err = check_force_units_with_mass(&t, 70.0).unwrap_err();
        // The sign, not the unit: −2000 N is 2.91 BW for 70 kg (2000 / (70 × 9.80665)).
        assert!(matches!(err, IoError::ForceSign { .. }), "{err}");
        let text = err.to_string();
        assert!(
            text.contains("-2000 N (2.91 body weights for 70 kg) downwards"),
            "{text}"
        );
        assert!(text.contains("multiply fy_N by -1"), "{text}");
        assert!(!text.contains("kilonewtons"), "{text}");
        // The same forces upwards pass.
        assert!(check_force_units_with_mass(&stance(-300.0, 100.0, 1.0), 70.0).is_ok());
    }

    #[test]
    fn a_horizontal_force_that_does_not_brake_first_is_a_warning() {
        // 5% of 70 kg's weight is 34.3 N: the rule's threshold.
        let w = 0.05 * 70.0 * G;
        let contact = (20, 219);
        let warn = |early: f64, late: f64| {
            check_braking(&stance(early, late, 1.0), contact.0, contact.1, 70.0)
        };
        // Braking first, as a take-off: nothing.
        assert_eq!(warn(-300.0, 100.0), None);
        // Reversed: forward first, braking late.
        assert_eq!(
            warn(300.0, -100.0),
            Some(TrialWarning::ReversedFx {
                early_mean_n: 300.0,
                late_mean_n: -100.0
            })
        );
        // Each criterion at its threshold: forward by less than 5% BW is noise ...
        assert_eq!(warn(0.99 * w, -100.0), None);
        assert!(warn(1.01 * w, -100.0).is_some());
        // ... and a first half that pushes less than the second is not reversed.
        assert_eq!(warn(100.0, 150.0), None);
        assert!(warn(150.0, 100.0).is_some());
        // Without a mass, or with too short a contact, no verdict.
        assert_eq!(
            check_braking(&stance(300.0, -100.0, 1.0), 20, 219, f64::NAN),
            None
        );
        assert_eq!(
            check_braking(&stance(300.0, -100.0, 1.0), 20, 22, 70.0),
            None
        );
    }

    #[test]
    fn a_contact_that_ends_beyond_the_record_gets_no_braking_verdict() {
        // The stance has 240 samples (0..=239): a contact said to end at sample 240 or later
        // lies partly outside the record, so there is no verdict, whatever the mass (and
        // no sample past the end is read).
        let t = stance(300.0, -100.0, 1.0);
        assert_eq!(t.fx_n.len(), 240);
        for last in [240, 241, 1000] {
            assert_eq!(
                check_braking(&t, 20, last, 70.0),
                None,
                "a contact ending at sample {last} of a 240-sample record must give no verdict"
            );
        }
        // The same contact inside the record is judged (reversed: 300 N forward first).
        assert!(check_braking(&t, 20, 239, 70.0).is_some());
    }

    #[test]
    fn a_forward_first_half_above_a_fifth_of_body_weight_is_refused() {
        // By hand: 70 kg weighs 70 × 9.80665 = 686.47 N; the error threshold is
        // 0.2 × 686.47 = 137.29 N (a fifth of the weight, not 0.2 N more than it).
        let contact = (20, 219);
        let refused =
            |early: f64| check_reversed_fx(&stance(early, -100.0, 1.0), contact.0, contact.1, 70.0);
        // 300 N forward (0.437 BW): refused, with the numbers.
        let err = refused(300.0).expect_err("300 N forward is 0.44 BW, above 0.2 BW");
        let IoError::ReversedFx {
            early_mean_n,
            late_mean_n,
            early_bw,
            ..
        } = err
        else {
            panic!("expected ReversedFx, got {err}")
        };
        assert_eq!((early_mean_n, late_mean_n), (300.0, -100.0));
        assert!(
            (early_bw - 300.0 / (70.0 * G)).abs() < 1e-12,
            "early_bw {early_bw} should be 300 / 686.47 = 0.437"
        );
        // Either side of 137.29 N: 1% below is only the warning, 1% above is refused.
        let threshold = REVERSED_FX_ERROR_BW * 70.0 * G;
        assert!(
            refused(0.99 * threshold).is_ok(),
            "{} N is below 0.2 BW: a warning, not an error",
            0.99 * threshold
        );
        assert!(
            refused(1.01 * threshold).is_err(),
            "{} N is above 0.2 BW: refused",
            1.01 * threshold
        );
    }

    #[test]
    fn short_flight_on_either_side_is_a_warning_with_its_consequence() {
        // The 1 kHz stance above: samples 20..=219 loaded, 20 samples of flight either side.
        let t = stance(-300.0, 100.0, 1.0);
        let contact =
            |i_touchdown: usize, touchdown_s: f64, i_takeoff: usize, takeoff_s: f64| Contact {
                touchdown_s,
                takeoff_s,
                i_touchdown,
                i_takeoff,
                threshold_on_n: 50.0,
                threshold_off_n: 30.0,
                baseline_n: 0.0,
                baseline_drift_n: 0.0,
                noise_sd_n: 1.0,
                noise_source: crate::contact::NoiseSource::Flight,
                zero_threshold: None,
                cut_at_start: false,
                cut_at_end: false,
                window: 0..240,
                contacts_in_record: 1,
            };
        // 20.5 ms before (first sample at 0 s), 20.5 ms after (last at 0.239 s): no warning.
        assert!(check_flight(&t, &contact(20, 0.0205, 219, 0.2185)).is_empty());
        // 19.5 ms before: a warning for that side alone, with the numbers.
        let w = check_flight(&t, &contact(20, 0.0195, 219, 0.2185));
        assert_eq!(w.len(), 1);
        let TrialWarning::ShortFlight {
            side,
            flight_s,
            samples,
            contact_time_s,
        } = &w[0]
        else {
            panic!("{w:?}")
        };
        assert_eq!((*side, *samples), (FlightSide::Before, 20));
        assert!((flight_s - 0.0195).abs() < 1e-12 && (contact_time_s - 0.199).abs() < 1e-12);
        let text = w[0].to_string();
        assert!(
            text.starts_with("only 19.5 ms (20 samples) of flight before the contact"),
            "{text}"
        );
        assert!(
            text.contains("the contact time of 199.0 ms may be short"),
            "{text}"
        );
        // The same record starting 5 s late (a C3D's first frame, a cut
        // export): the flight is measured from the first sample, not from 0.
        let mut late = t.clone();
        late.time_s.iter_mut().for_each(|x| *x += 5.0);
        assert!(check_flight(&late, &contact(20, 5.0205, 219, 5.2185)).is_empty());
        let w = check_flight(&late, &contact(20, 5.0195, 219, 5.2185));
        assert!(
            matches!(w[..], [TrialWarning::ShortFlight { side: FlightSide::Before, samples: 20, flight_s, .. }] if (flight_s - 0.0195).abs() < 1e-9),
            "{w:?}"
        );
        // 0.5 ms after: the take-off side.
        let w = check_flight(&t, &contact(20, 0.0205, 238, 0.2385));
        assert!(
            matches!(
                w[..],
                [TrialWarning::ShortFlight {
                    side: FlightSide::After,
                    samples: 1,
                    ..
                }]
            ),
            "{w:?}"
        );
    }

    /// 1 kHz: `stand_s` of standing at `stand_n` N (± 5 N of a 37 Hz sway), 0.2 s of
    /// flight, a 0.25 s half-sine stance of 2000 N, 0.2 s of flight.
    fn standing_then_stance(stand_s: f64, stand_n: f64) -> (Vec<f64>, Vec<f64>) {
        let n = ((stand_s + 0.65) * 1000.0).round() as usize;
        let time: Vec<f64> = (0..n).map(|i| i as f64 / 1000.0).collect();
        let fy = time
            .iter()
            .map(|&t| {
                if t < stand_s {
                    stand_n + 5.0 * (2.0 * std::f64::consts::PI * 37.0 * t).sin()
                } else if (stand_s + 0.2..stand_s + 0.45).contains(&t) {
                    2000.0 * (std::f64::consts::PI * (t - stand_s - 0.2) / 0.25).sin()
                } else {
                    0.0
                }
            })
            .collect();
        (time, fy)
    }

    #[test]
    fn a_c3d_mass_that_disagrees_with_the_standing_weight_is_a_warning() {
        // The issue's case: 55.14 kg stored for a 69.3 kg athlete (679.6 N standing).
        let (time, fy) = standing_then_stance(0.8, 69.3 * G);
        let w = check_c3d_mass(&time, &fy, 55.14).expect("a warning");
        let TrialWarning::C3dMass {
            stored_kg,
            plate_kg,
            start_s,
            duration_s,
        } = w
        else {
            panic!("{w:?}")
        };
        assert_eq!(stored_kg, 55.14);
        // The mean of whole sway periods is the standing force; the stretch is the whole
        // standing part (0.8 s), give or take the window's last sample.
        assert!((plate_kg - 69.3).abs() < 0.05, "{plate_kg}");
        assert_eq!(start_s, 0.0);
        assert!((duration_s - 0.8).abs() < 0.003, "{duration_s}");
        let text = w.to_string();
        assert!(text.contains("stores a body mass of 55.14 kg"), "{text}");
        assert!(text.contains("plate weighed 69.3 kg"), "{text}");
        assert!(text.contains("55.14 kg, the C3D's, is used"), "{text}");
        assert!(text.contains("--set mass_kg=69.3"), "{text}");
        // The 5% tolerance (of the stored mass), either side of it, above and below.
        assert!(check_c3d_mass(&time, &fy, 69.3 / 1.049).is_none());
        assert!(check_c3d_mass(&time, &fy, 69.3 / 1.051).is_some());
        assert!(check_c3d_mass(&time, &fy, 69.3 / 0.951).is_none());
        assert!(check_c3d_mass(&time, &fy, 69.3 / 0.949).is_some());
        // Standing too short (0.25 s < 0.3 s), or too light (below half the stored body
        // weight: a foot resting on the plate): no standing part, no verdict.
        let (time, fy) = standing_then_stance(0.25, 69.3 * G);
        assert!(check_c3d_mass(&time, &fy, 55.14).is_none());
        let (time, fy) = standing_then_stance(0.8, 0.45 * 55.14 * G);
        assert!(check_c3d_mass(&time, &fy, 55.14).is_none());
        // Not steady: a sway of 5% of the mean (SD 3.5% > 3%).
        let (time, mut fy) = standing_then_stance(0.8, 69.3 * G);
        for (f, t) in fy.iter_mut().zip(&time).take(800) {
            *f += (0.05 * 69.3 * G - 5.0) * (2.0 * std::f64::consts::PI * 37.0 * t).sin();
        }
        assert!(check_c3d_mass(&time, &fy, 55.14).is_none());
        // A take-off record without standing: nothing.
        let t = stance(-300.0, 100.0, 1.0);
        assert!(check_c3d_mass(&t.time_s, &t.fy_n, 55.14).is_none());
        // No stored mass to check (0, negative, not finite), or times that
        // do not match the forces: no verdict, though the plate weighs 69.3 kg.
        let (time, fy) = standing_then_stance(0.8, 69.3 * G);
        for stored in [0.0, -55.14, f64::INFINITY, f64::NAN] {
            assert!(check_c3d_mass(&time, &fy, stored).is_none(), "{stored}");
        }
        assert!(check_c3d_mass(&time[1..], &fy, 55.14).is_none());
    }

    /// 20 samples 1/16 s apart (exact in binary), `stand` on the plate first, then 0 N.
    fn coarse_standing(stand: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let time: Vec<f64> = (0..20).map(|i| i as f64 * 0.0625).collect();
        let fy = (0..20)
            .map(|i| stand.get(i).copied().unwrap_or(0.0))
            .collect();
        (time, fy)
    }

    #[test]
    fn the_standing_window_is_0_3_s_at_the_mean_sample_interval() {
        // By hand: 20 samples over 19 × 0.0625 = 1.1875 s, so the interval is
        // 1.1875 / 19 = 0.0625 s (span over count − 1) and the window
        // ceil(0.3 / 0.0625) + 1 = ceil(4.8) + 1 = 6 samples (0.3125 s). Six samples of
        // 700 N then nothing: exactly one window, 700 N = 71.38 kg, against 55 kg stored.
        // (An interval of span / count, 0.059375 s, would ask for 7 samples and find none.)
        let (time, fy) = coarse_standing(&[700.0; 6]);
        let w = check_c3d_mass(&time, &fy, 55.0)
            .expect("six steady samples of 700 N fill the 6-sample standing window");
        let TrialWarning::C3dMass {
            stored_kg,
            plate_kg,
            start_s,
            duration_s,
        } = w
        else {
            panic!("{w:?}")
        };
        assert_eq!(stored_kg, 55.0);
        assert!(
            (plate_kg - 700.0 / G).abs() < 1e-9,
            "plate weighing {plate_kg} kg, expected 700 / 9.80665 = 71.38 kg"
        );
        assert_eq!(
            start_s, 0.0,
            "the standing stretch starts at the first sample"
        );
        assert_eq!(
            duration_s, 0.3125,
            "the stretch is samples 0 to 5: 5 × 0.0625 s"
        );
        // Five samples (0.25 s) are too short.
        let (time, fy) = coarse_standing(&[700.0; 5]);
        assert!(
            check_c3d_mass(&time, &fy, 55.0).is_none(),
            "0.25 s is no standing"
        );
    }

    #[test]
    fn the_standing_sd_has_k_minus_1_by_hand() {
        // Six samples 700 ± a, alternating: mean 700, squares 6a², SD with k − 1 = 5:
        // a·√(6/5) = 1.0954·a. The limit is 3% of 700 = 21 N: a = 19 gives 20.81 N
        // (steady), a = 20 gives 21.91 N (not steady; with k + 1 it would be 18.52 N).
        let alternating = |a: f64| -> Vec<f64> {
            (0..6)
                .map(|i| if i % 2 == 0 { 700.0 + a } else { 700.0 - a })
                .collect()
        };
        let (time, fy) = coarse_standing(&alternating(19.0));
        assert!(
            check_c3d_mass(&time, &fy, 55.0).is_some(),
            "700 ± 19 N: SD 20.81 N < 21 N, a standing stretch"
        );
        let (time, fy) = coarse_standing(&alternating(20.0));
        assert!(
            check_c3d_mass(&time, &fy, 55.0).is_none(),
            "700 ± 20 N: SD 20·√(6/5) = 21.91 N > 21 N (3%), not steady"
        );
    }

    #[test]
    fn the_force_ceiling_is_a_hundred_body_weights_or_fifty_kilonewtons_without_a_weight() {
        // 100 BW of 70 kg is 68 646.5 N: 60 kN passes with the weight and is
        // impossible without it (above 50 kN); a weight that is no weight
        // (0, negative, NaN) falls back to the absolute ceiling, words and all.
        // (A smooth rise, so that no sample is a spike.)
        let fy = [0.0, 30_000.0, 60_000.0, 30_000.0];
        let fx = [0.0; 4];
        assert!(find_impossible_force(&fx, &fy, Some(70.0 * G)).is_none());
        let bad = find_impossible_force(&fx, &fy, Some(40.0 * G)).expect("40 kg: above 100 BW");
        assert_eq!((bad.column, bad.index, bad.value_n), ("fy_N", 2, 60_000.0));
        assert!(
            bad.problem
                .contains("more than 100 body weights (39227 N for 40.0 kg)"),
            "{}",
            bad.problem
        );
        for weight in [
            None,
            Some(0.0),
            Some(-686.0),
            Some(f64::NAN),
            Some(f64::INFINITY),
        ] {
            let bad = find_impossible_force(&fx, &fy, weight).expect("above 50 kN");
            // The 60 kN sample, not a sample below a ceiling made negative.
            assert_eq!((bad.index, bad.value_n), (2, 60_000.0), "{weight:?}");
            assert!(
                bad.problem.contains("above 50 kN"),
                "{weight:?}: {}",
                bad.problem
            );
            assert!(
                !bad.problem.contains("more than"),
                "{weight:?}: {}",
                bad.problem
            );
        }
    }

    #[test]
    fn a_negative_force_in_kilonewtons_is_called_both() {
        // -2.4 kN on the plate, written in kN: the sign and the unit.
        let t = stance(-0.3, 0.1, -0.0012);
        let err = check_force_units_with_mass(&t, 70.0).unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, IoError::ForceUnits { .. }), "{text}");
        assert!(text.contains("downwards"), "{text}");
        assert!(
            text.contains("multiply fy_N by -1000 (a peak of 2400 N = 3.5 body weights)"),
            "{text}"
        );
    }

    #[test]
    fn impossible_forces_are_found_with_their_reason() {
        let fy: Vec<f64> = (0..200)
            .map(|i| {
                let t = i as f64 / 1000.0;
                if (0.05..0.17).contains(&t) {
                    2000.0 * (std::f64::consts::PI * (t - 0.05) / 0.12).sin()
                } else {
                    (i % 5) as f64
                }
            })
            .collect();
        let fx = vec![0.0; 200];
        assert_eq!(find_impossible_force(&fx, &fy, None), None);
        assert_eq!(find_impossible_force(&fx, &fy, Some(75.0 * G)), None);
        // A ceiling: 1e30 N, or 40 kN for a 30 kg athlete (136 BW) though below 50 kN.
        let mut high = fy.clone();
        high[100] = 1e30;
        let bad = find_impossible_force(&fx, &high, None).unwrap();
        assert_eq!((bad.column, bad.index), ("fy_N", 100));
        assert!(bad.problem.starts_with("is above 50 kN"), "{}", bad.problem);
        high[100] = 40_000.0;
        assert_eq!(find_impossible_force(&fx, &high, None), None);
        let bad = find_impossible_force(&fx, &high, Some(30.0 * G)).unwrap();
        assert!(
            bad.problem
                .starts_with("is 136.0 body weights, more than 100 body weights"),
            "{}",
            bad.problem
        );
        // A spike in flight, and one in fx; a sharp but real rise is not one.
        let mut spiky = fy.clone();
        spiky[20] = 1500.0;
        let bad = find_impossible_force(&fx, &spiky, None).unwrap();
        assert_eq!(bad.index, 20);
        assert!(
            bad.problem.contains("more than 50 times its neighbours"),
            "{}",
            bad.problem
        );
        let mut fx_spike = fx.clone();
        fx_spike[30] = -2000.0;
        assert_eq!(
            find_impossible_force(&fx_spike, &fy, None).unwrap().column,
            "fx_N"
        );
        let mut step = fy.clone();
        step[49] = 0.0;
        step[50] = 1200.0; // a touch-down within one sample: its neighbour after is large
        assert_eq!(find_impossible_force(&fx, &step, None), None);
    }

    #[test]
    fn a_run_at_exactly_the_clipping_floor_is_clipping() {
        // Rule: a run of CLIP_RUN (3) equal samples at the extreme is clipping when
        // |extreme| ≥ CLIP_MIN_N (50 N), the floor itself included; below it, not.
        // Source: by hand: fy rises 0, 10, 30 to three samples of exactly 50 N at
        // 3, 4 and 5 ms: the maximum is 50 N = CLIP_MIN_N, a run of 3 from 0.003 s.
        let text = |top: f64| {
            let fy = [
                0.0, 10.0, 30.0, top, top, top, 30.0, 10.0, 0.0, 0.0, 0.0, 0.0,
            ];
            let mut s = String::from("time_s,fx_N,fy_N\n");
            for (i, f) in fy.iter().enumerate() {
                s += &format!("{},{},{}\n", i as f64 * 0.001, 0.0, f);
            }
            s
        };
        let t = parse(&text(50.0)).unwrap();
        assert_eq!(
            t.warnings,
            vec![TrialWarning::Clipped {
                column: "fy_N".into(),
                value_n: 50.0,
                start_s: 0.003,
                samples: 3
            }],
            "three samples at exactly 50 N (= CLIP_MIN_N) are a clipped run"
        );
        let t = parse(&text(49.0)).unwrap();
        assert!(
            t.warnings.is_empty(),
            "a run at 49 N is below CLIP_MIN_N (50 N), no clipping: {:?}",
            t.warnings
        );
    }

    #[test]
    fn a_record_exactly_one_standing_window_long_is_checked() {
        // Rule: the standing window (0.3 s at the mean interval, plus one sample) may be
        // the whole record.
        // Source: by hand: 6 samples 0.0625 s apart: interval 0.3125 / 5 = 0.0625 s,
        // window ceil(0.3 / 0.0625) + 1 = 6 samples = the record. 700 N = 71.38 kg
        // (700 / 9.80665), 30% above the 55 kg stored: a warning, over the whole record.
        let time: Vec<f64> = (0..6).map(|i| i as f64 * 0.0625).collect();
        let fy = [700.0; 6];
        let w = check_c3d_mass(&time, &fy, 55.0)
            .expect("a 6-sample record holds exactly one 6-sample standing window");
        let TrialWarning::C3dMass {
            plate_kg,
            start_s,
            duration_s,
            ..
        } = w
        else {
            panic!("{w:?}")
        };
        assert!(
            (plate_kg - 700.0 / G).abs() < 1e-9,
            "plate weighing {plate_kg} kg, expected 700 / 9.80665 = 71.38 kg"
        );
        assert_eq!(
            (start_s, duration_s),
            (0.0, 0.3125),
            "the stretch is the whole record: samples 0 to 5"
        );
        // One sample fewer is shorter than a window: no verdict.
        assert!(
            check_c3d_mass(&time[..5], &fy[..5], 55.0).is_none(),
            "5 samples (0.25 s) are no standing window"
        );
    }

    #[test]
    fn standing_at_exactly_half_the_stored_weight_is_not_standing() {
        // Rule: a standing stretch's mean must be above STANDING_MIN_BW (0.5) of the
        // stored body weight, strictly: at exactly half it is a foot resting on the plate.
        // Source: by hand: stored 1400 / g = 142.76 kg weighs 1400 N (1400 / 9.80665 ×
        // 9.80665 rounds back to 1400.0 in f64, asserted below); half of it is 700 N. Six
        // samples of 700 N (sums 700·k exact, mean 4200 / 6 = 700 exactly, SD 0) are at
        // the limit, not above it: no standing part, no verdict. At 700.5 N (exact in
        // binary) they stand: 71.43 kg against 142.76 kg, a warning.
        let stored = 1400.0 / G;
        assert_eq!(
            0.5 * (stored * G),
            700.0,
            "the test's premise: half the weight is 700 N"
        );
        let (time, fy) = coarse_standing(&[700.0; 6]);
        assert_eq!(
            check_c3d_mass(&time, &fy, stored),
            None,
            "700 N is exactly half the stored weight of 1400 N: not above it, no standing"
        );
        let (time, fy) = coarse_standing(&[700.5; 6]);
        let w = check_c3d_mass(&time, &fy, stored)
            .expect("700.5 N is above half the stored weight (700 N): standing");
        assert!(
            matches!(w, TrialWarning::C3dMass { plate_kg, .. } if (plate_kg - 700.5 / G).abs() < 1e-9),
            "the plate weighs 700.5 / 9.80665 = 71.43 kg: {w:?}"
        );
    }

    /// Boundaries and arms of the checks, each with a hand-computed consequence.
    mod thresholds {
        use super::*;
        use crate::contact::NoiseSource;
        use crate::meta::TrialMeta;
        use std::path::PathBuf;

        /// A mass whose weight m·g is exactly 640 N in f64 (asserted where used): 5% of it
        /// is exactly 32 N, 20% exactly 128 N.
        const M640: f64 = 65.261_837_630_587_41;

        /// A trial at 1 kHz (sample i at i ms) with these forces.
        fn trial(fx: &[f64], fy: &[f64]) -> Trial {
            assert_eq!(fx.len(), fy.len());
            Trial {
                path: PathBuf::from("jump07.csv"),
                time_s: (0..fx.len()).map(|i| i as f64 / 1000.0).collect(),
                fx_n: fx.to_vec(),
                fy_n: fy.to_vec(),
                extra: Vec::new(),
                sample_rate_hz: 1000.0,
                meta: TrialMeta::default(),
                checksum: String::new(),
                warnings: Vec::new(),
            }
        }

        /// `fy` with fx all zero.
        fn vertical(fy: &[f64]) -> Trial {
            trial(&vec![0.0; fy.len()], fy)
        }

        #[test]
        fn the_weight_of_m640_is_exactly_640_n() {
            // The premise of the tests below that use M640.
            assert_eq!(M640 * G, 640.0);
            assert_eq!(REVERSED_FX_MIN_BW * (M640 * G), 32.0);
            assert_eq!(MIN_PEAK_BW * (M640 * G), 128.0);
        }

        #[test]
        fn a_forward_first_half_at_exactly_five_percent_of_body_weight_is_no_warning() {
            // Rule: check_braking warns when the first half's mean forward force is above
            // REVERSED_FX_MIN_BW (5%) of the body weight, strictly.
            // Source: by hand: M640 weighs 640 N, 5% is 32 N (exact). Contact 0..=7: mid =
            // 0 + 8 / 2 = 4; the first half is four samples of 32 N (sum 128, mean 32
            // exactly), the second four of −100 N. At 32 N: not above, nothing; at 32.5 N
            // (sum 130, mean 32.5): above, and the warning carries both means.
            let at = |early: f64| {
                let mut fx = vec![early; 4];
                fx.extend([-100.0; 4]);
                check_braking(&trial(&fx, &[0.0; 8]), 0, 7, M640)
            };
            assert_eq!(
                at(32.0),
                None,
                "a mean of exactly 5% of the weight (32 N of 640 N) is not above it"
            );
            assert_eq!(
                at(32.5),
                Some(TrialWarning::ReversedFx {
                    early_mean_n: 32.5,
                    late_mean_n: -100.0
                }),
                "32.5 N is above 5% of 640 N"
            );
        }

        #[test]
        fn a_first_half_that_pushes_exactly_as_much_as_the_second_is_not_reversed() {
            // Rule: the first half must push forward more than the second, strictly.
            // Source: by hand: 8 samples of 100 N (70 kg: 5% BW = 34.3 N, well below):
            // early = late = 100: no warning. 100 then 99: early 100 > late 99: a warning.
            let fx = [100.0; 8];
            assert_eq!(check_braking(&trial(&fx, &[0.0; 8]), 0, 7, 70.0), None);
            let fx = [100.0, 100.0, 100.0, 100.0, 99.0, 99.0, 99.0, 99.0];
            assert_eq!(
                check_braking(&trial(&fx, &[0.0; 8]), 0, 7, 70.0),
                Some(TrialWarning::ReversedFx {
                    early_mean_n: 100.0,
                    late_mean_n: 99.0
                })
            );
        }

        #[test]
        fn the_second_half_runs_to_the_contacts_last_sample() {
            // Rule: the halves are first..mid and mid..=last (the last sample included).
            // Source: by hand: contact 0..=7, mid 4; fx 300 ×4, then −100, −100, −100, 60:
            // late mean (−300 + 60) / 4 = −60 (without the last sample it would be −100).
            let fx = [300.0, 300.0, 300.0, 300.0, -100.0, -100.0, -100.0, 60.0];
            assert_eq!(
                check_braking(&trial(&fx, &[0.0; 8]), 0, 7, 70.0),
                Some(TrialWarning::ReversedFx {
                    early_mean_n: 300.0,
                    late_mean_n: -60.0
                })
            );
        }

        #[test]
        fn a_contact_of_five_samples_is_judged_and_one_of_four_is_not() {
            // Rule: a contact needs last > first + 3 (five samples or more) for a verdict.
            // Source: by hand: fx 300, 300, 300, −100, −100, −100. Contact 0..=4: mid =
            // 0 + 5 / 2 = 2; early (300 + 300) / 2 = 300, late (300 − 100 − 100) / 3 =
            // 33.3: reversed. Contact 0..=3 (four samples): no verdict, though its halves
            // (300 and 100) would warn.
            let fx = [300.0, 300.0, 300.0, -100.0, -100.0, -100.0];
            let t = trial(&fx, &[0.0; 6]);
            let w = check_braking(&t, 0, 4, 70.0).expect("five samples are judged");
            assert_eq!(
                w,
                TrialWarning::ReversedFx {
                    early_mean_n: 300.0,
                    late_mean_n: 100.0 / 3.0
                }
            );
            assert_eq!(
                check_braking(&t, 0, 3, 70.0),
                None,
                "four samples are too few"
            );
        }

        #[test]
        fn a_mass_of_zero_or_below_gives_no_braking_verdict() {
            // Rule: without a positive mass there is no body weight to compare with.
            // Source: by hand: 300 N forward then −100 N is reversed for 70 kg; for 0 kg
            // the threshold would be 0 N and for −70 kg negative: no verdict either way.
            let t = stance(300.0, -100.0, 1.0);
            assert!(check_braking(&t, 20, 219, 70.0).is_some());
            for mass in [0.0, -70.0] {
                assert_eq!(check_braking(&t, 20, 219, mass), None, "{mass} kg");
                assert!(check_reversed_fx(&t, 20, 219, mass).is_ok(), "{mass} kg");
            }
        }

        #[test]
        fn the_reversed_axis_is_refused_with_the_fix_for_the_file_kind() {
            // Rule: the refusal's fix is the direction of travel for a C3D, negating fx_N
            // otherwise.
            // Source: by hand: 300 N forward is 0.44 BW of 70 kg, above 0.2 BW.
            let mut t = stance(300.0, -100.0, 1.0);
            let fix = |t: &Trial| match check_reversed_fx(t, 20, 219, 70.0) {
                Err(IoError::ReversedFx { fix, .. }) => fix,
                other => panic!("{other:?}"),
            };
            assert_eq!(
                fix(&t),
                "negate fx_N (multiply the column by -1) so that x points in the running direction"
            );
            t.path = PathBuf::from("jump07.C3D");
            assert_eq!(
                fix(&t),
                "give the direction of travel the other way round (e.g. --travel=-y for +y), or negate fx_N"
            );
        }

        #[test]
        fn forces_at_exactly_the_ceiling_are_possible() {
            // Rule: a force is impossible above the ceiling (50 kN, or 100 BW), strictly.
            // Source: by hand: a smooth 0, 25, 50, 25, 0 kN passes (50 kN is the ceiling);
            // 50 001 N is above it. With a weight of 400 N the ceiling is 100 × 400 =
            // 40 000 N: 40 000 passes, 40 001 N is 100.0025 BW ("100.0"), for 400 / g =
            // 40.79 kg ("40.8").
            let fx = [0.0; 5];
            let fy = [0.0, 25_000.0, 50_000.0, 25_000.0, 0.0];
            assert_eq!(find_impossible_force(&fx, &fy, None), None);
            let fy = [0.0, 25_000.0, 50_001.0, 25_000.0, 0.0];
            let bad = find_impossible_force(&fx, &fy, None).expect("above 50 kN");
            assert_eq!((bad.column, bad.index, bad.value_n), ("fy_N", 2, 50_001.0));
            assert_eq!(
                bad.problem,
                "is above 50 kN: no force plate measures that from a jump (a take-off peaks at 2–15 body weights, a few kN)"
            );
            let fy = [0.0, 20_000.0, 40_000.0, 20_000.0, 0.0];
            assert_eq!(find_impossible_force(&fx, &fy, Some(400.0)), None);
            let fy = [0.0, 20_000.0, 40_001.0, 20_000.0, 0.0];
            let bad = find_impossible_force(&fx, &fy, Some(400.0)).expect("above 100 BW");
            assert_eq!(
                bad.problem,
                "is 100.0 body weights, more than 100 body weights (40000 N for 40.8 kg): no force plate measures that from a jump (a take-off peaks at 2–15 body weights, a few kN)"
            );
        }

        #[test]
        fn a_weight_that_is_no_weight_gives_no_body_weights_in_the_words() {
            // Rule: with a weight that is not positive and finite the ceiling is 50 kN and
            // the words name no body weights.
            // Source: by hand: 60 kN between 30 kN samples (no spike) is above 50 kN; 0 N,
            // −686 N, ∞ and NaN are no weights, so the problem is the plain one.
            let fx = [0.0; 5];
            let fy = [0.0, 30_000.0, 60_000.0, 30_000.0, 0.0];
            for weight in [0.0, -686.0, f64::INFINITY, f64::NAN] {
                let bad = find_impossible_force(&fx, &fy, Some(weight)).expect("above 50 kN");
                assert_eq!(
                    bad.problem,
                    "is above 50 kN: no force plate measures that from a jump (a take-off peaks at 2–15 body weights, a few kN)",
                    "weight {weight}"
                );
            }
        }

        #[test]
        fn a_spike_of_exactly_the_spike_floor_is_checked() {
            // Rule: samples of at least SPIKE_MIN_N (1000 N) are checked for spikes; smaller
            // ones, however sharp, are left to the contact detector.
            // Source: by hand: 1000 N between zeros is more than 50 × 0: a spike; 999 N and
            // a 3 N blip between zeros are below the floor: none.
            let spike = |v: f64| {
                let fy = [0.0, 0.0, v, 0.0, 0.0];
                find_impossible_force(&[0.0; 5], &fy, None)
            };
            let bad = spike(1000.0).expect("1000 N is at the spike floor");
            assert_eq!((bad.column, bad.index, bad.value_n), ("fy_N", 2, 1000.0));
            assert_eq!(spike(999.0), None);
            assert_eq!(spike(3.0), None);
        }

        #[test]
        fn a_sample_exactly_fifty_times_its_neighbour_is_no_spike() {
            // Rule: a spike is more than SPIKE_RATIO (50) times its larger neighbour,
            // strictly; the problem names both neighbours.
            // Source: by hand: neighbours 40 N before and 30 N after: 50 × 40 = 2000 N
            // exactly is no spike, 2001 N is.
            let fy = |v: f64| [0.0, 40.0, v, 30.0, 0.0];
            assert_eq!(find_impossible_force(&[0.0; 5], &fy(2000.0), None), None);
            let bad = find_impossible_force(&[0.0; 5], &fy(2001.0), None).expect("a spike");
            assert_eq!((bad.column, bad.index, bad.value_n), ("fy_N", 2, 2001.0));
            assert_eq!(
                bad.problem,
                "is more than 50 times its neighbours (40.0 N before, 30.0 N after): a single sample no force plate measures (a spike or a transmission error)"
            );
        }

        #[test]
        fn a_spike_at_either_end_of_the_record_names_its_one_neighbour() {
            // Rule: the first sample has only a neighbour after, the last only one before.
            // Source: by hand: 3000 N next to 20 N is 150 times it.
            let bad = find_impossible_force(&[0.0; 4], &[3000.0, 20.0, 0.0, 0.0], None)
                .expect("a spike at the start");
            assert_eq!(bad.index, 0);
            assert!(
                bad.problem
                    .contains("(the record's first sample, 20.0 N after)"),
                "{}",
                bad.problem
            );
            let bad = find_impossible_force(&[0.0; 4], &[0.0, 0.0, 20.0, 3000.0], None)
                .expect("a spike at the end");
            assert_eq!(bad.index, 3);
            assert!(
                bad.problem
                    .contains("(20.0 N before, the record's last sample)"),
                "{}",
                bad.problem
            );
        }

        #[test]
        fn a_peak_of_exactly_a_fifth_of_body_weight_is_newtons() {
            // Rule: a peak below MIN_PEAK_BW (0.2) body weights is not newtons; at it, it is.
            // Source: by hand: M640 weighs 640 N, a fifth is 128 N. A peak of 128 N passes;
            // 127.5 N (0.19921875 BW, exact) fits neither kN (199 BW) nor BW (127.5 BW):
            // the plain fix.
            let t = vertical(&[0.0, 64.0, 128.0, 64.0, 0.0]);
            assert!(check_force_units_with_mass(&t, M640).is_ok());
            let t = vertical(&[0.0, 64.0, 127.5, 64.0, 0.0]);
            match check_force_units_with_mass(&t, M640) {
                Err(IoError::ForceUnits {
                    peak, peak_bw, fix, ..
                }) => {
                    assert_eq!((peak, peak_bw), (127.5, 0.199_218_75));
                    assert_eq!(
                        fix,
                        "check that the file holds a contact and that the forces are in newtons"
                    );
                }
                other => panic!("{other:?}"),
            }
        }

        #[test]
        fn a_downward_force_of_exactly_a_fifth_of_body_weight_is_the_force_on_the_plate() {
            // Rule: a record that reaches MIN_PEAK_BW (0.2) body weights downwards, but not
            // upwards, has the plate's sign convention.
            // Source: by hand: M640 weighs 640 N: −128 N is 0.2 BW downwards, the peak 0 N.
            // At −127.5 N it is too small for that: not the sign but the unit (and no unit
            // fits: 127.5 kN would be 199 BW).
            let t = vertical(&[0.0, -64.0, -128.0, -64.0, 0.0]);
            match check_force_units_with_mass(&t, M640) {
                Err(IoError::ForceSign {
                    extreme_n,
                    extreme_bw,
                    peak_n,
                    mass_kg,
                    ..
                }) => {
                    assert_eq!((extreme_n, extreme_bw, peak_n), (-128.0, 0.2, 0.0));
                    assert_eq!(mass_kg, M640);
                }
                other => panic!("{other:?}"),
            }
            let t = vertical(&[0.0, -64.0, -127.5, -64.0, 0.0]);
            let err = check_force_units_with_mass(&t, M640).unwrap_err();
            assert!(
                matches!(&err, IoError::ForceUnits { fix, .. } if fix == "check that the file holds a contact and that the forces are in newtons"),
                "{err}"
            );
        }

        #[test]
        fn kilonewtons_with_an_undershoot_are_not_called_downwards() {
            // Rule: "downwards and in kilonewtons" needs the downward extreme to be larger
            // than the peak, strictly, and plausible as kN.
            // Source: by hand, 70 kg (686.47 N): a peak of 2.4 (kN: 3.5 BW; BW: 2.4) with
            // an undershoot of −1.0 (1 kN would be 1.46 BW, plausible, but 1 < 2.4); and
            // −1.2 against a peak of 1.2 (equal, not larger). Both get the upward fix.
            for (fy, kn) in [
                (vec![-1.0, 0.0, 1.2, 2.4, 1.2, 0.0], "2400 N = 3.5"),
                (vec![-1.2, 0.0, 1.2, 0.0], "1200 N = 1.7"),
            ] {
                let err = check_force_units_with_mass(&vertical(&fy), 70.0).unwrap_err();
                let IoError::ForceUnits { fix, .. } = &err else {
                    panic!("{err}")
                };
                assert!(
                    fix.starts_with(&format!(
                        "they look like kilonewtons (× 1000 gives a peak of {kn} body weights) or body weights"
                    )),
                    "{fy:?}: {fix}"
                );
                assert!(!fix.contains("downwards"), "{fy:?}: {fix}");
            }
        }

        #[test]
        fn a_downward_record_implausible_in_kilonewtons_gets_the_plain_fix() {
            // Rule: downwards and in kN only when −low × 1000 is a plausible peak.
            // Source: by hand, 70 kg: −20 is 0.03 BW (not the sign); as kN it would be
            // 20 000 N = 29 BW, above 15 BW: the plain fix.
            let t = vertical(&[0.0, -10.0, -20.0, -10.0, 0.0]);
            let err = check_force_units_with_mass(&t, 70.0).unwrap_err();
            assert!(
                matches!(&err, IoError::ForceUnits { fix, .. } if fix == "check that the file holds a contact and that the forces are in newtons"),
                "{err}"
            );
        }

        #[test]
        fn downward_kilonewtons_carry_the_upward_peak_in_body_weights() {
            // Rule: the downward-kN error reports the (upward) peak and its body weights.
            // Source: by hand, 70 kg: peak 0.3, low −2.4 (2400 N = 3.5 BW): peak_bw =
            // 0.3 / 686.4655.
            let t = vertical(&[0.3, 0.0, -1.2, -2.4, -1.2, 0.0]);
            match check_force_units_with_mass(&t, 70.0) {
                Err(IoError::ForceUnits {
                    peak, peak_bw, fix, ..
                }) => {
                    assert_eq!(peak, 0.3);
                    assert_eq!(peak_bw, 0.3 / (70.0 * G));
                    assert!(fix.contains("multiply fy_N by -1000"), "{fix}");
                }
                other => panic!("{other:?}"),
            }
        }

        #[test]
        fn no_unit_check_without_a_positive_mass() {
            // Rule: a mass that is NaN, 0 or negative is no mass: nothing is checked.
            // Source: by hand: −300 N everywhere would be the sign for 70 kg (0.44 BW).
            let t = vertical(&[-300.0; 6]);
            assert!(matches!(
                check_force_units_with_mass(&t, 70.0),
                Err(IoError::ForceSign { .. })
            ));
            for mass in [f64::NAN, 0.0, -70.0] {
                assert!(check_force_units_with_mass(&t, mass).is_ok(), "{mass}");
            }
        }

        #[test]
        fn the_checks_with_mass_run_only_for_a_plausible_mass() {
            // Rule: check_with_mass checks units and ceiling only for a mass within
            // limits::MASS_KG (20–200 kg, inclusive).
            // Source: by hand: a peak of 2.4 is kN for any mass in range; out of range
            // (10, 250 kg) or absent, nothing is checked.
            let mut t = vertical(&[0.0, 1.2, 2.4, 1.2, 0.0]);
            for mass in [20.0, 70.0, 200.0] {
                t.meta.mass_kg = Some(mass);
                assert!(
                    matches!(check_with_mass(&t), Err(IoError::ForceUnits { .. })),
                    "{mass} kg"
                );
            }
            for mass in [Some(10.0), Some(250.0), None] {
                t.meta.mass_kg = mass;
                assert!(check_with_mass(&t).is_ok(), "{mass:?}");
            }
            // The ceiling too: 60 kN is above 100 BW of 40 kg (39 227 N).
            let mut t = vertical(&[0.0, 30_000.0, 60_000.0, 30_000.0, 0.0]);
            t.meta.mass_kg = Some(40.0);
            assert!(matches!(
                check_with_mass(&t),
                Err(IoError::ImpossibleForce { .. })
            ));
        }

        #[test]
        fn the_force_ceiling_with_a_mass_names_the_sample_and_its_time() {
            // Rule: check_force_ceiling uses 100 BW of the mass, and names the sample by
            // its number (from 1) and time; no positive finite mass, no check.
            // Source: by hand: 100 BW of 70 kg is 68 646 N, of 40 kg 39 227 N; 60 kN is
            // sample 3 (index 2), at 2 ms.
            let t = vertical(&[0.0, 30_000.0, 60_000.0, 30_000.0, 0.0]);
            assert!(check_force_ceiling(&t, 70.0).is_ok());
            match check_force_ceiling(&t, 40.0) {
                Err(IoError::ImpossibleForce {
                    at, value, time_s, ..
                }) => {
                    assert_eq!(at.column.as_deref(), Some("fy_N, sample 3"));
                    assert_eq!(at.path, PathBuf::from("jump07.csv"));
                    assert_eq!((value.as_str(), time_s), ("60000.0", 0.002));
                }
                other => panic!("{other:?}"),
            }
            for mass in [0.0, -40.0, f64::INFINITY, f64::NAN] {
                assert!(check_force_ceiling(&t, mass).is_ok(), "{mass}");
            }
        }

        /// A contact of the 240-sample `stance` from `touchdown_s` to 0.2185 s.
        fn contact_from(touchdown_s: f64, cut_at_start: bool) -> Contact {
            Contact {
                touchdown_s,
                takeoff_s: 0.2185,
                i_touchdown: 20,
                i_takeoff: 219,
                threshold_on_n: 50.0,
                threshold_off_n: 30.0,
                baseline_n: 0.0,
                baseline_drift_n: 0.0,
                noise_sd_n: 1.0,
                noise_source: NoiseSource::Flight,
                zero_threshold: None,
                cut_at_start,
                cut_at_end: false,
                window: 0..240,
                contacts_in_record: 1,
            }
        }

        #[test]
        fn exactly_twenty_ms_of_flight_is_enough() {
            // Rule: flight shorter than MIN_FLIGHT_S (20 ms) is a warning, strictly.
            // Source: by hand: the record starts at 0 s; a touch-down at 0.020 s leaves
            // 0.020 − 0 = 0.020 s exactly: nothing. At 0.0199 s: a warning.
            let t = stance(-300.0, 100.0, 1.0);
            assert_eq!(check_flight(&t, &contact_from(0.020, false)), vec![]);
            assert_eq!(check_flight(&t, &contact_from(0.0199, false)).len(), 1);
        }

        #[test]
        fn a_contact_cut_at_the_start_is_at_the_edge() {
            // Rule: a contact that touches the first sample is ContactAtEdge on that side,
            // with the edge's time and the contact time, whatever the flight.
            // Source: by hand: first sample at 0 s; contact 0.0205..0.2185 s = 0.198 s.
            let t = stance(-300.0, 100.0, 1.0);
            let w = check_flight(&t, &contact_from(0.0205, true));
            let [TrialWarning::ContactAtEdge {
                side,
                edge_s,
                contact_time_s,
            }] = w[..]
            else {
                panic!("{w:?}")
            };
            assert_eq!((side, edge_s), (FlightSide::Before, 0.0));
            assert!((contact_time_s - 0.198).abs() < 1e-12, "{contact_time_s}");
        }

        /// 20 samples 1/16 s apart from `t0` (exact in binary), with these forces.
        fn coarse(t0: f64, fy: &[f64]) -> (Vec<f64>, Vec<f64>) {
            let time = (0..fy.len()).map(|i| t0 + i as f64 * 0.0625).collect();
            (time, fy.to_vec())
        }

        #[test]
        fn a_standing_sd_of_exactly_three_percent_of_the_mean_is_not_steady() {
            // Rule: a standing window's SD must be below STANDING_MAX_CV (3%) of its mean,
            // strictly.
            // Source: by hand: the 6-sample window 836, 764, 812, 788, 800, 800 has mean
            // 4800 / 6 = 800 and deviations ±36, ±12, 0, 0: squares 2 × (1296 + 144) =
            // 2880, SD √(2880 / 5) = √576 = 24 = 3% of 800 (0.03 × 800 rounds to 24.0,
            // asserted). Sums of integers are exact. With ±11 instead of ±12 the SD is
            // √(2834 / 5) = 23.8 < 24: standing, 800 N = 81.58 kg against 55 kg.
            assert_eq!(STANDING_MAX_CV * 800.0, 24.0);
            let mut fy = vec![836.0, 764.0, 812.0, 788.0, 800.0, 800.0];
            fy.resize(20, 0.0);
            let (time, f) = coarse(0.0, &fy);
            assert_eq!(
                check_c3d_mass(&time, &f, 55.0),
                None,
                "SD 24 N is exactly 3% of 800 N: not below it, no standing"
            );
            fy[2] = 811.0;
            fy[3] = 789.0;
            let (time, f) = coarse(0.0, &fy);
            let w = check_c3d_mass(&time, &f, 55.0).expect("SD 23.8 N < 24 N: standing");
            assert!(
                matches!(w, TrialWarning::C3dMass { plate_kg, .. } if plate_kg == 800.0 / G),
                "{w:?}"
            );
        }

        #[test]
        fn a_record_of_two_samples_can_hold_a_standing_window() {
            // Rule: two samples are enough when they span the standing window.
            // Source: by hand: 0 and 0.3125 s: interval 0.3125 s, window
            // ceil(0.3 / 0.3125) + 1 = 2 samples; 700 N twice (SD 0) is 71.38 kg
            // against 55 kg. Fewer than two samples: no verdict.
            let w = check_c3d_mass(&[0.0, 0.3125], &[700.0, 700.0], 55.0)
                .expect("two samples 0.3125 s apart fill a 2-sample window");
            assert_eq!(
                w,
                TrialWarning::C3dMass {
                    stored_kg: 55.0,
                    plate_kg: 700.0 / G,
                    start_s: 0.0,
                    duration_s: 0.3125
                }
            );
            assert_eq!(check_c3d_mass(&[0.0], &[700.0], 55.0), None);
            assert_eq!(check_c3d_mass(&[], &[], 55.0), None);
        }

        #[test]
        fn times_that_go_backwards_give_no_standing_verdict() {
            // Rule: a mean interval that is not positive gives no verdict.
            // Source: by hand: the 20 coarse times reversed step by −0.0625 s; 700 N
            // throughout would otherwise be standing at 71.38 kg against 55 kg.
            let (mut time, fy) = coarse(0.0, &[700.0; 20]);
            assert!(check_c3d_mass(&time, &fy, 55.0).is_some());
            time.reverse();
            assert_eq!(check_c3d_mass(&time, &fy, 55.0), None);
        }

        #[test]
        fn a_standing_stretch_inside_the_record_is_found_with_its_times() {
            // Rule: the steadiest window and the qualifying windows next to it make the
            // stretch; its mean is the weighing, its first and last samples its times.
            // Source: by hand: 20 samples 1/16 s apart from t = 10 s (interval
            // 1.1875 / 19 = 0.0625 s, window 6 samples). Samples 0–3 are 50 N (below half
            // of 55 kg's weight), 4–11 stand: 702, 700 ×6, 698; then 0 N. Windows 4, 5, 6
            // qualify, 5 (all 700) is the steadiest; the stretch is samples 4–11: mean
            // 5600 / 8 = 700 N (71.38 kg), from 10.25 s for 11 × 0.0625 − 4 × 0.0625 =
            // 0.4375 s.
            let mut fy = vec![50.0; 4];
            fy.extend([702.0, 700.0, 700.0, 700.0, 700.0, 700.0, 700.0, 698.0]);
            fy.resize(20, 0.0);
            let (time, f) = coarse(10.0, &fy);
            assert_eq!(
                check_c3d_mass(&time, &f, 55.0),
                Some(TrialWarning::C3dMass {
                    stored_kg: 55.0,
                    plate_kg: 700.0 / G,
                    start_s: 10.25,
                    duration_s: 0.4375
                })
            );
            // Five standing samples (0.25 s) are too short, wherever the record starts.
            let mut fy = vec![50.0; 4];
            fy.extend([700.0; 5]);
            fy.resize(20, 0.0);
            let (time, f) = coarse(10.0, &fy);
            assert_eq!(check_c3d_mass(&time, &f, 55.0), None);
        }

        #[test]
        fn of_two_standing_stretches_the_steadier_relative_to_its_mean_is_used() {
            // Rule: the best window has the least SD / mean (not the least SD).
            // Source: by hand: samples 0–5 alternate 700 ± 10 (SD 10·√1.2 = 10.95 N,
            // 1.56% of 700), 10–15 alternate 1400 ± 15 (SD 16.43 N, 1.17% of 1400), zeros
            // between and after. The second is steadier relative to its mean: the plate
            // weighs 1400 / g = 142.76 kg, from 0.625 s for 0.3125 s.
            let mut fy = vec![0.0; 20];
            for i in 0..6 {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                fy[i] = 700.0 + sign * 10.0;
                fy[10 + i] = 1400.0 + sign * 15.0;
            }
            let (time, f) = coarse(0.0, &fy);
            assert_eq!(
                check_c3d_mass(&time, &f, 55.0),
                Some(TrialWarning::C3dMass {
                    stored_kg: 55.0,
                    plate_kg: 1400.0 / G,
                    start_s: 0.625,
                    duration_s: 0.3125
                })
            );
        }
    }
}
