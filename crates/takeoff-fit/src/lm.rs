//! Local refinement by Levenberg–Marquardt (the `levenberg-marquardt`
//! crate), with the bounds enforced by the smooth transform
//! s = lo + (hi − lo)(1 + sin z)/2 and a forward-difference Jacobian whose
//! columns are computed in parallel.
//!
//! The transform's derivative vanishes at the bounds, so a parameter whose
//! optimum lies on a bound (the coupling's elastic constant c = 0, say) is
//! approached ever more slowly and would use up the evaluation budget. So the
//! refinement runs in two phases, an active-set strategy: a short first pass
//! over every free parameter; those that reach a bound (within 1e-6 of their
//! range) are then held on it and a second pass refines the others.

use crate::problem::FitProblem;
use crate::termination::Termination;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};
use rayon::prelude::*;

/// Step of the forward differences in z (the transformed coordinate, whose
/// range is about π): about 1e-4 of a parameter's range, large against the
/// integrator's noise (GRF relative error ~1e-7) and small against curvature.
const FD_STEP: f64 = 3e-4;

/// Result of one local refinement.
#[derive(Debug, Clone)]
pub struct LmOutcome {
    /// Search coordinates of the free parameters at the end.
    pub search: Vec<f64>,
    /// Sum of squared residuals there.
    pub cost: f64,
    /// Why it stopped.
    pub termination: Termination,
    /// True when the solver reports convergence (ftol/xtol/gtol).
    pub converged: bool,
    /// Residual evaluations the solver made (Jacobians not counted).
    pub evaluations: usize,
}

fn z_from_s(s: f64, lo: f64, hi: f64) -> f64 {
    (2.0 * (s - lo) / (hi - lo) - 1.0)
        .clamp(-1.0 + 1e-12, 1.0 - 1e-12)
        .asin()
}

fn s_from_z(z: f64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * 0.5 * (1.0 + z.sin())
}

struct Adapter<'a> {
    problem: &'a FitProblem,
    /// Search coordinates of every free parameter (the inactive ones stay put).
    full: Vec<f64>,
    /// Indices (into the free list) of the parameters this pass moves.
    active: Vec<usize>,
    z: DVector<f64>,
    residuals: Option<DVector<f64>>,
}

impl Adapter<'_> {
    fn search(&self, z: &[f64]) -> Vec<f64> {
        let mut s = self.full.clone();
        for (k, &j) in self.active.iter().enumerate() {
            let (lo, hi) = self.problem.search_range(j);
            s[j] = s_from_z(z[k], lo, hi);
        }
        s
    }
    fn residuals_at(&self, z: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.problem.evaluate_search(&self.search(z)).residuals)
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Adapter<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, z: &DVector<f64>) {
        self.z = z.clone();
        // One simulation per parameter set, cached for residuals() (the
        // solver calls set_params, then residuals and maybe jacobian).
        self.residuals = Some(self.residuals_at(z.as_slice()));
    }
    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals.clone()
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.residuals.as_ref()?;
        let n = self.z.len();
        let cols: Vec<DVector<f64>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut z = self.z.as_slice().to_vec();
                z[j] += FD_STEP;
                (self.residuals_at(&z) - r0) / FD_STEP
            })
            .collect();
        Some(DMatrix::from_columns(&cols))
    }
}

/// Refines from search coordinates `start`: short passes, each followed by
/// holding on their bound the parameters that reached one (see the module
/// docs), until a pass converges with no new parameter on a bound or the
/// budget of `patience · (free + 1)` evaluations is spent.
pub fn refine(problem: &FitProblem, start: &[f64], patience: usize) -> LmOutcome {
    let n = start.len();
    let budget = patience.max(1) * (n + 1);
    let mut s = start.to_vec();
    let mut active: Vec<usize> = (0..n).collect();
    let mut used = 0;
    loop {
        let left = budget.saturating_sub(used);
        let short = 5 * (active.len() + 1);
        let last_chance = left <= short;
        let p = if last_chance {
            left.max(1) / (active.len() + 1)
        } else {
            5
        };
        let out = pass(problem, s, active.clone(), p.max(1));
        used += out.evaluations;
        s = out.search.clone();
        let before = active.len();
        active.retain(|&j| {
            let (lo, hi) = problem.search_range(j);
            let u = (s[j] - lo) / (hi - lo);
            if u <= 1e-6 {
                s[j] = lo;
                false
            } else if u >= 1.0 - 1e-6 {
                s[j] = hi;
                false
            } else {
                true
            }
        });
        let pinned_new = active.len() < before;
        if active.is_empty() || (out.converged && !pinned_new) || used >= budget || last_chance {
            let cost = if pinned_new {
                problem.evaluate_search(&s).cost()
            } else {
                out.cost
            };
            return LmOutcome {
                search: s,
                cost,
                evaluations: used,
                ..out
            };
        }
    }
}

/// One Levenberg–Marquardt pass over the `active` parameters.
fn pass(problem: &FitProblem, full: Vec<f64>, active: Vec<usize>, patience: usize) -> LmOutcome {
    let z0: Vec<f64> = active
        .iter()
        .map(|&j| {
            let (lo, hi) = problem.search_range(j);
            z_from_s(full[j], lo, hi)
        })
        .collect();
    let mut adapter = Adapter {
        problem,
        full,
        active,
        z: DVector::from_vec(z0.clone()),
        residuals: None,
    };
    adapter.set_params(&DVector::from_vec(z0));
    let solver = LevenbergMarquardt::new()
        .with_patience(patience.max(1))
        // A relative change of 1e-7 in the cost moves the parameters by far
        // less than their confidence intervals (which span a cost change of
        // about 4σ²/SSR ≈ 1e-2 relative for 1% body-weight noise), and lies
        // above the finite-difference noise of an adaptive integrator.
        .with_ftol(1e-7)
        .with_xtol(1e-7)
        .with_gtol(1e-8);
    let (adapter, report) = solver.minimize(adapter);
    let evaluations = report.number_of_evaluations;
    let search = adapter.search(adapter.z.as_slice());
    let cost = adapter
        .residuals
        .as_ref()
        .map_or(f64::INFINITY, |r| r.norm_squared());
    let converged = report.termination.was_successful();
    let termination = Termination::from_solver(&report.termination);
    LmOutcome {
        search,
        cost,
        termination,
        converged,
        evaluations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bound_transform_round_trips_inside_the_range() {
        for &s in &[0.1, 2.5, 4.9] {
            let z = z_from_s(s, 0.0, 5.0);
            assert!((s_from_z(z, 0.0, 5.0) - s).abs() < 1e-12);
        }
        // A start on a bound, or beyond it, maps just inside, where the
        // transform still has a slope: asin(1 − 1e-12) = π/2 − √(2e-12)
        // (to 1e-12), not π/2, whose slope cos z is 0 and would hold the
        // parameter on its bound for good.
        let edge = std::f64::consts::FRAC_PI_2 - 2e-12f64.sqrt();
        for s in [5.0, 6.0] {
            assert!((z_from_s(s, 0.0, 5.0) - edge).abs() < 1e-9, "{s}");
        }
        for s in [0.0, -1.0] {
            assert!((z_from_s(s, 0.0, 5.0) + edge).abs() < 1e-9, "{s}");
        }
        // Any z maps inside the bounds.
        for i in -50..50 {
            let s = s_from_z(i as f64 * 0.37, -1.0, 3.0);
            assert!((-1.0..=3.0).contains(&s));
        }
    }

    #[test]
    fn a_parameter_that_reaches_its_bound_is_returned_on_it_with_the_cost_there() {
        // Source: the module docs: a parameter within 1e-6 of its range of
        // a bound is held on it. With patience 2 (a budget of 20
        // evaluations) the one pass moves c to within 1e-6 of its range of
        // 0 (its truth) and ends; the refinement returns c = 0 exactly,
        // and the cost of the point it returns, not of the pass's end.
        let (problem, s0, c) = crate::synth::two_mass_near_c_bound();
        let r = refine(&problem, &s0, 2);
        assert_eq!(r.search[c], 0.0);
        assert_eq!(r.cost, problem.evaluate_search(&r.search).cost());
        // The pass alone stops short of the bound, at another cost.
        let one = pass(&problem, s0.clone(), (0..s0.len()).collect(), 2);
        assert!(
            one.search[c] > 0.0 && one.search[c] <= 1e-6 * 2e8,
            "{}",
            one.search[c]
        );
        assert_ne!(one.cost, r.cost);
    }

    #[test]
    fn the_evaluations_of_every_pass_are_counted() {
        // Source: the LmOutcome docs (the residual evaluations the solver
        // made): the first pass (patience 5) pins c and a second pass
        // refines the others, so the refinement made more evaluations
        // than its first pass.
        let (problem, s0, _) = crate::synth::two_mass_near_c_bound();
        let first = pass(&problem, s0.clone(), (0..s0.len()).collect(), 5);
        let r = refine(&problem, &s0, 10);
        assert!(
            r.evaluations > first.evaluations,
            "{} vs {}",
            r.evaluations,
            first.evaluations
        );
        assert!(r.evaluations <= 10 * (s0.len() + 1));
    }
}
