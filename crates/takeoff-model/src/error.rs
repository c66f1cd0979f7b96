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
        /// The effect (`model` when the whole model is at fault).
        effect: String,
        /// What is wrong.
        reason: DeclarationError,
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
    #[error(
        "{name} = {}{} is outside its physical range [{}, {}]",
        number(*value),
        unit_suffix(unit),
        number(*lower),
        number(*upper)
    )]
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
        /// Why, in the effect's own sentence ([`crate::Effect::validate`]).
        reason: String,
    },
    /// Invalid numerical settings.
    #[error("invalid simulation settings: {0}")]
    Settings(SettingsError),
}

/// What is wrong with an effect's declarations (its [`crate::ParamSpec`]s,
/// or the model's point masses).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum DeclarationError {
    /// Two parameters of one effect share a name.
    #[error("parameter name `{name}` is declared twice")]
    NameTwice {
        /// The name.
        name: &'static str,
    },
    /// The lower bound is not below the upper.
    #[error("parameter `{name}` has bounds [{lower}, {upper}]: the lower must be below the upper")]
    BoundsUnordered {
        /// The parameter.
        name: &'static str,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The default lies outside the bounds.
    #[error("parameter `{name}` default {default} lies outside [{lower}, {upper}]")]
    DefaultOutside {
        /// The parameter.
        name: &'static str,
        /// Its default.
        default: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The typical range is unordered or leaves the bounds.
    #[error(
        "parameter `{name}` typical range [{from}, {to}] must be ordered and lie inside [{lower}, {upper}]"
    )]
    TypicalOutside {
        /// The parameter.
        name: &'static str,
        /// Start of the typical range.
        from: f64,
        /// End of the typical range.
        to: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A log-scale parameter's lower bound is not positive.
    #[error("parameter `{name}` is on log scale but its lower bound {lower} is not positive")]
    LogScaleNotPositive {
        /// The parameter.
        name: &'static str,
        /// Lower bound.
        lower: f64,
    },
    /// The effects add more point masses than the model supports.
    #[error("{count} extra point masses; at most {max} are supported")]
    TooManyBodies {
        /// Point masses declared.
        count: usize,
        /// Supported.
        max: usize,
    },
}

/// What is wrong with numerical settings.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SettingsError {
    /// The adaptive method's tolerances are out of range.
    #[error("tolerances must satisfy 0 < rtol < 1 and atol > 0 (got rtol {rtol}, atol {atol})")]
    Tolerances {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// A fixed step is not a positive, finite time.
    #[error("the fixed step must be positive (got {dt} s)")]
    FixedStep {
        /// The step (s).
        dt: f64,
    },
    /// A sweep axis has no values.
    #[error("axis `{axis}` needs at least one value")]
    EmptyAxis {
        /// The axis's parameter.
        axis: String,
    },
}

/// A number in a message: as Rust writes it when moderate, in scientific
/// notation when huge or tiny (1e308, 1e-9, never a 300-digit decimal).
fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A unit after a value: ` N/m`; nothing for a dimensionless `1` or `-`
/// (not "mu = -1 1").
fn unit_suffix(unit: &str) -> String {
    match unit.trim() {
        "" | "1" | "-" => String::new(),
        u => format!(" {u}"),
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;

    #[test]
    fn a_dimensionless_value_out_of_bounds_reads_well() {
        let e = ModelError::OutOfBounds {
            name: "mu".into(),
            value: -1.0,
            unit: "1".into(),
            lower: 1e-9,
            upper: 1.0,
        };
        assert_eq!(
            e.to_string(),
            "mu = -1 is outside its physical range [1e-9, 1]"
        );
        let e = ModelError::OutOfBounds {
            name: "k".into(),
            value: 1e308,
            unit: "N/m".into(),
            lower: 1000.0,
            upper: 1e5,
        };
        assert_eq!(
            e.to_string(),
            "k = 1e308 N/m is outside its physical range [1000, 100000]"
        );
    }
}
