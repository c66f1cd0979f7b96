//! Beyond the library: the force a fitted model lacks, estimated per sample,
//! split along and across the leg, with its uncertainty; what state of the
//! model it follows; and the shape an effect would need to supply it
//! (docs/discovery.md).
//!
//! 1. **The missing force.** The measured GRF minus the fitted model's, at
//!    the compared samples inside the model's stance, turned into the leg's
//!    frame (along: from the foot to the body; across: the direction of
//!    increasing leg angle) and smoothed by a Gaussian kernel whose width is
//!    chosen by leave-one-block-out cross-validation ([`smooth`]). Its
//!    standard error is the noise floor times the kernel's noise gain,
//!    inflated for the smoothed residual's own correlation.
//! 2. **What it follows.** Each shape of the library ([`library`]) adds a
//!    force along the leg; projected off the fit's Jacobian (what the fitted
//!    parameters can absorb is not evidence), fitted to the residual, and
//!    scored by ΔBIC at the residual's effective sample size. Per variable
//!    the best shape; the variables ranked by ΔBIC; each with the share of
//!    the (smoothed) missing force it explains.
//! 3. **Present or not.** A missing force is reported present when the fit
//!    is not at the noise floor and the smoothed force stays beyond three
//!    standard errors for at least [`MIN_STRETCH_S`]: a control fitted by
//!    its own model has neither.

pub mod library;
pub mod propose;
pub mod smooth;

use crate::fit::{FitArtefacts, FitOptions, FitOutcome, FitProgress};
use crate::problem::FitProblem;
use crate::result::FitResult;
use library::{Scored, States, Term};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use takeoff_model::DiscoveredSpec;

/// The shortest stretch (s) over which the smoothed missing force must stay
/// beyond three standard errors to count as present: longer than any
/// bandwidth's single excursion of coloured noise, shorter than an impact
/// peak (10–15 ms).
pub const MIN_STRETCH_S: f64 = 0.010;

/// A bump in time centred this early (s after touch-down) lies in the
/// passive phase of the diagnosis (its first 40 ms), where an impact acts:
/// it is described as a transient, not an active push.
pub const IMPACT_PHASE_S: f64 = 0.040;

/// A fit whose RMSE is within this factor of the noise floor lacks nothing
/// the record can show (the diagnosis's "fits to noise" rule).
pub const FLOOR_FACTOR: f64 = 1.15;

/// Two variables whose ΔBIC differ by less than this cannot be told apart
/// by the record (a Bayes factor below e⁵ ≈ 150, "very strong" on Kass and
/// Raftery's scale, is not claimed as a distinction).
pub const DISTINCT_BIC: f64 = 10.0;

/// One dependence of the missing force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dependence {
    /// The state variable (or product) it follows: `time`,
    /// `leg_compression`, `leg_compression_rate`, `leg_angle`,
    /// `swing_displacement`, `swing_velocity`, or `a*b`.
    pub variable: String,
    /// The best shape of that variable, as a formula.
    pub term: String,
    /// The shape in words.
    pub shape: String,
    /// Share of the smoothed missing force (its squared norm in the
    /// weighted residual space) that the shape explains, 0–1.
    pub explained_share: f64,
    /// ΔBIC of adding this shape to the fit (negative is better).
    pub delta_bic: f64,
    /// The force along the leg is `amplitude` × term.
    pub amplitude: f64,
    /// Unit of `amplitude`.
    pub amplitude_unit: String,
    /// The shape's grid choices by name (SI units), e.g. a bump's centre
    /// and width.
    pub settings: std::collections::BTreeMap<String, f64>,
    /// RMSE after refitting the whole model with this dependence as an
    /// effect (N), when it was refitted.
    #[serde(rename = "refit_rmse_N")]
    pub refit_rmse_n: Option<f64>,
    /// ΔBIC of that refit.
    pub refit_delta_bic: Option<f64>,
}

/// The missing force over the stance, for figures.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MissingSeries {
    /// Time since the model's touch-down (s).
    pub time_s: Vec<f64>,
    /// Smoothed missing force along the leg (N, + pushing the body away
    /// from the foot).
    #[serde(rename = "along_N")]
    pub along_n: Vec<f64>,
    /// Smoothed missing force across the leg (N, + in the direction of
    /// increasing leg angle, i.e. forwards).
    #[serde(rename = "across_N")]
    pub across_n: Vec<f64>,
    /// Standard error of either smoothed component (N).
    #[serde(rename = "se_N")]
    pub se_n: Vec<f64>,
    /// The best dependence's force along the leg at the samples (N).
    #[serde(rename = "best_along_N")]
    pub best_along_n: Vec<f64>,
    /// The part of the best dependence's force along the leg that the
    /// fitted parameters cannot absorb (its projection off the fit's
    /// Jacobian, N): what the missing force shows of it. The force itself
    /// (`best_along_N`) is larger where the fit's parameters would re-adjust
    /// to take the rest.
    #[serde(rename = "best_unabsorbed_along_N", default)]
    pub best_unabsorbed_along_n: Vec<f64>,
    /// The best dependence's variable at the samples (its SI unit).
    pub best_variable: Vec<f64>,
}

/// What the fitted model lacks (`diagnose --json`: `missing_force`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MissingForce {
    /// True when a missing force stands out of the noise (module docs).
    pub present: bool,
    /// The dependences, best first (one per variable, those that explain
    /// any of it).
    pub depends_on: Vec<Dependence>,
    /// Share of the smoothed missing force's squared magnitude along the leg.
    pub along_leg_share: f64,
    /// The smoothed missing force's largest magnitude (N), signed by its
    /// dominant component (+ along: pushing; + across: forwards).
    #[serde(rename = "peak_N")]
    pub peak_n: f64,
    /// Its time after touch-down (s).
    pub peak_time_s: f64,
    /// Where it stays beyond half its peak (s after touch-down).
    pub half_peak_window_s: [f64; 2],
    /// The kernel bandwidth the cross-validation chose (s).
    pub bandwidth_s: f64,
    /// RMSE of the fit whose residual this is (N).
    #[serde(rename = "fit_rmse_N")]
    pub fit_rmse_n: f64,
    /// The noise floor it was judged against (N).
    #[serde(rename = "noise_floor_N")]
    pub noise_floor_n: f64,
    /// The longest stretch beyond three standard errors (s).
    pub significant_stretch_s: f64,
    /// True when the two best variables are within [`DISTINCT_BIC`]: the
    /// record cannot tell them apart.
    pub ambiguous: bool,
    /// The effect the best dependence proposes, as a spec to add to a model
    /// (`null` when nothing is present).
    pub proposed_effect: Option<ProposedEffect>,
    /// The finding in words.
    pub summary: String,
    /// The series for the figure.
    pub series: MissingSeries,
    /// The proposed effect's refit with its artefacts, for the ladder (not
    /// serialised).
    #[serde(skip)]
    pub refit: Option<Box<FitOutcome>>,
}

/// An effect made from a discovered dependence and refitted with the whole
/// model: save `spec` as a file and add it to any model with
/// `--effects …,discovered:FILE.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProposedEffect {
    /// The effect's name (`discovered-time`, …).
    pub name: String,
    /// The formula of the force along the leg.
    pub formula: String,
    /// The spec, with the refit's values (the file `discovered:` reads).
    pub spec: DiscoveredSpec,
    /// RMSE of the refit with it (N).
    #[serde(rename = "rmse_after_N")]
    pub rmse_after_n: f64,
    /// ΔBIC of adding it, at the fit residual's effective sample size.
    pub delta_bic: f64,
    /// Whether a missing force still stands out after it (the diagnosis
    /// again, on the refit).
    pub missing_after: bool,
    /// The refit's missing force in words.
    pub after: String,
    /// Its force along the leg over the refit's stance: the largest
    /// magnitude (N, signed) and its time (s after touch-down).
    #[serde(rename = "force_peak_N")]
    pub force_peak_n: f64,
    /// Time of `force_peak_N` (s after touch-down).
    pub force_peak_time_s: f64,
    /// The refitted dependences, best first.
    pub refits: Vec<Refit>,
}

/// One dependence refitted as an effect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Refit {
    /// Its variable.
    pub variable: String,
    /// RMSE of the refit (N).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// ΔBIC of adding it.
    pub delta_bic: f64,
}

/// The model's state at each compared sample in its stance, and the leg's
/// unit vectors there; `None` without a simulation.
struct Frame {
    /// Indices of the compared samples inside the model's stance.
    idx: Vec<usize>,
    states: States,
    /// Unit vectors from the foot to the body, (x, y).
    e_r: Vec<(f64, f64)>,
    /// Unit vectors of increasing leg angle.
    e_t: Vec<(f64, f64)>,
}

fn frame(problem: &FitProblem, artefacts: &FitArtefacts) -> Option<Frame> {
    let sim = artefacts.simulation()?;
    let n_model = problem.model().len();
    let shift = artefacts.params().get(n_model).copied().unwrap_or(0.0);
    let end = sim.end_time();
    let times = problem.times();
    let mut f = Frame {
        idx: Vec::new(),
        states: States::default(),
        e_r: Vec::new(),
        e_t: Vec::new(),
    };
    let swing = problem.model().effect_names().contains(&"swing-mass");
    let (mut sd, mut sv) = (Vec::new(), Vec::new());
    let h = 1e-4;
    let out = |i: &takeoff_model::Instant, name: &str| {
        i.outputs
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .unwrap_or(0.0)
    };
    // The state at touch-down, as each sample's (a forward difference for
    // the rate).
    if end > h {
        let (i0, ib) = (sim.instant(0.0), sim.instant(h));
        f.states.touchdown = Some([
            0.0,
            i0.shortening_m,
            (ib.shortening_m - i0.shortening_m) / h,
            i0.leg_angle_deg.to_radians(),
        ]);
    }
    for (k, &t) in times.iter().enumerate() {
        let tm = t - shift;
        if !(0.0..=end).contains(&tm) {
            continue;
        }
        let i = sim.instant(tm);
        let (a, b) = ((tm - h).max(0.0), (tm + h).min(end));
        if b <= a {
            continue;
        }
        let (ia, ib) = (sim.instant(a), sim.instant(b));
        let alpha = i.leg_angle_deg.to_radians();
        f.idx.push(k);
        f.states.time.push(tm);
        f.states.compression.push(i.shortening_m);
        f.states
            .compression_rate
            .push((ib.shortening_m - ia.shortening_m) / (b - a));
        f.states.angle.push(alpha);
        f.states
            .touchdown_share
            .push(takeoff_model::step_record_share(tm, problem.period(), true));
        f.e_r.push((-alpha.cos(), alpha.sin()));
        f.e_t.push((alpha.sin(), alpha.cos()));
        if swing {
            sd.push(out(&i, "swing_dq_m"));
            sv.push((out(&ib, "swing_dq_m") - out(&ia, "swing_dq_m")) / (b - a));
        }
    }
    if swing {
        f.states.swing_displacement = Some(sd);
        f.states.swing_velocity = Some(sv);
    }
    (f.idx.len() >= 8).then_some(f)
}

/// The force along the leg (N) at compared sample `k` of `v`, a vector in
/// the weighted residual space (the `n` Fx samples, then the `n` Fy samples,
/// weighted by `wx`, `wy` per newton): unweighted, then projected on the
/// leg's unit vector `e_r`.
fn along_leg(v: &DVector<f64>, n: usize, k: usize, (wx, wy): (f64, f64), e_r: (f64, f64)) -> f64 {
    v[k] / wx * e_r.0 + v[n + k] / wy * e_r.1
}

/// Lag-1 autocorrelation of `x`.
fn lag1(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 3 {
        return 0.0;
    }
    let m = x.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = x.iter().map(|v| v - m).collect();
    let den: f64 = d.iter().map(|v| v * v).sum();
    if den <= 0.0 {
        return 0.0;
    }
    d.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / den
}

/// Effective samples of a residual of `n` samples with lag-1 `rho`.
fn effective(n: usize, rho: f64) -> f64 {
    let r = rho.clamp(0.0, 0.99);
    (n as f64 * (1.0 - r) / (1.0 + r)).max(2.0)
}

/// Effective samples of the two components (Fx, Fy; `n` samples each at
/// interval `dt`) for the term fits, from the larger lag-1 `rho` of the two,
/// capped where the correlation would reach past 5 ms
/// ([`crate::stats::MAX_CORRELATION_S`]).
fn term_samples(n: usize, dt: f64, rho: f64) -> f64 {
    2.0 * effective(n, rho.min(crate::stats::max_lag1(dt)))
}

/// The missing force of the fit (`artefacts` of `problem`) against the
/// noise floor `noise_n` (N) and the fit's RMSE `rmse_n` (N); `None` when
/// the fit has no simulation or fewer than 8 samples in its stance.
pub fn missing_force(
    problem: &FitProblem,
    artefacts: &FitArtefacts,
    noise_n: f64,
    rmse_n: f64,
) -> Option<MissingForce> {
    estimate(problem, artefacts, noise_n, rmse_n).map(|e| e.missing)
}

/// What [`estimate`] finds, with what [`discover`] needs to go on.
struct Estimate {
    missing: MissingForce,
    terms: Vec<Term>,
    /// The term of each dependence.
    term_of: Vec<usize>,
    /// The curves of each dependence.
    curves: Vec<Curves>,
    n_eff: f64,
}

/// One dependence's curves along the stance (the series' `best_…` keys).
#[derive(Debug, Clone, Default)]
struct Curves {
    along: Vec<f64>,
    unabsorbed: Vec<f64>,
    variable: Vec<f64>,
}

fn estimate(
    problem: &FitProblem,
    artefacts: &FitArtefacts,
    noise_n: f64,
    rmse_n: f64,
) -> Option<Estimate> {
    let fr = frame(problem, artefacts)?;
    let n = problem.n_samples();
    let f = artefacts.forces();
    let (fx, fy) = (problem.fx(), problem.fy());
    // Data − model, in the leg's frame.
    let mut along = Vec::with_capacity(fr.idx.len());
    let mut across = Vec::with_capacity(fr.idx.len());
    for (j, &k) in fr.idx.iter().enumerate() {
        let d = (fx[k] - f[k].x, fy[k] - f[k].y);
        along.push(d.0 * fr.e_r[j].0 + d.1 * fr.e_r[j].1);
        across.push(d.0 * fr.e_t[j].0 + d.1 * fr.e_t[j].1);
    }
    let t = &fr.states.time;
    let sa = smooth::smooth(t, &along)?;
    let sc = smooth::smooth(t, &across)?;
    // One bandwidth for both, the wider (a force has one time scale).
    let h = sa.bandwidth_s.max(sc.bandwidth_s);
    let (sa, sc) = (
        smooth::smooth_with(t, &along, h),
        smooth::smooth_with(t, &across, h),
    );
    let h = sa.bandwidth_s;
    // The noise left after smoothing, and its correlation.
    let rest: Vec<f64> = along.iter().zip(&sa.values).map(|(a, b)| a - b).collect();
    let rho = lag1(&rest).clamp(0.0, 0.95);
    let inflation = ((1.0 + rho) / (1.0 - rho)).sqrt();
    let se: Vec<f64> = sa
        .noise_gain
        .iter()
        .map(|g| noise_n * g * inflation)
        .collect();
    // The longest stretch beyond 3 SE, either component.
    let dt = problem.measurement().dt();
    let (mut best_run, mut run) = (0.0f64, 0.0f64);
    for ((a, c), e) in sa.values.iter().zip(&sc.values).zip(&se) {
        if a.abs() > 3.0 * e || c.abs() > 3.0 * e {
            run += dt;
            best_run = best_run.max(run);
        } else {
            run = 0.0;
        }
    }
    let present = rmse_n > FLOOR_FACTOR * noise_n && best_run >= MIN_STRETCH_S - 0.5 * dt;
    let ea: f64 = sa.values.iter().map(|v| v * v).sum();
    let ec: f64 = sc.values.iter().map(|v| v * v).sum();
    let along_leg_share = if ea + ec > 0.0 { ea / (ea + ec) } else { 0.0 };
    let (mut peak_j, mut peak_m) = (0, 0.0);
    for j in 0..t.len() {
        let m = sa.values[j].hypot(sc.values[j]);
        if m > peak_m {
            peak_m = m;
            peak_j = j;
        }
    }
    let peak_n = if along_leg_share >= 0.5 {
        peak_m * sa.values[peak_j].signum()
    } else {
        peak_m * sc.values[peak_j].signum()
    };
    let half: Vec<usize> = (0..t.len())
        .filter(|&j| sa.values[j].hypot(sc.values[j]) >= 0.5 * peak_m)
        .collect();
    let half_peak_window_s = [
        half.first().map_or(0.0, |&j| t[j]),
        half.last().map_or(0.0, |&j| t[j]),
    ];

    // The dependences: each term's force along the leg in the residual's
    // space, projected off the Jacobian, fitted to the residual.
    let bw = problem.body_weight();
    let w = problem.weights();
    let (wx, wy) = (w.fx / bw, w.fy / bw);
    let residual = DVector::from_column_slice(artefacts.residuals());
    let q = library::basis(artefacts.jacobian());
    let rho_r = lag1(&artefacts.residuals()[..n]).max(lag1(&artefacts.residuals()[n..]));
    let n_eff = term_samples(n, dt, rho_r);
    // The smoothed missing force in the residual's space (model − data is
    // the residual, so the missing force is its negative).
    let mut smoothed = DVector::zeros(2 * n);
    for (j, &k) in fr.idx.iter().enumerate() {
        let (a, c) = (sa.values[j], sc.values[j]);
        smoothed[k] = -wx * (a * fr.e_r[j].0 + c * fr.e_t[j].0);
        smoothed[n + k] = -wy * (a * fr.e_r[j].1 + c * fr.e_t[j].1);
    }
    let s_norm = smoothed.norm_squared();
    let terms = library::terms(&fr.states);
    let mut scored: Vec<Scored> = terms
        .iter()
        .enumerate()
        .filter_map(|(i, term)| {
            let mut col = DVector::zeros(2 * n);
            for (j, &k) in fr.idx.iter().enumerate() {
                col[k] = wx * term.values[j] * fr.e_r[j].0;
                col[n + k] = wy * term.values[j] * fr.e_r[j].1;
            }
            library::score(i, &col, &q, &residual, term.grid_parameters, n_eff)
        })
        .collect();
    scored.sort_by(|a, b| a.delta_bic.total_cmp(&b.delta_bic));
    let mut depends_on: Vec<Dependence> = Vec::new();
    let mut term_of: Vec<usize> = Vec::new();
    let mut scored_of: Vec<&Scored> = Vec::new();
    for s in &scored {
        let term = &terms[s.index];
        if depends_on.iter().any(|d| d.variable == term.variable) {
            continue;
        }
        // The term's force in the residual's space, `projected`, cancels
        // residual (r + projected is the refit's residual), so it compares
        // with the missing force, −smoothed. Its share of the latter.
        let share = if s_norm > 0.0 {
            (1.0 - (&s.projected + &smoothed).norm_squared() / s_norm).clamp(0.0, 1.0)
        } else {
            0.0
        };
        scored_of.push(s);
        term_of.push(s.index);
        depends_on.push(Dependence {
            variable: term.variable.to_string(),
            term: term.term.clone(),
            shape: term.shape.clone(),
            explained_share: share,
            delta_bic: s.delta_bic,
            amplitude: s.amplitude,
            amplitude_unit: term.unit.clone(),
            settings: term
                .settings
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect(),
            refit_rmse_n: None,
            refit_delta_bic: None,
        });
    }
    let ambiguous =
        depends_on.len() >= 2 && indistinct(depends_on[0].delta_bic, depends_on[1].delta_bic);
    // Each dependence's curves for the figure: the series shows the first,
    // and [`discover`] swaps them when its refits re-rank the dependences.
    let curves: Vec<Curves> = scored_of
        .iter()
        .map(|s| {
            let term = &terms[s.index];
            let p = &s.projected;
            Curves {
                along: term.values.iter().map(|v| v * s.amplitude).collect(),
                unabsorbed: fr
                    .idx
                    .iter()
                    .enumerate()
                    .map(|(j, &k)| along_leg(p, n, k, (wx, wy), fr.e_r[j]))
                    .collect(),
                variable: variable_values(&fr.states, term.variable),
            }
        })
        .collect();
    let Curves {
        along: best_along_n,
        unabsorbed: best_unabsorbed_along_n,
        variable: best_variable,
    } = curves.first().cloned().unwrap_or_default();
    let mut mf = MissingForce {
        present,
        depends_on,
        along_leg_share,
        peak_n,
        peak_time_s: t[peak_j],
        half_peak_window_s,
        bandwidth_s: h,
        fit_rmse_n: rmse_n,
        noise_floor_n: noise_n,
        significant_stretch_s: best_run,
        ambiguous,
        proposed_effect: None,
        summary: String::new(),
        refit: None,
        series: MissingSeries {
            time_s: t.clone(),
            along_n: sa.values,
            across_n: sc.values,
            se_n: se,
            best_along_n,
            best_unabsorbed_along_n,
            best_variable,
        },
    };
    mf.summary = summary(&mf, noise_n);
    Some(Estimate {
        missing: mf,
        terms,
        term_of,
        curves,
        n_eff,
    })
}

/// Whether a refitted dependence with this ΔBIC becomes `proposed_effect`:
/// below −[`DISTINCT_BIC`] (the model with it "very strongly" better).
fn proposes(delta_bic: f64) -> bool {
    delta_bic < -DISTINCT_BIC
}

/// Whether the runner-up's ΔBIC `next` lies within [`DISTINCT_BIC`] of the
/// best's, `best` (the record cannot tell the two apart).
fn indistinct(best: f64, next: f64) -> bool {
    next - best < DISTINCT_BIC
}

/// [`missing_force`], and when a force is missing along the leg, the best
/// [`propose::REFIT_TOP`] dependences a leg force can follow refitted as
/// effects with the whole model (`opts`, warm starts only): the refits
/// re-rank them (the refitted first, by ΔBIC), the best becomes
/// `proposed_effect` when its ΔBIC is below −10, and the diagnosis is run
/// again on its refit.
pub fn discover(
    problem: &FitProblem,
    result: &FitResult,
    artefacts: &FitArtefacts,
    noise_n: f64,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Option<MissingForce> {
    let e = estimate(problem, artefacts, noise_n, result.rmse_n)?;
    let mut mf = e.missing;
    if !mf.present || mf.along_leg_share < 0.5 {
        return Some(mf);
    }
    let specs: Vec<(usize, DiscoveredSpec)> = mf
        .depends_on
        .iter()
        .enumerate()
        .filter_map(|(k, d)| propose::spec_of(d, &e.terms[e.term_of[k]]).map(|s| (k, s)))
        .take(propose::REFIT_TOP)
        .collect();
    let mut props = propose::refit_all(problem, result, artefacts, &specs, e.n_eff, opts, progress);
    props.sort_by(|a, b| a.delta_bic.total_cmp(&b.delta_bic));
    // Re-rank: the refitted dependences first, by their refit.
    let mut order: Vec<usize> = props.iter().map(|p| p.dependence).collect();
    for k in 0..mf.depends_on.len() {
        if !order.contains(&k) {
            order.push(k);
        }
    }
    let old = std::mem::take(&mut mf.depends_on);
    let mut deps: Vec<Option<Dependence>> = old.into_iter().map(Some).collect();
    mf.depends_on = order.iter().filter_map(|&k| deps[k].take()).collect();
    // The figure follows the new first.
    if let Some(c) = order.first().and_then(|&k| e.curves.get(k)) {
        mf.series.best_along_n = c.along.clone();
        mf.series.best_unabsorbed_along_n = c.unabsorbed.clone();
        mf.series.best_variable = c.variable.clone();
    }
    for p in &props {
        let rmse = p.rmse_n;
        if let Some(d) = mf
            .depends_on
            .iter_mut()
            .find(|d| d.variable == p.spec.variable.name())
        {
            d.refit_rmse_n = Some(rmse);
            d.refit_delta_bic = Some(p.delta_bic);
        }
    }
    mf.ambiguous = match (props.first(), props.get(1)) {
        (Some(a), Some(b)) => indistinct(a.delta_bic, b.delta_bic),
        _ => mf.ambiguous,
    };
    if let Some(best) = props.first().filter(|p| proposes(p.delta_bic)) {
        let after = missing_force(
            &best.problem,
            &best.outcome.artefacts,
            noise_n,
            best.outcome.result.rmse_n,
        );
        let (peak, peak_t, window) =
            effect_peak(&best.problem, &best.outcome.artefacts, &best.spec);
        mf.peak_n = peak;
        mf.peak_time_s = peak_t;
        mf.half_peak_window_s = window;
        mf.proposed_effect = Some(ProposedEffect {
            name: best.spec.variable.effect_name().to_string(),
            formula: best.spec.formula(),
            spec: best.spec.clone(),
            rmse_after_n: best.outcome.result.rmse_n,
            delta_bic: best.delta_bic,
            missing_after: after.as_ref().is_some_and(|a| a.present),
            after: after.map(|a| a.summary).unwrap_or_default(),
            force_peak_n: peak,
            force_peak_time_s: peak_t,
            refits: props
                .iter()
                .map(|p| Refit {
                    variable: p.spec.variable.name().to_string(),
                    rmse_n: p.rmse_n,
                    delta_bic: p.delta_bic,
                })
                .collect(),
        });
        mf.refit = Some(Box::new(best.outcome.clone()));
    }
    mf.summary = summary(&mf, noise_n);
    Some(mf)
}

/// The largest force (N, signed) the effect of `spec` exerts along the leg
/// over the refit's stance, and its time (s after touch-down).
fn effect_peak(
    problem: &FitProblem,
    artefacts: &FitArtefacts,
    spec: &DiscoveredSpec,
) -> (f64, f64, [f64; 2]) {
    let Some(fr) = frame(problem, artefacts) else {
        return (0.0, 0.0, [0.0, 0.0]);
    };
    let mut q = vec![spec.amplitude];
    q.extend(spec.shape.own());
    let force: Vec<f64> = (0..fr.states.time.len())
        .map(|j| {
            let z = spec.variable.value_of(
                fr.states.time[j],
                fr.states.compression[j],
                fr.states.compression_rate[j],
                fr.states.angle[j],
            );
            q[0] * spec.shape.eval(spec.variable, z, &q[1..])
        })
        .collect();
    let (mut best, mut at) = (0.0f64, 0.0);
    for (j, f) in force.iter().enumerate() {
        if f.abs() > best.abs() {
            best = *f;
            at = fr.states.time[j];
        }
    }
    let half: Vec<f64> = force
        .iter()
        .zip(&fr.states.time)
        .filter(|(f, _)| f.abs() >= 0.5 * best.abs() && f.signum() == best.signum())
        .map(|(_, t)| *t)
        .collect();
    let window = [
        half.first().copied().unwrap_or(0.0),
        half.last().copied().unwrap_or(0.0),
    ];
    (best, at, window)
}

/// The values of `variable` at the samples (SI units; products multiplied).
fn variable_values(s: &States, variable: &str) -> Vec<f64> {
    let one = |name: &str| -> Vec<f64> {
        match name {
            "time" => s.time.clone(),
            "leg_compression" => s.compression.clone(),
            "leg_compression_rate" => s.compression_rate.clone(),
            "leg_angle" => s.angle.clone(),
            "swing_displacement" => s.swing_displacement.clone().unwrap_or_default(),
            "swing_velocity" => s.swing_velocity.clone().unwrap_or_default(),
            _ => Vec::new(),
        }
    };
    match variable.split_once('*') {
        Some((a, b)) => one(a).iter().zip(one(b)).map(|(x, y)| x * y).collect(),
        None => one(variable),
    }
}

/// The finding in the domain's words.
fn summary(m: &MissingForce, noise_n: f64) -> String {
    if !m.present {
        return format!(
            "no missing force stands out of the noise (floor {noise_n:.1} N): no stretch of {:.0} ms beyond three standard errors, or the fit is within {:.0}% of the floor",
            MIN_STRETCH_S * 1e3,
            (FLOOR_FACTOR - 1.0) * 100.0
        );
    }
    let dir = if m.along_leg_share >= 0.5 {
        if m.peak_n >= 0.0 {
            "along the leg (pushing)"
        } else {
            "along the leg (pulling)"
        }
    } else if m.peak_n >= 0.0 {
        "across the leg (forwards)"
    } else {
        "across the leg (backwards)"
    };
    let mut s = format!(
        "a force {dir} of about {:.0} N is missing, largest at {:.0} ms, above half its peak from {:.0} to {:.0} ms ({:.0}% of it along the leg)",
        m.peak_n.abs(),
        m.peak_time_s * 1e3,
        m.half_peak_window_s[0] * 1e3,
        m.half_peak_window_s[1] * 1e3,
        m.along_leg_share * 100.0
    );
    if let Some(d) = m.depends_on.first() {
        s.push_str(&format!(
            "; it follows {} ({}, explains {:.0}%)",
            d.variable.replace('_', " "),
            d.shape,
            d.explained_share * 100.0
        ));
        if let Some(e) = m.depends_on.get(1) {
            let other = match e.refit_rmse_n {
                Some(r) => format!("its refit reaches {r:.1} N"),
                None => format!("{:.0}%", e.explained_share * 100.0),
            };
            if m.ambiguous {
                s.push_str(&format!(
                    "; the record cannot tell it from {} ({other}, ΔBIC within {DISTINCT_BIC})",
                    e.variable.replace('_', " ")
                ));
            } else {
                s.push_str(&format!(", not {} ({other})", e.variable.replace('_', " ")));
            }
        }
        let early = d
            .settings
            .get("centre_s")
            .is_some_and(|c| *c <= IMPACT_PHASE_S);
        s.push_str(match d.variable.as_str() {
            "time" if early => ": a short transient early in the stance, where the impact of touch-down acts: a distal mass decelerated at touch-down (the swing-mass effect) or a heel strike the model's foot does not have, more than an active push",
            "time" => ": an active push, as from an arm swing or a late extension of the hip and knee, follows time rather than the leg's state",
            "leg_compression" => ": a leg whose force grows with compression beyond what the spring gives (a stop, a stiffer tissue)",
            "leg_compression_rate" => ": a damping that follows the rate of compression",
            "leg_angle" => ": a force that follows the leg's rotation",
            "swing_displacement" | "swing_velocity" => ": a coupling of the swing mass beyond the model's",
            _ => "",
        });
    }
    if let Some(p) = &m.proposed_effect {
        s.push_str(&format!(
            ". Added as `{}` ({}), it lowers the RMSE from {:.1} N to {:.1} N (noise floor {:.1} N){}",
            p.name,
            p.formula,
            m.fit_rmse_n,
            p.rmse_after_n,
            noise_n,
            if p.missing_after {
                "; a missing force still stands out after it"
            } else {
                "; nothing stands out of the noise after it"
            }
        ));
    }
    if m.along_leg_share < 0.5 {
        s.push_str("; mostly across the leg, which a leg force cannot supply (a moment at the hip or a moving centre of pressure)");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lag_one_correlation_is_computed_from_three_samples_on() {
        // Source: by hand: 1, 1, −2 has mean 0, Σ d_i d_(i+1) = 1 − 2 = −1
        // and Σ d² = 6: −1/6. Two samples give 0 (no estimate).
        assert!((lag1(&[1.0, 1.0, -2.0]) + 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(lag1(&[1.0, -1.0]), 0.0);
    }
    use crate::fit::FitArtefacts;

    #[test]
    fn lag1_is_the_sample_autocorrelation_by_hand() {
        // Alternating ±1: mean 0, Σ d² = 4, Σ d_i d_{i+1} = −3 → −0.75.
        assert!((lag1(&[1.0, -1.0, 1.0, -1.0]) + 0.75).abs() < 1e-15);
        // 1, 2, 3, 4, 5: d = −2…2, Σ d² = 10, Σ d_i d_{i+1} = 2 − 0 + 0 + 2 → 0.4.
        assert!((lag1(&[1.0, 2.0, 3.0, 4.0, 5.0]) - 0.4).abs() < 1e-15);
        // Too short, or constant: no correlation to measure.
        assert_eq!(lag1(&[1.0, 2.0]), 0.0);
        assert_eq!(lag1(&[3.0; 6]), 0.0);
        // n (1 − ρ)/(1 + ρ), at least 2.
        assert!((effective(100, 0.5) - 100.0 / 3.0).abs() < 1e-12);
        assert_eq!(effective(100, -0.3), 100.0);
        assert_eq!(effective(3, 0.9), 2.0);
    }

    #[test]
    fn the_term_fits_count_both_components_and_cap_the_correlation_at_5_ms() {
        // Source: `term_samples`, by hand. 300 samples a component: white,
        // 2 × 300; ρ = 0.5, 2 × 300 / 3 = 200; ρ = 0.95 at 1 kHz is capped
        // at e^(−0.2) = 0.818 731, 2 × 300 × 0.181 269 / 1.818 731 = 59.80;
        // at 300 Hz the cap e^(−0.6667) = 0.513 417 lies above ρ = 0.5, which
        // stays: 200 again.
        assert_eq!(term_samples(300, 1e-3, 0.0), 600.0);
        assert!((term_samples(300, 1e-3, 0.5) - 200.0).abs() < 1e-9);
        let cap = (-0.2f64).exp();
        let want = 600.0 * (1.0 - cap) / (1.0 + cap);
        assert!((want - 59.80).abs() < 0.01, "{want}");
        assert!((term_samples(300, 1e-3, 0.95) - want).abs() < 1e-9);
        assert!((term_samples(300, 1.0 / 300.0, 0.5) - 200.0).abs() < 1e-9);
    }

    /// The RMSE of `artefacts` in newtons (the residuals are in body weights).
    fn rmse_of(problem: &FitProblem, artefacts: &FitArtefacts) -> f64 {
        (artefacts.cost() / problem.n_residuals() as f64).sqrt() * problem.body_weight()
    }

    /// The spring–mass problem at its truth on a 1 kHz recording with 1% BW
    /// of white noise, with `extra` (N, at stance time t) added to Fy.
    fn at_truth(extra: impl Fn(f64) -> f64) -> (FitProblem, FitArtefacts, f64) {
        crate::synth::spring_mass_at_truth(5, |m| {
            for (f, &t) in m.fy_n.iter_mut().zip(&m.time_s) {
                *f += extra(t);
            }
        })
    }

    #[test]
    fn a_force_added_to_the_record_is_found_where_and_as_large_as_it_is() {
        // Source: recovery of a known missing force. A 400 N Gaussian bump
        // (SD 12 ms) in Fy at 60 ms of stance, where the leg is nearly
        // vertical, so along the leg; the model at the truth lacks it.
        let bump = |t: f64| 400.0 * (-0.5 * ((t - 0.06) / 0.012).powi(2)).exp();
        let (problem, artefacts, noise) = at_truth(bump);
        let rmse = rmse_of(&problem, &artefacts);
        let m = missing_force(&problem, &artefacts, noise, rmse).unwrap();
        assert!(m.present, "{}", m.summary);
        assert!(
            m.summary
                .starts_with("a force along the leg (pushing) of about"),
            "{}",
            m.summary
        );
        assert!((m.peak_n / 400.0 - 1.0).abs() < 0.2, "peak {} N", m.peak_n);
        assert!(
            (m.peak_time_s - 0.06).abs() < 0.006,
            "at {} s",
            m.peak_time_s
        );
        assert!(
            m.along_leg_share > 0.8,
            "along the leg: {}",
            m.along_leg_share
        );
        // Half its peak within about ±1.18 SD (±14 ms) of the centre.
        let [a, b] = m.half_peak_window_s;
        assert!(
            (a - 0.046).abs() < 0.008 && (b - 0.074).abs() < 0.008,
            "{a}–{b} s"
        );
        assert!(
            m.significant_stretch_s > 0.02,
            "{} s",
            m.significant_stretch_s
        );
    }

    #[test]
    fn two_dependences_within_10_of_delta_bic_cannot_be_told_apart() {
        // Source: the rule (Kass & Raftery's "very strong" evidence is a
        // BIC difference of 10 or more): −300 and −295 are indistinct,
        // −300 and −290.1 too; −300 and −290, and −300 and −250, are not;
        // nor are −5 and 60 (one better than nothing, one worse).
        assert!(indistinct(-300.0, -295.0));
        assert!(indistinct(-300.0, -290.1));
        assert!(!indistinct(-300.0, -290.0));
        assert!(!indistinct(-300.0, -250.0));
        assert!(!indistinct(-5.0, 60.0));
    }

    #[test]
    fn a_missing_force_needs_an_rmse_beyond_1_15_times_the_floor() {
        // Source: the floor rule (FLOOR_FACTOR), on both sides of it: the
        // bump's long stretch beyond 3 SE is there either way; an RMSE said
        // to be 1.151 × the floor counts, 1.149 × does not.
        let bump = |t: f64| 400.0 * (-0.5 * ((t - 0.06) / 0.012).powi(2)).exp();
        let (problem, artefacts, noise) = at_truth(bump);
        let above = missing_force(&problem, &artefacts, noise, 1.151 * noise).unwrap();
        assert!(above.present, "{}", above.summary);
        let below = missing_force(&problem, &artefacts, noise, 1.149 * noise).unwrap();
        assert!(!below.present, "{}", below.summary);
        assert!(below.significant_stretch_s >= MIN_STRETCH_S);
    }

    #[test]
    fn a_residual_above_the_floor_without_a_long_stretch_is_no_missing_force() {
        // Both conditions are needed: an RMSE above 1.15 × the floor (here
        // said to be twice the noise) and a stretch beyond 3 SE of at least
        // MIN_STRETCH_S; the model at its truth has the first but not the
        // second.
        let (problem, artefacts, noise) = at_truth(|_| 0.0);
        let m = missing_force(&problem, &artefacts, noise, 2.0 * noise).unwrap();
        assert!(
            m.significant_stretch_s < MIN_STRETCH_S,
            "{} s",
            m.significant_stretch_s
        );
        assert!(!m.present, "{}", m.summary);
    }

    #[test]
    fn a_record_the_model_explains_has_no_missing_force() {
        // The model at its truth: the residual is the noise; no stretch of
        // the smoothed residual stays beyond 3 SE for MIN_STRETCH_S.
        let (problem, artefacts, noise) = at_truth(|_| 0.0);
        let rmse = rmse_of(&problem, &artefacts);
        let m = missing_force(&problem, &artefacts, noise, rmse).unwrap();
        assert!(!m.present, "{}", m.summary);
        assert!(
            m.summary
                .starts_with("no missing force stands out of the noise (floor 7.4 N)"),
            "{}",
            m.summary
        );
        assert!(
            m.significant_stretch_s < MIN_STRETCH_S,
            "{} s beyond 3 SE",
            m.significant_stretch_s
        );
        assert!(
            (rmse / noise - 1.0).abs() < 0.15,
            "rmse {rmse} vs noise {noise}"
        );
    }

    #[test]
    fn the_added_force_is_proposed_as_an_effect_of_its_size_that_takes_the_fit_to_the_noise() {
        // The bump above, now through the whole discovery: fit k, look for
        // the missing force, propose a discovered effect and refit with it.
        let bump = |t: f64| 400.0 * (-0.5 * ((t - 0.06) / 0.012).powi(2)).exp();
        let (problem, _, noise) = at_truth(bump);
        let opts = crate::FitOptions::new(5);
        let out = crate::fit(&problem, &opts, &|_| {});
        let m = discover(&problem, &out.result, &out.artefacts, noise, &opts, &|_| {}).unwrap();
        // It follows time: a bump centred at 60 ms, 12 ms wide, as added.
        assert_eq!(m.depends_on[0].variable, "time", "{}", m.summary);
        assert!(m.depends_on[0].explained_share > 0.9, "{}", m.summary);
        let p = m.proposed_effect.as_ref().expect("an effect is proposed");
        assert_eq!(p.name, "discovered-time");
        let takeoff_model::effects::discovered::Shape::Bump { centre, width } = p.spec.shape else {
            panic!("{:?}", p.spec.shape)
        };
        assert!((centre - 0.06).abs() < 0.003, "centre {centre} s");
        assert!((width - 0.012).abs() < 0.002, "width {width} s");
        // Its force peaks near 400 N at 60 ms: a leg force's share of the
        // vertical bump (the leg is some 20° off vertical there).
        assert!(
            (p.force_peak_n - 400.0).abs() < 50.0,
            "peak {} N",
            p.force_peak_n
        );
        assert!(
            (p.force_peak_time_s - 0.06).abs() < 0.005,
            "at {} s",
            p.force_peak_time_s
        );
        // The refit with it more than halves the RMSE (67.6 → 27.8 N on
        // 2026-12-24); a purely vertical push is not all a leg force, so a
        // force (horizontal) is still missing after it.
        assert!(
            p.rmse_after_n < 0.5 * out.result.rmse_n,
            "{} vs {}",
            p.rmse_after_n,
            out.result.rmse_n
        );
        assert!(p.missing_after);
        // The proposed effect's force is above half its peak within about
        // ±1.18 SD (±14 ms) of 60 ms, as the bump added.
        let [a, b] = m.half_peak_window_s;
        assert!(
            (a - 0.046).abs() < 0.008 && (b - 0.074).abs() < 0.008,
            "{a}–{b} s"
        );
        // The refit's numbers are recorded on the dependence they refitted.
        assert_eq!(m.depends_on[0].refit_rmse_n, Some(p.rmse_after_n));
        assert_eq!(m.depends_on[0].refit_delta_bic, Some(p.delta_bic));
    }

    #[test]
    fn a_residual_space_vector_along_the_leg_is_its_unweighted_force_dotted_with_the_leg() {
        // Source: by hand: at sample 1 of n = 3, weights 2 and 4 per newton,
        // v holds the force (3, 4) N as (6, 16); along e_r = (0.6, 0.8) it
        // is 3·0.6 + 4·0.8 = 5 N, along (0.8, −0.6) it is 0.
        let v = DVector::from_vec(vec![0.0, 6.0, 0.0, 0.0, 16.0, 0.0]);
        assert!((along_leg(&v, 3, 1, (2.0, 4.0), (0.6, 0.8)) - 5.0).abs() < 1e-12);
        assert!(along_leg(&v, 3, 1, (2.0, 4.0), (0.8, -0.6)).abs() < 1e-12);
    }

    #[test]
    fn the_compression_rate_at_touch_down_is_the_bodys_speed_into_the_leg() {
        // Source: by hand: at touch-down the c.g. lies at r0 (−cos α0,
        // sin α0) from the foot, so the leg shortens at −v·e_r = vx cos α0 −
        // vy sin α0 (the forward difference over 0.1 ms is that to ~1e-3:
        // the shortening accelerates at some 40 m/s² there); the rate at the
        // first compared sample, 0.8 ms later, is within 2% of it.
        let (problem, artefacts, _) = at_truth(|_| 0.0);
        let td = takeoff_model::TouchDown::from_slice(problem.base());
        let a0 = td.angle_of_attack_deg.to_radians();
        let rate = td.vx_m_s * a0.cos() - td.vy_m_s * a0.sin();
        assert!(rate > 1.0, "{rate} m/s");
        let fr = frame(&problem, &artefacts).unwrap();
        let [t, dr, drate, angle] = fr.states.touchdown.unwrap();
        assert_eq!((t, dr), (0.0, 0.0));
        assert!((angle - a0).abs() < 1e-12);
        assert!((drate / rate - 1.0).abs() < 1e-3, "{drate} vs {rate} m/s");
        assert!(fr.states.time[0] < 0.001);
        assert!((fr.states.compression_rate[0] / rate - 1.0).abs() < 0.02);
    }

    #[test]
    fn the_swing_velocity_is_the_rate_of_the_swing_displacement() {
        // Source: the derivative by its definition: the states' swing
        // velocity against the central difference of the swing
        // displacement over the neighbouring samples (1 ms apart), on the
        // two-mass model at its truth; the difference is O(dt²) of a motion
        // of some 20 ms.
        let (problem, artefacts) =
            crate::synth::preset_at_truth("two-mass", &["k"], 5, crate::ProblemSettings::DEFAULT);
        let fr = frame(&problem, &artefacts).unwrap();
        let (t, sd) = (&fr.states.time, fr.states.swing_displacement.unwrap());
        let sv = fr.states.swing_velocity.unwrap();
        assert_eq!((sd.len(), sv.len()), (t.len(), t.len()));
        let peak = sv.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(peak > 0.1, "swing velocity peak {peak} m/s");
        for j in 1..t.len() - 1 {
            let central = (sd[j + 1] - sd[j - 1]) / (t[j + 1] - t[j - 1]);
            assert!(
                (sv[j] - central).abs() < 0.05 * peak,
                "at {} s: {} vs {central} m/s",
                t[j],
                sv[j]
            );
        }
    }

    #[test]
    fn a_record_the_model_reproduces_exactly_has_no_missing_force_in_any_direction() {
        // Source: by hand: data equal to the model's forces leave a zero
        // residual: nothing smoothed, so no share along the leg (0, not
        // 0/0), no peak, no stretch.
        let (problem, artefacts, noise) = at_truth(|_| 0.0);
        let f = artefacts.forces();
        let n = problem.n_samples();
        let exact = problem.with_data(
            (0..n).map(|i| f[i].x).collect(),
            (0..n).map(|i| f[i].y).collect(),
        );
        let art = FitArtefacts::at(&exact, artefacts.search());
        assert_eq!(art.cost(), 0.0);
        let m = missing_force(&exact, &art, noise, 0.0).unwrap();
        assert!(!m.present);
        assert_eq!(m.along_leg_share, 0.0);
        assert_eq!(m.peak_n, 0.0);
        assert_eq!(m.significant_stretch_s, 0.0);
    }

    #[test]
    fn a_force_across_the_leg_counts_where_it_stays_beyond_three_standard_errors() {
        // Source: the module docs (3.): the stretch is the longest run of
        // samples (1 ms each) where either smoothed component lies beyond
        // three of its standard errors, here computed from the series
        // itself; a 150 N Gaussian bump (SD 12 ms) in Fx at 90 ms, where
        // the leg is vertical, is across the leg and present.
        let bump = |t: f64| 150.0 * (-0.5 * ((t - 0.09) / 0.012).powi(2)).exp();
        let (problem, artefacts, noise) = crate::synth::spring_mass_at_truth(5, |m| {
            for (f, &t) in m.fx_n.iter_mut().zip(&m.time_s) {
                *f += bump(t);
            }
        });
        let rmse = rmse_of(&problem, &artefacts);
        // The floor as given and twice it: the standard errors scale with it.
        for floor in [noise, 2.0 * noise] {
            let m = missing_force(&problem, &artefacts, floor, rmse).unwrap();
            let s = &m.series;
            let (mut best, mut run) = (0usize, 0usize);
            for j in 0..s.time_s.len() {
                if s.along_n[j].abs() > 3.0 * s.se_n[j] || s.across_n[j].abs() > 3.0 * s.se_n[j] {
                    run += 1;
                    best = best.max(run);
                } else {
                    run = 0;
                }
            }
            let dt = problem.measurement().dt();
            assert!(
                (m.significant_stretch_s - best as f64 * dt).abs() < 1e-9,
                "floor {floor}: {} s vs {best} samples",
                m.significant_stretch_s
            );
            assert!(m.significant_stretch_s > 0.02, "{}", m.summary);
            assert!(m.along_leg_share < 0.5, "{}", m.along_leg_share);
            assert!(m.present, "{}", m.summary);
            assert!(
                m.summary.contains("across the leg (forwards)"),
                "{}",
                m.summary
            );
        }
    }

    #[test]
    fn each_variable_a_missing_force_follows_is_named_in_the_domain_s_words() {
        // The summary's sentence for each variable the force can follow
        // (the bump's own finding, its variable replaced).
        let bump = |t: f64| 400.0 * (-0.5 * ((t - 0.06) / 0.012).powi(2)).exp();
        let (problem, artefacts, noise) = at_truth(bump);
        let rmse = rmse_of(&problem, &artefacts);
        let mut m = missing_force(&problem, &artefacts, noise, rmse).unwrap();
        m.depends_on.truncate(1);
        assert!(!m.depends_on.is_empty(), "{}", m.summary);
        for (variable, words) in [
            ("leg_angle", "a force that follows the leg's rotation"),
            (
                "leg_compression",
                "a leg whose force grows with compression",
            ),
            (
                "leg_compression_rate",
                "a damping that follows the rate of compression",
            ),
            (
                "swing_velocity",
                "a coupling of the swing mass beyond the model's",
            ),
        ] {
            m.depends_on[0].variable = variable.into();
            let s = summary(&m, noise);
            assert!(s.contains(words), "{variable}: {s}");
            assert!(
                s.contains(&format!("it follows {}", variable.replace('_', " "))),
                "{s}"
            );
        }
    }

    #[test]
    fn a_dependence_is_proposed_only_below_a_delta_bic_of_minus_10() {
        assert!(proposes(-10.1));
        assert!(!proposes(-9.9));
        assert!(!proposes(5.0), "a worse model is never proposed");
        assert!(proposes(-400.0));
    }

    #[test]
    fn coloured_noise_at_the_truth_is_not_a_missing_force() {
        // Source: recovery of a known truth. The spring–mass model at its
        // truth on a record whose 1% BW of noise is AR(1) with lag-1 0.7
        // (a plate's colour at a high rate): the standard error is inflated
        // by √((1 + ρ)/(1 − ρ)) for the colour, so the noise's slow wander
        // is not taken for a force.
        use crate::synth::{record_with, Ar1, Quirks, Recording};
        let model = takeoff_model::Model::preset("spring-mass").unwrap();
        let truth = model.defaults();
        let quirks = Quirks {
            noise: [Ar1 {
                sd_bw: 0.01,
                lag1: 0.7,
            }; 2],
            ..Quirks::NONE
        };
        let rec = Recording {
            noise_bw: 0.0,
            ..Recording::new(21)
        };
        let trial = record_with(&model, &truth, &rec, &quirks).unwrap();
        let (problem, artefacts, noise) =
            crate::synth::spring_mass_problem_at_truth(trial.measurement(truth[0], "coloured"));
        let rmse = rmse_of(&problem, &artefacts);
        let m = missing_force(&problem, &artefacts, noise, rmse).unwrap();
        assert!(!m.present, "{}", m.summary);
        // Not only because the fit is at the floor: no stretch stays beyond
        // three (coloured) standard errors for MIN_STRETCH_S.
        assert!(
            m.significant_stretch_s < MIN_STRETCH_S,
            "{} s beyond 3 SE",
            m.significant_stretch_s
        );
    }
}
