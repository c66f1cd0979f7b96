//! Errors of the identification crate.

use thiserror::Error;

/// What can make a fit impossible to start. A fit that runs but does not
/// converge is not an error: see [`crate::FitResult::converged`].
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FitError {
    /// The model rejected the fixed parameters.
    #[error(transparent)]
    Model(#[from] takeoff_model::ModelError),
    /// The measurement is unusable.
    #[error("measurement: {0}")]
    Measurement(String),
    /// No parameter is free.
    #[error("no parameter is free: name at least one with --free (for example --free k,eps)")]
    NothingFree,
    /// A free parameter appears twice.
    #[error("parameter `{0}` is freed twice")]
    DuplicateFree(String),
    /// Too few samples for the number of free parameters.
    #[error(
        "{samples} force samples cannot determine {free} free parameters; free fewer parameters"
    )]
    TooFewSamples {
        /// Residuals available.
        samples: usize,
        /// Free parameters.
        free: usize,
    },
    /// Invalid settings.
    #[error("invalid fit settings: {0}")]
    Settings(String),
}
