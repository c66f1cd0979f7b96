//! Effects and presets by name.

use crate::effect::Effect;
use crate::effects::{
    CopShift, LegDamping, LegLengthening, LegSpring, StiffeningSpring, SwingMass,
};
use crate::error::ModelError;
use std::sync::Arc;

/// The paper's three models, by the names the CLI uses:
/// `spring-mass` (Sec. 3.1, Eq. 5), `spring-mass-lengthening` (Sec. 3.2,
/// Eq. 2) and `two-mass` (Sec. 3.5, Eqs. 6–9).
pub const PRESETS: [(&str, &[&str]); 3] = [
    ("spring-mass", &["leg-spring"]),
    (
        "spring-mass-lengthening",
        &["leg-spring", "leg-lengthening"],
    ),
    ("two-mass", &["leg-spring", "leg-lengthening", "swing-mass"]),
];

/// A set of effects that models can be assembled from by name.
#[derive(Debug, Clone)]
pub struct Registry {
    effects: Vec<Arc<dyn Effect>>,
}

impl Registry {
    /// The built-in effects: the paper's three, then the library beyond it.
    pub fn builtin() -> Registry {
        Registry {
            effects: vec![
                Arc::new(LegSpring),
                Arc::new(LegLengthening),
                Arc::new(SwingMass),
                Arc::new(CopShift),
                Arc::new(LegDamping),
                Arc::new(StiffeningSpring),
            ],
        }
    }

    /// The built-in effects and the discovered forces of `specs` (as a
    /// result document records them), or the first spec's error in words.
    pub fn builtin_with(specs: &[crate::DiscoveredSpec]) -> Result<Registry, String> {
        let mut registry = Registry::builtin();
        for spec in specs {
            registry.register(Arc::new(crate::Discovered::new(spec.clone())?));
        }
        Ok(registry)
    }

    /// Adds an effect (a user's own, for example). An effect of the same
    /// name is replaced.
    pub fn register(&mut self, effect: Arc<dyn Effect>) {
        self.effects.retain(|e| e.name() != effect.name());
        self.effects.push(effect);
    }

    /// The effect of that name.
    pub fn get(&self, name: &str) -> Result<Arc<dyn Effect>, ModelError> {
        self.effects
            .iter()
            .find(|e| e.name() == name)
            .cloned()
            .ok_or_else(|| ModelError::UnknownEffect {
                name: name.to_string(),
                known: self.names().join(", "),
            })
    }

    /// Names of every registered effect.
    pub fn names(&self) -> Vec<&'static str> {
        self.effects.iter().map(|e| e.name()).collect()
    }

    /// Every registered effect.
    pub fn effects(&self) -> &[Arc<dyn Effect>] {
        &self.effects
    }
}

/// The effect names of a preset.
pub fn preset_effects(name: &str) -> Result<&'static [&'static str], ModelError> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, e)| *e)
        .ok_or_else(|| ModelError::UnknownPreset {
            name: name.to_string(),
            known: PRESETS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}
