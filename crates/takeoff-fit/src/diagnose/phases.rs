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
    pub measured_passive: Option<[f64; 2]>,
    /// Model passive peak (N) and time (s), if the model's Fy has one.
    pub model_passive: Option<[f64; 2]>,
    /// Measured active peak of Fy after the passive phase (N, s).
    pub measured_active: [f64; 2],
    /// Model active peak (N, s).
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

/// The noise floor of a measurement: the SD of the flight samples (more than
/// 10 ms from the contact) when there are at least 20, else from the
/// second differences of the contact samples. Returns (σ_x, σ_y, source).
pub fn noise_floor(problem: &FitProblem) -> (f64, f64, String) {
    let m = problem.measurement();
    let tc = m.contact_time_s;
    let idx: Vec<usize> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] < -0.01 || m.time_s[i] > tc + 0.01)
        .collect();
    if idx.len() >= 20 {
        let fx: Vec<f64> = idx.iter().map(|&i| m.fx_n[i]).collect();
        let fy: Vec<f64> = idx.iter().map(|&i| m.fy_n[i]).collect();
        (
            stats::sd(&fx),
            stats::sd(&fy),
            format!("{} flight samples", idx.len()),
        )
    } else {
        (
            stats::noise_from_second_differences(problem.fx()),
            stats::noise_from_second_differences(problem.fy()),
            "second differences of the contact samples".into(),
        )
    }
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

/// The passive and active peaks of a sampled Fy (times from touch-down).
/// `noise_sd` is the force noise (0 for the model), `dt` the sampling interval.
fn peaks_of(
    t: &[f64],
    fy: &[f64],
    passive_s: f64,
    noise_sd: f64,
    dt: f64,
) -> (Option<[f64; 2]>, [f64; 2]) {
    let contact: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 0.0).collect();
    let y: Vec<f64> = contact.iter().map(|&i| fy[i]).collect();
    let window = contact
        .iter()
        .take_while(|&&i| t[i] <= 2.0 * passive_s)
        .count();
    let head = &y[..window.min(y.len())];
    let phase = if noise_sd > 0.0 {
        stats::measured_passive_phase(head, dt, noise_sd)
    } else {
        takeoff_model::signal::passive_phase(head)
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
        let (sx, sy, noise_source) = noise_floor(problem);
        let noise = ((sx * sx + sy * sy) / 2.0).sqrt();
        let white = whiteness(&rx, &ry, opts.white_alpha);
        let phases = phases(problem, f, opts);
        let t = problem.times();
        let model_y: Vec<f64> = f.iter().map(|v| v.y).collect();
        let dt = problem.measurement().dt();
        let (mp, ma) = peaks_of(t, fy, opts.passive_s, sy, dt);
        let (pp, pa) = peaks_of(t, &model_y, opts.passive_s, 0.0, dt);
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
        let fits_to_noise = white.white && result.rmse_n <= 1.15 * noise;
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
