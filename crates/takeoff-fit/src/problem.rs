//! The least-squares problem: a model, which of its parameters are free, and
//! the measured forces it must reproduce.
//!
//! Free parameters are searched on their declared scale (linear, or log10 for
//! `d`) between their declared bounds. The genetic algorithm works on genes
//! u ∈ [0, 1]; Levenberg–Marquardt on unbounded z through the smooth bound
//! transform s = lo + (hi − lo)(1 + sin z)/2 (as MINUIT does), so neither can
//! leave the physical range.

use crate::error::FitError;
use crate::measurement::Measurement;
use std::sync::atomic::{AtomicUsize, Ordering};
use takeoff_model::{Model, ParamSpec, Scale, SimSettings, Vec2};

/// Most integrator steps of one simulation during the global search. A
/// two-mass take-off at the search's tolerance takes about 30 steps; a
/// candidate that needs 30× more lies in a stiff corner of the parameter
/// space (a coupling near its upper bounds), where no measured take-off's
/// optimum lies, and is stopped there (its residual then counts the forces
/// it did not reach as misses, so it ranks badly). Measured on the drop jump
/// of ../shared/realdata/dropjump-geiger (two-mass, one core): a few such
/// candidates took 7 of the fit's 8.7 s; capped, the fit takes 1.2 s and
/// ends 0.1 N (of 462 N) from the uncapped optimum.
pub const COARSE_MAX_STEPS: usize = 1000;

/// Most integrator steps of one simulation in the refinement, for the same
/// reason at the fine tolerance: the paper's two-mass take-off takes 60
/// steps, and 3 000 over a stance of 0.1–0.3 s still follow an oscillation of
/// 1 kHz, beyond what a force plate resolves. A refinement that wanders into
/// a stiffer corner is stopped there and sees the forces it did not reach as
/// misses. Measured on one core: the leg-lengthening fixture's fit (two-mass)
/// took 2.9 s at 20 000 steps, 82 of its 10 711 simulations failed ones in
/// that corner; the drop jump's diagnosis 22.8 s against 10.3 s capped
/// (docs/performance.md).
pub const FINE_MAX_STEPS: usize = 3_000;

/// The measurement's own parameter: how far the model's touch-down lies
/// after the detected one. A threshold detects touch-down a fraction of a
/// sample late, and on the passive peak's slope (about 1 N/µs) a shift of
/// 0.1 ms is an error of 100 N, so the alignment is fitted with the rest.
pub const TOUCHDOWN_SHIFT: ParamSpec = ParamSpec {
    name: "touchdown_shift_s",
    unit: "s",
    description: "model touch-down time minus the detected touch-down time",
    default: 0.0,
    default_source: "the detected touch-down",
    lower: -0.004,
    upper: 0.004,
    typical: (-0.0015, 0.0015),
    scale: Scale::Linear,
    neutral: Some(0.0),
};

/// Weights of the horizontal and vertical residuals.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Weights {
    /// Weight of Fx residuals.
    pub fx: f64,
    /// Weight of Fy residuals.
    pub fy: f64,
}

impl Weights {
    /// Equal weights (the default).
    pub const EQUAL: Weights = Weights { fx: 1.0, fy: 1.0 };
}

/// How a model is compared with a measurement: the residual weights, how
/// long after the measured take-off the forces are still compared, and the
/// integrator. Every problem built from another ([`FitProblem::with_model`])
/// keeps these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProblemSettings {
    /// Weights of the Fx and Fy residuals.
    pub weights: Weights,
    /// Samples after the measured take-off that are compared too (s), so
    /// that a model whose stance lasts too long is penalised.
    pub margin_s: f64,
    /// Integrator settings of the refinement (the global search relaxes
    /// their tolerances, [`FitProblem::coarse_settings`]).
    pub simulation: SimSettings,
}

impl ProblemSettings {
    /// Equal weights, a margin of 30 ms (about ten samples at 333 Hz, the
    /// command line's default), [`SimSettings::DEFAULT`].
    pub const DEFAULT: ProblemSettings = ProblemSettings {
        weights: Weights::EQUAL,
        margin_s: 0.03,
        simulation: SimSettings::DEFAULT,
    };

    /// These settings with other residual weights.
    pub fn with_weights(self, weights: Weights) -> ProblemSettings {
        ProblemSettings { weights, ..self }
    }

    /// These settings with another margin after take-off (s).
    pub fn with_margin_s(self, margin_s: f64) -> ProblemSettings {
        ProblemSettings { margin_s, ..self }
    }

    /// These settings with other integrator settings.
    pub fn with_simulation(self, simulation: SimSettings) -> ProblemSettings {
        ProblemSettings { simulation, ..self }
    }
}

/// The clip levels of a saturated plate ([`FitProblem::with_censoring`]): a measured sample
/// at exactly a clip level is censored, its true value lies at or beyond the level. Its
/// residual counts only where the model is on the near side of the level (below a maximum,
/// above a minimum), as the model's distance from the level; beyond it the model agrees with
/// what the plate could show, and the residual is 0. Recorded in the result as `censored`.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Censoring {
    /// The vertical force's clip level (its maximum), N.
    #[serde(rename = "fy_max_N", default)]
    pub fy_max_n: Option<f64>,
    /// The horizontal force's upper clip level, N.
    #[serde(rename = "fx_max_N", default)]
    pub fx_max_n: Option<f64>,
    /// The horizontal force's lower clip level, N.
    #[serde(rename = "fx_min_N", default)]
    pub fx_min_n: Option<f64>,
    /// The compared samples that are censored (fx and fy together).
    #[serde(default)]
    pub samples: usize,
}

impl Censoring {
    /// Whether no level is given.
    pub fn is_empty(&self) -> bool {
        self.fy_max_n.is_none() && self.fx_max_n.is_none() && self.fx_min_n.is_none()
    }
}

/// Per compared sample: 0 a plain residual, +1 censored at a maximum, −1 at a minimum.
fn censor_marks(values: &[f64], max: Option<f64>, min: Option<f64>) -> Vec<i8> {
    values
        .iter()
        .map(|&v| {
            if max == Some(v) {
                1
            } else if min == Some(v) {
                -1
            } else {
                0
            }
        })
        .collect()
}

/// A fitting problem. Evaluations are `&self` and thread-safe, so a
/// population can be evaluated in parallel; the count of evaluations and of
/// failed simulations is kept in atomics.
#[derive(Debug)]
pub struct FitProblem {
    model: Model,
    /// The model's parameter declarations followed by [`TOUCHDOWN_SHIFT`].
    specs: Vec<ParamSpec>,
    base: Vec<f64>,
    free: Vec<usize>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    times: Vec<f64>,
    fx: Vec<f64>,
    fy: Vec<f64>,
    bw: f64,
    /// The settings as given (`settings` below is their simulation limited
    /// to the compared window).
    given: ProblemSettings,
    weights: Weights,
    settings: SimSettings,
    margin_s: f64,
    measurement: Measurement,
    /// The clip levels, and per compared sample whether fx and fy are censored.
    censoring: Censoring,
    censor_fx: Vec<i8>,
    censor_fy: Vec<i8>,
    evaluations: AtomicUsize,
    failures: AtomicUsize,
}

/// One evaluation: the residual vector and whether the simulation took off.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Residuals (model − measured) / body weight × weight: Fx samples, then Fy samples.
    pub residuals: Vec<f64>,
    /// True when the simulation ran through the compared window (took off,
    /// or was still in contact at its end); false when it failed.
    pub took_off: bool,
}

impl Evaluation {
    /// Sum of squared residuals.
    pub fn cost(&self) -> f64 {
        self.residuals.iter().map(|r| r * r).sum()
    }
}

impl FitProblem {
    /// Builds the problem: `base` holds every model parameter (fixed values
    /// and starting values of the free ones), optionally followed by the
    /// touch-down shift (else it starts at 0), `free` names the parameters to fit (model parameters or
    /// `touchdown_shift_s`). Samples from touch-down to the measured take-off
    /// plus `settings.margin_s` are compared.
    pub fn new(
        model: Model,
        base: Vec<f64>,
        free: &[&str],
        measurement: Measurement,
        settings: ProblemSettings,
    ) -> Result<FitProblem, FitError> {
        let given = settings;
        let ProblemSettings {
            weights,
            margin_s,
            simulation: settings,
        } = settings;
        measurement.validate()?;
        let n_model = model.len();
        model.check(&base[..n_model.min(base.len())])?;
        if free.is_empty() {
            return Err(FitError::NothingFree);
        }
        let mut specs = model.params().to_vec();
        specs.push(TOUCHDOWN_SHIFT);
        let mut base = base;
        match base.len().checked_sub(n_model) {
            Some(0) => base.push(TOUCHDOWN_SHIFT.default),
            Some(1) if TOUCHDOWN_SHIFT.contains(base[n_model]) => {}
            _ => {
                return Err(FitError::StartLength {
                    given: base.len(),
                    parameters: n_model,
                })
            }
        }
        let mut idx = Vec::new();
        for name in free {
            let i = match specs.iter().position(|s| s.name == *name) {
                Some(i) => i,
                None => {
                    model.index_of(name)?;
                    unreachable!("index_of errs for names the model lacks")
                }
            };
            if idx.contains(&i) {
                return Err(FitError::DuplicateFree(name.to_string()));
            }
            idx.push(i);
        }
        if !(weights.fx >= 0.0
            && weights.fy >= 0.0
            && weights.fx + weights.fy > 0.0
            && (weights.fx + weights.fy).is_finite())
        {
            return Err(FitError::Weights {
                fx: weights.fx,
                fy: weights.fy,
            });
        }
        if !(margin_s >= 0.0 && margin_s.is_finite()) {
            return Err(FitError::Margin { margin_s });
        }
        let w = measurement.window(margin_s);
        let times = measurement.time_s[w.clone()].to_vec();
        let fx = measurement.fx_n[w.clone()].to_vec();
        let fy = measurement.fy_n[w].to_vec();
        if 2 * times.len() <= idx.len() + 1 {
            return Err(FitError::TooFewSamples {
                samples: 2 * times.len(),
                free: idx.len(),
            });
        }
        // Nothing after the compared window matters: stop simulating there,
        // and bound the work a pathological parameter set can cause.
        let window_end = times.last().copied().unwrap_or(0.0);
        let mut settings = settings;
        settings.limits.max_duration = settings.limits.max_duration.min(window_end + 0.01);
        settings.limits.max_steps = settings.limits.max_steps.min(FINE_MAX_STEPS);
        let lo = idx
            .iter()
            .map(|&i| specs[i].to_search(specs[i].lower))
            .collect();
        let hi = idx
            .iter()
            .map(|&i| specs[i].to_search(specs[i].upper))
            .collect();
        Ok(FitProblem {
            bw: measurement.body_weight(),
            given,
            model,
            specs,
            base,
            free: idx,
            lo,
            hi,
            times,
            fx,
            fy,
            weights,
            settings,
            margin_s,
            measurement,
            censoring: Censoring::default(),
            censor_fx: Vec::new(),
            censor_fy: Vec::new(),
            evaluations: AtomicUsize::new(0),
            failures: AtomicUsize::new(0),
        })
    }

    /// This problem with the measured samples at the clip levels of `censoring` censored (see
    /// [`Censoring`]); `censoring.samples` is set to the number of compared samples it marks.
    /// Empty levels leave the problem as it is.
    pub fn with_censoring(mut self, censoring: Censoring) -> FitProblem {
        if censoring.is_empty() {
            return self;
        }
        self.censor_fy = censor_marks(&self.fy, censoring.fy_max_n, None);
        self.censor_fx = censor_marks(&self.fx, censoring.fx_max_n, censoring.fx_min_n);
        let marked = |m: &[i8]| m.iter().filter(|v| **v != 0).count();
        self.censoring = Censoring {
            samples: marked(&self.censor_fx) + marked(&self.censor_fy),
            ..censoring
        };
        self
    }

    /// The clip levels the residuals are censored at (empty when none).
    pub fn censoring(&self) -> Censoring {
        self.censoring
    }

    /// The same measurement and settings with another model, start and free
    /// list (arguments as in [`FitProblem::new`]): the problem of a model that
    /// gained an effect, or of an effect's own parameters alone.
    pub fn with_model(
        &self,
        model: Model,
        base: Vec<f64>,
        free: &[&str],
    ) -> Result<FitProblem, FitError> {
        Ok(
            FitProblem::new(model, base, free, self.measurement.clone(), self.given)?
                .with_censoring(self.censoring),
        )
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// Every parameter declaration: the model's, then `touchdown_shift_s`.
    pub fn specs(&self) -> &[ParamSpec] {
        &self.specs
    }
    /// Every parameter value (model parameters, then the touch-down shift)
    /// with the free ones at their starting values.
    pub fn base(&self) -> &[f64] {
        &self.base
    }
    /// Indices of the free parameters in the model's parameter vector.
    pub fn free(&self) -> &[usize] {
        &self.free
    }
    /// Declarations of the free parameters.
    pub fn free_specs(&self) -> Vec<&ParamSpec> {
        self.free.iter().map(|&i| &self.specs[i]).collect()
    }
    /// Number of free parameters.
    pub fn n_free(&self) -> usize {
        self.free.len()
    }
    /// Number of compared samples per component.
    pub fn n_samples(&self) -> usize {
        self.times.len()
    }
    /// Number of residuals (2 × samples).
    pub fn n_residuals(&self) -> usize {
        2 * self.times.len()
    }
    /// Compared sample times (s from touch-down).
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    /// Compared measured Fx (N).
    pub fn fx(&self) -> &[f64] {
        &self.fx
    }
    /// Compared measured Fy (N).
    pub fn fy(&self) -> &[f64] {
        &self.fy
    }
    /// Body weight (N).
    pub fn body_weight(&self) -> f64 {
        self.bw
    }
    /// The residual weights.
    pub fn weights(&self) -> Weights {
        self.weights
    }
    /// The measurement's sampling interval (s): the model's force steps are
    /// seen through a box filter this wide ([`takeoff_model::Simulation::sample_record`]).
    pub fn period(&self) -> f64 {
        self.measurement.dt()
    }

    /// Samples after the measured take-off that are compared too (s).
    pub fn margin_s(&self) -> f64 {
        self.margin_s
    }
    /// The settings the problem was built with.
    pub fn problem_settings(&self) -> ProblemSettings {
        self.given
    }
    /// The simulation settings, limited to the compared window.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }
    /// The measurement.
    pub fn measurement(&self) -> &Measurement {
        &self.measurement
    }
    /// Evaluations (one simulation each) run so far through
    /// [`FitProblem::evaluate`] and its variants; [`FitProblem::model_forces`]
    /// is not counted.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }
    /// Simulations that did not take off (or diverged) so far.
    pub fn failures(&self) -> usize {
        self.failures.load(Ordering::Relaxed)
    }

    /// A copy of this problem with other measured forces on the same time
    /// base (for the bootstrap): counters start at zero.
    pub fn with_data(&self, fx: Vec<f64>, fy: Vec<f64>) -> FitProblem {
        FitProblem {
            model: self.model.clone(),
            specs: self.specs.clone(),
            base: self.base.clone(),
            free: self.free.clone(),
            lo: self.lo.clone(),
            hi: self.hi.clone(),
            times: self.times.clone(),
            fx,
            fy,
            bw: self.bw,
            given: self.given,
            weights: self.weights,
            settings: self.settings,
            margin_s: self.margin_s,
            measurement: self.measurement.clone(),
            // The replicate's samples at the clipped positions stay censored.
            censoring: self.censoring,
            censor_fx: self.censor_fx.clone(),
            censor_fy: self.censor_fy.clone(),
            evaluations: AtomicUsize::new(0),
            failures: AtomicUsize::new(0),
        }
    }

    /// Genes of the typical range of free parameter `j` (where the global
    /// search starts), as (low, high) in [0, 1].
    pub fn typical_genes(&self, j: usize) -> (f64, f64) {
        let spec = &self.specs[self.free[j]];
        let (lo, hi) = (self.lo[j], self.hi[j]);
        let g = |v: f64| ((spec.to_search(v) - lo) / (hi - lo)).clamp(0.0, 1.0);
        (g(spec.typical.0), g(spec.typical.1))
    }

    /// Search coordinate range of free parameter `j`.
    pub fn search_range(&self, j: usize) -> (f64, f64) {
        (self.lo[j], self.hi[j])
    }

    /// Full parameter vector from search coordinates of the free parameters.
    pub fn params_from_search(&self, s: &[f64]) -> Vec<f64> {
        let mut p = self.base.clone();
        let specs = &self.specs;
        for ((&i, &v), (&lo, &hi)) in self.free.iter().zip(s).zip(self.lo.iter().zip(&self.hi)) {
            let v = v.clamp(lo, hi);
            p[i] = specs[i]
                .from_search(v)
                .clamp(specs[i].lower, specs[i].upper);
        }
        p
    }

    /// Search coordinates of the free parameters of a full vector.
    pub fn search_from_params(&self, p: &[f64]) -> Vec<f64> {
        self.free
            .iter()
            .map(|&i| self.specs[i].to_search(p[i]))
            .collect()
    }

    /// Search coordinates from genes u ∈ [0, 1].
    pub fn search_from_genes(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(&u, (&lo, &hi))| lo + u.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }

    /// Genes u ∈ [0, 1] from search coordinates.
    pub fn genes_from_search(&self, s: &[f64]) -> Vec<f64> {
        s.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(&s, (&lo, &hi))| ((s - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    /// Model GRF at the compared sample times for a full parameter vector
    /// (model parameters, then the touch-down shift), as the plate records
    /// it (force steps through a one-sample box filter), and whether the
    /// simulation ran through the window. `None` when the parameters are invalid.
    pub fn model_forces(&self, p: &[f64]) -> Option<(Vec<Vec2>, bool, takeoff_model::Simulation)> {
        self.model_forces_with(p, &self.settings)
    }

    /// As [`FitProblem::model_forces`] with other integrator settings (the
    /// global search uses coarser tolerances than the refinement).
    pub fn model_forces_with(
        &self,
        p: &[f64],
        settings: &SimSettings,
    ) -> Option<(Vec<Vec2>, bool, takeoff_model::Simulation)> {
        let n_model = self.model.len();
        let sim = self.model.simulate(&p[..n_model], settings).ok()?;
        let shift = p.get(n_model).copied().unwrap_or(0.0);
        let mut f = vec![Vec2::ZERO; self.times.len()];
        let period = self.period();
        if shift == 0.0 {
            sim.sample_record(&self.times, period, &mut f);
        } else {
            let shifted: Vec<f64> = self.times.iter().map(|t| t - shift).collect();
            sim.sample_record(&shifted, period, &mut f);
        }
        // A stance still going at the end of the compared window is a valid
        // prediction (a contact longer than measured), not a failure.
        let ok = matches!(
            sim.outcome(),
            takeoff_model::Outcome::TookOff { .. } | takeoff_model::Outcome::TimeLimit { .. }
        );
        Some((f, ok, sim))
    }

    /// Evaluates the residuals for a full parameter vector. A simulation that
    /// does not take off still yields residuals (its force is zero after the
    /// stance ends) and is counted as a failure.
    pub fn evaluate(&self, p: &[f64]) -> Evaluation {
        self.evaluate_with(p, &self.settings)
    }

    /// Settings for the global search: the refinement's tolerances relaxed
    /// to `rtol` (GRF error about `rtol` relative: enough to rank candidates),
    /// and at most [`COARSE_MAX_STEPS`] steps.
    pub fn coarse_settings(&self, rtol: f64) -> SimSettings {
        let mut s = self.settings;
        s.method = takeoff_model::Method::DormandPrince {
            rtol,
            atol: rtol * 1e-2,
        };
        s.limits.max_steps = s.limits.max_steps.min(COARSE_MAX_STEPS);
        s
    }

    /// As [`FitProblem::evaluate`] with other integrator settings.
    pub fn evaluate_with(&self, p: &[f64], settings: &SimSettings) -> Evaluation {
        self.evaluate_simulated(p, settings).0
    }

    /// As [`FitProblem::evaluate`], also returning what the one simulation
    /// gave: the model GRF at the compared samples and the simulation itself
    /// (`None` when the parameters are invalid). Counted as one evaluation.
    pub(crate) fn evaluate_simulated(
        &self,
        p: &[f64],
        settings: &SimSettings,
    ) -> (Evaluation, Option<(Vec<Vec2>, takeoff_model::Simulation)>) {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let n = self.times.len();
        let mut r = vec![0.0; 2 * n];
        match self.model_forces_with(p, settings) {
            Some((f, took_off, sim)) => {
                let (wx, wy) = (self.weights.fx / self.bw, self.weights.fy / self.bw);
                for i in 0..n {
                    r[i] = wx * (f[i].x - self.fx[i]);
                    r[n + i] = wy * (f[i].y - self.fy[i]);
                }
                // Censored samples: no residual where the model is beyond the clip level
                // (the plate could not have shown more).
                let censor = |r: &mut f64, mark: i8| {
                    if (mark > 0 && *r > 0.0) || (mark < 0 && *r < 0.0) {
                        *r = 0.0;
                    }
                };
                for (i, &m) in self.censor_fx.iter().enumerate() {
                    censor(&mut r[i], m);
                }
                for (i, &m) in self.censor_fy.iter().enumerate() {
                    censor(&mut r[n + i], m);
                }
                if !took_off || r.iter().any(|v| !v.is_finite()) {
                    self.failures.fetch_add(1, Ordering::Relaxed);
                    for v in r.iter_mut().filter(|v| !v.is_finite()) {
                        *v = 1e3;
                    }
                }
                let eval = Evaluation {
                    residuals: r,
                    took_off,
                };
                (eval, Some((f, sim)))
            }
            None => {
                self.failures.fetch_add(1, Ordering::Relaxed);
                let (wx, wy) = (self.weights.fx / self.bw, self.weights.fy / self.bw);
                for i in 0..n {
                    r[i] = -wx * self.fx[i];
                    r[n + i] = -wy * self.fy[i];
                }
                let eval = Evaluation {
                    residuals: r,
                    took_off: false,
                };
                (eval, None)
            }
        }
    }

    /// Evaluates at search coordinates of the free parameters.
    pub fn evaluate_search(&self, s: &[f64]) -> Evaluation {
        self.evaluate(&self.params_from_search(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{record, Recording};

    #[test]
    fn a_problem_of_another_model_keeps_the_measurement_and_settings() {
        let model = Model::preset("spring-mass").unwrap();
        let truth = model.defaults();
        let trial = record(&model, &truth, &Recording::new(2)).unwrap();
        let settings = ProblemSettings::DEFAULT
            .with_weights(Weights { fx: 2.0, fy: 0.5 })
            .with_margin_s(0.01)
            .with_simulation(SimSettings::PRECISE);
        let p = FitProblem::new(
            model.clone(),
            truth.clone(),
            &["k"],
            trial.measurement(truth[0], "with-model"),
            settings,
        )
        .unwrap();
        let bigger = Model::preset("spring-mass-lengthening").unwrap();
        let q = p
            .with_model(bigger.clone(), bigger.defaults(), &["k", "eps"])
            .unwrap();
        assert_eq!(q.weights(), Weights { fx: 2.0, fy: 0.5 });
        assert_eq!(q.margin_s(), 0.01);
        assert_eq!(q.problem_settings(), settings);
        assert_eq!(q.settings(), p.settings());
        // The integrator given is the one it simulates with (its limits
        // fitted to the record).
        assert_ne!(SimSettings::PRECISE.method, SimSettings::DEFAULT.method);
        assert_eq!(p.settings().method, SimSettings::PRECISE.method);
        assert_eq!(settings.simulation, SimSettings::PRECISE);
        assert_eq!(q.times(), p.times());
        assert_eq!(q.measurement(), p.measurement());
        assert_eq!(q.model().name(), bigger.name());
        assert_eq!(q.n_free(), 2);
        // The same model and start give the same residuals, bit for bit.
        let same = p.with_model(model, truth.clone(), &["k"]).unwrap();
        assert_eq!(
            same.evaluate(same.base()).residuals,
            p.evaluate(p.base()).residuals
        );
        // Its errors are the constructor's.
        let mut long = bigger.defaults();
        long.extend([0.0, 0.0]);
        assert_eq!(
            p.with_model(bigger.clone(), long, &["k"]).unwrap_err(),
            FitError::StartLength {
                given: bigger.len() + 2,
                parameters: bigger.len()
            }
        );
        assert_eq!(
            p.with_model(bigger.clone(), bigger.defaults(), &[])
                .unwrap_err(),
            FitError::NothingFree
        );
    }

    #[test]
    fn the_typical_range_in_genes_is_where_the_global_search_starts() {
        // Genes are the search coordinate scaled to [0, 1] over the bounds:
        // linear for k, log10 for d. By hand from the declarations.
        let model = Model::preset("two-mass").unwrap();
        let truth = model.defaults();
        let trial = record(&model, &truth, &Recording::new(2)).unwrap();
        let p = FitProblem::new(
            model.clone(),
            truth.clone(),
            &["k", "d"],
            trial.measurement(truth[0], "genes"),
            ProblemSettings::DEFAULT,
        )
        .unwrap();
        let k = &model.params()[model.index_of("k").unwrap()];
        let lin = |v: f64| (v - k.lower) / (k.upper - k.lower);
        let (a, b) = p.typical_genes(0);
        assert!((a - lin(k.typical.0)).abs() < 1e-12 && (b - lin(k.typical.1)).abs() < 1e-12);
        assert!(a > 0.0 && b < 1.0 && a < b, "({a}, {b})");
        let d = &model.params()[model.index_of("d").unwrap()];
        let log = |v: f64| (v.log10() - d.lower.log10()) / (d.upper.log10() - d.lower.log10());
        let (a, b) = p.typical_genes(1);
        assert!(
            (a - log(d.typical.0)).abs() < 1e-12 && (b - log(d.typical.1)).abs() < 1e-12,
            "({a}, {b})"
        );
        // d: 1e5–1e10, typical 1e6–1e9: genes 0.2 and 0.8.
        assert!(
            (a - 0.2).abs() < 1e-12 && (b - 0.8).abs() < 1e-12,
            "({a}, {b})"
        );
    }

    #[test]
    fn a_time_that_does_not_increase_is_named_by_its_sample() {
        let model = Model::preset("spring-mass").unwrap();
        let truth = model.defaults();
        let trial = record(&model, &truth, &Recording::new(2)).unwrap();
        let mut m = trial.measurement(truth[0], "times");
        m.time_s[7] = m.time_s[6];
        assert_eq!(
            m.validate(),
            Err(crate::MeasurementError::TimesNotIncreasing { index: 7 })
        );
    }

    #[test]
    fn a_simulation_that_fails_leaves_the_whole_weighted_record_as_residual() {
        // Source: the rule of `evaluate_simulated`: without a model force
        // every residual is −w F / BW (weights 3 and 0.25 here).
        let (p0, _, _) = crate::synth::spring_mass_at_truth(4, |_| {});
        let problem = FitProblem::new(
            p0.model().clone(),
            p0.base().to_vec(),
            &["k"],
            p0.measurement().clone(),
            ProblemSettings {
                weights: Weights { fx: 3.0, fy: 0.25 },
                ..ProblemSettings::DEFAULT
            },
        )
        .unwrap();
        let mut p = problem.base().to_vec();
        p.push(0.0);
        p[0] = -1.0; // a negative mass: nothing to simulate
        let e = problem.evaluate(&p);
        let (n, bw) = (problem.n_samples(), problem.body_weight());
        for i in 0..n {
            assert!((e.residuals[i] + 3.0 * problem.fx()[i] / bw).abs() < 1e-12);
            assert!((e.residuals[n + i] + 0.25 * problem.fy()[i] / bw).abs() < 1e-12);
        }
        assert!(!e.took_off);
        assert_eq!(problem.failures(), 1);
        assert_eq!(problem.evaluations(), 1);
        // Two more, the base (which takes off) and the negative mass again:
        // three evaluations, two of them failed.
        let mut ok = problem.base().to_vec();
        ok.push(0.0);
        assert!(problem.evaluate(&ok).took_off);
        problem.evaluate(&p);
        assert_eq!((problem.evaluations(), problem.failures()), (3, 2));
    }
}
