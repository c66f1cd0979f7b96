//! What a fit computed at its optimum besides the serialisable result: the
//! residuals, the model's forces and simulation, which free parameters lie
//! inside their bounds, and the Jacobian there. The diagnosis and the ladder
//! start from these instead of simulating the optimum again.

use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::uncertainty;
use nalgebra::DMatrix;
use takeoff_model::{Simulation, Vec2};

/// A fit's result together with its artefacts.
#[derive(Debug, Clone)]
pub struct FitOutcome {
    /// The serialisable result.
    pub result: FitResult,
    /// What was computed at the optimum.
    pub artefacts: FitArtefacts,
}

/// What a fit computed at its optimum (see the module docs). Built only by
/// the fit, so the pieces belong together: the residuals, forces and
/// simulation come from one simulation of [`FitArtefacts::params`], and the
/// Jacobian's columns are the [`FitArtefacts::interior`] parameters.
#[derive(Debug, Clone)]
pub struct FitArtefacts {
    params: Vec<f64>,
    search: Vec<f64>,
    residuals: Vec<f64>,
    cost: f64,
    forces: Vec<Vec2>,
    simulation: Option<Simulation>,
    interior: Vec<usize>,
    jacobian: DMatrix<f64>,
}

/// A free parameter whose gene (position in its search range, 0 to 1) lies
/// within this of 0 or 1 sits on its bound: no error bar, no Jacobian column.
pub(crate) const ON_BOUND: f64 = 1e-4;

impl FitArtefacts {
    /// Simulates `problem` once at search coordinates `search` (counted as
    /// one evaluation) and builds the Jacobian of the interior parameters
    /// (two evaluations per column).
    pub(crate) fn at(problem: &FitProblem, search: &[f64]) -> FitArtefacts {
        let params = problem.params_from_search(search);
        let (eval, run) = problem.evaluate_simulated(&params, problem.settings());
        let cost = eval.cost();
        let (forces, simulation) = match run {
            Some((f, sim)) => (f, Some(sim)),
            None => (vec![Vec2::ZERO; problem.n_samples()], None),
        };
        let genes = problem.genes_from_search(search);
        let interior: Vec<usize> = (0..problem.n_free())
            .filter(|&j| genes[j] > ON_BOUND && genes[j] < 1.0 - ON_BOUND)
            .collect();
        let jacobian = uncertainty::jacobian(problem, search, &interior);
        FitArtefacts {
            params,
            search: search.to_vec(),
            residuals: eval.residuals,
            cost,
            forces,
            simulation,
            interior,
            jacobian,
        }
    }

    /// Every parameter value at the optimum: the model's, then the
    /// touch-down shift (the values of [`FitResult::values`]).
    pub fn params(&self) -> &[f64] {
        &self.params
    }
    /// Search coordinates of the free parameters at the optimum.
    pub fn search(&self) -> &[f64] {
        &self.search
    }
    /// Residuals there, (model − measured) / body weight × weight: the Fx
    /// samples, then the Fy samples.
    pub fn residuals(&self) -> &[f64] {
        &self.residuals
    }
    /// Sum of squared residuals.
    pub fn cost(&self) -> f64 {
        self.cost
    }
    /// Model GRF at the compared samples (N); zero when the simulation failed.
    pub fn forces(&self) -> &[Vec2] {
        &self.forces
    }
    /// The simulation at the optimum; `None` when the model rejected the parameters.
    pub fn simulation(&self) -> Option<&Simulation> {
        self.simulation.as_ref()
    }
    /// Indices (into the free list) of the free parameters inside their
    /// bounds: the Jacobian's columns.
    pub fn interior(&self) -> &[usize] {
        &self.interior
    }
    /// Central-difference Jacobian of the residuals with respect to the
    /// search coordinates of the interior parameters.
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jacobian
    }

    /// Checks that these artefacts have the shape of `problem`'s.
    ///
    /// # Panics
    /// When they come from a problem with other samples or free parameters
    /// (a programming error: artefacts belong to the fit that made them).
    pub(crate) fn assert_fits(&self, problem: &FitProblem) {
        assert_eq!(
            (self.residuals.len(), self.search.len(), self.params.len()),
            (
                problem.n_residuals(),
                problem.n_free(),
                problem.specs().len()
            ),
            "fit artefacts of another problem"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::{candidates_for, diagnose, DiagnoseOptions};
    use crate::synth::{record, Recording};
    use crate::{fit, FitOptions, ProblemSettings};
    use takeoff_model::{Model, Registry};

    /// A spring–mass trial of known truth (k = 17 kN/m, no leg
    /// lengthening, 1% BW noise) fitted for k, the leg lengthening ε and the
    /// touch-down shift, by a small GA.
    fn fitted() -> (FitProblem, FitOutcome) {
        let model = Model::preset("spring-mass-lengthening").unwrap();
        let mut truth = model.defaults();
        model.set(&mut truth, "k", 17_000.0).unwrap();
        model.set(&mut truth, "eps", 0.0).unwrap();
        let trial = record(&model, &truth, &Recording::new(3)).unwrap();
        let free = ["k", "eps", "touchdown_shift_s"];
        let problem = FitProblem::new(
            model.clone(),
            model.defaults(),
            &free,
            trial.measurement(truth[0], "artefacts"),
            ProblemSettings::DEFAULT,
        )
        .unwrap();
        let mut opts = FitOptions::new(5);
        opts.ga.population = 16;
        opts.ga.generations = 6;
        opts.bootstrap = 0;
        let out = fit(&problem, &opts, &|_| {});
        (problem, out)
    }

    #[test]
    fn the_artefacts_are_what_the_optimum_gives() {
        // Source: the optimum simulated again, independently of the cache.
        let (problem, out) = fitted();
        let (r, a) = (&out.result, &out.artefacts);
        let values = r.values();
        assert_eq!(a.params(), &values[..]);
        let eval = problem.evaluate(&values);
        assert_eq!(a.residuals(), &eval.residuals[..]);
        assert_eq!(a.cost(), eval.cost());
        let (forces, _, sim) = problem.model_forces(&values).unwrap();
        assert_eq!(a.forces(), &forces[..]);
        assert_eq!(
            a.simulation().unwrap().summary().contact_time_s,
            sim.summary().contact_time_s
        );
        assert_eq!(r.model_summary.contact_time_s, sim.summary().contact_time_s);
        // The Jacobian's columns are the free parameters the result gives
        // an interval (not on a bound).
        let inside: Vec<usize> = (r.free.iter().enumerate())
            .filter(|(_, n)| !r.parameters.get(n).unwrap().at_bound)
            .map(|(j, _)| j)
            .collect();
        assert_eq!(a.interior(), &inside[..]);
        assert!(!inside.is_empty());
        let jac = uncertainty::jacobian(&problem, a.search(), a.interior());
        assert_eq!(a.jacobian(), &jac);
        assert_eq!(a.jacobian().shape(), (problem.n_residuals(), inside.len()));
        // The result's RMSE is the artefacts' residual in newtons.
        let rmse = (a.cost() / problem.n_residuals() as f64).sqrt() * problem.body_weight();
        assert!(
            (r.rmse_n / rmse - 1.0).abs() < 1e-12,
            "{} vs {rmse}",
            r.rmse_n
        );
    }

    #[test]
    fn the_diagnosis_does_not_simulate_the_fitted_problem_again() {
        // Before the artefacts, the diagnosis evaluated the optimum again
        // (1) and rebuilt its Jacobian (2 per interior parameter) on the
        // fitted problem; now it runs only the candidates' own problems.
        let (problem, out) = fitted();
        let before = problem.evaluations();
        let mut opts = DiagnoseOptions::new(5);
        opts.refit_top = 1;
        opts.global_refit = false;
        opts.fit.ga.population = 16;
        opts.fit.ga.generations = 4;
        let cands = candidates_for(problem.model(), &Registry::builtin());
        let d = diagnose(
            &problem,
            &out.result,
            &out.artefacts,
            &cands,
            &opts,
            &|_| {},
        );
        assert_eq!(problem.evaluations(), before);
        // Every candidate effect, and the touch-down state refitted.
        assert_eq!(d.candidates.len(), cands.len() + 1);
        assert!(d
            .candidates
            .iter()
            .any(|c| c.effect == crate::diagnose::TOUCHDOWN_STATE));
        // The refitted candidate keeps its own artefacts, of its own model.
        let refit = d
            .candidates
            .iter()
            .filter(|c| c.effect != crate::diagnose::TOUCHDOWN_STATE)
            .find_map(|c| c.refit.as_ref())
            .unwrap();
        assert_eq!(refit.artefacts.params(), &refit.result.values()[..]);
        assert!(refit.artefacts.params().len() > problem.specs().len());
    }
}
