//! Parameters as data: every effect declares what it needs, with units,
//! physical bounds and the scale on which a fitter should search.
//!
//! The fitter, the reports and the command line never name a parameter in
//! code; they read these declarations.

use crate::error::DeclarationError;
use serde::{Deserialize, Serialize};

/// How a fitter should move through a parameter's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Search on the value itself.
    Linear,
    /// Search on log10 of the value (the bounds must be positive). The paper
    /// reports the coupling constant d this way ("log d" in Table 1).
    Log,
}

/// The declaration of one model parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamSpec {
    /// Unique name, used the same way in the CLI, JSON and reports (e.g. `k`).
    pub name: &'static str,
    /// Unit of the value as the user reads and writes it (e.g. `N/m`, `m/deg`).
    pub unit: &'static str,
    /// One-line physical meaning.
    pub description: &'static str,
    /// Value used when the user sets none; the source is given in `default_source`.
    pub default: f64,
    /// Where the default comes from (e.g. "Table 1 model mean").
    pub default_source: &'static str,
    /// Lowest physically admissible value.
    pub lower: f64,
    /// Highest physically admissible value.
    pub upper: f64,
    /// The range in which values usually lie (inside the bounds): where a
    /// global search starts looking. A fit may still leave it, up to the bounds.
    pub typical: (f64, f64),
    /// Search scale for fitting.
    pub scale: Scale,
    /// Value at which the effect has no influence at all, if there is one
    /// (e.g. `eps = 0`). Diagnosis uses it to test whether an effect is missing.
    pub neutral: Option<f64>,
}

impl ParamSpec {
    /// True when `value` lies within the declared bounds (inclusive).
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && value >= self.lower && value <= self.upper
    }

    /// Maps a value to the search coordinate (identity or log10).
    pub fn to_search(&self, value: f64) -> f64 {
        match self.scale {
            Scale::Linear => value,
            Scale::Log => value.log10(),
        }
    }

    /// Inverse of [`ParamSpec::to_search`].
    pub fn from_search(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => u,
            Scale::Log => 10f64.powf(u),
        }
    }
}

/// Checks a list of parameter declarations for internal consistency: unique
/// names, ordered bounds, defaults inside bounds, positive bounds on log scale.
pub(crate) fn validate_specs(specs: &[ParamSpec]) -> Result<(), DeclarationError> {
    for (i, s) in specs.iter().enumerate() {
        let (name, lower, upper) = (s.name, s.lower, s.upper);
        if specs[..i].iter().any(|o| o.name == s.name) {
            return Err(DeclarationError::NameTwice { name });
        }
        if s.lower.partial_cmp(&s.upper) != Some(std::cmp::Ordering::Less) {
            return Err(DeclarationError::BoundsUnordered { name, lower, upper });
        }
        if !s.contains(s.default) {
            return Err(DeclarationError::DefaultOutside {
                name,
                default: s.default,
                lower,
                upper,
            });
        }
        if !(s.typical.0 >= s.lower && s.typical.1 <= s.upper && s.typical.0 < s.typical.1) {
            return Err(DeclarationError::TypicalOutside {
                name,
                from: s.typical.0,
                to: s.typical.1,
                lower,
                upper,
            });
        }
        if s.scale == Scale::Log && s.lower <= 0.0 {
            return Err(DeclarationError::LogScaleNotPositive { name, lower });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(name: &'static str, scale: Scale, lower: f64, upper: f64, default: f64) -> ParamSpec {
        ParamSpec {
            name,
            unit: "1",
            description: "test",
            default,
            default_source: "test",
            lower,
            upper,
            typical: (lower, upper),
            scale,
            neutral: None,
        }
    }

    #[test]
    fn log_scale_round_trips() {
        let s = spec("d", Scale::Log, 1e5, 1e10, 10f64.powf(7.45));
        let u = s.to_search(s.default);
        assert!((u - 7.45).abs() < 1e-12);
        assert!((s.from_search(u) / s.default - 1.0).abs() < 1e-12);
    }

    #[test]
    fn validation_rejects_bad_declarations() {
        assert!(validate_specs(&[spec("a", Scale::Linear, 0.0, 1.0, 0.5)]).is_ok());
        assert!(validate_specs(&[
            spec("a", Scale::Linear, 0.0, 1.0, 0.5),
            spec("a", Scale::Linear, 0.0, 1.0, 0.5)
        ])
        .is_err());
        assert!(validate_specs(&[spec("a", Scale::Linear, 1.0, 0.0, 0.5)]).is_err());
        assert!(validate_specs(&[spec("a", Scale::Linear, 0.0, 1.0, 2.0)]).is_err());
        assert!(validate_specs(&[spec("a", Scale::Log, 0.0, 1.0, 0.5)]).is_err());
        // Each failure is named, and says so in the words it always used.
        assert_eq!(
            validate_specs(&[spec("a", Scale::Log, 0.0, 1.0, 0.5)]),
            Err(DeclarationError::LogScaleNotPositive {
                name: "a",
                lower: 0.0
            })
        );
        assert_eq!(
            validate_specs(&[spec("a", Scale::Linear, 1.0, 0.0, 0.5)])
                .unwrap_err()
                .to_string(),
            "parameter `a` has bounds [1, 0]: the lower must be below the upper"
        );
    }

    #[test]
    fn bounds_are_inclusive_and_nothing_beyond_them_or_non_finite_is_inside() {
        let s = spec("k", Scale::Linear, 1000.0, 100_000.0, 15_000.0);
        for (v, inside) in [
            (1000.0, true),
            (100_000.0, true),
            (15_000.0, true),
            (999.999, false),
            (100_000.001, false),
            (f64::NAN, false),
            (f64::INFINITY, false),
        ] {
            assert_eq!(s.contains(v), inside, "{v}");
        }
        // Linear search coordinates are the value itself; log ones its log10.
        assert_eq!(s.to_search(3.7e4), 3.7e4);
        assert_eq!(s.from_search(3.7e4), 3.7e4);
        let d = spec("d", Scale::Log, 1e5, 1e10, 1e7);
        assert!((d.to_search(1e8) - 8.0).abs() < 1e-12);
        assert!((d.from_search(6.5) / 10f64.powf(6.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn each_declaration_rule_decides_on_both_sides_of_its_limit() {
        let ok = |s: ParamSpec| validate_specs(&[s]);
        let base = spec("a", Scale::Linear, 0.0, 1.0, 0.5);
        // The default on either bound is inside; a hair beyond is not.
        assert!(ok(ParamSpec {
            default: 0.0,
            ..base
        })
        .is_ok());
        assert!(ok(ParamSpec {
            default: 1.0,
            ..base
        })
        .is_ok());
        assert!(matches!(
            ok(ParamSpec {
                default: -1e-9,
                ..base
            }),
            Err(DeclarationError::DefaultOutside { .. })
        ));
        // Equal bounds are unordered; a NaN bound too.
        for (lower, upper) in [(1.0, 1.0), (f64::NAN, 1.0), (0.0, f64::NAN)] {
            assert!(
                matches!(
                    ok(ParamSpec {
                        lower,
                        upper,
                        ..base
                    }),
                    Err(DeclarationError::BoundsUnordered { .. })
                ),
                "[{lower}, {upper}]"
            );
        }
        // The typical range may reach both bounds, must lie inside and be
        // ordered.
        assert!(ok(ParamSpec {
            typical: (0.0, 1.0),
            ..base
        })
        .is_ok());
        assert!(ok(ParamSpec {
            typical: (0.2, 0.3),
            ..base
        })
        .is_ok());
        for typical in [(-0.1, 0.5), (0.5, 1.1), (0.5, 0.5), (0.6, 0.4)] {
            assert!(
                matches!(
                    ok(ParamSpec { typical, ..base }),
                    Err(DeclarationError::TypicalOutside { .. })
                ),
                "{typical:?}"
            );
        }
        // A log scale needs a positive lower bound, and any positive one does.
        let log = spec("d", Scale::Log, 1e-6, 1.0, 0.5);
        assert!(ok(log.clone()).is_ok());
        assert!(matches!(
            ok(ParamSpec {
                lower: 0.0,
                typical: (0.1, 1.0),
                ..log
            }),
            Err(DeclarationError::LogScaleNotPositive { .. })
        ));
        // A name used twice, only when it is the same name.
        let b = spec("b", Scale::Linear, 0.0, 1.0, 0.5);
        assert!(validate_specs(&[base.clone(), b.clone()]).is_ok());
        assert_eq!(
            validate_specs(&[base.clone(), b, base]),
            Err(DeclarationError::NameTwice { name: "a" })
        );
    }
}
