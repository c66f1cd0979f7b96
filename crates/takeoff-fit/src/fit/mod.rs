//! The fitting pipeline: GA → Levenberg–Marquardt from the GA's distinct
//! basins and the warm starts → the distinct minima ([`minima`]) → the
//! optimum's artefacts (residuals, simulation, Jacobian) → uncertainty
//! (Jacobian and block bootstrap) → result ([`finish`]).

mod artefacts;
mod finish;
mod minima;

pub use artefacts::{FitArtefacts, FitOutcome};

use crate::ga::{self, GaSettings};
use crate::lm::{self, LmOutcome};
use crate::problem::FitProblem;
use crate::result::{MinimumStart, RestartsReport, StartReport, StartSource};

/// Options of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Seed of every random choice.
    pub seed: u64,
    /// GA settings.
    pub ga: GaSettings,
    /// Levenberg–Marquardt starts from the GA: the GA's individuals are
    /// clustered into basins ([`minima`]), and the best two of the best
    /// basin and the best of each next one are refined, this many in all
    /// (fewer when the GA found fewer basins). 1: the GA's best alone.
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
    /// Complete reruns (GA and refinements) with the seeds seed + 1 …
    /// seed + `restarts`: the result keeps the best minimum over all runs and
    /// reports the spread of the runs' optima (`FitResult::restarts`). The
    /// warm starts are refined in the first run only. 0: none.
    pub restarts: usize,
    /// How many more budgets the best start's refinement may take when it
    /// ran out of evaluations before converging (default
    /// [`DEFAULT_POLISH_ROUNDS`]; 0: none, every start gets one budget).
    pub polish_rounds: usize,
}

/// The default [`FitOptions::lm_starts`]: measured on the fixtures and the
/// Fukuchi stances (docs/performance.md, *Issue 13*).
pub const DEFAULT_LM_STARTS: usize = 6;

impl FitOptions {
    /// Defaults for `seed`: [`GaSettings::DEFAULT`], [`DEFAULT_LM_STARTS`]
    /// starts, 200 bootstrap replicates in 20 ms blocks, no restarts.
    pub fn new(seed: u64) -> FitOptions {
        FitOptions {
            seed,
            ga: GaSettings::DEFAULT,
            lm_starts: DEFAULT_LM_STARTS,
            lm_patience: 30,
            bootstrap: 200,
            bootstrap_block_s: 0.02,
            start_in_population: false,
            record_timing: false,
            warm_starts: Vec::new(),
            restarts: 0,
            polish_rounds: DEFAULT_POLISH_ROUNDS,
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
    /// A local refinement starts.
    Refinement {
        /// Which start, from 1.
        index: usize,
        /// Of how many starts in this run.
        of: usize,
        /// Which run, from 1 (the fit's own; then the restarts).
        run: usize,
        /// Of how many runs (1 without restarts).
        runs: usize,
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

/// One refinement's end and where it started.
struct End {
    /// The refinement.
    lm: lm::LmOutcome,
    /// Where it started.
    from: MinimumStart,
}

/// How the search ended: the best local refinement, the distinct minima,
/// and what led to them.
struct Search {
    /// The refinement with the lowest cost.
    best: lm::LmOutcome,
    /// Every refinement, in order (over every run).
    starts: Vec<StartReport>,
    /// GA generations run (0 without a GA; the first run's).
    generations: usize,
    /// Best GA cost per generation (the first run's).
    history: Vec<f64>,
    /// The distinct minima, best first, with the artefacts of the best.
    minima: minima::Minima,
    /// The search coordinates (of the free parameters) of every distinct
    /// minimum whose cost cannot be told from the best's
    /// (`Minimum::equal_to_best`), the best first: the basins of equal cost
    /// an interval has to cover.
    equal_minima: Vec<Vec<f64>>,
    /// The spread over the restarts, if any were run.
    restarts: Option<RestartsReport>,
}

/// One complete run: the GA with `seed`, then the refinements.
struct Run {
    ends: Vec<End>,
    reports: Vec<StartReport>,
    generations: usize,
    history: Vec<f64>,
}

/// Fits `problem`: the result and the artefacts of its optimum.
pub fn fit(
    problem: &FitProblem,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitOutcome {
    let clock = std::time::Instant::now();
    let runs = opts.restarts + 1;
    let mut all: Vec<Run> = Vec::with_capacity(runs);
    for r in 0..runs {
        all.push(run(
            problem,
            opts,
            opts.seed.wrapping_add(r as u64),
            r + 1,
            runs,
            progress,
        ));
    }
    let generations = all[0].generations;
    let history = std::mem::take(&mut all[0].history);
    let seeds: Vec<u64> = (0..runs)
        .map(|r| opts.seed.wrapping_add(r as u64))
        .collect();
    let mut starts = Vec::new();
    let mut ends = Vec::new();
    let mut run_of_end = Vec::new();
    for (r, run) in all.into_iter().enumerate() {
        starts.extend(run.reports);
        run_of_end.extend(std::iter::repeat_n(r, run.ends.len()));
        ends.extend(run.ends);
    }
    let found = minima::cluster(problem, ends, runs);
    let restarts = (opts.restarts > 0).then(|| found.restarts_report(problem, &seeds, &run_of_end));
    let equal_minima = found.equal_minima();
    let search = Search {
        best: found.best_end().clone(),
        starts,
        generations,
        history,
        minima: found,
        equal_minima,
        restarts,
    };
    finish::finish(problem, opts, search, progress, clock)
}

/// One run of the search with `seed`: the GA, its basins' starts and the
/// warm starts, each refined.
fn run(
    problem: &FitProblem,
    opts: &FitOptions,
    seed: u64,
    index: usize,
    runs: usize,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Run {
    let start_genes = opts
        .start_in_population
        .then(|| problem.genes_from_search(&problem.search_from_params(problem.base())));
    let ga_out = ga::run(
        problem,
        &opts.ga,
        seed,
        start_genes.as_deref(),
        &|g, best| {
            progress(FitProgress::Generation {
                index: g,
                of: opts.ga.generations,
                best,
            })
        },
    );
    let basins = minima::basin_starts(problem, &ga_out, opts.lm_starts.max(1));
    // Every start in search coordinates with its cost and origin: the GA's, then the warm ones.
    let mut todo: Vec<(Vec<f64>, f64, MinimumStart)> = basins
        .iter()
        .map(|(ind, cluster)| {
            (
                problem.search_from_genes(&ind.genes),
                ind.cost,
                MinimumStart {
                    seed,
                    source: StartSource::GaCluster,
                    index: cluster + 1,
                },
            )
        })
        .collect();
    // The warm starts in the first run only: refined again in a restart they
    // would end where they ended, and count as reaching their minimum again.
    let warm: &[Vec<f64>] = if index == 1 { &opts.warm_starts } else { &[] };
    for (i, w) in warm.iter().enumerate() {
        let s0 = problem.search_from_params(w);
        let c0 = problem.evaluate_search(&s0).cost();
        todo.push((
            s0,
            c0,
            MinimumStart {
                seed,
                source: StartSource::WarmStart,
                index: i + 1,
            },
        ));
    }
    let mut reports = Vec::new();
    let mut ends = Vec::new();
    for (i, (s0, c0, from)) in todo.into_iter().enumerate() {
        progress(FitProgress::Refinement {
            index: i + 1,
            of: basins.len() + warm.len(),
            run: index,
            runs,
        });
        let out = lm::refine(problem, &s0, opts.lm_patience);
        reports.push(StartReport {
            start_cost: c0,
            evaluations: out.evaluations,
            cost: out.cost,
            termination: out.termination.clone(),
            converged: out.converged,
        });
        ends.push(End { lm: out, from });
    }
    polish_best(
        problem,
        &mut ends,
        &mut reports,
        opts.lm_patience,
        opts.polish_rounds,
    );
    Run {
        ends,
        reports,
        generations: ga_out.generations,
        history: ga_out.history,
    }
}

/// The default of [`FitOptions::polish_rounds`]: the most budgets the best
/// start's refinement is continued by when it ran out of evaluations before
/// converging ([`polish_best`]).
pub const DEFAULT_POLISH_ROUNDS: usize = 4;

/// Continues the refinement of the lowest end in `ends` from where it
/// stopped, with a fresh budget, while it ran out of evaluations before
/// converging (up to `rounds` times), and writes the continued end
/// into its `reports` row (evaluations summed). The other starts keep their
/// budget: a start that stopped early above the best does not decide the
/// optimum, while the best one's unfinished descent along a flat valley would
/// make the whole fit "not converged" (the raw Fukuchi excerpt at 300 Hz:
/// stopped at 86.21 N after 326 evaluations, converged at 85.97 N after
/// 1359, three more budgets).
fn polish_best(
    problem: &FitProblem,
    ends: &mut [End],
    reports: &mut [StartReport],
    patience: usize,
    rounds: usize,
) {
    let Some(best) = (0..ends.len()).min_by(|&a, &b| ends[a].lm.cost.total_cmp(&ends[b].lm.cost))
    else {
        return;
    };
    for _ in 0..rounds {
        let e = &ends[best].lm;
        if e.converged
            || !matches!(
                e.termination,
                crate::termination::Termination::EvaluationLimit
            )
        {
            return;
        }
        let more = lm::refine(problem, &e.search, patience);
        let used = e.evaluations + more.evaluations;
        let keep = more.cost <= e.cost;
        let r = &mut reports[best];
        r.evaluations = used;
        if keep {
            r.cost = more.cost;
            r.termination = more.termination.clone();
            r.converged = more.converged;
            ends[best].lm = LmOutcome {
                evaluations: used,
                ..more
            };
        } else {
            ends[best].lm.evaluations = used;
            return;
        }
    }
}

/// Refines from the full parameter vector `start` (model parameters, then the
/// touch-down shift) by Levenberg–Marquardt alone, then reports as [`fit()`]
/// does (one start: its minimum is reached once). Used to refit a model that
/// gained an effect, from the old optimum.
pub fn refine_from(
    problem: &FitProblem,
    start: &[f64],
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitOutcome {
    let clock = std::time::Instant::now();
    let s0 = problem.search_from_params(start);
    let start_cost = problem.evaluate_search(&s0).cost();
    progress(FitProgress::Refinement {
        index: 1,
        of: 1,
        run: 1,
        runs: 1,
    });
    let out = lm::refine(problem, &s0, opts.lm_patience);
    let reports = vec![StartReport {
        start_cost,
        cost: out.cost,
        evaluations: out.evaluations,
        termination: out.termination.clone(),
        converged: out.converged,
    }];
    let found = minima::cluster(
        problem,
        vec![End {
            lm: out,
            from: MinimumStart {
                seed: opts.seed,
                source: StartSource::Given,
                index: 1,
            },
        }],
        1,
    );
    let equal_minima = found.equal_minima();
    let search = Search {
        best: found.best_end().clone(),
        starts: reports,
        generations: 0,
        history: Vec::new(),
        minima: found,
        equal_minima,
        restarts: None,
    };
    finish::finish(problem, opts, search, progress, clock)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::termination::Termination;

    #[test]
    fn a_continued_refinement_keeps_the_evaluations_it_had_and_adds_each_rounds() {
        // Source: the polish_best docs (evaluations summed): a best end that
        // ran out of evaluations after (say) 1000, continued with patience 1
        // (a budget of 10 per round), reports and keeps 1000 plus every
        // round's, in its row and in its end alike.
        let (problem, s0, _) = crate::synth::two_mass_near_c_bound();
        let cost = problem.evaluate_search(&s0).cost();
        let lm = LmOutcome {
            search: s0,
            cost,
            termination: Termination::EvaluationLimit,
            converged: false,
            evaluations: 1000,
        };
        let from = MinimumStart {
            seed: 1,
            source: StartSource::Given,
            index: 1,
        };
        let mut ends = vec![End { lm, from }];
        let mut reports = vec![StartReport {
            start_cost: cost,
            cost,
            evaluations: 1000,
            termination: Termination::EvaluationLimit,
            converged: false,
        }];
        polish_best(&problem, &mut ends, &mut reports, 1, 3);
        let (e, r) = (&ends[0].lm, &reports[0]);
        assert!(e.cost < cost, "the rounds lower the cost");
        assert_eq!(r.evaluations, e.evaluations);
        assert!(
            e.evaluations > 1000 && e.evaluations <= 1000 + 3 * 10,
            "{} evaluations",
            e.evaluations
        );
        assert_eq!((r.cost, r.converged), (e.cost, e.converged));
    }
}
