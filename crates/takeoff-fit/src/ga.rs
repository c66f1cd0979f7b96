//! A seeded, real-coded genetic algorithm for the global search.
//!
//! Written here rather than taken from a crate: it must evaluate each
//! generation in parallel yet give bit-identical results for a seed at any
//! thread count (all random draws happen on one thread, in order; only the
//! pure cost evaluations run in parallel), and respect the parameter bounds
//! exactly. The operators are the standard ones for real-coded GAs:
//! binary tournament selection, simulated binary crossover (SBX) and
//! polynomial mutation (Deb & Agrawal 1995, *Complex Systems* 9:115–148),
//! with elitism, on genes u ∈ [0, 1] that map linearly onto each parameter's
//! search range.

use crate::error::GaSettingsError;
use crate::problem::FitProblem;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use takeoff_model::SimSettings;

/// Settings of the genetic algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaSettings {
    /// Individuals per generation.
    pub population: usize,
    /// Number of generations after the initial one.
    pub generations: usize,
    /// Best individuals copied unchanged into the next generation.
    pub elite: usize,
    /// Tournament size for selection.
    pub tournament: usize,
    /// Probability that a pair is recombined.
    pub crossover_probability: f64,
    /// SBX distribution index (larger: children closer to the parents).
    pub crossover_eta: f64,
    /// Polynomial-mutation distribution index.
    pub mutation_eta: f64,
    /// Stop after this many generations without improvement of the best.
    pub stall_generations: usize,
    /// Relative tolerance of the integrator during the search: coarse, since
    /// ranking candidates needs far less accuracy than the refinement.
    pub rtol: f64,
}

impl GaSettings {
    /// Defaults that find the basin of the two-mass model's nine parameters
    /// from far starts (measured: population 48 × 40 generations found it for
    /// 2 of 3 far truths, 100 × 80 for 3 of 3; docs/performance-history.md).
    /// Since the refinements start from the GA's distinct basins (issue 13),
    /// 40 generations of 100 find the same optima: on the synthetic fixtures
    /// within 0.34% of the RMSE of 80 generations with 37% fewer simulations,
    /// on the Fukuchi stances as often better as worse (6 and 4 of 26 fits by
    /// more than 2%) with 19% fewer (docs/performance.md, *Issue 13*).
    pub const DEFAULT: GaSettings = GaSettings {
        population: 100,
        generations: 40,
        elite: 2,
        tournament: 2,
        crossover_probability: 0.9,
        crossover_eta: 10.0,
        mutation_eta: 20.0,
        stall_generations: 15,
        rtol: 1e-4,
    };

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), GaSettingsError> {
        if self.population < 4 {
            return Err(GaSettingsError::PopulationTooSmall {
                population: self.population,
            });
        }
        if self.elite >= self.population {
            return Err(GaSettingsError::EliteTooLarge {
                elite: self.elite,
                population: self.population,
            });
        }
        if self.tournament == 0 {
            return Err(GaSettingsError::NoTournament);
        }
        if !(0.0..=1.0).contains(&self.crossover_probability) {
            return Err(GaSettingsError::CrossoverProbability {
                probability: self.crossover_probability,
            });
        }
        Ok(())
    }
}

/// A candidate solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// Genes u ∈ [0, 1], one per free parameter.
    pub genes: Vec<f64>,
    /// Sum of squared residuals.
    pub cost: f64,
}

/// What the GA did.
#[derive(Debug, Clone)]
pub struct GaOutcome {
    /// The final population, best first.
    pub population: Vec<Individual>,
    /// The initial (Latin hypercube) population, evaluated, best first: the
    /// cost over the whole typical range, where the basins the final
    /// population left behind still show.
    pub initial: Vec<Individual>,
    /// Generations run (after the initial one).
    pub generations: usize,
    /// Best cost after each generation (index 0: the initial population).
    pub history: Vec<f64>,
}

/// Runs the GA. `start` (genes) joins the initial population if given.
/// `progress(generation, best_cost)` is called after every generation.
pub fn run(
    problem: &FitProblem,
    settings: &GaSettings,
    seed: u64,
    start: Option<&[f64]>,
    progress: &(dyn Fn(usize, f64) + Sync),
) -> GaOutcome {
    let n = problem.n_free();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let np = settings.population;
    // Latin hypercube initial population over each parameter's typical
    // range: that range is cut into np strata and each is used exactly once.
    // Offspring may leave it, up to the physical bounds.
    let mut genes: Vec<Vec<f64>> = vec![vec![0.0; n]; np];
    for j in 0..n {
        let (glo, ghi) = problem.typical_genes(j);
        let mut strata: Vec<usize> = (0..np).collect();
        for i in (1..np).rev() {
            let k = rng.random_range(0..=i);
            strata.swap(i, k);
        }
        for (i, g) in genes.iter_mut().enumerate() {
            g[j] = glo + (ghi - glo) * (strata[i] as f64 + rng.random::<f64>()) / np as f64;
        }
    }
    if let Some(s) = start {
        genes[0] = s.to_vec();
    }
    let sim = problem.coarse_settings(settings.rtol);
    let mut pop = evaluate(problem, genes, &sim);
    sort(&mut pop);
    let initial = pop.clone();
    let mut history = vec![pop[0].cost];
    progress(0, pop[0].cost);
    let mut stall = 0;
    let mut gens = 0;
    for gen in 1..=settings.generations {
        let mut children: Vec<Vec<f64>> = Vec::with_capacity(np);
        for e in pop.iter().take(settings.elite) {
            children.push(e.genes.clone());
        }
        while children.len() < np {
            let a = tournament(&pop, settings.tournament, &mut rng);
            let b = tournament(&pop, settings.tournament, &mut rng);
            let (mut c1, mut c2) = (pop[a].genes.clone(), pop[b].genes.clone());
            if rng.random::<f64>() < settings.crossover_probability {
                sbx(&mut c1, &mut c2, settings.crossover_eta, &mut rng);
            }
            let pm = 1.0 / n as f64;
            mutate(&mut c1, pm, settings.mutation_eta, &mut rng);
            mutate(&mut c2, pm, settings.mutation_eta, &mut rng);
            children.push(c1);
            if children.len() < np {
                children.push(c2);
            }
        }
        // The elite are not re-evaluated: their costs are known.
        let elite: Vec<Individual> = pop.iter().take(settings.elite).cloned().collect();
        let mut next = elite;
        next.extend(evaluate(problem, children.split_off(settings.elite), &sim));
        sort(&mut next);
        let improved = next[0].cost < pop[0].cost * (1.0 - 1e-9);
        pop = next;
        history.push(pop[0].cost);
        progress(gen, pop[0].cost);
        gens = gen;
        stall = if improved { 0 } else { stall + 1 };
        if stall >= settings.stall_generations {
            break;
        }
    }
    GaOutcome {
        population: pop,
        initial,
        generations: gens,
        history,
    }
}

/// Evaluates genes in parallel; the order of the result is the order of the input.
fn evaluate(problem: &FitProblem, genes: Vec<Vec<f64>>, sim: &SimSettings) -> Vec<Individual> {
    genes
        .into_par_iter()
        .map(|g| {
            let p = problem.params_from_search(&problem.search_from_genes(&g));
            let cost = problem.evaluate_with(&p, sim).cost();
            Individual {
                genes: g,
                cost: if cost.is_finite() { cost } else { f64::MAX },
            }
        })
        .collect()
}

/// Stable sort by cost (ties keep their order, so the result is deterministic).
fn sort(pop: &mut [Individual]) {
    pop.sort_by(|a, b| a.cost.total_cmp(&b.cost));
}

/// Index of the lowest cost among `k` individuals drawn from `pop` with
/// replacement; a tie keeps the earlier draw (as [`sort`] keeps the earlier
/// individual), so a seed decides the parents even where costs tie (every
/// failed simulation costs `f64::MAX`).
fn tournament(pop: &[Individual], k: usize, rng: &mut ChaCha8Rng) -> usize {
    let mut best = rng.random_range(0..pop.len());
    for _ in 1..k {
        let c = rng.random_range(0..pop.len());
        if pop[c].cost < pop[best].cost {
            best = c;
        }
    }
    best
}

/// Simulated binary crossover, gene by gene with probability ½, clamped to [0, 1].
fn sbx(a: &mut [f64], b: &mut [f64], eta: f64, rng: &mut ChaCha8Rng) {
    for j in 0..a.len() {
        if rng.random::<f64>() < 0.5 {
            continue;
        }
        let beta = sbx_spread(rng.random(), eta);
        (a[j], b[j]) = sbx_children(a[j], b[j], beta);
    }
}

/// SBX's spread factor β for a uniform draw `u` and distribution index
/// `eta` (Deb & Agrawal 1995): (2u)^(1/(η+1)) below ½, else
/// (1/(2(1 − u)))^(1/(η+1)); 1 at u = ½ (the children are the parents).
fn sbx_spread(u: f64, eta: f64) -> f64 {
    if u <= 0.5 {
        (2.0 * u).powf(1.0 / (eta + 1.0))
    } else {
        (1.0 / (2.0 * (1.0 - u))).powf(1.0 / (eta + 1.0))
    }
}

/// SBX's children of genes `x1`, `x2` with spread `beta`: they keep the
/// parents' mean and lie β times the parents' distance apart, clamped to
/// [0, 1].
fn sbx_children(x1: f64, x2: f64, beta: f64) -> (f64, f64) {
    (
        (0.5 * ((1.0 + beta) * x1 + (1.0 - beta) * x2)).clamp(0.0, 1.0),
        (0.5 * ((1.0 - beta) * x1 + (1.0 + beta) * x2)).clamp(0.0, 1.0),
    )
}

/// Polynomial mutation of each gene with probability `pm`, clamped to [0, 1].
fn mutate(g: &mut [f64], pm: f64, eta: f64, rng: &mut ChaCha8Rng) {
    for x in g.iter_mut() {
        if rng.random::<f64>() >= pm {
            continue;
        }
        *x = (*x + polynomial_step(rng.random(), eta)).clamp(0.0, 1.0);
    }
}

/// The polynomial mutation's step for a uniform draw `u` and distribution
/// index `eta` (Deb & Agrawal 1995): (2u)^(1/(η+1)) − 1 below ½, else
/// 1 − (2(1 − u))^(1/(η+1)); in (−1, 1), 0 at u = ½.
fn polynomial_step(u: f64, eta: f64) -> f64 {
    if u < 0.5 {
        (2.0 * u).powf(1.0 / (eta + 1.0)) - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u)).powf(1.0 / (eta + 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_stops_its_stall_generations_after_its_last_gain() {
        // Source: the stall rule: a generation whose best is not below the
        // last best by 1e-9 relative counts towards the stall, and the search
        // ends when `stall_generations` such generations follow one another.
        // One free parameter (k) converges long before 200 generations: the
        // search ends exactly 5 generations after its last gain.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(5, |_| {});
        let base = problem.model().defaults();
        let problem = problem
            .with_model(problem.model().clone(), base, &["k"])
            .unwrap();
        let settings = GaSettings {
            population: 12,
            generations: 200,
            stall_generations: 5,
            ..GaSettings::DEFAULT
        };
        let out = run(&problem, &settings, 1, None, &|_, _| {});
        assert!(
            out.generations < 200,
            "ran all {} generations",
            out.generations
        );
        let h = &out.history;
        let last_gain = (1..h.len())
            .rev()
            .find(|&g| h[g] < h[g - 1] * (1.0 - 1e-9))
            .unwrap_or(0);
        assert_eq!(out.generations - last_gain, 5, "history {h:?}");
    }

    #[test]
    fn operators_stay_inside_the_unit_box_and_are_seeded() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut a, mut b) = (vec![0.0, 0.5, 1.0], vec![1.0, 0.5, 0.0]);
        for _ in 0..1000 {
            sbx(&mut a, &mut b, 10.0, &mut rng);
            mutate(&mut a, 1.0, 20.0, &mut rng);
            assert!(a.iter().chain(&b).all(|x| (0.0..=1.0).contains(x)));
        }
        let mut r1 = ChaCha8Rng::seed_from_u64(3);
        let mut r2 = ChaCha8Rng::seed_from_u64(3);
        let (mut x, mut y) = (vec![0.2; 4], vec![0.2; 4]);
        mutate(&mut x, 1.0, 20.0, &mut r1);
        mutate(&mut y, 1.0, 20.0, &mut r2);
        assert_eq!(x, y);
    }

    #[test]
    fn the_crossover_and_mutation_distributions_by_hand() {
        // Source: the SBX and polynomial-mutation formulas (Deb & Agrawal
        // 1995), by hand with η = 2, exponent 1/3:
        // u = 1/8: (1/4)^(1/3) = 0.629 961; u = 7/8: 4^(1/3) = 1.587 401.
        let c = 0.25f64.powf(1.0 / 3.0);
        assert!((c - 0.629_961).abs() < 1e-6);
        assert_eq!(sbx_spread(0.5, 2.0), 1.0);
        assert!((sbx_spread(0.125, 2.0) - c).abs() < 1e-15);
        assert!((sbx_spread(0.875, 2.0) - 1.587_401).abs() < 1e-6);
        // β = 0.5 on 0.2 and 0.6: 0.3 and 0.5 (the mean 0.4 kept, half the
        // distance apart); β = 1 gives the parents; clamped to the box.
        let (c1, c2) = sbx_children(0.2, 0.6, 0.5);
        assert!(
            (c1 - 0.3).abs() < 1e-15 && (c2 - 0.5).abs() < 1e-15,
            "{c1} {c2}"
        );
        assert_eq!(sbx_children(0.2, 0.6, 1.0), (0.2, 0.6));
        assert_eq!(sbx_children(0.1, 0.9, 3.0), (0.0, 1.0));
        // The mutation's step: 0 at ½, ∓(1 − 0.629 961) at 1/8 and 7/8.
        assert_eq!(polynomial_step(0.5, 2.0), 0.0);
        assert!((polynomial_step(0.125, 2.0) + (1.0 - c)).abs() < 1e-15);
        assert!((polynomial_step(0.875, 2.0) - (1.0 - c)).abs() < 1e-15);
    }

    #[test]
    fn each_settings_rule_decides_on_both_sides_of_its_limit() {
        let ok = GaSettings::DEFAULT;
        ok.validate().unwrap();
        let with = |f: &dyn Fn(&mut GaSettings)| {
            let mut s = GaSettings::DEFAULT;
            f(&mut s);
            s.validate()
        };
        assert!(with(&|s| s.population = 4).is_ok());
        assert!(matches!(
            with(&|s| s.population = 3),
            Err(GaSettingsError::PopulationTooSmall { population: 3 })
        ));
        assert!(with(&|s| s.elite = 99).is_ok());
        assert!(matches!(
            with(&|s| s.elite = 100),
            Err(GaSettingsError::EliteTooLarge { .. })
        ));
        assert!(with(&|s| s.tournament = 1).is_ok());
        assert!(matches!(
            with(&|s| s.tournament = 0),
            Err(GaSettingsError::NoTournament)
        ));
        for p in [0.0, 0.5, 1.0] {
            assert!(with(&|s| s.crossover_probability = p).is_ok(), "{p}");
        }
        for p in [-0.01, 1.01, f64::NAN] {
            assert!(
                matches!(
                    with(&|s| s.crossover_probability = p),
                    Err(GaSettingsError::CrossoverProbability { .. })
                ),
                "{p}"
            );
        }
    }

    #[test]
    fn a_tournament_picks_the_lowest_cost_drawn_and_on_a_tie_the_first_drawn() {
        // Source: by construction: the same seed replays the draws. Costs
        // all equal: the first of k = 4 draws wins; costs equal to the
        // index: the lowest index drawn.
        let pop = |cost: &dyn Fn(usize) -> f64| -> Vec<Individual> {
            (0..8)
                .map(|i| Individual {
                    genes: vec![i as f64 / 8.0],
                    cost: cost(i),
                })
                .collect()
        };
        for seed in 0..20 {
            let mut replay = ChaCha8Rng::seed_from_u64(seed);
            let draws: Vec<usize> = (0..4).map(|_| replay.random_range(0..8)).collect();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            assert_eq!(
                tournament(&pop(&|_| f64::MAX), 4, &mut rng),
                draws[0],
                "{draws:?}"
            );
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let lowest = *draws.iter().min().unwrap();
            assert_eq!(
                tournament(&pop(&|i| i as f64), 4, &mut rng),
                lowest,
                "{draws:?}"
            );
        }
    }
}
