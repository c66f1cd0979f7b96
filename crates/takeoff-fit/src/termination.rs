//! Why a local refinement stopped.
//!
//! Serialised as the sentence its [`Display`](std::fmt::Display) prints (the
//! `termination` of the result documents), and read back from it, so that a
//! document written before the enum existed reads the same.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a Levenberg–Marquardt refinement stopped.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Termination {
    /// The relative change of the cost, of the parameters, or of both fell
    /// below its tolerance (the solver's ftol and xtol).
    Converged(Converged),
    /// The residual became orthogonal to the Jacobian's columns (gtol).
    GradientVanished,
    /// The residuals are exactly zero.
    ResidualsZero,
    /// The evaluation budget was spent before convergence.
    EvaluationLimit,
    /// A tolerance is below what the machine precision allows (the solver's words).
    NoImprovementPossible(String),
    /// NaN or infinity met in the solver (its words).
    Numerical(String),
    /// Any other reason of the solver, in its words.
    Other(String),
}

/// Which quantity stopped changing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Converged {
    /// The cost and the parameters.
    CostAndParameters,
    /// The cost.
    Cost,
    /// The parameters.
    Parameters,
}

impl Termination {
    /// True when the refinement converged (the solver's ftol, xtol or gtol,
    /// or zero residuals).
    pub fn converged(&self) -> bool {
        matches!(
            self,
            Termination::Converged(_) | Termination::GradientVanished | Termination::ResidualsZero
        )
    }

    /// From the solver's reason.
    pub(crate) fn from_solver(t: &levenberg_marquardt::TerminationReason) -> Termination {
        use levenberg_marquardt::TerminationReason as R;
        match t {
            R::Converged { ftol, xtol } => Termination::Converged(match (ftol, xtol) {
                (true, true) => Converged::CostAndParameters,
                (true, false) => Converged::Cost,
                _ => Converged::Parameters,
            }),
            R::Orthogonal => Termination::GradientVanished,
            R::ResidualsZero => Termination::ResidualsZero,
            R::LostPatience => Termination::EvaluationLimit,
            R::NoImprovementPossible(w) => Termination::NoImprovementPossible(w.to_string()),
            R::Numerical(w) => Termination::Numerical(w.to_string()),
            R::User(w) => Termination::Other(w.to_string()),
            other => Termination::Other(format!("{other:?}")),
        }
    }

    /// The reason a sentence printed by [`Display`](fmt::Display) names.
    fn parse(s: &str) -> Option<Termination> {
        let fixed = [
            Termination::Converged(Converged::CostAndParameters),
            Termination::Converged(Converged::Cost),
            Termination::Converged(Converged::Parameters),
            Termination::GradientVanished,
            Termination::ResidualsZero,
            Termination::EvaluationLimit,
        ];
        if let Some(t) = fixed.into_iter().find(|t| t.to_string() == s) {
            return Some(t);
        }
        let inner = |prefix: &str| {
            s.strip_prefix(prefix)
                .and_then(|r| r.strip_suffix(')'))
                .map(str::to_string)
        };
        if let Some(w) = inner("stopped: no improvement possible (") {
            return Some(Termination::NoImprovementPossible(w));
        }
        if let Some(w) = inner("stopped: numerical problem (") {
            return Some(Termination::Numerical(w));
        }
        s.strip_prefix("stopped: ")
            .map(|w| Termination::Other(w.to_string()))
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Termination::Converged(Converged::CostAndParameters) => {
                f.write_str("converged (cost and parameters stopped changing)")
            }
            Termination::Converged(Converged::Cost) => {
                f.write_str("converged (cost stopped changing)")
            }
            Termination::Converged(Converged::Parameters) => {
                f.write_str("converged (parameters stopped changing)")
            }
            Termination::GradientVanished => f.write_str("converged (gradient vanished)"),
            Termination::ResidualsZero => f.write_str("converged (residuals zero)"),
            Termination::EvaluationLimit => {
                f.write_str("stopped: evaluation limit reached before convergence")
            }
            Termination::NoImprovementPossible(w) => {
                write!(f, "stopped: no improvement possible ({w})")
            }
            Termination::Numerical(w) => write!(f, "stopped: numerical problem ({w})"),
            Termination::Other(w) => write!(f, "stopped: {w}"),
        }
    }
}

impl Serialize for Termination {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Termination {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Termination::parse(&s).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "termination `{s}`: expected `converged (...)` or `stopped: ...`"
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use levenberg_marquardt::TerminationReason as R;

    #[test]
    fn the_solvers_reasons_print_as_before_and_read_back() {
        // Source: the sentences the result documents have always held
        // (lm.rs's former `describe`, e.g. fixtures' fit.json).
        let cases = [
            (
                R::Converged {
                    ftol: true,
                    xtol: true,
                },
                "converged (cost and parameters stopped changing)",
            ),
            (
                R::Converged {
                    ftol: true,
                    xtol: false,
                },
                "converged (cost stopped changing)",
            ),
            (
                R::Converged {
                    ftol: false,
                    xtol: true,
                },
                "converged (parameters stopped changing)",
            ),
            (R::Orthogonal, "converged (gradient vanished)"),
            (R::ResidualsZero, "converged (residuals zero)"),
            (
                R::LostPatience,
                "stopped: evaluation limit reached before convergence",
            ),
            (
                R::NoImprovementPossible("gtol"),
                "stopped: no improvement possible (gtol)",
            ),
            (
                R::Numerical("jacobian"),
                "stopped: numerical problem (jacobian)",
            ),
            (R::User("residuals"), "stopped: residuals"),
            (R::NoParameters, "stopped: NoParameters"),
        ];
        for (reason, text) in cases {
            let t = Termination::from_solver(&reason);
            assert_eq!(t.to_string(), text);
            assert_eq!(t.converged(), reason.was_successful(), "{text}");
            let json = serde_json::to_string(&t).unwrap();
            assert_eq!(json, format!("\"{text}\""));
            let back: Termination = serde_json::from_str(&json).unwrap();
            assert_eq!(back, t, "{text}");
        }
        assert!(serde_json::from_str::<Termination>("\"finished\"").is_err());
    }
}
