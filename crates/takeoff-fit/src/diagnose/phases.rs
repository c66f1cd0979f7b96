//! Where a fit fails: the residual by phase (passive impact, active phase,
//! the last 30 ms) and component, the peak and timing errors, the
//! force-direction error in the Fx–Fy plane (paper Fig. 8B), and whether the
//! residual is noise or structure against the recording's own noise floor.

use super::DiagnoseOptions;
use crate::fit::FitArtefacts;
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::stats;
use serde::{Deserialize, Serialize};
use takeoff_model::Vec2;

/// Residual statistics of one phase and component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseStats {
    /// `passive`, `active` or `late`.
    pub phase: String,
    /// `fx` or `fy`.
    pub component: String,
    /// Start of the phase (s from touch-down).
    pub from_s: f64,
    /// End of the phase (s).
    pub to_s: f64,
    /// Samples.
    pub n: usize,
    /// Mean of model − measured (N).
    #[serde(rename = "bias_N")]
    pub bias_n: f64,
    /// RMS of model − measured (N).
    #[serde(rename = "rms_N")]
    pub rms_n: f64,
    /// Share of the total squared error.
    pub share: f64,
    /// Impulse error ∫(model − measured) dt over the phase (N s).
    #[serde(rename = "impulse_error_Ns")]
    pub impulse_error_ns: f64,
    /// Mean force-direction error in the Fx–Fy plane, model − measured (deg,
    /// weighted by the measured force); only on the `fx` row of each phase.
    pub direction_error_deg: Option<f64>,
}

/// Peak and timing errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakErrors {
    /// Measured passive peak (N) and its time (s), if the measured Fy has one.
    #[serde(with = "crate::serde_forms::opt_peak")]
    pub measured_passive: Option<[f64; 2]>,
    /// Model passive peak (N) and time (s), if the model's Fy has one.
    #[serde(with = "crate::serde_forms::opt_peak")]
    pub model_passive: Option<[f64; 2]>,
    /// Measured active peak of Fy after the passive phase (N, s).
    #[serde(with = "crate::serde_forms::peak")]
    pub measured_active: [f64; 2],
    /// Model active peak (N, s).
    #[serde(with = "crate::serde_forms::peak")]
    pub model_active: [f64; 2],
    /// Model contact time − measured (s).
    pub contact_time_error_s: Option<f64>,
}

/// Whiteness of the residual.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Whiteness {
    /// Ljung–Box p-value of the Fx residual (10 lags).
    pub p_fx: f64,
    /// Ljung–Box p-value of the Fy residual.
    pub p_fy: f64,
    /// Runs-test z of the Fx residual's signs.
    pub runs_z_fx: f64,
    /// Runs-test z of the Fy residual's signs.
    pub runs_z_fy: f64,
    /// Lag-1 autocorrelation of the Fx residual.
    pub lag1_fx: f64,
    /// Lag-1 autocorrelation of the Fy residual.
    pub lag1_fy: f64,
    /// Both components pass at the chosen level.
    pub white: bool,
}

/// The noise floor of a recording: one figure per component and how it
/// was obtained (see [`noise_floor`] and docs/diagnosis.md).
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseFloor {
    /// Fx noise SD (N).
    pub sx: f64,
    /// Fy noise SD (N).
    pub sy: f64,
    /// How they were obtained, in words.
    pub source: String,
}

impl NoiseFloor {
    /// Both components pooled: √((σx² + σy²)/2) (N).
    pub fn pooled(&self) -> f64 {
        ((self.sx * self.sx + self.sy * self.sy) / 2.0).sqrt()
    }
}

/// Share of exact zeros in the flight's Fy above which a plate is taken as
/// zero-thresholded (noise writes an exact 0.0 almost never).
const ZERO_SHARE: f64 = 0.2;

/// Fewest flight samples (unthresholded, or non-zero on a thresholded plate)
/// for a flight estimate.
const MIN_FLIGHT: usize = 8;

/// Flight and in-contact estimates are combined only when they agree within
/// this factor; otherwise the in-contact one is kept (the flight holds
/// something else: another stance, a drift the line does not remove).
const AGREE_FACTOR: f64 = 2.0;

/// The precision of a robust SD of second differences against the SD of
/// as many independent samples: the MAD's efficiency (0.37) times about 1/2
/// for the overlap of neighbouring second differences. The weight of the
/// in-contact estimate is this × its sample count.
const CONTACT_WEIGHT: f64 = 0.2;

/// Weight of a censored-normal flight estimate per flight sample (the share
/// of zeros carries less information than the samples themselves).
const CENSORED_WEIGHT: f64 = 0.3;

/// Lag-1 autocorrelation of a force plate's noise at 1 kHz, assumed when
/// the flight cannot measure it (zero-thresholded or short): measured
/// 0.11–0.23 on an unloaded plate and in flight (fixtures/realistic/README.md,
/// the Geiger drop jump); at another rate ρ^(1000 Hz / rate), one
/// correlation time of 0.62 ms.
const ASSUMED_LAG1_1KHZ: f64 = 0.2;

/// How far from the contact flight samples count (s): only the contact's
/// neighbourhood, not other stances of a long record.
const FLIGHT_REACH_S: f64 = 0.3;

/// An RMSE within this factor of the noise floor is "at the floor" (15%:
/// the spread of a noise SD estimated from a few hundred samples, and of the
/// floor's own estimate).
pub(super) const NEAR_FLOOR: f64 = 1.15;

/// Whether an RMSE of `rmse` N is at a noise floor of `noise` N
/// ([`NEAR_FLOOR`]).
pub(super) fn near_floor(rmse: f64, noise: f64) -> bool {
    rmse <= NEAR_FLOOR * noise
}

/// One component's flight estimate.
struct FlightEstimate {
    sd: f64,
    weight: f64,
    lag1: Option<f64>,
    words: String,
}

/// The flight estimate of one component: `v` at times `t` on both sides of
/// the contact (`before` marks the side), or the censored-normal estimate
/// when the plate is zero-thresholded below `threshold`.
fn flight_estimate(
    t: &[f64],
    v: &[f64],
    before: &[bool],
    thresholded: Option<(f64, f64)>,
) -> Option<FlightEstimate> {
    if let Some((share, threshold)) = thresholded {
        let nonzero = v.iter().filter(|x| **x != 0.0).count();
        if nonzero < MIN_FLIGHT {
            return None;
        }
        let sd = stats::censored_normal_sd(share, threshold)?;
        return Some(FlightEstimate {
            sd,
            weight: CENSORED_WEIGHT * v.len() as f64,
            lag1: None,
            words: format!(
                "censored-normal flight estimate ({:.0}% of {} flight samples are zeros below {:.1} N)",
                100.0 * share,
                v.len(),
                threshold
            ),
        });
    }
    if v.len() < MIN_FLIGHT {
        return None;
    }
    // Each side detrended on its own (a drifting baseline), then one robust SD.
    let mut resid = Vec::with_capacity(v.len());
    let mut lag1 = Vec::new();
    for side in [true, false] {
        let idx: Vec<usize> = (0..v.len()).filter(|&i| before[i] == side).collect();
        if idx.len() < 3 {
            resid.extend(idx.iter().map(|&i| v[i] - stats::mean(v)));
            continue;
        }
        let ts: Vec<f64> = idx.iter().map(|&i| t[i]).collect();
        let vs: Vec<f64> = idx.iter().map(|&i| v[i]).collect();
        let d = stats::detrended(&ts, &vs);
        if d.len() >= 15 {
            lag1.push((stats::autocorrelation(&d, 1)[0], d.len()));
        }
        resid.extend(d);
    }
    let n_lag: usize = lag1.iter().map(|l| l.1).sum();
    Some(FlightEstimate {
        // The plain SD: flight noise has no impact corners to be robust
        // against, and the SD is twice as precise as the MAD.
        sd: stats::sd(&resid),
        weight: resid.len() as f64,
        // The colour is measured where there are enough samples for it
        // (the SE of a lag-1 autocorrelation is about 1/√n).
        lag1: (n_lag >= 30)
            .then(|| lag1.iter().map(|(r, n)| r * *n as f64).sum::<f64>() / n_lag as f64),
        words: format!("flight, {} samples, detrended", resid.len()),
    })
}

/// The noise floor of one component from its flight estimate (if any) and
/// the in-contact residual `r` (measured − model in the contact).
fn component_floor(
    flight: Option<FlightEstimate>,
    r: &[f64],
    measured: &[f64],
    why_no_flight: &str,
    dt: f64,
) -> (f64, String) {
    let (rho, colour) = match flight.as_ref().and_then(|f| f.lag1) {
        Some(r) => {
            let r = r.clamp(0.0, 0.9);
            (r, format!(", lag-1 {r:.2} from the flight"))
        }
        None => {
            let r = ASSUMED_LAG1_1KHZ.powf(dt / 0.001);
            (r, format!(", assumed plate lag-1 {r:.2}"))
        }
    };
    let c = stats::noise_from_residual_second_differences(r, rho);
    let contact_words = format!(
        "in-contact residual second differences, {} samples{colour}",
        r.len()
    );
    let (sd, words) = match (flight, c.is_finite() && c > 0.0) {
        (Some(f), true) => {
            let ratio = f.sd / c;
            if (1.0 / AGREE_FACTOR..=AGREE_FACTOR).contains(&ratio) {
                let wc = CONTACT_WEIGHT * r.len() as f64;
                let ln = (f.weight * f.sd.ln() + wc * c.ln()) / (f.weight + wc);
                (
                    ln.exp(),
                    format!(
                        "{} ({:.1} N) and {contact_words} ({c:.1} N), weighted {:.0}:{:.0}",
                        f.words, f.sd, f.weight, wc
                    ),
                )
            } else {
                (
                    c,
                    format!(
                        "{contact_words} ({} gives {:.1} N, more than {AGREE_FACTOR}x away: not used)",
                        f.words, f.sd
                    ),
                )
            }
        }
        (Some(f), false) => (f.sd, f.words),
        (None, true) => (c, format!("{contact_words} ({why_no_flight})")),
        (None, false) => (f64::NAN, format!("no estimate ({why_no_flight})")),
    };
    // The resolution of the values is a lower bound: quantisation noise of
    // a step q has SD q/√12.
    let q = stats::resolution(measured).map_or(0.0, |q| q / 12f64.sqrt());
    if sd.is_nan() || sd < q || sd <= 0.0 {
        let q = if q > 0.0 { q } else { f64::MIN_POSITIVE };
        return (q, format!("the resolution of the values ({words})"));
    }
    (sd, words)
}

/// The noise floor of a measurement, per component, from the flight samples
/// near the contact and from the high-frequency content of the in-contact
/// residual `rx`, `ry` (model − measured at the compared samples):
///
/// * flight (more than 10 ms and less than 300 ms from the contact): each
///   side detrended, a robust SD; on a zero-thresholded plate (at least 20%
///   of the flight's Fy exact zeros) the censored-normal estimate of Fy from
///   the share of zeros and the smallest non-zero value, and none for Fx
///   (whose zeros follow Fy's);
/// * in contact: the robust SD of the residual's second differences, which
///   the signal's curvature does not enter, corrected for the AR(1) colour
///   measured in the flight (when it has at least 30 samples; else a
///   plate's typical colour, `ASSUMED_LAG1_1KHZ`);
/// * the two are combined with weights by their precision (in logarithms)
///   when they agree within a factor 2, else the in-contact one is taken;
///   the values' resolution / √12 is the lower bound.
///
/// The figure moves smoothly with the number of flight samples (no switch
/// at a count), and is above 0 whenever there are contact samples.
pub fn noise_floor(problem: &FitProblem, rx: &[f64], ry: &[f64]) -> NoiseFloor {
    let m = problem.measurement();
    let tc = m.contact_time_s;
    let idx: Vec<usize> = (0..m.time_s.len())
        .filter(|&i| {
            let t = m.time_s[i];
            (t < -0.01 && t > -0.01 - FLIGHT_REACH_S)
                || (t > tc + 0.01 && t < tc + 0.01 + FLIGHT_REACH_S)
        })
        .collect();
    let ft: Vec<f64> = idx.iter().map(|&i| m.time_s[i]).collect();
    let fx: Vec<f64> = idx.iter().map(|&i| m.fx_n[i]).collect();
    let fy: Vec<f64> = idx.iter().map(|&i| m.fy_n[i]).collect();
    let before: Vec<bool> = ft.iter().map(|t| *t < 0.0).collect();
    let zeros = fy.iter().filter(|v| **v == 0.0).count();
    let share = zeros as f64 / fy.len().max(1) as f64;
    let threshold = fy
        .iter()
        .filter(|v| **v != 0.0)
        .map(|v| v.abs())
        .min_by(f64::total_cmp);
    let thresholded = !fy.is_empty() && share >= ZERO_SHARE;
    let (flight_y, flight_x, why) = if thresholded {
        let why = match threshold {
            Some(th) => format!(
                "the flight is zero-thresholded below {th:.1} N: {zeros} of {} samples are exact zeros",
                fy.len()
            ),
            None => format!("the flight is zero-thresholded: all {} samples are exact zeros", fy.len()),
        };
        let fy_est = threshold.and_then(|th| flight_estimate(&ft, &fy, &before, Some((share, th))));
        (fy_est, None, why)
    } else {
        let why = format!("{} flight samples", fy.len());
        (
            flight_estimate(&ft, &fy, &before, None),
            flight_estimate(&ft, &fx, &before, None),
            why,
        )
    };
    // In-contact residuals, measured − model (the sign does not matter).
    let t = problem.times();
    let inside: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= 0.0 && t[i] <= tc)
        .collect();
    let cx: Vec<f64> = inside.iter().map(|&i| rx[i]).collect();
    let cy: Vec<f64> = inside.iter().map(|&i| ry[i]).collect();
    let mx: Vec<f64> = inside.iter().map(|&i| problem.fx()[i]).collect();
    let my: Vec<f64> = inside.iter().map(|&i| problem.fy()[i]).collect();
    let dt = m.dt();
    let (sy, wy) = component_floor(flight_y, &cy, &my, &why, dt);
    let (sx, wx) = component_floor(flight_x, &cx, &mx, &why, dt);
    // Fy's words; Fx's too when it was obtained another way.
    let method = |w: &str| w.split(" (").next().unwrap_or("").to_string();
    let source = if method(&wx) == method(&wy) {
        format!("Fy: {wy}; Fx the same way")
    } else {
        format!("Fy: {wy}; Fx: {wx}")
    };
    NoiseFloor { sx, sy, source }
}

/// Whiteness of residual vectors (N).
pub fn whiteness(rx: &[f64], ry: &[f64], alpha: f64) -> Whiteness {
    let p = |r: &[f64]| stats::chi2_sf(stats::ljung_box(r, 10), 10.0);
    let (p_fx, p_fy) = (p(rx), p(ry));
    Whiteness {
        p_fx,
        p_fy,
        runs_z_fx: stats::runs_z(rx),
        runs_z_fy: stats::runs_z(ry),
        lag1_fx: stats::autocorrelation(rx, 1)[0],
        lag1_fy: stats::autocorrelation(ry, 1)[0],
        white: p_fx > alpha && p_fy > alpha,
    }
}

/// Phase boundaries (s from touch-down) for a contact of `tc` seconds.
pub(super) fn phase_bounds(
    tc: f64,
    passive: f64,
    late: f64,
    end: f64,
) -> [(&'static str, f64, f64); 3] {
    let p = passive.min(tc / 3.0);
    let l = (tc - late).max(p);
    [
        ("passive", f64::NEG_INFINITY, p),
        ("active", p, l),
        ("late", l, end + 1.0),
    ]
}

/// Residual statistics by phase.
fn phases(problem: &FitProblem, f: &[Vec2], opts: &DiagnoseOptions) -> Vec<PhaseStats> {
    let t = problem.times();
    let (fx, fy) = (problem.fx(), problem.fy());
    let dt = problem.measurement().dt();
    let total: f64 = (0..t.len())
        .map(|i| (f[i].x - fx[i]).powi(2) + (f[i].y - fy[i]).powi(2))
        .sum();
    let tc = problem.measurement().contact_time_s;
    let mut out = Vec::new();
    for (name, a, b) in phase_bounds(tc, opts.passive_s, opts.late_s, *t.last().unwrap_or(&0.0)) {
        let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= a && t[i] < b).collect();
        if idx.is_empty() {
            continue;
        }
        // Direction error, weighted by the measured force magnitude.
        let (mut wsum, mut dsum) = (0.0, 0.0);
        for &i in &idx {
            let w = (fx[i] * fx[i] + fy[i] * fy[i]).sqrt();
            if w > 0.2 * problem.body_weight() && f[i].norm() > 0.0 {
                let d = (f[i].x.atan2(f[i].y) - fx[i].atan2(fy[i])).to_degrees();
                wsum += w;
                dsum += w * d;
            }
        }
        for (comp, meas, get) in [
            ("fx", fx, (|v: &Vec2| v.x) as fn(&Vec2) -> f64),
            ("fy", fy, |v: &Vec2| v.y),
        ] {
            let r: Vec<f64> = idx.iter().map(|&i| get(&f[i]) - meas[i]).collect();
            out.push(PhaseStats {
                phase: name.into(),
                component: comp.into(),
                from_s: t[idx[0]],
                to_s: t[*idx.last().unwrap_or(&0)],
                n: idx.len(),
                bias_n: stats::mean(&r),
                rms_n: stats::rms(&r),
                share: r.iter().map(|x| x * x).sum::<f64>() / total.max(1e-300),
                impulse_error_ns: r.iter().sum::<f64>() * dt,
                direction_error_deg: (comp == "fx" && wsum > 0.0).then(|| dsum / wsum),
            });
        }
    }
    out
}

/// The passive and active peaks of a sampled Fy (times from touch-down) in
/// a contact of `tc` seconds. `measured` is `Some((noise SD, body weight))`
/// for a measured force (the detector of [`stats::measured_passive_peak`],
/// searched in the first 40% of the contact, with or without noise) and
/// `None` for the model's noise-free force (the first maximum followed by a
/// dip of 2%, [`takeoff_model::signal::passive_phase`]).
fn peaks_of(
    t: &[f64],
    fy: &[f64],
    passive_s: f64,
    tc: f64,
    measured: Option<(f64, f64)>,
    dt: f64,
) -> (Option<[f64; 2]>, [f64; 2]) {
    let contact: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 0.0).collect();
    let y: Vec<f64> = contact.iter().map(|&i| fy[i]).collect();
    let phase = match measured {
        Some((noise_sd, bw)) => {
            let search = contact.iter().take_while(|&&i| t[i] <= 0.4 * tc).count();
            stats::measured_passive_peak(&y, dt, noise_sd, bw, search)
        }
        None => {
            let window = contact
                .iter()
                .take_while(|&&i| t[i] <= 2.0 * passive_s)
                .count();
            takeoff_model::signal::passive_phase(&y[..window.min(y.len())])
        }
    };
    let passive = phase.map(|(p, _)| [y[p], t[contact[p]]]);
    // The active peak is searched after the trough that ends the passive phase.
    let after = phase.map_or(0.0, |(_, trough)| t[contact[trough]]);
    let (mut best, mut bt) = (f64::NEG_INFINITY, 0.0);
    for &i in &contact {
        if t[i] > after && fy[i] > best {
            best = fy[i];
            bt = t[i];
        }
    }
    (passive, [best, bt])
}

/// The passive and active peaks of a model's noise-free Fy.
pub(super) fn model_peaks(
    t: &[f64],
    fy: &[f64],
    passive_s: f64,
    tc: f64,
    dt: f64,
) -> (Option<[f64; 2]>, [f64; 2]) {
    peaks_of(t, fy, passive_s, tc, None, dt)
}

/// Where a fit fails, from its artefacts (no simulation).
pub(super) struct Misfit {
    /// Noise floor of the recording, both components (N).
    pub noise: f64,
    /// How it was estimated.
    pub noise_source: String,
    /// The whiteness of the residual.
    pub white: Whiteness,
    /// The residual by phase and component.
    pub phases: Vec<PhaseStats>,
    /// Peak and timing errors.
    pub peaks: PeakErrors,
    /// White residual with an RMSE within 15% of the noise floor.
    pub fits_to_noise: bool,
}

impl Misfit {
    pub(super) fn of(
        problem: &FitProblem,
        result: &FitResult,
        artefacts: &FitArtefacts,
        opts: &DiagnoseOptions,
    ) -> Misfit {
        let params = artefacts.params();
        let f = artefacts.forces();
        let n = problem.n_samples();
        let (fx, fy) = (problem.fx(), problem.fy());
        let rx: Vec<f64> = (0..n).map(|i| f[i].x - fx[i]).collect();
        let ry: Vec<f64> = (0..n).map(|i| f[i].y - fy[i]).collect();
        let floor = noise_floor(problem, &rx, &ry);
        let (sy, noise) = (floor.sy, floor.pooled());
        let noise_source = floor.source;
        let white = whiteness(&rx, &ry, opts.white_alpha);
        let phases = phases(problem, f, opts);
        let t = problem.times();
        let model_y: Vec<f64> = f.iter().map(|v| v.y).collect();
        let dt = problem.measurement().dt();
        let tc = problem.measurement().contact_time_s;
        let bw = problem.body_weight();
        let (mp, ma) = peaks_of(t, fy, opts.passive_s, tc, Some((sy, bw)), dt);
        let (pp, pa) = model_peaks(t, &model_y, opts.passive_s, tc, dt);
        let peaks = PeakErrors {
            measured_passive: mp,
            model_passive: pp,
            measured_active: ma,
            model_active: pa,
            contact_time_error_s: result
                .model_summary
                .contact_time_s
                .map(|c| c + params[problem.model().len()] - result.measured_contact_time_s),
        };
        let fits_to_noise = white.white && near_floor(result.rmse_n, noise);
        Misfit {
            noise,
            noise_source,
            white,
            phases,
            peaks,
            fits_to_noise,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noise floor of a spring–mass record at its truth (1 kHz, 1% BW
    /// of white noise, 50 ms of flight either side), after `edit` of the
    /// measurement.
    fn floor_of(edit: impl Fn(&mut crate::Measurement)) -> (NoiseFloor, f64) {
        let (problem, a, noise) = crate::synth::spring_mass_at_truth(9, edit);
        let (f, n) = (a.forces(), problem.n_samples());
        let rx: Vec<f64> = (0..n).map(|i| f[i].x - problem.fx()[i]).collect();
        let ry: Vec<f64> = (0..n).map(|i| f[i].y - problem.fy()[i]).collect();
        (noise_floor(&problem, &rx, &ry), noise)
    }

    #[test]
    fn the_floor_of_white_noise_is_its_sd_from_flight_and_contact() {
        // Source: the recording's known noise, 7.35 N in each component.
        let (f, noise) = floor_of(|_| {});
        assert!(
            (f.sx / noise - 1.0).abs() < 0.2,
            "sx {} vs {noise} ({})",
            f.sx,
            f.source
        );
        assert!(
            (f.sy / noise - 1.0).abs() < 0.2,
            "sy {} vs {noise} ({})",
            f.sy,
            f.source
        );
        assert!(!f.source.contains("zero-thresholded"), "{}", f.source);
    }

    #[test]
    fn a_zero_thresholded_flight_gives_the_censored_estimate_not_zero() {
        // The plate's software zeroes everything below 8 N: the flight's Fy
        // is mostly exact zeros, which must not read as a floor of 0 N
        // (what the last round's real recordings showed).
        let (f, noise) = floor_of(|m| {
            let tc = m.contact_time_s;
            for (v, &t) in m.fy_n.iter_mut().zip(&m.time_s) {
                if (t < 0.0 || t > tc) && v.abs() < 8.0 {
                    *v = 0.0;
                }
            }
        });
        // The threshold is the smallest value the plate kept, just above 8 N.
        assert!(
            f.source.contains("zero-thresholded below 8."),
            "{}",
            f.source
        );
        assert!(
            f.sy > 0.5 * noise && f.sy < 2.0 * noise,
            "sy {} vs {noise} ({})",
            f.sy,
            f.source
        );
    }

    #[test]
    fn a_flight_that_disagrees_leaves_the_floor_to_the_contact_s_own_samples() {
        // An alternating ±20 N in the flight only (another machine's hum on
        // the unloaded plate): the flight's SD, some 21 N, is more than twice
        // the contact's, so the floor is the in-contact estimate from the
        // contact's samples alone: the recording's 7.35 N within 20%.
        let (f, noise) = floor_of(|m| {
            let tc = m.contact_time_s;
            for (i, &t) in m.time_s.iter().enumerate() {
                if t < 0.0 || t > tc {
                    let hum = if i % 2 == 0 { 20.0 } else { -20.0 };
                    m.fx_n[i] += hum;
                    m.fy_n[i] += hum;
                }
            }
        });
        assert!(f.source.contains("not used"), "{}", f.source);
        for s in [f.sx, f.sy] {
            assert!(
                (s / noise - 1.0).abs() < 0.2,
                "{s} vs {noise} ({})",
                f.source
            );
        }
    }

    #[test]
    fn the_pooled_floor_is_the_rms_of_the_two_components() {
        // √((3² + 4²)/2) = √12.5.
        let f = NoiseFloor {
            sx: 3.0,
            sy: 4.0,
            source: String::new(),
        };
        assert!((f.pooled() - 12.5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn the_phases_are_the_first_40_ms_the_last_30_ms_and_between() {
        // Source: by hand. A 150 ms contact: passive to 40 ms, late from
        // 120 ms to the end of the record plus 1 s.
        let b = phase_bounds(0.150, 0.040, 0.030, 0.2);
        assert_eq!(b[0], ("passive", f64::NEG_INFINITY, 0.040));
        assert_eq!(b[1], ("active", 0.040, 0.150 - 0.030));
        assert_eq!(b[2], ("late", 0.150 - 0.030, 1.2));
        // A 60 ms contact: the passive phase is at most a third of it (20 ms).
        let b = phase_bounds(0.060, 0.040, 0.030, 0.1);
        assert_eq!(b[0].2, 0.020);
        assert_eq!(b[1], ("active", 0.020, 0.060 - 0.030));
        // 45 ms: the late phase would start before the passive one ends.
        let b = phase_bounds(0.045, 0.040, 0.030, 0.1);
        assert_eq!(b[1], ("active", 0.015, 0.015));
        assert_eq!(b[2].1, 0.015);
    }

    /// A passive peak of 1500 N (SD 4 ms) at 15 ms on a half-sine of 2000 N
    /// over a 200 ms contact, sampled at 1 kHz from 20 ms before touch-down.
    fn two_peaks() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (-20..=200).map(|i| i as f64 * 1e-3).collect();
        let fy = t
            .iter()
            .map(|&t| {
                if t < 0.0 {
                    0.0
                } else {
                    1500.0 * (-0.5 * ((t - 0.015) / 0.004).powi(2)).exp()
                        + 2000.0 * (std::f64::consts::PI * t / 0.2).sin()
                }
            })
            .collect();
        (t, fy)
    }

    #[test]
    fn the_peaks_are_the_impact_and_the_active_maximum_after_its_trough() {
        // Source: the curve's own maxima. The impact sums to 1500 + 2000
        // sin(0.075 π) = 1966.9 N at the 15 ms sample (the rising half-sine
        // moves the continuous maximum some 0.1 ms later); the active peak is
        // 2000 N at 100 ms.
        let (t, fy) = two_peaks();
        let (passive, active) = model_peaks(&t, &fy, 0.040, 0.2, 1e-3);
        let p = passive.expect("the model's impact peak");
        assert!((p[0] - 1966.9).abs() < 0.1, "{p:?}");
        assert!((p[1] - 0.015).abs() < 1e-12, "{p:?}");
        assert!((active[0] - 2000.0).abs() < 1e-9, "{active:?}");
        assert!((active[1] - 0.100).abs() < 1e-12, "{active:?}");
        // The measured detector (noise 5 N, body weight 735 N) sees the same.
        let (passive, active) = peaks_of(&t, &fy, 0.040, 0.2, Some((5.0, 735.0)), 1e-3);
        let p = passive.expect("the record's impact peak");
        assert!((p[1] - 0.015).abs() < 0.002, "{p:?}");
        assert!((p[0] / 1966.9 - 1.0).abs() < 0.02, "{p:?}");
        assert!((active[1] - 0.100).abs() < 1e-12, "{active:?}");
        // A half-sine alone has no impact; its only peak is the active one.
        let plain: Vec<f64> = t
            .iter()
            .map(|&t| 2000.0 * (std::f64::consts::PI * t.max(0.0) / 0.2).sin())
            .collect();
        let (passive, active) = model_peaks(&t, &plain, 0.040, 0.2, 1e-3);
        assert_eq!(passive, None);
        assert!((active[1] - 0.100).abs() < 1e-12, "{active:?}");
    }

    /// (x, y) turned by `deg` away from the vertical: the angle atan2(x, y)
    /// grows by `deg`.
    fn turned(x: f64, y: f64, deg: f64) -> Vec2 {
        let (s, c) = deg.to_radians().sin_cos();
        Vec2::new(x * c + y * s, y * c - x * s)
    }

    #[test]
    fn the_phase_statistics_of_a_known_offset_and_a_known_turn() {
        // Source: by hand. A model 5 N above the measured Fy everywhere: in
        // every phase the Fy bias and RMS are 5 N, the impulse error
        // 5 N × n × dt, the share of the squared error n / N; Fx is exact.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(9, |_| {});
        let opts = DiagnoseOptions::new(1);
        let (fx, fy) = (problem.fx(), problem.fy());
        let n = problem.n_samples();
        let dt = problem.measurement().dt();
        let f: Vec<Vec2> = (0..n).map(|i| Vec2::new(fx[i], fy[i] + 5.0)).collect();
        let stats = phases(&problem, &f, &opts);
        assert_eq!(stats.len(), 6);
        let total: usize = stats
            .iter()
            .filter(|s| s.component == "fy")
            .map(|s| s.n)
            .sum();
        assert_eq!(total, n);
        for s in &stats {
            if s.component == "fy" {
                assert!((s.bias_n - 5.0).abs() < 1e-9, "{s:?}");
                assert!((s.rms_n - 5.0).abs() < 1e-9, "{s:?}");
                let impulse = 5.0 * s.n as f64 * dt;
                assert!((s.impulse_error_ns - impulse).abs() < 1e-9, "{s:?}");
                assert!((s.share - s.n as f64 / n as f64).abs() < 1e-12, "{s:?}");
            } else {
                assert!(s.bias_n.abs() < 1e-12 && s.rms_n.abs() < 1e-12, "{s:?}");
                assert_eq!(s.share, 0.0);
            }
        }
        // The force turned by 1° + |F|/BW degrees where the measured force
        // exceeds 0.2 BW and by 20° where it does not: the direction error
        // is the mean over the former weighted by |F|, Σ|F|(1 + |F|/BW) /
        // Σ|F|, in every phase that has such samples.
        let bw = problem.body_weight();
        let big = |i: usize| fx[i].hypot(fy[i]) > 0.2 * bw;
        // One sample of the active phase where the model has no force at all
        // has no direction to compare: it is left out.
        let t = problem.times();
        let none = (0..n).find(|&i| t[i] > 0.06 && big(i)).unwrap();
        let f: Vec<Vec2> = (0..n)
            .map(|i| {
                let a = fx[i].hypot(fy[i]);
                if i == none {
                    Vec2::new(0.0, 0.0)
                } else {
                    turned(fx[i], fy[i], if big(i) { 1.0 + a / bw } else { 20.0 })
                }
            })
            .collect();
        let stats = phases(&problem, &f, &opts);
        let mut seen = 0;
        for s in &stats {
            match (s.component.as_str(), s.direction_error_deg) {
                ("fx", Some(d)) => {
                    let (mut w, mut wd) = (0.0, 0.0);
                    let counted =
                        |i: usize| t[i] >= s.from_s && t[i] <= s.to_s && big(i) && i != none;
                    for i in (0..n).filter(|&i| counted(i)) {
                        let a = fx[i].hypot(fy[i]);
                        w += a;
                        wd += a * (1.0 + a / bw);
                    }
                    assert!((d - wd / w).abs() < 1e-9, "{d} vs {} ({s:?})", wd / w);
                    seen += 1;
                }
                ("fy", d) => assert_eq!(d, None),
                _ => {}
            }
        }
        assert!(seen >= 2, "{stats:?}");
    }

    #[test]
    fn a_fit_at_the_truth_fits_to_the_noise_and_one_with_a_missing_force_does_not() {
        // Source: recovery of a known truth. At 1% BW of white noise the
        // refitted spring–mass model leaves a white residual at the floor;
        // a 400 N bump the model lacks leaves structure far above it.
        let opts = DiagnoseOptions::new(4);
        for (bump, expected) in [(0.0, true), (400.0, false)] {
            let (problem, _, _) = crate::synth::spring_mass_at_truth(4, |m| {
                for (f, &t) in m.fy_n.iter_mut().zip(&m.time_s) {
                    *f += bump * (-0.5 * ((t - 0.06) / 0.012).powi(2)).exp();
                }
            });
            let out = crate::fit(&problem, &opts.fit, &|_| {});
            let misfit = Misfit::of(&problem, &out.result, &out.artefacts, &opts);
            assert_eq!(
                misfit.fits_to_noise, expected,
                "bump {bump} N: RMSE {} N, floor {} N, white {}",
                out.result.rmse_n, misfit.noise, misfit.white.white
            );
        }
    }

    #[test]
    fn a_plate_is_zero_thresholded_from_a_fifth_of_its_flight_in_exact_zeros() {
        // Source: ZERO_SHARE = 0.2 of the flight's Fy samples (more than
        // 10 ms from the contact) exact zeros. One exact zero, which noise
        // writes by chance, is not a thresholded plate; every other flight
        // sample zero is.
        for (one, thresholded) in [(true, false), (false, true)] {
            let (f, _) = floor_of(|m| {
                let tc = m.contact_time_s;
                let mut k = 0;
                for (v, &t) in m.fy_n.iter_mut().zip(&m.time_s) {
                    if t < -0.01 || t > tc + 0.01 {
                        if (one && k == 0) || (!one && k % 2 == 0) {
                            *v = 0.0;
                        }
                        k += 1;
                    }
                }
            });
            // (The censored estimate may then lose to the in-contact one;
            // its words still name the zeros.)
            assert_eq!(
                f.source.contains("zeros"),
                thresholded,
                "one zero only: {one}: {}",
                f.source
            );
        }
    }

    #[test]
    fn the_flight_reaches_three_hundred_milliseconds_before_the_contact() {
        // Source: the rule of `noise_floor`: flight samples are those more
        // than 10 ms and less than FLIGHT_REACH_S = 300 ms from the contact.
        // With 400 ms of flight prepended at 1 kHz, about 299 samples before
        // touch-down count (not the 279 of a reach ending at −290 ms), and
        // about 39 after take-off (the record's own 50 ms less 10 ms).
        let (f, _) = floor_of(|m| {
            let (t0, dt) = (m.time_s[0], m.dt());
            let k = 400;
            let mut t: Vec<f64> = (0..k).map(|i| t0 - (k - i) as f64 * dt).collect();
            let wiggle = |i: usize| if i % 2 == 0 { 5.0 } else { -5.0 };
            let mut fy: Vec<f64> = (0..k).map(wiggle).collect();
            let mut fx: Vec<f64> = (0..k).map(wiggle).collect();
            t.append(&mut m.time_s);
            fy.append(&mut m.fy_n);
            fx.append(&mut m.fx_n);
            (m.time_s, m.fy_n, m.fx_n) = (t, fy, fx);
        });
        let n: usize = f
            .source
            .split("flight, ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no count in {}", f.source));
        assert!((330..=345).contains(&n), "{n} flight samples: {}", f.source);
    }

    #[test]
    fn an_rmse_is_at_the_floor_within_fifteen_percent() {
        // Source: NEAR_FLOOR = 1.15; a 10 N floor.
        assert!(near_floor(11.49, 10.0));
        assert!(!near_floor(11.51, 10.0));
        assert!(near_floor(3.0, 10.0));
    }

    /// Residuals of `n` samples of white noise of SD `sd` (N), seed `seed`.
    fn white(n: usize, sd: f64, seed: u64) -> Vec<f64> {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| sd * crate::synth::normal(&mut rng))
            .collect()
    }

    fn flight_of(sd: f64) -> Option<FlightEstimate> {
        Some(FlightEstimate {
            sd,
            weight: 100.0,
            lag1: Some(0.0),
            words: "flight".into(),
        })
    }

    #[test]
    fn flight_and_contact_are_combined_only_within_a_factor_two() {
        // Source: by hand, the rule of `component_floor`: the logarithms
        // weighted 100 : 0.2 × 500 when the two agree within a factor 2,
        // else the in-contact estimate alone.
        let r = white(500, 14.0, 1);
        let measured: Vec<f64> = (0..500).map(|i| 1000.0 + 0.123 * i as f64).collect();
        let c = stats::noise_from_residual_second_differences(&r, 0.0);
        assert!((c / 14.0 - 1.0).abs() < 0.15, "{c}");
        let combined = |f: f64| ((100.0 * f.ln() + 100.0 * c.ln()) / 200.0).exp();
        for f in [10.0, 0.51 * c, 1.99 * c] {
            let (sd, words) = component_floor(flight_of(f), &r, &measured, "", 1e-3);
            assert!((sd - combined(f)).abs() < 1e-9 * sd, "{f}: {sd} ({words})");
            assert!(words.contains("weighted 100:100"), "{words}");
        }
        for f in [0.49 * c, 2.01 * c] {
            let (sd, words) = component_floor(flight_of(f), &r, &measured, "", 1e-3);
            assert_eq!(sd, c, "{f}: {words}");
            assert!(words.contains("not used"), "{words}");
        }
        // No flight: the in-contact estimate, with the plate's assumed colour.
        let (sd, words) = component_floor(None, &r, &measured, "no flight", 1e-3);
        let rho = ASSUMED_LAG1_1KHZ;
        assert_eq!(sd, stats::noise_from_residual_second_differences(&r, rho));
        assert!(words.contains("assumed plate lag-1 0.20"), "{words}");
    }

    #[test]
    fn a_residual_without_curvature_leaves_the_floor_to_the_flight() {
        // A residual along a straight line has no second differences: no
        // in-contact estimate (0 is not a noise SD), so the flight's 5 N.
        let r: Vec<f64> = (0..200).map(|i| 0.5 * i as f64).collect();
        let measured: Vec<f64> = (0..200).map(|i| 1000.0 + 0.123 * i as f64).collect();
        let (sd, words) = component_floor(flight_of(5.0), &r, &measured, "", 1e-3);
        assert_eq!(sd, 5.0, "{words}");
        assert_eq!(words, "flight");
    }

    #[test]
    fn the_values_resolution_bounds_the_floor_from_below() {
        // Source: quantisation noise of a step q has SD q/√12. Values in
        // steps of 5 N: at least 1.443 N.
        let measured: Vec<f64> = (0..500).map(|i| 5.0 * (200 + i % 37) as f64).collect();
        let q = 5.0 / 12f64.sqrt();
        let (sd, words) = component_floor(None, &white(500, 0.5, 2), &measured, "", 1e-3);
        assert!((sd - q).abs() < 1e-12, "{sd} ({words})");
        assert!(words.starts_with("the resolution of the values"), "{words}");
        // Noise above the resolution is the floor itself.
        let r = white(500, 3.0, 3);
        let (sd, _) = component_floor(None, &r, &measured, "", 1e-3);
        let c = stats::noise_from_residual_second_differences(&r, ASSUMED_LAG1_1KHZ);
        assert!(c > q);
        assert_eq!(sd, c);
    }

    #[test]
    fn a_side_of_the_flight_too_short_to_detrend_is_taken_about_the_mean() {
        // Source: by hand. A plate offset of 50 N with 1 N of noise: 40
        // samples after the contact, 2 before (too few to fit a line). Both
        // sides' residuals are about 1 N; taken about −mean they would be
        // 100 N (what a sign error makes of them).
        let noise = white(42, 1.0, 4);
        let t: Vec<f64> = (0..42)
            .map(|i| {
                if i < 2 {
                    -0.05 + 0.001 * i as f64
                } else {
                    0.2 + 0.001 * i as f64
                }
            })
            .collect();
        let v: Vec<f64> = noise.iter().map(|e| 50.0 + e).collect();
        let before: Vec<bool> = t.iter().map(|t| *t < 0.0).collect();
        let f = flight_estimate(&t, &v, &before, None).expect("42 flight samples");
        assert!(f.sd > 0.7 && f.sd < 1.3, "{}", f.sd);
        assert_eq!(f.weight, 42.0);
    }

    #[test]
    fn a_censored_flight_estimate_needs_eight_values_above_the_threshold() {
        // Source: MIN_FLIGHT = 8. 100 flight samples of a plate that zeroes
        // below 9 N: 7 values above it are too few, 8 are enough.
        let t: Vec<f64> = (0..100).map(|i| -0.3 + 0.001 * i as f64).collect();
        let before = vec![true; 100];
        let flight = |k: usize| {
            let v: Vec<f64> = (0..100).map(|i| if i < k { 9.5 } else { 0.0 }).collect();
            let share = (100 - k) as f64 / 100.0;
            flight_estimate(&t, &v, &before, Some((share, 9.0)))
        };
        assert!(flight(7).is_none());
        let f = flight(8).expect("8 values above the threshold");
        assert_eq!(f.sd, stats::censored_normal_sd(0.92, 9.0).unwrap());
        assert_eq!(f.weight, CENSORED_WEIGHT * 100.0);
        assert!(f.words.contains("92% of 100 flight samples"), "{}", f.words);
    }

    #[test]
    fn the_flight_measures_the_noise_colour_as_its_lag_1_autocorrelation() {
        // Source: the generating process. AR(1) noise with ρ = 0.5, 150
        // samples either side: the estimate is within 0.2 of 0.5 (its SE is
        // about 1/√300 = 0.06, plus the detrending's bias of −(1 + 3ρ)/n).
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let mut x = 0.0;
        let (mut t, mut v) = (Vec::new(), Vec::new());
        for i in 0..300 {
            x = 0.5 * x + 0.75f64.sqrt() * 5.0 * crate::synth::normal(&mut rng);
            t.push(if i < 150 {
                -0.2 + 0.001 * i as f64
            } else {
                0.3 + 0.001 * i as f64
            });
            v.push(x);
        }
        let before: Vec<bool> = t.iter().map(|t| *t < 0.0).collect();
        let f = flight_estimate(&t, &v, &before, None).unwrap();
        let lag1 = f.lag1.expect("300 samples measure a colour");
        assert!((lag1 - 0.5).abs() < 0.2, "lag-1 {lag1}");
        assert!((f.sd / 5.0 - 1.0).abs() < 0.2, "sd {}", f.sd);
    }

    #[test]
    fn a_record_that_ends_at_take_off_takes_its_flight_from_before_touch_down() {
        // The record cut 5 ms after take-off: the flight is the 50 ms
        // recorded before touch-down, less the 10 ms next to it: the samples
        // at −50 … −11 ms, 40 of them (41 on this time base, where the one
        // at −10 ms lies a rounding below −0.01 s), and its SD is the
        // recording's noise.
        let (f, noise) = floor_of(|m| {
            let keep = m
                .time_s
                .iter()
                .take_while(|&&t| t <= m.contact_time_s + 0.005)
                .count();
            m.time_s.truncate(keep);
            m.fx_n.truncate(keep);
            m.fy_n.truncate(keep);
        });
        assert!(
            f.source.starts_with("Fy: flight, 40 samples")
                || f.source.starts_with("Fy: flight, 41 samples"),
            "{}",
            f.source
        );
        assert!((f.sy / noise - 1.0).abs() < 0.25, "{} vs {noise}", f.sy);
    }

    #[test]
    fn flight_samples_count_only_within_300_ms_of_the_contact() {
        // Another stance from 350 ms after the take-off, in a record that
        // runs on: beyond the flight's reach, so the flight still agrees with
        // the contact and the two are combined.
        use rand::SeedableRng;
        let (f, _) = floor_of(|m| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
            let dt = m.time_s[1] - m.time_s[0];
            let tc = m.contact_time_s;
            let mut t = *m.time_s.last().unwrap();
            let sd = 0.01 * m.body_weight();
            while t < tc + 0.6 {
                t += dt;
                let next = if t > tc + 0.35 {
                    1000.0 * (std::f64::consts::PI * (t - tc - 0.35) / 0.25).sin()
                } else {
                    0.0
                };
                m.time_s.push(t);
                m.fx_n.push(sd * crate::synth::normal(&mut rng));
                m.fy_n.push(next + sd * crate::synth::normal(&mut rng));
            }
        });
        assert!(
            f.source.starts_with("Fy: flight, ") && f.source.contains("weighted"),
            "{}",
            f.source
        );
    }

    #[test]
    fn an_impact_is_searched_in_the_first_40_percent_of_the_contact() {
        // A 500 N bump (SD 4 ms) at 130 ms of a 200 ms half-sine: 65% into
        // the contact, so not an impact peak of the record.
        let (t, _) = two_peaks();
        let fy: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 0.0 {
                    0.0
                } else {
                    500.0 * (-0.5 * ((t - 0.13) / 0.004).powi(2)).exp()
                        + 2000.0 * (std::f64::consts::PI * t / 0.2).sin()
                }
            })
            .collect();
        let (passive, _) = peaks_of(&t, &fy, 0.040, 0.2, Some((5.0, 735.0)), 1e-3);
        assert_eq!(passive, None);
    }
}
