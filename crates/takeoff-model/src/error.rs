//! Errors of the model crate.

use thiserror::Error;

/// What can go wrong when a model is built or a parameter vector is checked.
/// Simulation outcomes (no take-off, divergence) are not errors: see
/// [`crate::Outcome`].
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelError {
    /// No effect of that name is registered.
    #[error("unknown effect `{name}`; known effects: {known}")]
    UnknownEffect {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the registered names.
        known: String,
    },
    /// No preset of that name exists.
    #[error("unknown model `{name}`; presets: {known}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the presets.
        known: String,
    },
    /// The same effect appears twice.
    #[error("effect `{0}` appears twice in the model")]
    DuplicateEffect(String),
    /// Two effects declare a parameter of the same name.
    #[error("parameter `{name}` is declared by both `{first}` and `{second}`")]
    DuplicateParameter {
        /// The parameter name.
        name: String,
        /// The first effect declaring it.
        first: String,
        /// The second effect declaring it.
        second: String,
    },
    /// An effect's parameter declarations are inconsistent.
    #[error("effect `{effect}` declares its parameters wrongly: {reason}")]
    BadDeclaration {
        /// The effect.
        effect: String,
        /// What is wrong.
        reason: String,
    },
    /// The model has more state variables than the integrator supports.
    #[error("the model needs {needed} state variables; at most {max} are supported")]
    TooManyStates {
        /// Needed.
        needed: usize,
        /// Supported.
        max: usize,
    },
    /// The model has no effect that pushes along the leg.
    #[error("a model needs the `leg-spring` effect (or an effect of your own that replaces it)")]
    NoLegSpring,
    /// A parameter name is not part of this model.
    #[error("`{name}` is not a parameter of this model; its parameters are: {known}")]
    UnknownParameter {
        /// The name asked for.
        name: String,
        /// Comma-separated list of the model's parameters.
        known: String,
    },
    /// The parameter vector has the wrong length.
    #[error("expected {expected} parameter values, got {got}")]
    WrongLength {
        /// Expected length.
        expected: usize,
        /// Supplied length.
        got: usize,
    },
    /// A parameter value is outside its physical bounds or not finite.
    #[error("{name} = {value} {unit} is outside its physical range [{lower}, {upper}]")]
    OutOfBounds {
        /// Parameter name.
        name: String,
        /// Value given.
        value: f64,
        /// Its unit.
        unit: String,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A combination of parameters makes no physical sense.
    #[error("invalid parameters for `{effect}`: {reason}")]
    InvalidCombination {
        /// The effect that rejected them.
        effect: String,
        /// Why.
        reason: String,
    },
    /// Invalid numerical settings.
    #[error("invalid simulation settings: {0}")]
    Settings(String),
}
