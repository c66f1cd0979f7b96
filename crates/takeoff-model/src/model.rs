//! [`Model`]: a list of effects with its parameter layout.

use crate::effect::Effect;
use crate::error::{DeclarationError, ModelError};
use crate::integrate::MAX_DIM;
use crate::param::{validate_specs, ParamSpec};
use crate::registry::{preset_effects, Registry};
use crate::touchdown::{TOUCHDOWN_LEN, TOUCHDOWN_PARAMS};
use std::fmt;
use std::ops::Range;
use std::sync::Arc;

/// Most point masses effects may add to one model.
pub const MAX_BODIES: usize = 4;

/// A take-off model: the body mass on a massless leg, plus effects.
///
/// Its parameter vector is the five touch-down parameters
/// ([`crate::TOUCHDOWN_PARAMS`]) followed by each effect's parameters in
/// effect order. Cloning is cheap (shared).
#[derive(Clone)]
pub struct Model {
    inner: Arc<Inner>,
}

struct Inner {
    name: String,
    effects: Vec<Arc<dyn Effect>>,
    specs: Vec<ParamSpec>,
    param_ranges: Vec<Range<usize>>,
    body_ranges: Vec<Range<usize>>,
    state_ranges: Vec<Range<usize>>,
    n_bodies: usize,
    n_states: usize,
}

impl fmt::Debug for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Model")
            .field("name", &self.inner.name)
            .field("effects", &self.effect_names())
            .finish()
    }
}

impl Model {
    /// Builds a model from effects, checking that names and parameters are
    /// unique, declarations are consistent and the state fits the integrator.
    pub fn new(
        name: impl Into<String>,
        effects: Vec<Arc<dyn Effect>>,
    ) -> Result<Model, ModelError> {
        let mut specs: Vec<ParamSpec> = TOUCHDOWN_PARAMS.to_vec();
        let mut owner: Vec<&str> = vec!["touch-down"; TOUCHDOWN_LEN];
        let mut param_ranges = Vec::new();
        let mut body_ranges = Vec::new();
        let mut state_ranges = Vec::new();
        let (mut nb, mut ns) = (0usize, 0usize);
        for (i, e) in effects.iter().enumerate() {
            if effects[..i].iter().any(|o| o.name() == e.name()) {
                return Err(ModelError::DuplicateEffect(e.name().to_string()));
            }
            validate_specs(e.params()).map_err(|reason| ModelError::BadDeclaration {
                effect: e.name().to_string(),
                reason,
            })?;
            for s in e.params() {
                if let Some(j) = specs.iter().position(|o| o.name == s.name) {
                    return Err(ModelError::DuplicateParameter {
                        name: s.name.to_string(),
                        first: owner[j].to_string(),
                        second: e.name().to_string(),
                    });
                }
            }
            let start = specs.len();
            specs.extend(e.params().iter().cloned());
            owner.extend(std::iter::repeat_n(e.name(), e.params().len()));
            param_ranges.push(start..specs.len());
            body_ranges.push(nb..nb + e.bodies());
            nb += e.bodies();
            state_ranges.push(ns..ns + e.states());
            ns += e.states();
        }
        if nb > MAX_BODIES {
            return Err(ModelError::BadDeclaration {
                effect: "model".into(),
                reason: DeclarationError::TooManyBodies {
                    count: nb,
                    max: MAX_BODIES,
                },
            });
        }
        // Body mass and extra bodies (4 each), effect states, one energy quadrature.
        let needed = 4 + 4 * nb + ns + 1;
        if needed > MAX_DIM {
            return Err(ModelError::TooManyStates {
                needed,
                max: MAX_DIM,
            });
        }
        Ok(Model {
            inner: Arc::new(Inner {
                name: name.into(),
                effects,
                specs,
                param_ranges,
                body_ranges,
                state_ranges,
                n_bodies: nb,
                n_states: ns,
            }),
        })
    }

    /// One of the paper's models by name (see [`crate::PRESETS`]).
    pub fn preset(name: &str) -> Result<Model, ModelError> {
        let names = preset_effects(name)?;
        let reg = Registry::builtin();
        let effects = names
            .iter()
            .map(|n| reg.get(n))
            .collect::<Result<Vec<_>, _>>()?;
        Model::new(name, effects)
    }

    /// A model from effect names looked up in `registry`. The `leg-spring`
    /// must be among them: without it nothing holds the jumper up. (A user
    /// effect that replaces the spring builds its model with [`Model::new`].)
    pub fn from_effect_names<S: AsRef<str>>(
        names: &[S],
        registry: &Registry,
    ) -> Result<Model, ModelError> {
        let effects = names
            .iter()
            .map(|n| registry.get(n.as_ref().trim()))
            .collect::<Result<Vec<_>, _>>()?;
        if !effects.iter().any(|e| e.name() == "leg-spring") {
            return Err(ModelError::NoLegSpring);
        }
        let name = names
            .iter()
            .map(|n| n.as_ref().trim())
            .collect::<Vec<_>>()
            .join("+");
        Model::new(name, effects)
    }

    /// This model with one more effect appended (its name gains `+effect`).
    pub fn with_effect(&self, effect: Arc<dyn Effect>) -> Result<Model, ModelError> {
        let mut effects = self.inner.effects.clone();
        let name = format!("{}+{}", self.inner.name, effect.name());
        effects.push(effect);
        Model::new(name, effects)
    }

    /// The model's name (a preset's name, or the effect names joined by `+`).
    pub fn name(&self) -> &str {
        &self.inner.name
    }

    /// The effects, in order.
    pub fn effects(&self) -> &[Arc<dyn Effect>] {
        &self.inner.effects
    }

    /// The effect names, in order.
    pub fn effect_names(&self) -> Vec<&'static str> {
        self.inner.effects.iter().map(|e| e.name()).collect()
    }

    /// True when an effect of that name is part of the model.
    pub fn has_effect(&self, name: &str) -> bool {
        self.inner.effects.iter().any(|e| e.name() == name)
    }

    /// Every parameter declaration: the touch-down ones, then each effect's.
    pub fn params(&self) -> &[ParamSpec] {
        &self.inner.specs
    }

    /// Number of parameters.
    pub fn len(&self) -> usize {
        self.inner.specs.len()
    }

    /// Always false: every model has the touch-down parameters.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Position of a parameter in the parameter vector.
    pub fn index_of(&self, name: &str) -> Result<usize, ModelError> {
        self.inner
            .specs
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| ModelError::UnknownParameter {
                name: name.to_string(),
                known: self
                    .inner
                    .specs
                    .iter()
                    .map(|s| s.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The effect that declares parameter `index`, or `None` for a touch-down parameter.
    pub fn owner_of(&self, index: usize) -> Option<&Arc<dyn Effect>> {
        self.inner
            .param_ranges
            .iter()
            .position(|r| r.contains(&index))
            .map(|i| &self.inner.effects[i])
    }

    /// The default parameter vector (every declared default).
    pub fn defaults(&self) -> Vec<f64> {
        self.inner.specs.iter().map(|s| s.default).collect()
    }

    /// Sets parameter `name` in `params`.
    pub fn set(&self, params: &mut [f64], name: &str, value: f64) -> Result<(), ModelError> {
        let i = self.index_of(name)?;
        params[i] = value;
        Ok(())
    }

    /// Checks length, bounds and every effect's own validation.
    pub fn check(&self, params: &[f64]) -> Result<(), ModelError> {
        if params.len() != self.len() {
            return Err(ModelError::WrongLength {
                expected: self.len(),
                got: params.len(),
            });
        }
        for (s, &v) in self.inner.specs.iter().zip(params) {
            if !s.contains(v) {
                return Err(ModelError::OutOfBounds {
                    name: s.name.to_string(),
                    value: v,
                    unit: s.unit.to_string(),
                    lower: s.lower,
                    upper: s.upper,
                });
            }
        }
        for (e, r) in self.inner.effects.iter().zip(&self.inner.param_ranges) {
            e.validate(&params[r.clone()])
                .map_err(|reason| ModelError::InvalidCombination {
                    effect: e.name().to_string(),
                    reason,
                })?;
        }
        Ok(())
    }

    pub(crate) fn param_ranges(&self) -> &[Range<usize>] {
        &self.inner.param_ranges
    }
    pub(crate) fn body_ranges(&self) -> &[Range<usize>] {
        &self.inner.body_ranges
    }
    pub(crate) fn state_ranges(&self) -> &[Range<usize>] {
        &self.inner.state_ranges
    }
    pub(crate) fn n_bodies(&self) -> usize {
        self.inner.n_bodies
    }
    pub(crate) fn n_states(&self) -> usize {
        self.inner.n_states
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_lay_out_their_parameters_in_effect_order() {
        let m = Model::preset("two-mass").unwrap();
        let names: Vec<_> = m.params().iter().map(|s| s.name).collect();
        assert_eq!(
            names,
            [
                "mass_kg",
                "vx_m_s",
                "vy_m_s",
                "leg_length_m",
                "angle_of_attack_deg",
                "k",
                "eps",
                "mu",
                "lambda",
                "c",
                "d",
                "nu",
                "v2",
                "v2_angle_deg"
            ]
        );
        assert_eq!(m.owner_of(5).unwrap().name(), "leg-spring");
        assert!(m.owner_of(0).is_none());
    }

    #[test]
    fn unknown_names_are_errors_that_list_the_alternatives() {
        let e = Model::preset("three-mass").unwrap_err().to_string();
        assert!(e.contains("spring-mass-lengthening"), "{e}");
        let e = Model::from_effect_names(&["leg-spring", "wings"], &Registry::builtin())
            .unwrap_err()
            .to_string();
        assert!(e.contains("swing-mass"), "{e}");
        let e = Model::from_effect_names(&["swing-mass"], &Registry::builtin()).unwrap_err();
        assert_eq!(e, ModelError::NoLegSpring);
    }

    #[test]
    fn bounds_are_enforced() {
        let m = Model::preset("spring-mass").unwrap();
        let mut p = m.defaults();
        assert!(m.check(&p).is_ok());
        m.set(&mut p, "k", -1.0).unwrap();
        let e = m.check(&p).unwrap_err().to_string();
        assert!(e.contains("k = -1"), "{e}");
        assert!(m.set(&mut p, "mu", 0.2).is_err());
    }
}
