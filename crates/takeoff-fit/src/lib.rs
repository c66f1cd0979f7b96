//! # takeoff-fit
//!
//! Identification of take-off model parameters from measured ground
//! reaction forces, the paper's method made into a tool: "the parameter set
//! was estimated which fulfils the least-square criterion between measured
//! and calculated ground reaction forces" (Sec. 2.3), with a genetic
//! algorithm, then refined by Levenberg–Marquardt.
//!
//! * [`Measurement`]: the measured Fx, Fy of one contact (arrays; this crate
//!   knows nothing of files).
//! * [`FitProblem`]: a model, which parameters are free, the residuals in
//!   body weights (Fx and Fy, weighted), bounds from the effects' declarations.
//! * [`fit()`]: seeded GA ([`GaSettings`]) → Levenberg–Marquardt from the
//!   best few (a bound transform and an active set) → uncertainty (Jacobian
//!   covariance and a moving-block bootstrap) → [`FitOutcome`]: the
//!   serialisable [`FitResult`] and the optimum's [`FitArtefacts`]
//!   (residuals, simulation, Jacobian), from which [`diagnose()`] and the
//!   [`ladder`] go on without simulating the optimum again.
//! * [`diagnose()`]: where the fit fails and which effect is missing.
//! * [`experimental`]: Table 1's experimental values from the forces alone.
//! * [`table1`]: the paper's Table 1 beside a squad.
//! * [`synth`]: synthetic trials of known truth.
//!
//! Same seed, same result to the last bit at any thread count: all random
//! draws happen in order on one thread, only pure evaluations run in parallel.
//!
//! ```
//! use takeoff_fit::{fit, FitOptions, FitProblem, Measurement, ProblemSettings};
//! use takeoff_fit::synth::{record, Recording};
//! use takeoff_model::Model;
//!
//! let model = Model::preset("spring-mass").unwrap();
//! let mut truth = model.defaults();
//! model.set(&mut truth, "k", 17_000.0).unwrap();
//! let trial = record(&model, &truth, &Recording::new(1)).unwrap();
//! let meas: Measurement = trial.measurement(75.0, "example");
//! let problem = FitProblem::new(model.clone(), model.defaults(), &["k"], meas, ProblemSettings::DEFAULT).unwrap();
//! let mut opts = FitOptions::new(7);
//! opts.bootstrap = 0;
//! let result = fit(&problem, &opts, &|_| {}).result;
//! let k = result.parameters.value("k").unwrap();
//! assert!((k / 17_000.0 - 1.0).abs() < 0.01);
//! ```

pub mod diagnose;
pub mod discover;
mod error;
pub mod experimental;
mod fit;
mod ga;
pub mod identifiability;
pub mod ladder;
mod lm;
mod measurement;
pub mod nested;
mod problem;
pub mod profile;
mod result;
mod serde_forms;
mod stats;
pub mod synth;
pub mod table1;
mod termination;
pub mod touchdown_check;
mod uncertainty;

pub use diagnose::{diagnose, DiagnoseOptions, Diagnosis};
pub use error::{FitError, GaSettingsError, MeasurementError};
pub use experimental::Experimental;
pub use fit::{
    fit, refine_from, FitArtefacts, FitOptions, FitOutcome, FitProgress, DEFAULT_LM_STARTS,
};
pub use ga::GaSettings;
pub use measurement::Measurement;
pub use problem::{Censoring, Evaluation, FitProblem, ProblemSettings, Weights, TOUCHDOWN_SHIFT};
pub use result::{
    CorrelatedPair, Correlation, FitResult, FitSettingsRecord, Minimum, MinimumStart, ModelSummary,
    NamedValues, ParamResult, ParamSource, Parameters, RestartsReport, StartReport, StartSource,
};
pub use table1::Table1;
pub use termination::{Converged, Termination};
