//! [`Model`]: a list of effects with its parameter layout.

use crate::effect::Effect;
use crate::error::{DeclarationError, ModelError};
use crate::integrate::MAX_DIM;
use crate::param::{validate_specs, ParamSpec};
use crate::registry::{preset_effects, Registry, PRESETS};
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
    /// Builds a model from effects **in the order given**, checking that
    /// names and parameters are unique, declarations are consistent and the
    /// state fits the integrator.
    ///
    /// The order is kept here, and only here, on purpose: the core calls
    /// every hook in model order (effect.rs), and while the built-ins'
    /// hooks all *add* (cop-shift adds to the pivot, leg-lengthening to the
    /// rest length, every leg force to the leg force), so that any order of
    /// them is the same physics, a user's own hook may overwrite the pivot or
    /// scale the rest length, and then the order is part of the model that
    /// the user wrote. The constructors that name effects —
    /// [`Model::preset`], [`Model::from_effect_names`], [`Model::canonical`]
    /// and [`Model::with_effect`] on a canonical model — put the effects in
    /// the canonical order ([`canonical_order`]), so that the order in which
    /// a user spells a model never changes its parameter vector, the fit's
    /// genes, or any result.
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
        Model::canonical(effects)
    }

    /// A model of `effects` in the canonical order ([`canonical_order`]),
    /// named canonically ([`canonical_name`]): any order of the same effects
    /// gives the same model, bit for bit.
    pub fn canonical(mut effects: Vec<Arc<dyn Effect>>) -> Result<Model, ModelError> {
        sort_canonically(&mut effects);
        let names: Vec<&str> = effects.iter().map(|e| e.name()).collect();
        Model::new(canonical_name(&names), effects)
    }

    /// A model from effect names looked up in `registry`, in the canonical
    /// order and with the canonical name ([`Model::canonical`]): `leg-spring,
    /// swing-mass,leg-lengthening` is the preset `two-mass`. The `leg-spring`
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
        Model::canonical(effects)
    }

    /// This model with one more effect. A model in the canonical order (every
    /// model built by name) stays canonical: the effect takes its canonical
    /// place and the model its canonical name (`spring-mass` +
    /// `leg-lengthening` is `spring-mass-lengthening`). A model whose builder
    /// chose another order ([`Model::new`]) keeps it: the effect is appended
    /// and the name gains `+effect`.
    pub fn with_effect(&self, effect: Arc<dyn Effect>) -> Result<Model, ModelError> {
        let mut effects = self.inner.effects.clone();
        if self.is_canonical() {
            effects.push(effect);
            return Model::canonical(effects);
        }
        let name = format!("{}+{}", self.inner.name, effect.name());
        effects.push(effect);
        Model::new(name, effects)
    }

    /// True when the effects are in the canonical order and the model has
    /// its canonical name (every model built by name is).
    pub fn is_canonical(&self) -> bool {
        let names = self.effect_names();
        let keys: Vec<_> = names.iter().map(|n| canonical_key(n)).collect();
        keys.windows(2).all(|w| w[0] <= w[1]) && self.inner.name == canonical_name(&names)
    }

    /// True when every effect of `smaller` is in this model: a fit of this
    /// model can start from `smaller`'s optimum ([`Model::nested_start`]).
    pub fn contains(&self, smaller: &Model) -> bool {
        smaller.effect_names().iter().all(|e| self.has_effect(e))
    }

    /// This model's parameter vector from the parameter vector `values` of
    /// the model `smaller` it contains: every parameter `smaller` has takes
    /// its value there (by name), every other one its effect's neutral value
    /// ([`ParamSpec::neutral`], the value at which the effect has no
    /// influence, brought within the bounds), or its default where the effect
    /// declares none. A value after `smaller`'s parameters (the fit's
    /// touch-down shift) is carried over at the end. `None` when `smaller`
    /// has a parameter this model lacks.
    pub fn nested_start(&self, smaller: &Model, values: &[f64]) -> Option<Vec<f64>> {
        let mut out: Vec<f64> = self
            .params()
            .iter()
            .map(|s| s.neutral.unwrap_or(s.default).clamp(s.lower, s.upper))
            .collect();
        for (j, s) in smaller.params().iter().enumerate() {
            let i = self.index_of(s.name).ok()?;
            out[i] = *values.get(j)?;
        }
        out.extend_from_slice(values.get(smaller.len()..).unwrap_or(&[]));
        Some(out)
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

/// The canonical place of an effect: the built-in registry's order
/// (leg-spring, leg-lengthening, swing-mass, cop-shift, leg-damping,
/// stiffening-spring, which is also the presets' order), then every other
/// effect by name.
fn canonical_key(name: &str) -> (usize, &str) {
    let builtin = Registry::builtin();
    let rank = builtin
        .names()
        .iter()
        .position(|n| *n == name)
        .unwrap_or(usize::MAX);
    (rank, if rank == usize::MAX { name } else { "" })
}

fn sort_canonically(effects: &mut [Arc<dyn Effect>]) {
    effects.sort_by(|a, b| canonical_key(a.name()).cmp(&canonical_key(b.name())));
}

/// The effect names in the canonical order: the built-ins in the registry's
/// order (leg-spring, leg-lengthening, swing-mass, cop-shift, leg-damping,
/// stiffening-spring), then any other effect by name.
pub fn canonical_order<'a>(names: &[&'a str]) -> Vec<&'a str> {
    let mut v = names.to_vec();
    v.sort_by(|a, b| canonical_key(a).cmp(&canonical_key(b)));
    v
}

/// The canonical name of a set of effects: the largest preset whose effects
/// are all among them, then `+` each other effect in the canonical order
/// (`two-mass+cop-shift`, `spring-mass+swing-mass`); the effects joined by
/// `+` when no preset is among them.
pub fn canonical_name(names: &[&str]) -> String {
    let ordered = canonical_order(names);
    let preset = PRESETS
        .iter()
        .rev()
        .find(|(_, list)| list.iter().all(|e| ordered.contains(e)));
    let mut parts: Vec<&str> = Vec::new();
    if let Some((p, list)) = preset {
        parts.push(p);
        parts.extend(ordered.iter().filter(|e| !list.contains(e)));
    } else {
        parts.extend(ordered.iter());
    }
    parts.join("+")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn builtin(names: &[&str]) -> Vec<Arc<dyn Effect>> {
        let reg = Registry::builtin();
        names.iter().map(|n| reg.get(n).unwrap()).collect()
    }

    /// Every permutation of `v`.
    fn permutations(v: &[&'static str]) -> Vec<Vec<&'static str>> {
        if v.len() <= 1 {
            return vec![v.to_vec()];
        }
        let mut out = Vec::new();
        for i in 0..v.len() {
            let mut rest = v.to_vec();
            let first = rest.remove(i);
            for mut p in permutations(&rest) {
                p.insert(0, first);
                out.push(p);
            }
        }
        out
    }

    #[test]
    fn every_spelling_of_a_set_of_effects_is_one_model() {
        let reg = Registry::builtin();
        let set = ["swing-mass", "cop-shift", "leg-spring", "leg-lengthening"];
        let perms = permutations(&set);
        assert_eq!(perms.len(), 24);
        for p in &perms {
            let m = Model::from_effect_names(p, &reg).unwrap();
            assert_eq!(
                m.effect_names(),
                ["leg-spring", "leg-lengthening", "swing-mass", "cop-shift"],
                "{p:?}"
            );
            assert_eq!(m.name(), "two-mass+cop-shift");
            assert!(m.is_canonical());
        }
        // A set equal to a preset's is the preset, name and all.
        let m = Model::from_effect_names(&["leg-spring", "swing-mass", "leg-lengthening"], &reg)
            .unwrap();
        assert_eq!(m.name(), "two-mass");
        let preset = Model::preset("two-mass").unwrap();
        let names = |m: &Model| m.params().iter().map(|s| s.name).collect::<Vec<_>>();
        assert_eq!(names(&m), names(&preset));
        // Adding effects one at a time in either order ends on the same model.
        let sm = Model::preset("spring-mass").unwrap();
        let a = sm
            .with_effect(reg.get("swing-mass").unwrap())
            .unwrap()
            .with_effect(reg.get("leg-lengthening").unwrap())
            .unwrap();
        let b = sm
            .with_effect(reg.get("leg-lengthening").unwrap())
            .unwrap()
            .with_effect(reg.get("swing-mass").unwrap())
            .unwrap();
        assert_eq!(a.name(), "two-mass");
        assert_eq!(b.name(), "two-mass");
        assert_eq!(names(&a), names(&preset));
        assert_eq!(names(&b), names(&preset));
        let c = sm.with_effect(reg.get("swing-mass").unwrap()).unwrap();
        assert_eq!(c.name(), "spring-mass+swing-mass");
        assert_eq!(
            canonical_name(&["leg-damping", "leg-spring", "stiffening-spring"]),
            "spring-mass+leg-damping+stiffening-spring"
        );
        // Effects outside the registry come after the built-ins, by name.
        assert_eq!(
            canonical_order(&["zeta", "leg-damping", "alpha", "leg-spring"]),
            ["leg-spring", "leg-damping", "alpha", "zeta"]
        );
    }

    #[test]
    fn a_model_built_in_its_own_order_keeps_it() {
        // Model::new keeps the order (a user's hooks may not commute);
        // with_effect then appends.
        let m = Model::new(
            "mine",
            builtin(&["leg-spring", "swing-mass", "leg-lengthening"]),
        )
        .unwrap();
        assert!(!m.is_canonical());
        assert_eq!(
            m.effect_names(),
            ["leg-spring", "swing-mass", "leg-lengthening"]
        );
        let m2 = m.with_effect(builtin(&["cop-shift"])[0].clone()).unwrap();
        assert_eq!(m2.name(), "mine+cop-shift");
        assert_eq!(
            m2.effect_names(),
            ["leg-spring", "swing-mass", "leg-lengthening", "cop-shift"]
        );
    }

    #[test]
    fn the_canonical_order_is_the_same_physics_as_any_other() {
        // Source: effect.rs; the built-ins' hooks all add (pivot, rest
        // length, leg force), so their order changes at most the rounding
        // of a sum. At the same state the equations of motion of the user's
        // order and of the canonical order give the same ground reaction
        // force and derivatives to 1e-12 (relative), on the fused kernel and
        // on the hooks with energy tracking; the integrated stances, where
        // the adaptive steps carry the rounding along, to 1e-9 of the peak
        // force (measured: 7e-14 fused, 3.4e-11 with PRECISE's hooks).
        let order = [
            "stiffening-spring",
            "swing-mass",
            "leg-damping",
            "cop-shift",
            "leg-lengthening",
            "leg-spring",
        ];
        let mine = Model::new("mine", builtin(&order)).unwrap();
        let canon = Model::from_effect_names(&order, &Registry::builtin()).unwrap();
        assert_ne!(mine.effect_names(), canon.effect_names());
        let mut pc = canon.defaults();
        for (n, v) in [
            ("k2", 2e5),
            ("b", 300.0),
            ("cop_shift_m", 0.04),
            ("eps", 0.004),
        ] {
            canon.set(&mut pc, n, v).unwrap();
        }
        let pm: Vec<f64> = mine
            .params()
            .iter()
            .map(|s| pc[canon.index_of(s.name).unwrap()])
            .collect();
        for settings in [crate::SimSettings::DEFAULT, crate::SimSettings::PRECISE] {
            let a = canon.simulate(&pc, &settings).unwrap();
            let b = mine.simulate(&pm, &settings).unwrap();
            let (da, db) = (a.dynamics(), b.dynamics());
            let (mut worst, mut peak, mut worst_eq) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..=150 {
                let t = i as f64 * 1e-3;
                let (fa, fb) = (a.grf_at(t), b.grf_at(t));
                worst = worst.max((fa.x - fb.x).abs()).max((fa.y - fb.y).abs());
                peak = peak.max(fa.y.abs());
                let y = a.state_at(t);
                let (mut dya, mut dyb) = (vec![0.0; y.len()], vec![0.0; y.len()]);
                let (ea, eb) = (da.evaluate(t, &y, &mut dya), db.evaluate(t, &y, &mut dyb));
                let scale = ea.grf.x.abs().max(ea.grf.y.abs()).max(1.0);
                worst_eq = worst_eq
                    .max((ea.grf.x - eb.grf.x).abs() / scale)
                    .max((ea.grf.y - eb.grf.y).abs() / scale);
                for (u, v) in dya.iter().zip(&dyb) {
                    worst_eq = worst_eq.max((u - v).abs() / u.abs().max(1.0));
                }
            }
            assert!(worst_eq < 1e-12, "equations differ by {worst_eq:e}");
            assert!(
                worst < 1e-9 * peak,
                "largest GRF difference {worst:e} N of {peak:.0} N"
            );
            assert!(a.grf_at(0.05).y > 500.0, "the stance is simulated");
        }
    }

    #[test]
    fn a_nested_start_carries_the_smaller_optimum_and_neutral_values() {
        let sm = Model::preset("spring-mass-lengthening").unwrap();
        let tm = Model::preset("two-mass").unwrap();
        let mut p = sm.defaults();
        sm.set(&mut p, "k", 12_345.0).unwrap();
        sm.set(&mut p, "eps", 0.001).unwrap();
        p.push(0.002); // the fit's touch-down shift
        let s = tm.nested_start(&sm, &p).unwrap();
        assert_eq!(s.len(), tm.len() + 1);
        assert_eq!(s[tm.index_of("k").unwrap()], 12_345.0);
        assert_eq!(s[tm.index_of("eps").unwrap()], 0.001);
        // mu's neutral 0 lies below its bound 1e-9: brought within it.
        assert_eq!(s[tm.index_of("mu").unwrap()], 1e-9);
        // No neutral value declared: the default.
        assert_eq!(s[tm.index_of("lambda").unwrap()], 0.252);
        assert_eq!(s[tm.len()], 0.002);
        assert!(tm.contains(&sm) && !sm.contains(&tm));
        assert!(sm.nested_start(&tm, &tm.defaults()).is_none());
    }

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
