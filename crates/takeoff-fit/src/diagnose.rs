//! Where a fit fails, and which physical effect is missing.
//!
//! 1. **Where it fails**: residuals by phase (passive impact, active phase,
//!    the last 30 ms) and component; peak, timing and impulse errors; the
//!    force-direction error in the Fx–Fy plane (paper Fig. 8B); and whether
//!    the residual is noise or structure, against a noise floor estimated
//!    from the recording itself (flight samples, else high-frequency content).
//! 2. **Which effect is missing**: every candidate effect not in the model is
//!    screened by a score (Lagrange-multiplier) statistic — the residual
//!    projected on the effect's sensitivity, orthogonally to what the fitted
//!    parameters can already do. The best few are refitted (a small GA over
//!    the new effect's parameters, then Levenberg–Marquardt over all), and
//!    judged by ΔBIC, a nested F-test and whether the residual becomes white.
//!
//! A candidate is significant only when the refit lowers BIC by more than 10
//! (very strong evidence, Kass & Raftery 1995) with the likelihood's
//! variance set to the recording's noise floor, the nested F-test's p is
//! below 0.001, and the RMSE falls by more than 3% of the noise floor. On
//! data whose model is complete, chance improvements from q extra parameters
//! are about q noise variances, far from all three. (The usual BIC, whose
//! variance is estimated from the residual itself, is reported too; when
//! another missing effect leaves a large structured residual it hides real
//! improvements, so it is not the criterion.)

use crate::fit::{refine_from, FitOptions, FitProgress};
use crate::ga;
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::stats;
use crate::uncertainty;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use takeoff_model::{Effect, Model, Registry, Vec2};

/// Settings of a diagnosis.
#[derive(Debug, Clone)]
pub struct DiagnoseOptions {
    /// Seed of the refits' searches.
    pub seed: u64,
    /// How many of the best-screened candidates are refitted.
    pub refit_top: usize,
    /// Length of the passive (impact) phase from touch-down (s).
    pub passive_s: f64,
    /// Length of the late phase before take-off (s).
    pub late_s: f64,
    /// ΔBIC a refit must beat to be significant (negative).
    pub bic_threshold: f64,
    /// Largest F-test p-value of a significant candidate.
    pub alpha: f64,
    /// Smallest RMSE reduction of a significant candidate, as a share of the noise floor.
    pub min_gain: f64,
    /// Significance level of the whiteness test (Ljung–Box, 10 lags).
    pub white_alpha: f64,
    /// Fit options of the refits (the bootstrap is skipped).
    pub fit: FitOptions,
    /// Also refit each candidate by a full GA (seeded with the local refit's
    /// start) and keep the better of the two.
    pub global_refit: bool,
}

impl DiagnoseOptions {
    /// Defaults for `seed`: refit the best 3, phases of 40 and 30 ms.
    pub fn new(seed: u64) -> DiagnoseOptions {
        let mut fit = FitOptions::new(seed);
        fit.bootstrap = 0;
        DiagnoseOptions {
            seed,
            refit_top: 3,
            passive_s: 0.040,
            late_s: 0.030,
            bic_threshold: -10.0,
            alpha: 1e-3,
            min_gain: 0.03,
            white_alpha: 0.01,
            fit,
            global_refit: true,
        }
    }
}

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

/// One candidate effect.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Candidate {
    /// Effect name.
    pub effect: String,
    /// Score (Lagrange-multiplier) statistic of the screen, χ²(1) under "not missing".
    pub score: f64,
    /// Its p-value.
    pub score_p: f64,
    /// Squared error the effect removes with only its own parameters fitted
    /// (the others held), in noise variances: the nonlinear screen that
    /// chooses the refits.
    pub screen_gain: f64,
    /// RMSE change after the refit (N; negative is better), if refitted.
    #[serde(rename = "delta_rmse_N")]
    pub delta_rmse_n: Option<f64>,
    /// BIC change after the refit (negative is better), if refitted; the
    /// residual variance estimated from the fit.
    pub delta_bic: Option<f64>,
    /// BIC change with the variance fixed at the noise floor:
    /// (SSR₁ − SSR₀)/σ²_noise + q ln m. The significance criterion.
    pub delta_bic_noise: Option<f64>,
    /// Nested F-test p-value, if refitted.
    pub f_test_p: Option<f64>,
    /// Whether the residual is white after the refit.
    pub residual_white_after: Option<bool>,
    /// RMSE after the refit (N).
    #[serde(rename = "rmse_after_N")]
    pub rmse_after_n: Option<f64>,
    /// The refitted values of the effect's own parameters.
    pub fitted: Vec<(String, f64)>,
    /// Significant by all criteria.
    pub significant: bool,
    /// Why it ranks where it does, in words.
    pub explanation: String,
    /// The refit (not serialised).
    #[serde(skip)]
    pub refit: Option<Box<FitResult>>,
}

/// A diagnosis.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Diagnosis {
    /// Model name.
    pub model: String,
    /// Its effects.
    pub effects: Vec<String>,
    /// RMSE of the fit (N, both components).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// Noise floor of the recording (N, both components).
    #[serde(rename = "noise_floor_N")]
    pub noise_floor_n: f64,
    /// How the noise floor was estimated.
    pub noise_source: String,
    /// The residual passes the whiteness test.
    pub residual_white: bool,
    /// The whiteness test.
    pub whiteness: Whiteness,
    /// "The model fits to the noise": white residual with RMSE within 15% of the floor.
    pub fits_to_noise: bool,
    /// Residuals by phase and component.
    pub phases: Vec<PhaseStats>,
    /// Peak errors.
    pub peaks: PeakErrors,
    /// Candidates, best first.
    pub candidates: Vec<Candidate>,
    /// One sentence: what the diagnosis concludes.
    pub verdict: String,
}

/// Model forces at the compared samples for the fitted parameters.
pub fn model_forces(problem: &FitProblem, params: &[f64]) -> Vec<Vec2> {
    problem
        .model_forces(params)
        .map(|x| x.0)
        .unwrap_or_else(|| vec![Vec2::ZERO; problem.n_samples()])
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
fn phase_bounds(tc: f64, passive: f64, late: f64, end: f64) -> [(&'static str, f64, f64); 3] {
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

/// Diagnoses a fit: where it fails and which of `candidates` (effects not
/// yet in the model) is missing.
pub fn diagnose(
    problem: &FitProblem,
    result: &FitResult,
    candidates: &[Arc<dyn Effect>],
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Diagnosis {
    let params = result.values();
    let f = model_forces(problem, &params);
    let n = problem.n_samples();
    let (fx, fy) = (problem.fx(), problem.fy());
    let rx: Vec<f64> = (0..n).map(|i| f[i].x - fx[i]).collect();
    let ry: Vec<f64> = (0..n).map(|i| f[i].y - fy[i]).collect();
    let (sx, sy, source) = noise_floor(problem);
    let noise = ((sx * sx + sy * sy) / 2.0).sqrt();
    let white = whiteness(&rx, &ry, opts.white_alpha);
    let phases = phases(problem, &f, opts);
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

    // --- The screen ---
    let s_best = problem.search_from_params(&params);
    let eval = problem.evaluate(&params);
    let r0 = DVector::from_vec(eval.residuals.clone());
    let m = r0.len();
    let genes = problem.genes_from_search(&s_best);
    let interior: Vec<usize> = (0..problem.n_free())
        .filter(|&j| genes[j] > 1e-4 && genes[j] < 1.0 - 1e-4)
        .collect();
    let jac = uncertainty::jacobian(problem, &s_best, &interior);
    let sigma2 = r0.norm_squared() / (m - interior.len()).max(1) as f64;
    // Projector onto the complement of the fitted directions.
    let pinv: Option<DMatrix<f64>> = (jac.ncols() > 0)
        .then(|| jac.clone().pseudo_inverse(1e-12 * jac.norm()).ok())
        .flatten();
    let model = problem.model();
    let mut cands: Vec<Candidate> = Vec::new();
    let mut extended: Vec<Option<(Model, Vec<f64>, usize)>> = Vec::new();
    for e in candidates.iter().filter(|e| !model.has_effect(e.name())) {
        let Ok(me) = model.with_effect(e.clone()) else {
            continue;
        };
        // Old optimum + the effect's defaults, then the shift.
        let mut base: Vec<f64> = params[..model.len()].to_vec();
        base.extend(e.params().iter().map(|s| s.default));
        base.push(params[model.len()]);
        let switch = e.params().iter().position(|s| s.neutral.is_some());
        let mut cand = Candidate {
            effect: e.name().to_string(),
            score: f64::NAN,
            score_p: 1.0,
            screen_gain: 0.0,
            delta_rmse_n: None,
            delta_bic: None,
            delta_bic_noise: None,
            f_test_p: None,
            residual_white_after: None,
            rmse_after_n: None,
            fitted: Vec::new(),
            significant: false,
            explanation: String::new(),
            refit: None,
        };
        if let Some(k) = switch {
            let spec = &e.params()[k];
            let neutral = spec.neutral.unwrap_or(spec.default);
            let span = spec.typical.1 - spec.typical.0;
            let probe = (neutral + 0.1 * span).clamp(spec.lower, spec.upper);
            let ik = model.len() + k;
            let mut pn = base.clone();
            pn[ik] = neutral.clamp(spec.lower, spec.upper);
            let mut pp = base.clone();
            pp[ik] = probe;
            base[ik] = probe;
            let pe = problem.with_model(me.clone(), pn.clone(), &[spec.name]);
            if let Ok(pe) = pe {
                let rn = DVector::from_vec(pe.evaluate(&pn).residuals);
                let rp = DVector::from_vec(pe.evaluate(&pp).residuals);
                let g = (rp - &rn) / (probe - neutral);
                let gt = match &pinv {
                    Some(pi) => &g - &jac * (pi * &g),
                    None => g.clone(),
                };
                let gg = gt.norm_squared();
                let gr = gt.dot(&rn);
                // Two-sided: the secant is a linearisation of an often
                // nonlinear effect, and the other fitted parameters move with
                // it in the refit, so a sensitivity of the "wrong" sign can
                // still mean the effect is missing: the refit decides.
                let score = if gg > 0.0 {
                    gr * gr / (sigma2 * gg)
                } else {
                    0.0
                };
                cand.score = score;
                cand.score_p = stats::chi2_sf(score, 1.0);
                cand.explanation = explain(problem, e.as_ref(), &gt, &rn, &phases, &peaks, opts);
            }
        }
        extended.push(Some((me, base, switch.unwrap_or(0))));
        cands.push(cand);
    }

    // --- The nonlinear screen: each effect's own parameters fitted alone ---
    // The score above linearises effects that are strongly nonlinear (a swing
    // mass's peak moves with its parameters), so the ranking for the refits
    // comes from a small GA over each candidate's own parameters with the
    // fitted ones held: the squared error it removes, in noise variances.
    let ssr0 = r0.norm_squared();
    let starts: Vec<Option<(Vec<f64>, f64)>> = extended
        .iter()
        .enumerate()
        .map(|(c, ext)| {
            let (me, base, _) = ext.as_ref()?;
            let e_params: Vec<&str> = me.params()[model.len()..].iter().map(|s| s.name).collect();
            let sub = problem
                .with_model(me.clone(), base.clone(), &e_params)
                .ok()?;
            let settings = ga::GaSettings {
                population: 24,
                generations: 12,
                stall_generations: 6,
                ..opts.fit.ga
            };
            let start_genes = sub.genes_from_search(&sub.search_from_params(base));
            let out = ga::run(
                &sub,
                &settings,
                opts.seed.wrapping_add(c as u64),
                Some(&start_genes),
                &|_, _| {},
            );
            let best = &out.population[0];
            let start = sub.params_from_search(&sub.search_from_genes(&best.genes));
            // The GA ranks with coarse tolerances: re-evaluate at the fit's.
            let ssr = sub.evaluate(&start).cost();
            Some((start, ssr))
        })
        .collect();
    for (c, st) in starts.iter().enumerate() {
        cands[c].screen_gain = st.as_ref().map_or(0.0, |(_, ssr)| (ssr0 - ssr) / sigma2);
    }

    // --- Refits of the best screened candidates ---
    let mut order: Vec<usize> = (0..cands.len()).collect();
    order.sort_by(|&a, &b| {
        let (sa, sb) = (cands[a].screen_gain, cands[b].screen_gain);
        sb.partial_cmp(&sa)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    let free: Vec<String> = result.free.clone();
    let bic0 = result.bic;
    let p0 = result.n_free as f64;
    for &c in order.iter().take(opts.refit_top) {
        let Some((me, _, _)) = extended[c].take() else {
            continue;
        };
        let Some((start, _)) = starts[c].clone() else {
            continue;
        };
        if cands[c].screen_gain.is_nan() || cands[c].screen_gain <= 0.0 {
            continue;
        }
        let e_params: Vec<&str> = me.params()[model.len()..].iter().map(|s| s.name).collect();
        let mut all_free: Vec<&str> = free.iter().map(String::as_str).collect();
        all_free.extend(e_params.iter().copied());
        let Ok(full) = problem.with_model(me.clone(), start.clone(), &all_free) else {
            continue;
        };
        // Then the whole model twice: Levenberg–Marquardt from that point, and
        // (unless switched off) an independent global fit, in case the new
        // effect moves the optimum of the old parameters into another basin;
        // the better of the two is kept. (Seeding the GA with the old optimum
        // instead lets its elite take over the population too early.)
        let mut fo = opts.fit.clone();
        fo.seed = opts.seed.wrapping_add(1000 + c as u64);
        let r1 = {
            let local = refine_from(&full, &start, &fo, progress);
            if opts.global_refit {
                let global = crate::fit::fit(&full, &fo, progress);
                if global.bic < local.bic {
                    global
                } else {
                    local
                }
            } else {
                local
            }
        };
        let q = e_params.len() as f64;
        let ssr1 = full.evaluate(&r1.values()).cost();
        let dof = (m as f64 - p0 - q).max(1.0);
        let fstat = ((ssr0 - ssr1).max(0.0) / q) / (ssr1 / dof);
        let p = stats::f_sf(fstat, q, dof);
        let f1 = model_forces(&full, &r1.values());
        let n1 = full.n_samples();
        let rx1: Vec<f64> = (0..n1).map(|i| f1[i].x - full.fx()[i]).collect();
        let ry1: Vec<f64> = (0..n1).map(|i| f1[i].y - full.fy()[i]).collect();
        let w1 = whiteness(&rx1, &ry1, opts.white_alpha);
        let cand = &mut cands[c];
        cand.delta_rmse_n = Some(r1.rmse_n - result.rmse_n);
        cand.delta_bic = Some(r1.bic - bic0);
        // Residuals are in body weights × weights; the noise floor in newtons.
        let noise_w = noise / problem.body_weight();
        let dbn = (ssr1 - ssr0) / (noise_w * noise_w).max(1e-300) + q * (m as f64).ln();
        cand.delta_bic_noise = Some(dbn);
        cand.f_test_p = Some(p);
        cand.residual_white_after = Some(w1.white);
        cand.rmse_after_n = Some(r1.rmse_n);
        cand.fitted = e_params
            .iter()
            .map(|n| (n.to_string(), r1.parameters.value(n).unwrap_or(f64::NAN)))
            .collect();
        cand.significant = dbn < opts.bic_threshold
            && p < opts.alpha
            && result.rmse_n - r1.rmse_n > opts.min_gain * noise;
        cand.refit = Some(Box::new(r1));
    }
    // Rank: significant refits by ΔBIC, then other refits by ΔBIC, then the rest by score.
    cands.sort_by(|a, b| {
        let key = |c: &Candidate| (!c.significant, c.delta_bic_noise.is_none());
        key(a)
            .cmp(&key(b))
            .then_with(|| match (a.delta_bic_noise, b.delta_bic_noise) {
                (Some(x), Some(y)) => x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal),
                _ => b
                    .screen_gain
                    .partial_cmp(&a.screen_gain)
                    .unwrap_or(std::cmp::Ordering::Equal),
            })
            .then_with(|| a.effect.cmp(&b.effect))
    });
    for c in cands.iter_mut() {
        c.explanation = finish_explanation(c, noise);
    }
    let verdict = match cands.iter().find(|c| c.significant) {
        Some(c) => format!(
            "{} is missing: adding it lowers the RMSE from {:.1} N to {:.1} N (noise floor {:.1} N)",
            c.effect,
            result.rmse_n,
            c.rmse_after_n.unwrap_or(f64::NAN),
            noise
        ),
        None if fits_to_noise => format!(
            "no effect is missing: the residual is white and its RMSE ({:.1} N) is within 15% of the noise floor ({:.1} N)",
            result.rmse_n, noise
        ),
        None => format!(
            "no candidate effect explains what is left (RMSE {:.1} N, noise floor {:.1} N{}): the remaining misfit is not one of the library's effects",
            result.rmse_n,
            noise,
            if white.white { "" } else { ", residual not white" }
        ),
    };
    Diagnosis {
        model: result.model.clone(),
        effects: result.effects.clone(),
        rmse_n: result.rmse_n,
        noise_floor_n: noise,
        noise_source: source,
        residual_white: white.white,
        whiteness: white,
        fits_to_noise,
        phases,
        peaks,
        candidates: cands,
        verdict,
    }
}

/// Where a candidate's sensitivity meets the residual, in words.
fn explain(
    problem: &FitProblem,
    effect: &dyn Effect,
    g: &DVector<f64>,
    r: &DVector<f64>,
    phases: &[PhaseStats],
    peaks: &PeakErrors,
    opts: &DiagnoseOptions,
) -> String {
    let n = problem.n_samples();
    let t = problem.times();
    let tc = problem.measurement().contact_time_s;
    let bounds = phase_bounds(tc, opts.passive_s, opts.late_s, *t.last().unwrap_or(&0.0));
    // With the best step δ = −gᵀr/gᵀg along the effect's sensitivity, each
    // phase × component loses −2δ Σ g r − δ² Σ g² of squared error: its share
    // of the total loss (gᵀr)²/gᵀg says where the effect helps.
    let gg = g.norm_squared().max(1e-300);
    let delta = -g.dot(r) / gg;
    let total = (g.dot(r) * g.dot(r) / gg).max(1e-300);
    let mut gains = Vec::new();
    for (name, a, b) in bounds {
        for (comp, off) in [("fx", 0usize), ("fy", n)] {
            let (mut gr, mut g2) = (0.0, 0.0);
            for i in (0..n).filter(|&i| t[i] >= a && t[i] < b) {
                gr += g[off + i] * r[off + i];
                g2 += g[off + i] * g[off + i];
            }
            gains.push((name, comp, (-2.0 * delta * gr - delta * delta * g2) / total));
        }
    }
    // Shares of the phases where the effect helps (some phases may lose).
    let positive: f64 = gains.iter().map(|g| g.2.max(0.0)).sum::<f64>().max(1e-300);
    let mut best = ("", "", 0.0);
    for (name, comp, gain) in gains {
        if gain / positive > best.2 {
            best = (name, comp, gain / positive);
        }
    }
    let bw = problem.body_weight();
    let stat = phases
        .iter()
        .find(|p| p.phase == best.0 && p.component == best.1);
    let peak =
        match (best.0, best.1, peaks.measured_passive, peaks.model_passive) {
            ("passive", "fy", Some(m), Some(p)) => {
                format!(
            "; the measured passive peak ({:.1} BW at {:.0} ms) is {} by {:.1} BW in the model",
            m[0] / bw,
            m[1] * 1e3,
            if p[0] < m[0] { "under-predicted" } else { "over-predicted" },
            (m[0] - p[0]).abs() / bw
        )
            }
            ("passive", "fy", Some(m), None) => format!(
                "; the measured passive peak ({:.1} BW at {:.0} ms) is missing from the model",
                m[0] / bw,
                m[1] * 1e3
            ),
            _ => String::new(),
        };
    let where_ = match stat {
        Some(p) => format!(
            "{} in the {} phase ({:.0}-{:.0} ms) holds {:.0}% of what it can explain: there the model is {} by {:.2} BW on average (RMS {:.2} BW)",
            if p.component == "fx" { "Fx" } else { "Fy" },
            p.phase,
            p.from_s.max(0.0) * 1e3,
            p.to_s * 1e3,
            100.0 * best.2,
            if p.bias_n < 0.0 { "too low" } else { "too high" },
            p.bias_n.abs() / bw,
            p.rms_n / bw
        ) + &peak,
        None => "its sensitivity does not meet the residual".to_string(),
    };
    let sig = effect.signature();
    if sig.is_empty() {
        where_
    } else {
        format!("{where_}; {sig}")
    }
}

/// Prefixes the verdict of the refit to the explanation.
fn finish_explanation(c: &Candidate, noise: f64) -> String {
    let head = match (c.significant, c.delta_rmse_n, c.delta_bic) {
        (true, Some(dr), Some(db)) => format!(
            "significant: RMSE {:+.1} N (to {:.1} N, noise floor {:.1} N), BIC {:+.0}",
            dr,
            c.rmse_after_n.unwrap_or(f64::NAN),
            noise,
            db
        ),
        (false, Some(dr), Some(db)) => format!("not significant: RMSE {dr:+.1} N, BIC {db:+.0}"),
        _ if c.score.is_nan() => "not screened (no neutral value to test from)".to_string(),
        _ if c.screen_gain > 0.5 => format!(
            "not refitted (with only its own parameters fitted it removes {:.0} noise variances of squared error)",
            c.screen_gain
        ),
        _ => "not refitted (with only its own parameters fitted it removes no squared error)".to_string(),
    };
    if c.explanation.is_empty() {
        head
    } else {
        format!("{head}. {}", c.explanation)
    }
}

/// Every registered effect that is not in `model`: the default candidates.
pub fn candidates_for(model: &Model, registry: &Registry) -> Vec<Arc<dyn Effect>> {
    registry
        .effects()
        .iter()
        .filter(|e| !model.has_effect(e.name()))
        .cloned()
        .collect()
}
