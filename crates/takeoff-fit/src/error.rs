//! Errors of the identification crate, in the words of the fit: they hold
//! the values that explain them and name no command-line flag (the binary
//! says which flag to use).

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
    Measurement(#[from] MeasurementError),
    /// No parameter is free.
    #[error("no parameter is free")]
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
    /// The start vector has the wrong length.
    #[error(
        "invalid fit settings: the start holds {given} values; the model has {parameters} parameters (plus an optional touch-down shift within ±4 ms)"
    )]
    StartLength {
        /// Values given.
        given: usize,
        /// The model's parameters.
        parameters: usize,
    },
    /// The residual weights are negative, not finite or both zero.
    #[error("invalid fit settings: component weights must be non-negative and not both zero")]
    Weights {
        /// Weight of Fx.
        fx: f64,
        /// Weight of Fy.
        fy: f64,
    },
    /// The margin after take-off is negative or not finite.
    #[error("invalid fit settings: the margin after take-off ({margin_s} s) must be a non-negative number of seconds")]
    Margin {
        /// The margin (s).
        margin_s: f64,
    },
}

/// Why a measurement cannot be fitted.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeasurementError {
    /// Fewer than 10 samples.
    #[error("only {samples} samples; a contact needs at least 10")]
    TooFewSamples {
        /// Samples given.
        samples: usize,
    },
    /// Time, Fx and Fy differ in length.
    #[error("time, fx and fy have different lengths")]
    LengthMismatch {
        /// Times.
        time: usize,
        /// Fx samples.
        fx: usize,
        /// Fy samples.
        fy: usize,
    },
    /// The body mass is not a positive number.
    #[error("body mass {mass_kg} kg is not positive")]
    Mass {
        /// The mass (kg).
        mass_kg: f64,
    },
    /// The contact time is not a positive number.
    #[error("contact time {contact_time_s} s is not positive")]
    ContactTime {
        /// The contact time (s).
        contact_time_s: f64,
    },
    /// A sample time is not after the one before it.
    #[error("sample times must increase")]
    TimesNotIncreasing {
        /// Index of the first sample that is not later than its predecessor.
        index: usize,
    },
    /// A time or force is NaN or infinite.
    #[error("a sample is NaN or infinite")]
    NotFinite,
}

/// Why genetic-algorithm settings are unusable ([`crate::GaSettings::validate`]).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GaSettingsError {
    /// Fewer than 4 individuals.
    #[error("population {population} is too small (at least 4)")]
    PopulationTooSmall {
        /// The population asked for.
        population: usize,
    },
    /// The elite is the whole population.
    #[error("the elite must be smaller than the population")]
    EliteTooLarge {
        /// Elite.
        elite: usize,
        /// Population.
        population: usize,
    },
    /// A tournament of nobody.
    #[error("tournament size must be at least 1")]
    NoTournament,
    /// A crossover probability outside [0, 1].
    #[error("crossover probability must lie in [0, 1]")]
    CrossoverProbability {
        /// The probability given.
        probability: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_speak_of_the_fit_not_of_flags() {
        // Source: the messages users have seen (the binary adds the flag to
        // NothingFree); none names a command-line flag.
        let cases: Vec<(FitError, &str)> = vec![
            (FitError::NothingFree, "no parameter is free"),
            (
                FitError::Measurement(MeasurementError::TooFewSamples { samples: 3 }),
                "measurement: only 3 samples; a contact needs at least 10",
            ),
            (
                FitError::StartLength {
                    given: 3,
                    parameters: 7,
                },
                "invalid fit settings: the start holds 3 values; the model has 7 parameters (plus an optional touch-down shift within ±4 ms)",
            ),
            (
                FitError::Weights { fx: -1.0, fy: 1.0 },
                "invalid fit settings: component weights must be non-negative and not both zero",
            ),
        ];
        for (e, text) in cases {
            assert_eq!(e.to_string(), text);
            assert!(!text.contains("--"), "{text}");
        }
        assert_eq!(
            GaSettingsError::PopulationTooSmall { population: 2 }.to_string(),
            "population 2 is too small (at least 4)"
        );
    }
}
