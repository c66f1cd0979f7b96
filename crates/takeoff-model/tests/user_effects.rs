//! A user's effect with more than one point mass and an internal state,
//! held to an exact equivalence and an analytic solution.
//!
//! The built-in effects add at most one point mass (the swing mass) and no
//! internal state, so nothing else in the suite reaches the state layout of
//! a model with two bodies or a state variable (mutation testing found
//! `4 + 4 i` made `8 − 4 i` and the state offset made `− n_states` alive).
//! The extension promise (a new effect in Rust, without touching the core)
//! rests on that layout, so it is checked here through the public API only.
//!
//! **The equivalence.** `Springs` hangs point masses of shares w_i of the
//! effect's mass m_b on the leg, each at the attachment a0 = λ r1(t0) by a
//! linear spring of stiffness w_i k2: F_i = −w_i k2 (p_i − C − a0 e_r). The
//! force is linear in p_i and proportional to the mass, so every mass obeys
//! the same equation, and so does their mass-weighted centre; the leg's
//! moment Σ (p_i − C) × F_i = w_i k2 a0 (p_i − C) × e_r is linear too (the
//! p × p part vanishes). Two masses of shares 0.3 and 0.7 whose
//! mass-weighted initial velocity is the single mass's therefore give m1
//! exactly the single mass's motion, and the ground the same force.
//!
//! **The state.** The effect also carries an activation s with
//! ds/dt = −s/τ, s(0) = 1, which pushes along the leg with F0 s: its value
//! at any time is e^(−t/τ) (analytic), and it must reach the leg force.

mod common;

use takeoff_model::{
    BodySpec, Effect, Hooks, Model, Own, ParamSpec, Registry, Scale, Setup, SimSettings, Snapshot,
    Vec2,
};

use std::sync::Arc;

/// The effect's share of the body mass, m_b / m.
const SHARE: f64 = 0.2;
/// The activation's time constant τ (s).
const TAU: f64 = 0.05;
/// The velocity of the single mass at touch-down (m/s).
const V_SINGLE: Vec2 = Vec2::new(7.0, -1.5);
/// The spread of the twin masses' velocities about the single one (m/s).
const SPREAD: Vec2 = Vec2::new(1.5, 0.8);

const PARAMS: [ParamSpec; 3] = [
    ParamSpec {
        name: "k2",
        unit: "N/m",
        description: "stiffness of the springs holding the masses, in all",
        default: 40_000.0,
        default_source: "a test value",
        lower: 0.0,
        upper: 1e6,
        typical: (1e3, 1e5),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "attach",
        unit: "1",
        description: "attachment on the leg, as a fraction of r1(t0)",
        default: 0.4,
        default_source: "a test value",
        lower: 0.05,
        upper: 0.95,
        typical: (0.1, 0.8),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "push",
        unit: "N",
        description: "the activation's push along the leg at touch-down, F0",
        default: 300.0,
        default_source: "a test value",
        lower: 0.0,
        upper: 5_000.0,
        typical: (0.0, 1_000.0),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
];

/// Point masses of shares `weights` of `SHARE`, on linear springs, with an
/// activation pushing along the leg.
#[derive(Debug)]
struct Springs {
    weights: Vec<f64>,
    velocities: Vec<Vec2>,
}

impl Springs {
    fn single() -> Springs {
        Springs {
            weights: vec![1.0],
            velocities: vec![V_SINGLE],
        }
    }
    /// Shares 0.3 and 0.7 whose mass-weighted velocity is `V_SINGLE`.
    fn twin() -> Springs {
        Springs {
            weights: vec![0.3, 0.7],
            velocities: vec![V_SINGLE + 0.7 * SPREAD, V_SINGLE - 0.3 * SPREAD],
        }
    }
}

impl Effect for Springs {
    fn name(&self) -> &'static str {
        "test-springs"
    }
    fn description(&self) -> &'static str {
        "point masses on linear springs, and a decaying push"
    }
    fn signature(&self) -> &'static str {
        "a test effect"
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            forces: true,
            states: true,
            ..Hooks::NONE
        }
    }
    fn bodies(&self) -> usize {
        self.weights.len()
    }
    fn body(&self, p: &[f64], index: usize) -> BodySpec {
        BodySpec {
            mass_share: SHARE * self.weights[index],
            leg_fraction: p[1],
            velocity: self.velocities[index],
        }
    }
    fn states(&self) -> usize {
        1
    }
    fn initial_states(&self, _p: &[f64], _setup: &Setup, out: &mut [f64]) {
        out[0] = 1.0;
    }
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        own: &Own<'_>,
        leg_force: &mut f64,
        body_forces: &mut [Vec2],
    ) {
        let (k2, a0) = (p[0], p[1] * snap.setup.leg0);
        let anchor = snap.pivot.pos + a0 * snap.leg.e_r;
        for (i, f) in body_forces.iter_mut().enumerate() {
            *f = -(self.weights[i] * k2) * (own.bodies[i].pos - anchor);
        }
        *leg_force += p[2] * own.state[0];
    }
    fn state_derivatives(&self, _p: &[f64], _snap: &Snapshot<'_>, own: &Own<'_>, d: &mut [f64]) {
        d[0] = -own.state[0] / TAU;
    }
    fn output_names(&self) -> &[&'static str] {
        &["activation"]
    }
    fn outputs(&self, _p: &[f64], _snap: &Snapshot<'_>, own: &Own<'_>) -> Vec<(&'static str, f64)> {
        vec![("activation", own.state[0])]
    }
}

/// A second effect with an internal state, a clock: ds/dt = 1, s(0) = 0,
/// and no force. Its state comes after the springs' activation, so its
/// offset in the state vector is not the first.
#[derive(Debug)]
struct Clock;

impl Effect for Clock {
    fn name(&self) -> &'static str {
        "test-clock"
    }
    fn description(&self) -> &'static str {
        "a state that counts the time since touch-down"
    }
    fn signature(&self) -> &'static str {
        "a test effect"
    }
    fn params(&self) -> &[ParamSpec] {
        &[]
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            states: true,
            ..Hooks::NONE
        }
    }
    fn states(&self) -> usize {
        1
    }
    fn state_derivatives(&self, _p: &[f64], _snap: &Snapshot<'_>, _own: &Own<'_>, d: &mut [f64]) {
        d[0] = 1.0;
    }
    fn output_names(&self) -> &[&'static str] {
        &["clock_s"]
    }
    fn outputs(&self, _p: &[f64], _snap: &Snapshot<'_>, own: &Own<'_>) -> Vec<(&'static str, f64)> {
        vec![("clock_s", own.state[0])]
    }
}

fn model(springs: Springs) -> (Model, Vec<f64>) {
    let spring = Registry::builtin().get("leg-spring").unwrap();
    let model = Model::new("leg-spring+test-springs", vec![spring, Arc::new(springs)]).unwrap();
    let params = model.defaults();
    (model, params)
}

#[test]
fn two_masses_that_share_one_springs_motion_load_the_ground_as_the_one_does() {
    let (one, p) = model(Springs::single());
    let (two, q) = model(Springs::twin());
    let settings = SimSettings::PRECISE;
    let a = one.simulate(&p, &settings).unwrap();
    let b = two.simulate(&q, &settings).unwrap();
    assert_eq!(a.dynamics().n_bodies(), 1);
    assert_eq!(b.dynamics().n_bodies(), 2);
    assert_eq!(b.dynamics().extra_masses().len(), 2);
    let (ta, tb) = (a.takeoff_time().unwrap(), b.takeoff_time().unwrap());
    assert!((ta - tb).abs() < 1e-7, "take-off {ta} s vs {tb} s");
    // The twins really move apart (else the test would not see their layout).
    let mid = 0.5 * ta;
    let y = b.state_at(mid);
    let (p1, p2) = (
        b.dynamics().extra_body(&y, 0),
        b.dynamics().extra_body(&y, 1),
    );
    let apart = (p1.vel - p2.vel).dot(p1.vel - p2.vel).sqrt();
    assert!(apart > 0.2, "the twins' speeds differ by {apart} m/s only");
    // The mass-weighted centre of the twins is the single mass.
    let single = a.dynamics().extra_body(&a.state_at(mid), 0);
    let centre = 0.3 * p1.pos + 0.7 * p2.pos;
    assert!(
        (centre - single.pos).dot(centre - single.pos).sqrt() < 1e-7,
        "the twins' centre {centre:?} vs the single mass {:?}",
        single.pos
    );
    let peak = (0..=200)
        .map(|i| a.grf_at(ta * i as f64 / 200.0).y)
        .fold(0.0, f64::max);
    assert!(peak > 1_500.0, "a stance to compare: peak {peak} N");
    // Up to the earlier take-off: at take-off the force steps to zero.
    for i in 0..100 {
        let t = ta.min(tb) * i as f64 / 100.0;
        let (fa, fb) = (a.grf_at(t), b.grf_at(t));
        assert!(
            (fa - fb).dot(fa - fb).sqrt() < 1e-6 * peak,
            "t = {t} s: GRF {fa:?} with one mass, {fb:?} with two"
        );
        let (ca, cb) = (a.instant(t).cg, b.instant(t).cg);
        assert!(
            (ca.pos - cb.pos).dot(ca.pos - cb.pos).sqrt() < 1e-8,
            "t = {t} s: c.g. {:?} vs {:?}",
            ca.pos,
            cb.pos
        );
    }
}

#[test]
fn an_effects_internal_state_follows_its_equation_and_reaches_the_leg() {
    for springs in [Springs::single(), Springs::twin()] {
        let n = springs.weights.len();
        let (model, p) = model(springs);
        let model = model.with_effect(Arc::new(Clock)).unwrap();
        let sim = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        let t_end = sim.takeoff_time().unwrap();
        for i in 0..=20 {
            let t = t_end * i as f64 / 20.0;
            let inst = sim.instant(t);
            let s = inst
                .outputs
                .iter()
                .find(|(name, _)| *name == "activation")
                .map(|&(_, v)| v)
                .unwrap();
            // Analytic: s = e^(−t/τ).
            let exact = (-t / TAU).exp();
            assert!(
                (s - exact).abs() < 1e-8,
                "{n} masses, t = {t} s: activation {s} vs e^(-t/tau) = {exact}"
            );
            // Each effect reads its own state: the clock is t.
            let clock: Vec<f64> = inst
                .outputs
                .iter()
                .filter(|(name, _)| *name == "clock_s")
                .map(|&(_, v)| v)
                .collect();
            assert_eq!(clock.len(), 1, "{:?}", inst.outputs);
            assert!(
                (clock[0] - t).abs() < 1e-12,
                "{n} masses: clock {} at t = {t} s",
                clock[0]
            );
        }
        // The push reaches the leg: at touch-down the leg spring is relaxed
        // and the springs unstretched, so the leg force is F0 exactly.
        let f0 = sim.instant(0.0).leg_force_n;
        assert!(
            (f0 - 300.0).abs() < 1e-9,
            "{n} masses: leg force {f0} N at touch-down"
        );
    }
}

#[test]
fn every_built_in_effect_describes_itself_and_states_its_signature() {
    // Source: the contract of `Effect::description` (one paragraph naming
    // the physics) and `Effect::signature` (a clause a diagnosis quotes
    // after "…: "). The paragraph names the effect (the last word of its
    // name: "damping", "shift", "mass", …) and ends a sentence; every effect
    // but the leg spring itself, which no fit lacks, has a clause of at
    // least five words in lower case, and no two effects share either.
    let model = common::all_effects();
    let spec = takeoff_model::DiscoveredSpec {
        variable: takeoff_model::effects::discovered::Variable::Time,
        shape: takeoff_model::effects::discovered::Shape::Linear,
        amplitude: 1.0,
        amplitude_limit: 1e6,
        note: String::new(),
    };
    let discovered: Arc<dyn Effect> = Arc::new(takeoff_model::Discovered::new(spec).unwrap());
    let mut effects: Vec<Arc<dyn Effect>> = model.effects().to_vec();
    effects.push(discovered);
    let (mut descriptions, mut signatures) = (Vec::new(), Vec::new());
    for e in &effects {
        let d = e.description();
        let key = e.name().rsplit('-').next().unwrap();
        assert!(
            d.to_lowercase().contains(key) && d.ends_with('.'),
            "{}'s description does not name it: {d:?}",
            e.name()
        );
        descriptions.push(d);
        let s = e.signature();
        if e.name() == "leg-spring" {
            assert_eq!(s, "");
            continue;
        }
        assert!(
            s.split_whitespace().count() >= 5
                && s.starts_with(|c: char| c.is_lowercase())
                && !s.ends_with('.'),
            "{}'s signature is not a clause: {s:?}",
            e.name()
        );
        signatures.push(s);
    }
    for list in [&descriptions, &signatures] {
        let mut sorted = list.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), list.len(), "{list:?}");
    }
}
