//! The fitting pipeline: GA → Levenberg–Marquardt from the best few →
//! the optimum's artefacts (residuals, simulation, Jacobian) → uncertainty
//! (Jacobian and block bootstrap) → result ([`finish`]).

mod artefacts;
mod finish;

pub use artefacts::{FitArtefacts, FitOutcome};

use crate::ga::{self, GaSettings};
use crate::lm;
use crate::problem::FitProblem;
use crate::result::StartReport;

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
    /// Further Levenberg–Marquardt starts, each a full parameter vector
    /// (the model's parameters, then the touch-down shift): a smaller
    /// model's optimum with the new effect's parameters at their neutral
    /// values, say. Refined after the GA's starts; the best of all is kept.
    pub warm_starts: Vec<Vec<f64>>,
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
            warm_starts: Vec::new(),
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
    /// A ladder starts fitting rung `index` (0: the starting model).
    Rung {
        /// Rung index.
        index: usize,
        /// The effect it adds (`touchdown-state` for the touch-down state;
        /// none on the first rung).
        added: Option<&'static str>,
    },
    /// A diagnosis starts refitting a candidate.
    Candidate {
        /// The candidate: an effect's name or `touchdown-state`.
        name: &'static str,
        /// Its place among the diagnosis's refits (from 1).
        index: usize,
        /// How many the diagnosis refits.
        of: usize,
    },
}

/// How the search ended: the best local refinement and what led to it.
struct Search {
    /// The refinement with the lowest cost.
    best: lm::LmOutcome,
    /// Every refinement, in order.
    starts: Vec<StartReport>,
    /// GA generations run (0 without a GA).
    generations: usize,
    /// Best GA cost per generation.
    history: Vec<f64>,
}

/// Fits `problem`: the result and the artefacts of its optimum.
pub fn fit(
    problem: &FitProblem,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitOutcome {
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
    // Every start in search coordinates with its cost: the GA's, then the warm ones.
    let mut all: Vec<(Vec<f64>, f64)> = starts
        .iter()
        .map(|s| (problem.search_from_genes(&s.genes), s.cost))
        .collect();
    for w in &opts.warm_starts {
        let s0 = problem.search_from_params(w);
        let c0 = problem.evaluate_search(&s0).cost();
        all.push((s0, c0));
    }
    let mut reports = Vec::new();
    let mut best: Option<(lm::LmOutcome, f64)> = None;
    for (i, (s0, c0)) in all.iter().enumerate() {
        let out = lm::refine(problem, s0, opts.lm_patience);
        reports.push(StartReport {
            start_cost: *c0,
            evaluations: out.evaluations,
            cost: out.cost,
            termination: out.termination.clone(),
            converged: out.converged,
        });
        progress(FitProgress::Refinement {
            index: i + 1,
            of: all.len(),
        });
        // Keep the lowest cost; a tie keeps the earlier start (deterministic).
        if best.as_ref().is_none_or(|(b, _)| out.cost < b.cost) {
            best = Some((out, *c0));
        }
    }
    let (best, _) = best.expect("at least one start");
    let search = Search {
        best,
        starts: reports,
        generations: ga_out.generations,
        history: ga_out.history,
    };
    finish::finish(problem, opts, search, progress, clock)
}

/// Refines from the full parameter vector `start` (model parameters, then the
/// touch-down shift) by Levenberg–Marquardt alone, then reports as [`fit()`]
/// does. Used to refit a model that gained an effect, from the old optimum.
pub fn refine_from(
    problem: &FitProblem,
    start: &[f64],
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitOutcome {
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
    let search = Search {
        best: out,
        starts: reports,
        generations: 0,
        history: Vec::new(),
    };
    finish::finish(problem, opts, search, progress, clock)
}
