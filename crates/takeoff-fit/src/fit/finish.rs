//! From the best refinement to the result, in named steps: the optimum's
//! artefacts, the uncertainty (Jacobian covariance and block bootstrap), each
//! parameter's interval or why it has none (its bounds), the correlations,
//! the goodness of fit with the information criteria, and the summary of the
//! fitted model's take-off.

use super::{FitArtefacts, FitOptions, FitOutcome, FitProgress, Search};
use crate::experimental;
use crate::identifiability::{self, Identifiability};
use crate::problem::FitProblem;
use crate::profile::Profiles;
use crate::result::*;
use crate::uncertainty;
use nalgebra::DMatrix;
use takeoff_model::{ParamSpec, Scale, Simulation, TouchDown, TOUCHDOWN_LEN};

/// The result of the search `search` on `problem`.
pub(super) fn finish(
    problem: &FitProblem,
    opts: &FitOptions,
    search: Search,
    progress: &(dyn Fn(FitProgress) + Sync),
    clock: std::time::Instant,
) -> FitOutcome {
    let minima = search.minima.report(problem);
    let status = search.minima.status();
    let converged = search.minima.converged();
    let art = search.minima.artefacts;
    let cov = uncertainty::covariance(art.jacobian(), art.cost());
    let boot = bootstrap(problem, opts, &art, progress);
    let free_names: Vec<String> = problem
        .free_specs()
        .iter()
        .map(|s| s.name.to_string())
        .collect();
    // The residual's autocorrelation leaves n_eff of the m samples independent.
    let inflation =
        problem.n_residuals() as f64 / crate::profile::effective_samples(problem, art.residuals());
    let mut parameters = parameter_results(problem, &art, cov.as_ref(), &boot, inflation);
    let correlation = correlation(&free_names, art.interior(), cov.as_ref());
    // The other minima of statistically equal cost to the best (search
    // coordinates of the free parameters; the first is the best itself).
    let equal_minima = search.equal_minima.get(1..).unwrap_or(&[]);
    let widened = cover_equal_minima(problem, &mut parameters, equal_minima);
    let g = Goodness::of(problem, &art);
    let model = problem.model();
    let p_best = art.params();
    let result = FitResult {
        tool: "takeoff".into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        model: model.name().to_string(),
        effects: model.effect_names().iter().map(|s| s.to_string()).collect(),
        discovered_effects: model
            .effects()
            .iter()
            .filter_map(|e| e.discovered_spec().cloned())
            .collect(),
        seed: opts.seed,
        input_checksum: problem.measurement().checksum.clone(),
        parameters,
        free: free_names,
        correlation,
        uncertainty_shown_first: shown_first(opts.bootstrap > 0, widened),
        identifiability: Identifiability::default(),
        profiles: Profiles::default(),
        censored: Some(problem.censoring()).filter(|c| !c.is_empty()),
        rmse_n: g.rmse,
        rmse_bw: g.rmse / g.bw,
        rmse_fx_n: g.rmse_fx,
        rmse_fy_n: g.rmse_fy,
        rmse_fx_bw: g.rmse_fx / g.bw,
        rmse_fy_bw: g.rmse_fy / g.bw,
        r_squared: g.r_squared,
        aic: g.aic,
        bic: g.bic,
        n_samples: problem.n_samples(),
        n_free: problem.n_free(),
        converged,
        termination: search.best.termination.clone(),
        status,
        n_evaluations: problem.evaluations(),
        n_failed_simulations: problem.failures(),
        ga_generations: search.generations,
        ga_history: search.history,
        starts: search.starts,
        minima,
        restarts: search.restarts,
        settings: FitSettingsRecord {
            ga: opts.ga,
            lm_starts: opts.lm_starts,
            bootstrap_replicates: opts.bootstrap,
            bootstrap_block_s: opts.bootstrap_block_s,
            weights: problem.weights(),
            margin_s: problem.margin_s(),
            simulation: *problem.settings(),
        },
        measured_contact_time_s: problem.measurement().contact_time_s,
        model_summary: model_summary(art.simulation()),
        experimental: experimental_values(problem, p_best),
        wall_time_s: opts.record_timing.then(|| clock.elapsed().as_secs_f64()),
    };
    let mut result = result;
    result.identifiability = identifiability::of(&result, problem.specs());
    FitOutcome {
        result,
        artefacts: art,
    }
}

/// The bootstrap's replicates (search coordinates of every free parameter),
/// empty when none were asked for or JᵀJ is singular.
fn bootstrap(
    problem: &FitProblem,
    opts: &FitOptions,
    art: &FitArtefacts,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Vec<Vec<f64>> {
    if opts.bootstrap == 0 {
        return Vec::new();
    }
    let block = ((opts.bootstrap_block_s / problem.measurement().dt()).round() as usize).max(1);
    uncertainty::block_bootstrap(
        problem,
        art.search(),
        art.residuals(),
        art.jacobian(),
        art.interior(),
        opts.bootstrap,
        block,
        2,
        opts.seed.wrapping_add(0xB007),
        &|| progress(FitProgress::Bootstrap { of: opts.bootstrap }),
    )
    .unwrap_or_default()
}

/// Every parameter's value and, for the free ones, its intervals or the
/// reason it has none (on a bound, or not identifiable).
fn parameter_results(
    problem: &FitProblem,
    art: &FitArtefacts,
    cov: Option<&DMatrix<f64>>,
    boot: &[Vec<f64>],
    inflation: f64,
) -> Parameters {
    let (p_best, s_best) = (art.params(), art.search());
    let genes = problem.genes_from_search(s_best);
    let mut params = Vec::new();
    for (i, spec) in problem.specs().iter().enumerate() {
        let free_j = problem.free().iter().position(|&f| f == i);
        let mut r = ParamResult {
            value: p_best[i],
            unit: spec.unit.to_string(),
            free: free_j.is_some(),
            stderr: None,
            ci95: None,
            ci95_bootstrap: None,
            at_bound: false,
            note: None,
            // The caller knows better where a fixed value came from (FitResult::label_sources).
            source: Some(if free_j.is_some() {
                ParamSource::Fitted
            } else {
                ParamSource::Default
            }),
        };
        if let Some(j) = free_j {
            match art.interior().iter().position(|&c| c == j) {
                Some(k) => match cov {
                    Some(c) => {
                        let se_s = c[(k, k)].sqrt();
                        let (stderr, ci95) = jacobian_interval(spec, s_best[j], p_best[i], se_s);
                        r.stderr = Some(stderr);
                        r.ci95 = Some(clip_to_bounds(spec, ci95, &mut r.note));
                    }
                    None => {
                        r.note = Some(
                            "not identifiable: the data do not determine it independently of the other free parameters"
                                .into(),
                        );
                    }
                },
                None => {
                    r.at_bound = true;
                    r.note = Some(bound_note(spec, genes[j]));
                }
            }
            if !boot.is_empty() && !r.at_bound {
                let v: Vec<f64> = boot.iter().map(|b| b[j]).collect();
                let se_s = art
                    .interior()
                    .iter()
                    .position(|&c| c == j)
                    .zip(cov)
                    .map(|(k, c)| c[(k, k)].sqrt() * inflation.max(1.0).sqrt());
                let [lo, hi] = bootstrap_interval(&v, s_best[j], se_s, problem.search_range(j));
                r.ci95_bootstrap = Some([spec.from_search(lo), spec.from_search(hi)]);
            }
        }
        params.push((spec.name.to_string(), r));
    }
    Parameters(params)
}

/// The bootstrap's 95% interval of a search coordinate estimated at `est`
/// from its replicates `v`: est ± 1.96 × their standard deviation about
/// est (the normal bootstrap interval, Efron & Tibshirani 1993, §13.2), and
/// at least est ± 1.96 `se_eff` (the Jacobian standard error scaled by
/// √(m/n_eff), the residual's effective samples), within the search range
/// `range`. Not the percentiles: the percentile interval of linearised
/// replicates need not contain the estimate (k 18.88 outside
/// [18.97, 22.17] on a Fukuchi stance, issue 13). And not the bootstrap
/// alone: a 0.3 s contact holds some 15 blocks of 20 ms, so its spread is
/// itself uncertain by ±20% (0.72–1.49 of the Jacobian's on white-noise
/// trials of one truth), and the intervals covered 80–85% of the truths
/// (docs/uncertainty.md).
fn bootstrap_interval(v: &[f64], est: f64, se_eff: Option<f64>, range: (f64, f64)) -> [f64; 2] {
    let n = v.len().max(1) as f64;
    let sd = (v.iter().map(|x| (x - est).powi(2)).sum::<f64>() / n).sqrt();
    let sd = se_eff.filter(|s| s.is_finite()).map_or(sd, |s| sd.max(s));
    [
        (est - 1.96 * sd).max(range.0),
        (est + 1.96 * sd).min(range.1),
    ]
}

/// The Jacobian interval `ci` clipped to the bounds of `spec`; when it had
/// to be, `note` says so (the interval ±1.96 SE assumes a cost quadratic
/// out to the bounds, which it is not: the verdict then says not identified).
fn clip_to_bounds(spec: &ParamSpec, ci: [f64; 2], note: &mut Option<String>) -> [f64; 2] {
    let clipped = [ci[0].max(spec.lower), ci[1].min(spec.upper)];
    if clipped != ci {
        let n = format!(
            "the Jacobian interval [{}, {}] is shown clipped to the bounds",
            identifiability::fmt(ci[0]),
            identifiability::fmt(ci[1]),
        );
        *note = Some(match note.take() {
            Some(o) => format!("{o}; {n}"),
            None => n,
        });
    }
    clipped
}

/// Widens each free parameter's reported 95% interval (the bootstrap's when
/// it ran, else the Jacobian's) to cover its values at `equal_minima`, the
/// other minima of statistically equal cost to the best (search coordinates
/// of the free parameters, the layout of [`FitArtefacts::search`]): the
/// bootstrap resamples the basin of the best alone, and so does the
/// Jacobian. A parameter whose interval grew says so in its note. Returns
/// how many minima were covered (those of the right length).
pub(crate) fn cover_equal_minima(
    problem: &FitProblem,
    params: &mut Parameters,
    equal_minima: &[Vec<f64>],
) -> usize {
    let n_free = problem.n_free();
    let minima: Vec<&Vec<f64>> = equal_minima.iter().filter(|m| m.len() == n_free).collect();
    if minima.is_empty() {
        return 0;
    }
    for (j, &i) in problem.free().iter().enumerate() {
        let spec = &problem.specs()[i];
        let (mlo, mhi) = minima
            .iter()
            .map(|m| spec.from_search(m[j]).clamp(spec.lower, spec.upper))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let r = &mut params.0[i].1;
        let slot = if r.ci95_bootstrap.is_some() {
            &mut r.ci95_bootstrap
        } else {
            &mut r.ci95
        };
        // A parameter on its bound has no interval: the minima make one.
        let rep = slot.unwrap_or([r.value, r.value]);
        let wide = [rep[0].min(mlo), rep[1].max(mhi)];
        if wide == rep {
            continue;
        }
        *slot = Some(wide);
        let n = format!(
            "95% interval widened to [{}, {}] to cover {} other minima of equal cost",
            identifiability::fmt(wide[0]),
            identifiability::fmt(wide[1]),
            minima.len()
        );
        r.note = Some(match r.note.take() {
            Some(o) => format!("{o}; {n}"),
            None => n,
        });
    }
    minima.len()
}

/// Which interval reports show first, and why; and, with `widened` other
/// minima of equal cost, that the bootstrap resampled the best's basin alone.
fn shown_first(bootstrap: bool, widened: usize) -> String {
    let mut s: String = if bootstrap {
        "bootstrap: force-plate residuals are correlated in time, so the Jacobian interval (which assumes white residuals) is too narrow".into()
    } else {
        "jacobian: no bootstrap was run".into()
    };
    if widened > 0 {
        s += &format!(
            "; the bootstrap resampled only the basin of the best minimum, and {widened} other minima of equal cost exist: the intervals shown first are widened to cover them"
        );
    }
    s
}

/// The standard error in the declared unit and the 95% interval (±1.96
/// standard errors on the search scale) of a parameter at search coordinate
/// `s` (value `value`) whose search coordinate has standard error `se_s`.
fn jacobian_interval(spec: &ParamSpec, s: f64, value: f64, se_s: f64) -> (f64, [f64; 2]) {
    let (lo, hi) = (
        spec.from_search(s - 1.96 * se_s),
        spec.from_search(s + 1.96 * se_s),
    );
    let stderr = match spec.scale {
        Scale::Linear => se_s,
        Scale::Log => value * std::f64::consts::LN_10 * se_s,
    };
    (stderr, [lo, hi])
}

/// Why a parameter on its bound (gene `gene`) has no error bar.
fn bound_note(spec: &ParamSpec, gene: f64) -> String {
    let lower = gene <= super::artefacts::ON_BOUND;
    let which = if lower { "lower" } else { "upper" };
    let bound = if lower { spec.lower } else { spec.upper };
    format!(
        "at its {which} bound {bound} {}: no error bar (the optimum lies on the bound, where the curvature does not measure the uncertainty)",
        spec.unit
    )
}

/// Correlations of the interior free parameters, with the pairs beyond |ρ| > 0.9.
fn correlation(
    free_names: &[String],
    interior: &[usize],
    cov: Option<&DMatrix<f64>>,
) -> Correlation {
    let Some(c) = cov else {
        return Correlation::default();
    };
    let rho = uncertainty::correlation(c);
    let names: Vec<String> = interior.iter().map(|&j| free_names[j].clone()).collect();
    let mut flagged = Vec::new();
    for a in 0..names.len() {
        for b in a + 1..names.len() {
            if rho[(a, b)].abs() > 0.9 {
                flagged.push(CorrelatedPair {
                    a: names[a].clone(),
                    b: names[b].clone(),
                    rho: rho[(a, b)],
                });
            }
        }
    }
    Correlation {
        matrix: (0..names.len())
            .map(|a| (0..names.len()).map(|b| rho[(a, b)]).collect())
            .collect(),
        names,
        flagged,
    }
}

/// Errors in newtons, the coefficient of determination and the information
/// criteria of a fit.
struct Goodness {
    /// Body weight (N).
    bw: f64,
    /// RMSE over both components, of Fx, of Fy (N).
    rmse: f64,
    rmse_fx: f64,
    rmse_fy: f64,
    /// R² over both components.
    r_squared: f64,
    /// AIC and BIC of the Gaussian likelihood of the weighted residuals:
    /// m ln(SSR/m) + 2k, and + k ln m.
    aic: f64,
    bic: f64,
}

impl Goodness {
    fn of(problem: &FitProblem, art: &FitArtefacts) -> Goodness {
        let residuals = art.residuals();
        let ns = problem.n_samples();
        let bw = problem.body_weight();
        let w = problem.weights();
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..ns {
            let ex = residuals[i] * bw / w.fx.max(1e-300);
            let ey = residuals[ns + i] * bw / w.fy.max(1e-300);
            sx += ex * ex;
            sy += ey * ey;
        }
        let all: Vec<f64> = problem.fx().iter().chain(problem.fy()).copied().collect();
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        let sst: f64 = all.iter().map(|v| (v - mean).powi(2)).sum();
        let m = problem.n_residuals() as f64;
        let k = problem.n_free() as f64;
        let ll = m * (art.cost() / m).max(1e-300).ln();
        Goodness {
            bw,
            rmse: ((sx + sy) / (2 * ns) as f64).sqrt(),
            rmse_fx: (sx / ns as f64).sqrt(),
            rmse_fy: (sy / ns as f64).sqrt(),
            r_squared: 1.0 - (sx + sy) / sst,
            aic: ll + 2.0 * k,
            bic: ll + k * m.ln(),
        }
    }
}

/// The summary numbers of the fitted model's take-off (NaN and `None` when
/// the model rejected the parameters).
fn model_summary(sim: Option<&Simulation>) -> ModelSummary {
    let summary = sim.map(|s| s.summary());
    ModelSummary {
        took_off: summary.as_ref().is_some_and(|s| s.took_off),
        contact_time_s: summary.as_ref().and_then(|s| s.contact_time_s),
        x_jump_m: summary.as_ref().and_then(|s| s.x_jump_m),
        takeoff_velocity_m_s: summary.as_ref().and_then(|s| s.takeoff_velocity_m_s),
        dr_max_m: summary.as_ref().map_or(f64::NAN, |s| s.dr_max_m),
        f_max_n: summary.as_ref().map_or(f64::NAN, |s| s.f_max_n),
        passive_peak_n: summary.as_ref().and_then(|s| s.passive_peak_n),
    }
}

/// Table 1's experimental values on the fitted touch-down time base.
fn experimental_values(problem: &FitProblem, p_best: &[f64]) -> Option<experimental::Experimental> {
    let td = TouchDown::from_slice(&p_best[..TOUCHDOWN_LEN]);
    let shift = p_best[problem.model().len()];
    let mut aligned = problem.measurement().clone();
    for t in aligned.time_s.iter_mut() {
        *t -= shift;
    }
    experimental::derive(&aligned, &td)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{record, Recording};
    use crate::{fit, FitOptions, ProblemSettings};
    use takeoff_model::Model;

    #[test]
    fn the_reported_interval_covers_every_minimum_of_equal_cost() {
        // Source: by construction: a hand-made second minimum 1500 N/m above
        // the best k (search coordinates, the layout of FitArtefacts::search)
        // must lie inside k's reported interval after widening, and the
        // interval's other end is untouched.
        let model = Model::preset("spring-mass-lengthening").unwrap();
        let truth = model.defaults();
        let trial = record(&model, &truth, &Recording::new(2)).unwrap();
        let problem = FitProblem::new(
            model.clone(),
            truth.clone(),
            &["k", "eps"],
            trial.measurement(truth[0], "t"),
            ProblemSettings::DEFAULT,
        )
        .unwrap();
        let mut opts = FitOptions::new(2);
        opts.bootstrap = 50;
        let out = fit(&problem, &opts, &|_| {});
        let mut params = out.result.parameters.clone();
        let before = params.get("k").unwrap().ci95_bootstrap.unwrap();
        let s = out.artefacts.search();
        let other = vec![s[0] + 1500.0, s[1]];
        assert_eq!(
            cover_equal_minima(&problem, &mut params, std::slice::from_ref(&other)),
            1
        );
        let k = params.get("k").unwrap();
        let after = k.ci95_bootstrap.unwrap();
        assert_eq!(after[0], before[0]);
        assert_eq!(after[1], other[0]);
        assert!(
            k.note.as_deref().unwrap().contains("cover 1 other minima"),
            "{:?}",
            k.note
        );
        // eps, the same at both minima, keeps its interval and says nothing.
        assert_eq!(params.get("eps"), out.result.parameters.get("eps"));
        // A list of the wrong length is not a minimum of this problem.
        assert_eq!(cover_equal_minima(&problem, &mut params, &[vec![1.0]]), 0);
        assert!(shown_first(true, 1).contains("only the basin of the best minimum"));
    }

    #[test]
    fn a_log_parameters_standard_error_is_its_search_error_times_value_ln10() {
        // Source: the delta method: for s = log10 v, dv/ds = v ln 10, so
        // SE(v) = v ln 10 · SE(s); d = 1e7 with SE(s) = 0.1 decade gives
        // 1e7 · 2.302585… · 0.1 = 2.302585e6 N s/m^(ν+1), and the interval is
        // 10^(7 ± 0.196). A linear parameter keeps its search error.
        let two_mass = Model::preset("two-mass").unwrap();
        let spec = |name: &str| {
            two_mass
                .params()
                .iter()
                .find(|s| s.name == name)
                .unwrap()
                .clone()
        };
        let (se, [lo, hi]) = jacobian_interval(&spec("d"), 7.0, 1e7, 0.1);
        assert!(
            (se / (1e7 * std::f64::consts::LN_10 * 0.1) - 1.0).abs() < 1e-12,
            "{se}"
        );
        assert!((se - 2.302_585e6).abs() < 1.0, "{se}");
        assert!((lo / 10f64.powf(6.804) - 1.0).abs() < 1e-12, "{lo}");
        assert!((hi / 10f64.powf(7.196) - 1.0).abs() < 1e-12, "{hi}");
        let (se, iv) = jacobian_interval(&spec("k"), 20_000.0, 20_000.0, 500.0);
        assert_eq!(se, 500.0);
        assert_eq!(iv, [20_000.0 - 980.0, 20_000.0 + 980.0]);
    }

    #[test]
    fn the_rmse_and_r_squared_are_of_the_unweighted_forces() {
        // Source: the definitions, from the model's forces and the record
        // sample by sample: weights 3 and 0.25 scale the residuals the
        // fitter sees, not the RMSE in newtons; the pooled RMSE is
        // √((SSx + SSy) / 2n).
        let weighted =
            crate::ProblemSettings::DEFAULT.with_weights(crate::Weights { fx: 3.0, fy: 0.25 });
        let (problem, art) = crate::synth::preset_at_truth("spring-mass", &["k"], 4, weighted);
        let g = Goodness::of(&problem, &art);
        let f = art.forces();
        let n = problem.n_samples();
        let sx: f64 = (0..n).map(|i| (f[i].x - problem.fx()[i]).powi(2)).sum();
        let sy: f64 = (0..n).map(|i| (f[i].y - problem.fy()[i]).powi(2)).sum();
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
        assert!(close(g.rmse_fx, (sx / n as f64).sqrt()), "{}", g.rmse_fx);
        assert!(close(g.rmse_fy, (sy / n as f64).sqrt()), "{}", g.rmse_fy);
        assert!(
            close(g.rmse, ((sx + sy) / (2 * n) as f64).sqrt()),
            "{}",
            g.rmse
        );
        // R² = 1 − (SSx + SSy) / SST, SST about the mean of both components
        // pooled; at the truth, with 7 N of noise on forces of 1–2 kN,
        // above 0.999.
        let all: Vec<f64> = problem.fx().iter().chain(problem.fy()).copied().collect();
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        let sst: f64 = all.iter().map(|v| (v - mean).powi(2)).sum();
        assert!(close(1.0 - g.r_squared, (sx + sy) / sst), "{}", g.r_squared);
        assert!(g.r_squared > 0.999 && g.r_squared < 1.0, "{}", g.r_squared);
        // At the truth the RMSE is the recording's noise, 1% BW (7.35 N).
        assert!((g.rmse / 7.355 - 1.0).abs() < 0.15, "{}", g.rmse);
        // The result reports each also in body weights.
        let (problem, out) = crate::synth::spring_mass_fitted(6);
        let (r, bw) = (&out.result, problem.body_weight());
        assert!(close(r.rmse_bw * bw, r.rmse_n));
        assert!(close(r.rmse_fx_bw * bw, r.rmse_fx_n));
        assert!(close(r.rmse_fy_bw * bw, r.rmse_fy_n));
    }

    #[test]
    fn the_information_criteria_add_2k_and_k_ln_m_to_the_gaussian_deviance() {
        // Source: AIC = m ln(SSR/m) + 2k, BIC = m ln(SSR/m) + k ln m (the
        // Goodness docs), from the problem's own m, k and the cost.
        let (problem, art, _) = crate::synth::spring_mass_at_truth(4, |_| {});
        let g = Goodness::of(&problem, &art);
        let m = problem.n_residuals() as f64;
        let k = problem.n_free() as f64;
        assert!(m > 100.0 && k >= 1.0, "m {m}, k {k}");
        let ll = m * (art.cost() / m).ln();
        assert!(
            (g.aic - (ll + 2.0 * k)).abs() < 1e-9 * ll.abs(),
            "{}",
            g.aic
        );
        assert!(
            (g.bic - (ll + k * m.ln())).abs() < 1e-9 * ll.abs(),
            "{}",
            g.bic
        );
        // Two free parameters (2k ≠ 2/k): AIC − BIC = 4 − 2 ln m.
        let two = problem
            .with_model(
                problem.model().clone(),
                problem.base().to_vec(),
                &["k", "leg_length_m"],
            )
            .unwrap();
        let mut p = problem.base().to_vec();
        p.push(0.0);
        let art2 = crate::FitArtefacts::at(&two, &two.search_from_params(&p));
        let g2 = Goodness::of(&two, &art2);
        assert_eq!(two.n_free(), 2);
        assert!(
            (g2.aic - g2.bic - (4.0 - 2.0 * m.ln())).abs() < 1e-9,
            "AIC {} BIC {}",
            g2.aic,
            g2.bic
        );
    }
}
