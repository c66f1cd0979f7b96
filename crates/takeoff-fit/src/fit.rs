//! The fitting pipeline: GA → Levenberg–Marquardt from the best few →
//! uncertainty (Jacobian and block bootstrap) → result.

use crate::experimental;
use crate::ga::{self, GaSettings};
use crate::lm;
use crate::problem::FitProblem;
use crate::result::*;
use crate::uncertainty;
use takeoff_model::{TouchDown, TOUCHDOWN_LEN};

/// Options of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Seed of every random choice.
    pub seed: u64,
    /// GA settings.
    pub ga: GaSettings,
    /// Levenberg–Marquardt starts from the best distinct GA individuals.
    pub lm_starts: usize,
    /// Levenberg–Marquardt evaluation budget per start, as a multiple of (free + 1).
    pub lm_patience: usize,
    /// Bootstrap replicates (0 to skip).
    pub bootstrap: usize,
    /// Bootstrap block length (s): residuals stay correlated over about this long.
    pub bootstrap_block_s: f64,
    /// Put the starting parameters into the GA's initial population.
    pub start_in_population: bool,
    /// Record the wall time in the result (breaks byte-identical reruns).
    pub record_timing: bool,
}

impl FitOptions {
    /// Defaults for `seed`: [`GaSettings::DEFAULT`], 3 starts, 200 bootstrap
    /// replicates in 20 ms blocks.
    pub fn new(seed: u64) -> FitOptions {
        FitOptions {
            seed,
            ga: GaSettings::DEFAULT,
            lm_starts: 3,
            lm_patience: 30,
            bootstrap: 200,
            bootstrap_block_s: 0.02,
            start_in_population: false,
            record_timing: false,
        }
    }
}

/// Progress of a fit, for progress bars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitProgress {
    /// A GA generation finished.
    Generation {
        /// Generation index (0 = initial population).
        index: usize,
        /// Maximum number of generations.
        of: usize,
        /// Best cost so far.
        best: f64,
    },
    /// A local refinement finished.
    Refinement {
        /// Index.
        index: usize,
        /// Of how many.
        of: usize,
    },
    /// A bootstrap replicate finished.
    Bootstrap {
        /// Total replicates.
        of: usize,
    },
}

/// Fits `problem`.
pub fn fit(
    problem: &FitProblem,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitResult {
    let clock = std::time::Instant::now();
    let start_genes = opts
        .start_in_population
        .then(|| problem.genes_from_search(&problem.search_from_params(problem.base())));
    let ga_out = ga::run(
        problem,
        &opts.ga,
        opts.seed,
        start_genes.as_deref(),
        &|g, best| {
            progress(FitProgress::Generation {
                index: g,
                of: opts.ga.generations,
                best,
            })
        },
    );

    // Distinct starts: skip individuals within 1% of the range (in every gene) of one already chosen.
    let mut starts: Vec<&ga::Individual> = Vec::new();
    for ind in &ga_out.population {
        if starts.len() >= opts.lm_starts.max(1) {
            break;
        }
        let close = starts.iter().any(|s| {
            s.genes
                .iter()
                .zip(&ind.genes)
                .all(|(a, b)| (a - b).abs() < 0.01)
        });
        if !close {
            starts.push(ind);
        }
    }
    let mut reports = Vec::new();
    let mut best: Option<(lm::LmOutcome, f64)> = None;
    for (i, s) in starts.iter().enumerate() {
        let out = lm::refine(
            problem,
            &problem.search_from_genes(&s.genes),
            opts.lm_patience,
        );
        reports.push(StartReport {
            start_cost: s.cost,
            evaluations: out.evaluations,
            cost: out.cost,
            termination: out.termination.clone(),
            converged: out.converged,
        });
        progress(FitProgress::Refinement {
            index: i + 1,
            of: starts.len(),
        });
        // Keep the lowest cost; a tie keeps the earlier start (deterministic).
        if best.as_ref().is_none_or(|(b, _)| out.cost < b.cost) {
            best = Some((out, s.cost));
        }
    }
    let (best, _) = best.expect("at least one start");
    finish(
        problem,
        opts,
        best,
        reports,
        ga_out.generations,
        ga_out.history,
        progress,
        clock,
    )
}

/// Refines from the full parameter vector `start` (model parameters, then the
/// touch-down shift) by Levenberg–Marquardt alone, then reports as [`fit()`]
/// does. Used to refit a model that gained an effect, from the old optimum.
pub fn refine_from(
    problem: &FitProblem,
    start: &[f64],
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitResult {
    let clock = std::time::Instant::now();
    let s0 = problem.search_from_params(start);
    let start_cost = problem.evaluate_search(&s0).cost();
    let out = lm::refine(problem, &s0, opts.lm_patience);
    let reports = vec![StartReport {
        start_cost,
        cost: out.cost,
        evaluations: out.evaluations,
        termination: out.termination.clone(),
        converged: out.converged,
    }];
    finish(problem, opts, out, reports, 0, Vec::new(), progress, clock)
}

/// Uncertainty and the result, from the best local refinement.
#[allow(clippy::too_many_arguments)]
fn finish(
    problem: &FitProblem,
    opts: &FitOptions,
    best: lm::LmOutcome,
    reports: Vec<StartReport>,
    generations: usize,
    history: Vec<f64>,
    progress: &(dyn Fn(FitProgress) + Sync),
    clock: std::time::Instant,
) -> FitResult {
    let n = problem.n_free();
    let s_best = best.search.clone();
    let p_best = problem.params_from_search(&s_best);
    let eval = problem.evaluate(&p_best);
    let ssr = eval.cost();

    // Which free parameters sit on a bound (no error bar there).
    let genes = problem.genes_from_search(&s_best);
    let interior: Vec<usize> = (0..n)
        .filter(|&j| genes[j] > 1e-4 && genes[j] < 1.0 - 1e-4)
        .collect();
    let jac = uncertainty::jacobian(problem, &s_best, &interior);
    let cov = uncertainty::covariance(&jac, ssr);

    // Bootstrap.
    let block = ((opts.bootstrap_block_s / problem.measurement().dt()).round() as usize).max(1);
    let boot = if opts.bootstrap > 0 {
        uncertainty::block_bootstrap(
            problem,
            &s_best,
            &eval.residuals,
            &jac,
            &interior,
            opts.bootstrap,
            block,
            2,
            opts.seed.wrapping_add(0xB007),
            &|| progress(FitProgress::Bootstrap { of: opts.bootstrap }),
        )
        .unwrap_or_default()
    } else {
        Vec::new()
    };

    let model = problem.model();
    let specs = problem.specs();
    let free_names: Vec<String> = problem
        .free()
        .iter()
        .map(|&i| specs[i].name.to_string())
        .collect();
    let mut params = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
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
        };
        if let Some(j) = free_j {
            if let Some(k) = interior.iter().position(|&c| c == j) {
                match &cov {
                    Some(c) => {
                        let se_s = c[(k, k)].sqrt();
                        let s = s_best[j];
                        let (lo, hi) = (
                            spec.from_search(s - 1.96 * se_s),
                            spec.from_search(s + 1.96 * se_s),
                        );
                        r.stderr = Some(match spec.scale {
                            takeoff_model::Scale::Linear => se_s,
                            takeoff_model::Scale::Log => p_best[i] * std::f64::consts::LN_10 * se_s,
                        });
                        r.ci95 = Some([lo, hi]);
                    }
                    None => {
                        r.note = Some(
                            "not identifiable: the data do not determine it independently of the other free parameters"
                                .into(),
                        );
                    }
                }
            } else {
                r.at_bound = true;
                let which = if genes[j] <= 1e-4 { "lower" } else { "upper" };
                let bound = if genes[j] <= 1e-4 {
                    spec.lower
                } else {
                    spec.upper
                };
                r.note = Some(format!(
                    "at its {which} bound {bound} {}: no error bar (the optimum lies on the bound, where the curvature does not measure the uncertainty)",
                    spec.unit
                ));
            }
            if !boot.is_empty() && !r.at_bound {
                let mut v: Vec<f64> = boot.iter().map(|b| b[j]).collect();
                let lo = uncertainty::quantile(&mut v, 0.025);
                let hi = uncertainty::quantile(&mut v, 0.975);
                r.ci95_bootstrap = Some([spec.from_search(lo), spec.from_search(hi)]);
            }
        }
        params.push((spec.name.to_string(), r));
    }

    let correlation = match &cov {
        Some(c) => {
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
        None => Correlation::default(),
    };

    // Errors in newtons and body weights.
    let ns = problem.n_samples();
    let bw = problem.body_weight();
    let w = problem.weights();
    let (mut sx, mut sy) = (0.0, 0.0);
    for i in 0..ns {
        let ex = eval.residuals[i] * bw / w.fx.max(1e-300);
        let ey = eval.residuals[ns + i] * bw / w.fy.max(1e-300);
        sx += ex * ex;
        sy += ey * ey;
    }
    let rmse_fx = (sx / ns as f64).sqrt();
    let rmse_fy = (sy / ns as f64).sqrt();
    let rmse = ((sx + sy) / (2 * ns) as f64).sqrt();
    let all: Vec<f64> = problem.fx().iter().chain(problem.fy()).copied().collect();
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let sst: f64 = all.iter().map(|v| (v - mean).powi(2)).sum();
    let m = problem.n_residuals() as f64;
    let k = n as f64;
    let ll = m * (ssr / m).max(1e-300).ln();
    let sim = problem.model_forces(&p_best).map(|x| x.2);
    let summary = sim.as_ref().map(|s| s.summary());
    let model_summary = ModelSummary {
        took_off: summary.as_ref().is_some_and(|s| s.took_off),
        contact_time_s: summary.as_ref().and_then(|s| s.contact_time_s),
        x_jump_m: summary.as_ref().and_then(|s| s.x_jump_m),
        takeoff_velocity_m_s: summary.as_ref().and_then(|s| s.takeoff_velocity_m_s),
        dr_max_m: summary.as_ref().map_or(f64::NAN, |s| s.dr_max_m),
        f_max_n: summary.as_ref().map_or(f64::NAN, |s| s.f_max_n),
        passive_peak_n: summary.as_ref().and_then(|s| s.passive_peak_n),
    };
    let td = TouchDown::from_slice(&p_best[..TOUCHDOWN_LEN]);
    // The experimental values on the fitted touch-down time base.
    let shift = p_best[model.len()];
    let mut aligned = problem.measurement().clone();
    for t in aligned.time_s.iter_mut() {
        *t -= shift;
    }
    FitResult {
        tool: "takeoff".into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        model: model.name().to_string(),
        effects: model.effect_names().iter().map(|s| s.to_string()).collect(),
        seed: opts.seed,
        input_checksum: problem.measurement().checksum.clone(),
        parameters: Parameters(params),
        free: free_names,
        correlation,
        uncertainty_shown_first: if opts.bootstrap > 0 {
            "bootstrap: force-plate residuals are correlated in time, so the Jacobian interval (which assumes white residuals) is too narrow".into()
        } else {
            "jacobian: no bootstrap was run".into()
        },
        rmse_n: rmse,
        rmse_bw: rmse / bw,
        rmse_fx_n: rmse_fx,
        rmse_fy_n: rmse_fy,
        rmse_fx_bw: rmse_fx / bw,
        rmse_fy_bw: rmse_fy / bw,
        r_squared: 1.0 - (sx + sy) / sst,
        aic: ll + 2.0 * k,
        bic: ll + k * m.ln(),
        n_samples: ns,
        n_free: n,
        converged: best.converged,
        termination: best.termination.clone(),
        n_evaluations: problem.evaluations(),
        n_failed_simulations: problem.failures(),
        ga_generations: generations,
        ga_history: history,
        starts: reports,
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
        model_summary,
        experimental: experimental::derive(&aligned, &td),
        wall_time_s: opts.record_timing.then(|| clock.elapsed().as_secs_f64()),
    }
}
