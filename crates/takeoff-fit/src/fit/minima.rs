//! Distinct basins and distinct minima.
//!
//! **Basins (the starts).** The GA's individuals (its final population and
//! its evaluated initial Latin-hypercube population, whose best points still
//! mark the basins the final population left) are clustered greedily by
//! cost ("leader" clustering): in order of cost, an individual joins the
//! first cluster whose leader lies within [`BASIN_RADIUS`] of it (the RMS
//! over the genes of the difference in units of each parameter's typical
//! range), else it leads a new cluster. Chosen over k-medoids because the
//! leader of each cluster is its best individual, the start a refinement
//! wants (a medoid is the most central, not the lowest), because the number
//! of clusters need not be known in advance, and because it is one
//! deterministic pass over sorted costs. The best two individuals of the best
//! cluster (distinct by 1% of a range in some gene) and the leader of each
//! next cluster are refined.
//!
//! **Minima (the end points).** The refinements' end points are clustered
//! the same way, best first: an end point belongs to a minimum when its cost
//! differs from the minimum's by no more than a χ² test can tell apart and
//! its parameters agree with the minimum's within their uncertainty. The
//! cost tolerance is χ²₀.₉₅(1) · σ̂² with σ̂² = SSR/(m − p), the noise
//! variance the best residual holds (m residuals, p free parameters): the
//! profile-likelihood threshold of a 95% interval, so two minima within it
//! are points of one 95% confidence region of some parameter. (The residuals
//! of a force plate are correlated in time, which would widen the tolerance;
//! with the model error of a real stance in σ̂² it is wide enough.) The
//! parameters agree when each free parameter's search coordinates differ by
//! no more than 1.96 · √2 standard errors (the Jacobian's, at the best) or 1%
//! of its range, whichever is larger; by 1% of its range alone where there
//! is no standard error (a parameter on a bound, a singular JᵀJ).

use super::{End, FitArtefacts};
use crate::ga::{GaOutcome, Individual};
use crate::lm::LmOutcome;
use crate::problem::FitProblem;
use crate::result::{Minimum, NamedValues, RestartsReport};
use crate::uncertainty;

/// Individuals closer than this (RMS over the genes of the difference, in
/// units of each parameter's typical range) to a cluster's leader belong to
/// its basin: two random points of the typical range lie ≈ 0.41 apart, the
/// final population's members of one basin a few hundredths.
pub(crate) const BASIN_RADIUS: f64 = 0.2;

/// Two individuals closer than this in every gene are the same start.
const SAME_START: f64 = 0.01;

/// χ²₀.₉₅ with one degree of freedom.
pub(crate) const CHI2_95_1: f64 = 3.841_458_820_694_124;

/// The starts the GA's basins give, best basin first, each with the index
/// of its cluster (0 = the GA's best): the two best of the best cluster and
/// the leader of each next, `n` in all (fewer when there are fewer basins).
pub(super) fn basin_starts<'a>(
    problem: &FitProblem,
    ga: &'a GaOutcome,
    n: usize,
) -> Vec<(&'a Individual, usize)> {
    let mut pool: Vec<&Individual> = ga.population.iter().chain(&ga.initial).collect();
    // Stable: a tie keeps the final population first (deterministic).
    pool.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    let widths: Vec<f64> = (0..problem.n_free())
        .map(|j| {
            let (lo, hi) = problem.typical_genes(j);
            (hi - lo).max(0.05)
        })
        .collect();
    let distance = |a: &Individual, b: &Individual| {
        let s: f64 = a
            .genes
            .iter()
            .zip(&b.genes)
            .zip(&widths)
            .map(|((x, y), w)| ((x - y) / w).powi(2))
            .sum();
        (s / widths.len().max(1) as f64).sqrt()
    };
    let mut leaders: Vec<&Individual> = Vec::new();
    let mut runner_up: Option<&Individual> = None;
    for ind in pool {
        if !ind.cost.is_finite() || ind.cost == f64::MAX {
            continue;
        }
        match leaders.iter().position(|l| distance(l, ind) < BASIN_RADIUS) {
            Some(0) if runner_up.is_none() => {
                let same = ind
                    .genes
                    .iter()
                    .zip(&leaders[0].genes)
                    .all(|(a, b)| (a - b).abs() < SAME_START);
                if !same {
                    runner_up = Some(ind);
                }
            }
            Some(_) => {}
            None => leaders.push(ind),
        }
    }
    let mut out: Vec<(&Individual, usize)> = Vec::new();
    if let Some(best) = leaders.first() {
        out.push((best, 0));
    } else if let Some(first) = ga.population.first() {
        // Every individual failed: refine the GA's first anyway.
        out.push((first, 0));
        return out;
    }
    if n >= 2 {
        if let Some(r) = runner_up {
            out.push((r, 0));
        }
    }
    for (c, l) in leaders.iter().enumerate().skip(1) {
        if out.len() >= n {
            break;
        }
        out.push((l, c));
    }
    out.truncate(n.max(1));
    out
}

/// One distinct minimum.
struct Found {
    /// Its end points (indices into `Minima::ends`), best first.
    members: Vec<usize>,
    /// RMSE (N) at its best end point.
    rmse_n: f64,
    /// Cost indistinguishable from the best's.
    equal_to_best: bool,
}

/// The refinements' end points clustered into distinct minima, best first,
/// with the artefacts of the best end point.
pub(super) struct Minima {
    /// Every end point, in the order refined.
    ends: Vec<End>,
    /// The distinct minima, best first.
    found: Vec<Found>,
    /// For each end point, its minimum.
    of_end: Vec<usize>,
    /// The best end point's artefacts (residuals, Jacobian, …).
    pub(super) artefacts: FitArtefacts,
    /// Complete runs (the fit's and its restarts).
    runs: usize,
}

/// RMSE over both components (N) of weighted residuals in body weights.
pub(super) fn rmse_n(problem: &FitProblem, residuals: &[f64]) -> f64 {
    let ns = problem.n_samples();
    let bw = problem.body_weight();
    let w = problem.weights();
    let mut s = 0.0;
    for i in 0..ns.min(residuals.len()) {
        let ex = residuals[i] * bw / w.fx.max(1e-300);
        let ey = residuals[ns + i] * bw / w.fy.max(1e-300);
        s += ex * ex + ey * ey;
    }
    (s / (2 * ns).max(1) as f64).sqrt()
}

/// Clusters the end points `ends` (of `runs` complete runs) into minima.
pub(super) fn cluster(problem: &FitProblem, ends: Vec<End>, runs: usize) -> Minima {
    assert!(!ends.is_empty(), "at least one start");
    let mut order: Vec<usize> = (0..ends.len()).collect();
    // Stable: a tie keeps the earlier start.
    order.sort_by(|&a, &b| ends[a].lm.cost.total_cmp(&ends[b].lm.cost));
    let best = &ends[order[0]].lm;
    let artefacts = FitArtefacts::at(problem, &best.search);
    let m = problem.n_residuals();
    let p = problem.n_free();
    let sigma2 = artefacts.cost() / (m.saturating_sub(p).max(1)) as f64;
    let cost_tolerance = CHI2_95_1 * sigma2;
    // Per free parameter, how far apart (search coordinates) two end points
    // of one minimum may lie.
    let cov = uncertainty::covariance(artefacts.jacobian(), artefacts.cost());
    let reach: Vec<f64> = (0..p)
        .map(|j| {
            let (lo, hi) = problem.search_range(j);
            let floor = SAME_START * (hi - lo);
            let se = cov.as_ref().and_then(|c| {
                let k = artefacts.interior().iter().position(|&i| i == j)?;
                Some(c[(k, k)].max(0.0).sqrt())
            });
            se.map_or(floor, |se| {
                (1.96 * std::f64::consts::SQRT_2 * se).max(floor)
            })
        })
        .collect();
    let same = |a: &LmOutcome, b: &LmOutcome| {
        (a.cost - b.cost).abs() <= cost_tolerance
            && a.search
                .iter()
                .zip(&b.search)
                .zip(&reach)
                .all(|((x, y), r)| (x - y).abs() <= *r)
    };
    let mut found: Vec<Found> = Vec::new();
    let mut of_end = vec![0; ends.len()];
    for &e in &order {
        match found
            .iter()
            .position(|f| same(&ends[f.members[0]].lm, &ends[e].lm))
        {
            Some(k) => {
                found[k].members.push(e);
                of_end[e] = k;
            }
            None => {
                of_end[e] = found.len();
                let rmse = if found.is_empty() {
                    rmse_n(problem, artefacts.residuals())
                } else {
                    rmse_n(
                        problem,
                        &problem.evaluate_search(&ends[e].lm.search).residuals,
                    )
                };
                found.push(Found {
                    members: vec![e],
                    rmse_n: rmse,
                    equal_to_best: (ends[e].lm.cost - best.cost).abs() <= cost_tolerance,
                });
            }
        }
    }
    // The members in the order refined (the leader stays the best).
    for f in &mut found {
        let leader = f.members[0];
        f.members.sort_unstable();
        f.members.retain(|&x| x != leader);
        f.members.insert(0, leader);
    }
    Minima {
        ends,
        found,
        of_end,
        artefacts,
        runs,
    }
}

impl Minima {
    /// The best refinement.
    pub(super) fn best_end(&self) -> &LmOutcome {
        &self.ends[self.found[0].members[0]].lm
    }

    /// How many starts reached the best minimum.
    pub(super) fn reached_best(&self) -> usize {
        self.found[0].members.len()
    }

    /// Reproducible: the best minimum was reached by ≥ 2 starts and its
    /// refinement converged.
    pub(super) fn converged(&self) -> bool {
        self.best_end().converged && self.reached_best() >= 2
    }

    /// The search coordinates of each minimum of cost equal to the best's, best first.
    pub(super) fn equal_minima(&self) -> Vec<Vec<f64>> {
        self.found
            .iter()
            .filter(|f| f.equal_to_best)
            .map(|f| self.ends[f.members[0]].lm.search.clone())
            .collect()
    }

    /// The status in words.
    pub(super) fn status(&self) -> String {
        let n = self.ends.len();
        let of = if n == 1 {
            "1 start".to_string()
        } else {
            format!("{n} starts")
        };
        let runs = if self.runs > 1 {
            format!(" in {} runs", self.runs)
        } else {
            String::new()
        };
        let k = self.reached_best();
        let reach = if k == 1 {
            "reached once".to_string()
        } else {
            format!("reached by {k}")
        };
        let best = self.best_end();
        if !best.converged {
            format!(
                "not converged: best of {of}{runs}, {reach}; {}",
                best.termination
            )
        } else if k >= 2 {
            format!("converged: best of {of}{runs}, {reach}")
        } else {
            format!(
                "best of {of}{runs}, {reach}: its refinement converged, but no other start confirmed the minimum"
            )
        }
    }

    /// The minima as the result lists them.
    pub(super) fn report(&self, problem: &FitProblem) -> Vec<Minimum> {
        let names: Vec<&str> = problem.free_specs().iter().map(|s| s.name).collect();
        self.found
            .iter()
            .map(|f| {
                let lm = &self.ends[f.members[0]].lm;
                Minimum {
                    cost: lm.cost,
                    rmse_n: f.rmse_n,
                    parameters: free_values(problem, &names, &lm.search),
                    starts: f.members.len(),
                    equal_to_best: f.equal_to_best,
                    from: f.members.iter().map(|&e| self.ends[e].from).collect(),
                }
            })
            .collect()
    }

    /// The spread over the runs whose seeds are `seeds` (`run_of_end[e]`: the run of end point `e`).
    pub(super) fn restarts_report(
        &self,
        problem: &FitProblem,
        seeds: &[u64],
        run_of_end: &[usize],
    ) -> RestartsReport {
        let names: Vec<&str> = problem.free_specs().iter().map(|s| s.name).collect();
        // Each run's best end point (a tie keeps the earlier).
        let bests: Vec<usize> = (0..seeds.len())
            .filter_map(|r| {
                (0..self.ends.len())
                    .filter(|&e| run_of_end[e] == r)
                    .min_by(|&a, &b| self.ends[a].lm.cost.total_cmp(&self.ends[b].lm.cost))
            })
            .collect();
        let mut lo = [f64::INFINITY, f64::NEG_INFINITY];
        let mut ranges: Vec<[f64; 2]> = vec![[f64::INFINITY, f64::NEG_INFINITY]; names.len()];
        for &e in &bests {
            let leader = self.found[self.of_end[e]].members[0];
            let rmse = if leader == e {
                self.found[self.of_end[e]].rmse_n
            } else {
                rmse_n(
                    problem,
                    &problem.evaluate_search(&self.ends[e].lm.search).residuals,
                )
            };
            lo = [lo[0].min(rmse), lo[1].max(rmse)];
            let v = free_values(problem, &names, &self.ends[e].lm.search);
            for (r, (_, x)) in ranges.iter_mut().zip(&v.0) {
                *r = [r[0].min(*x), r[1].max(*x)];
            }
        }
        let best = self.found[0].members[0];
        RestartsReport {
            seeds: seeds.to_vec(),
            best_seed: seeds[run_of_end[best]],
            reached_best: bests.iter().filter(|&&e| self.of_end[e] == 0).count(),
            rmse_n: lo,
            parameters: NamedValues(names.iter().map(|n| n.to_string()).zip(ranges).collect()),
        }
    }
}

/// The free parameters' values (declared units) at search coordinates `s`.
fn free_values(problem: &FitProblem, names: &[&str], s: &[f64]) -> NamedValues<f64> {
    let p = problem.params_from_search(s);
    NamedValues(
        names
            .iter()
            .zip(problem.free())
            .map(|(n, &i)| (n.to_string(), p[i]))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::result::{MinimumStart, StartSource};
    use crate::termination::Termination;

    /// An end point at search coordinates `search` that reports `cost`.
    fn end(search: Vec<f64>, cost: f64, index: usize) -> End {
        End {
            lm: LmOutcome {
                search,
                cost,
                termination: Termination::GradientVanished,
                converged: true,
                evaluations: 1,
            },
            from: MinimumStart {
                seed: 1,
                source: StartSource::Given,
                index,
            },
        }
    }

    #[test]
    fn a_failed_simulation_is_never_a_basin_start_unless_every_one_failed() {
        // Source: the rule in `basin_starts`: individuals whose simulation
        // failed (cost f64::MAX, as the GA records them) lead no basin; only
        // when every one failed is the GA's first refined anyway.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(3, |_| {});
        let n = problem.n_free();
        let ind = |g: f64, cost: f64| Individual {
            genes: vec![g; n],
            cost,
        };
        let ga = |population: Vec<Individual>| crate::ga::GaOutcome {
            population,
            initial: Vec::new(),
            generations: 0,
            history: Vec::new(),
        };
        let mixed = ga(vec![
            ind(0.1, f64::MAX),
            ind(0.5, 2.0),
            ind(0.9, f64::MAX),
            ind(0.2, 3.0),
        ]);
        let starts = basin_starts(&problem, &mixed, 4);
        assert!(!starts.is_empty());
        assert!(
            starts.iter().all(|(i, _)| i.cost < f64::MAX),
            "{:?}",
            starts.iter().map(|(i, c)| (i.cost, *c)).collect::<Vec<_>>()
        );
        let failed = ga(vec![ind(0.1, f64::MAX), ind(0.9, f64::MAX)]);
        let starts = basin_starts(&problem, &failed, 4);
        assert_eq!(starts.len(), 1);
        assert_eq!(starts[0].0.genes, vec![0.1; n]);
    }

    #[test]
    fn end_points_closer_than_a_hundredth_of_the_range_are_one_minimum() {
        // Source: the reach rule: two end points of equal cost are one
        // minimum when every free parameter is within max(1.96 √2 SE,
        // SAME_START (hi − lo)) of the other. A free parameter of the
        // spring–mass record whose standard error is well below a hundredth
        // of its search range has that hundredth as its reach: 0.99 of it
        // apart is one minimum, 1.01 of it two (the range's ends are not
        // symmetric about 0, so (hi + lo) would not give the same).
        let (problem, artefacts, _) = crate::synth::spring_mass_at_truth(3, |_| {});
        let best = artefacts.search().to_vec();
        let cost = artefacts.cost();
        let cov = uncertainty::covariance(artefacts.jacobian(), cost).unwrap();
        let j = (0..problem.n_free())
            .find(|&j| {
                let (lo, hi) = problem.search_range(j);
                1.96 * std::f64::consts::SQRT_2 * cov[(j, j)].sqrt() < 0.5 * SAME_START * (hi - lo)
            })
            .expect("a parameter whose reach is the range's hundredth");
        let (lo, hi) = problem.search_range(j);
        assert!(
            lo + hi > 1.02 * (hi - lo) || lo + hi < 0.98 * (hi - lo),
            "({lo}, {hi})"
        );
        let step = SAME_START * (hi - lo);
        let side = if best[j] + 2.0 * step < hi { 1.0 } else { -1.0 };
        for (share, count) in [(0.99, 1), (1.01, 2)] {
            let mut near = best.clone();
            near[j] += side * share * step;
            let ends = vec![end(best.clone(), cost, 1), end(near, cost, 2)];
            let minima = cluster(&problem, ends, 1);
            assert_eq!(
                minima.found.len(),
                count,
                "{share} of the reach apart in {j}"
            );
        }
    }

    #[test]
    fn a_far_minimum_is_of_equal_cost_within_chi2_times_the_noise_variance_and_not_beyond() {
        // Source: the module docs: the cost tolerance is χ²₀.₉₅(1) σ̂², with
        // σ̂² = SSR/(m − p) of the best end point. A second end point far
        // away in k (a fifth of its search range: beyond any reach) whose
        // cost is 0.9 of that tolerance above the best is a distinct minimum
        // of equal cost; one 1.1 of it above is a distinct minimum of higher
        // cost.
        let (problem, artefacts, _) = crate::synth::spring_mass_at_truth(3, |_| {});
        let best = artefacts.search().to_vec();
        let cost = artefacts.cost();
        let (m, p) = (problem.n_residuals(), problem.n_free());
        let tolerance = CHI2_95_1 * cost / (m - p) as f64;
        let (lo, hi) = problem.search_range(0);
        let mut far = best.clone();
        far[0] = if best[0] - lo > hi - best[0] {
            best[0] - 0.2 * (hi - lo)
        } else {
            best[0] + 0.2 * (hi - lo)
        };
        for (share, equal) in [(0.9, true), (1.1, false)] {
            let ends = vec![
                end(best.clone(), cost, 1),
                end(far.clone(), cost + share * tolerance, 2),
            ];
            let minima = cluster(&problem, ends, 1);
            assert_eq!(minima.found.len(), 2, "distinct in k");
            assert_eq!(
                minima.found[1].equal_to_best, equal,
                "{share} of the tolerance"
            );
            assert_eq!(minima.equal_minima().len(), if equal { 2 } else { 1 });
        }
    }
}
