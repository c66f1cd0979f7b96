//! The built-ins' kernel of the equations of motion against the hooks'.
//!
//! A model made only of built-in effects is evaluated through their decoded
//! terms (`dynamics/builtin.rs`), any other through the effects' hooks
//! (`dynamics/hooks.rs`); both are the one body of `dynamics/body.rs`,
//! compiled twice. These tests run every preset and every combination of
//! built-in effects through both kernels (the hooks are forced by wrapping
//! each effect in [`Hidden`], which delegates everything but the decoding,
//! just like a user's effect) and require states, GRFs and single
//! evaluations to agree to 1e-11 relative over the stance, the same steps,
//! and the summaries to 1e-6 (see `SUMMARY_TOL`). Since the kernels run the
//! same arithmetic in the same order, they in fact agree bit for bit
//! (`the_kernels_agree_bit_for_bit`); the tolerances are what any future
//! reordering of the built-ins' arithmetic would be held to.

use std::sync::Arc;
use takeoff_model::integrate::OdeSystem;
use takeoff_model::{
    BodySpec, Effect, EnergyTerms, Hooks, Leg, Model, Own, ParamSpec, Pivot, Registry, RestLength,
    Setup, SimSettings, Simulation, Snapshot, TakeOff, Vec2, PRESETS,
};

/// A built-in effect seen as a user's effect: every hook delegated, the
/// decoding hidden (the trait's default, `None`).
#[derive(Debug)]
struct Hidden(Arc<dyn Effect>);

impl Effect for Hidden {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn description(&self) -> &'static str {
        self.0.description()
    }
    fn signature(&self) -> &'static str {
        self.0.signature()
    }
    fn params(&self) -> &[ParamSpec] {
        self.0.params()
    }
    fn hooks(&self) -> Hooks {
        self.0.hooks()
    }
    fn validate(&self, p: &[f64]) -> Result<(), String> {
        self.0.validate(p)
    }
    fn bodies(&self) -> usize {
        self.0.bodies()
    }
    fn body(&self, p: &[f64], index: usize) -> BodySpec {
        self.0.body(p, index)
    }
    fn states(&self) -> usize {
        self.0.states()
    }
    fn initial_states(&self, p: &[f64], setup: &Setup, out: &mut [f64]) {
        self.0.initial_states(p, setup, out)
    }
    fn pivot(&self, p: &[f64], t: f64, pivot: &mut Pivot) {
        self.0.pivot(p, t, pivot)
    }
    fn rest_length(&self, p: &[f64], leg: &Leg, setup: &Setup, rest: &mut RestLength) {
        self.0.rest_length(p, leg, setup, rest)
    }
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        own: &Own<'_>,
        leg_force: &mut f64,
        body_forces: &mut [Vec2],
    ) {
        self.0.forces(p, snap, own, leg_force, body_forces)
    }
    fn state_derivatives(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>, d: &mut [f64]) {
        self.0.state_derivatives(p, snap, own, d)
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>) -> EnergyTerms {
        self.0.energy(p, snap, own)
    }
    fn outputs(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>) -> Vec<(&'static str, f64)> {
        self.0.outputs(p, snap, own)
    }
    fn first_step(&self, p: &[f64]) -> Option<f64> {
        self.0.first_step(p)
    }
    fn output_names(&self) -> &[&'static str] {
        self.0.output_names()
    }
}

/// Relative tolerance of states, forces and single evaluations: rounding,
/// amplified over a stance (most cases agree to 1e-14; a dry-friction
/// coupling, whose force jumps where the displacement changes sign, to
/// ~1e-12).
const TOL: f64 = 1e-11;

/// The same effects, once as built-ins and once hidden.
fn both(names: &[&str]) -> (Model, Model) {
    let reg = Registry::builtin();
    let effects: Vec<Arc<dyn Effect>> = names.iter().map(|n| reg.get(n).unwrap()).collect();
    let hidden: Vec<Arc<dyn Effect>> = effects
        .iter()
        .map(|e| Arc::new(Hidden(e.clone())) as Arc<dyn Effect>)
        .collect();
    let name = names.join("+");
    (
        Model::new(name.clone(), effects).unwrap(),
        Model::new(name, hidden).unwrap(),
    )
}

/// |a − b| ≤ TOL · max(|a|, |b|, floor).
fn close(a: f64, b: f64, floor: f64) -> bool {
    a == b || (a - b).abs() <= TOL * a.abs().max(b.abs()).max(floor)
}

fn assert_close(what: &str, a: f64, b: f64, floor: f64) {
    assert!(
        close(a, b, floor),
        "{what}: fused {a:e} vs generic {b:e} (rel {:e})",
        (a - b).abs() / a.abs().max(b.abs()).max(floor)
    );
}

/// Tolerance of the summary: relative, and 1e-6 s for times.
///
/// The summary's passive phase is bounded by extrema (the passive peak and
/// the trough after it) that a search locates on the GRF. Where a smooth
/// curve peaks or dips is known only to about the square root of the
/// precision of its values, because it is flat there: forces that differ in
/// the 13th digit move those times by up to ~1e-8 s, and the impulse shares
/// measured between them by ~1e-8 relative; with a dry-friction coupling
/// (c > 0, a force that jumps where Δ changes sign) ~1e-7. States and forces
/// are compared to 1e-11 (above); the summary to this.
const SUMMARY_TOL: f64 = 1e-6;

/// Every number in two JSON values, pairwise, to [`SUMMARY_TOL`].
fn assert_json_close(what: &str, a: &serde_json::Value, b: &serde_json::Value) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if what.ends_with(".evaluations") {
                // Checked with the solutions' counts (the event location).
                assert!((x - y).abs() <= 32.0, "{what}: fused {x} vs generic {y}");
                return;
            }
            let scale = if what.ends_with("_s") {
                1.0
            } else {
                x.abs().max(y.abs()).max(1e-9)
            };
            assert!(
                (x - y).abs() <= SUMMARY_TOL * scale,
                "{what}: fused {x:e} vs generic {y:e}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{what}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_json_close(&format!("{what}[{i}]"), u, v);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{what}");
            for (k, u) in x {
                assert_json_close(&format!("{what}.{k}"), u, &y[k]);
            }
        }
        _ => assert_eq!(a, b, "{what}"),
    }
}

/// Simulates both models with `params` and compares everything over the stance.
fn compare(fused: &Model, generic: &Model, params: &[f64], label: &str) {
    let s = SimSettings::DEFAULT;
    let a = fused.simulate(params, &s).unwrap();
    let b = generic.simulate(params, &s).unwrap();
    assert!(
        a.dynamics().uses_fused_path(),
        "{label}: fused path not taken"
    );
    assert!(
        !b.dynamics().uses_fused_path(),
        "{label}: generic path not forced"
    );
    compare_sims(&a, &b, label);
}

fn compare_sims(a: &Simulation, b: &Simulation, label: &str) {
    assert_eq!(
        std::mem::discriminant(a.outcome()),
        std::mem::discriminant(b.outcome()),
        "{label}: {:?} vs {:?}",
        a.outcome(),
        b.outcome()
    );
    assert_close(
        &format!("{label}: end time"),
        a.end_time(),
        b.end_time(),
        0.0,
    );
    assert_eq!(a.solution().steps(), b.solution().steps(), "{label}: steps");
    assert_eq!(
        a.solution().rejected_steps(),
        b.solution().rejected_steps(),
        "{label}: rejected steps"
    );
    // The same steps; only the take-off's location on the last step's
    // interpolant (regula falsi to 1e-14 s, up to 100 iterations) may take
    // more or fewer evaluations when the two paths round differently.
    let (ea, eb) = (a.solution().evaluations(), b.solution().evaluations());
    assert!(ea.abs_diff(eb) <= 32, "{label}: evaluations {ea} vs {eb}");
    // States at 1 kHz and at every step end (m, m/s: floor 1).
    let end = a.end_time().min(b.end_time());
    let mut times: Vec<f64> = (0..=(end * 1e3) as usize)
        .map(|i| i as f64 * 1e-3)
        .collect();
    times.extend(a.solution().step_times().map(|(_, t1)| t1.min(end)));
    let peak = {
        let mut g = vec![Vec2::ZERO; times.len()];
        b.sample_grf(&times, &mut g);
        g.iter().map(|f| f.norm()).fold(1.0, f64::max)
    };
    let (mut ga, mut gb) = (vec![Vec2::ZERO; times.len()], vec![Vec2::ZERO; times.len()]);
    a.sample_grf(&times, &mut ga);
    b.sample_grf(&times, &mut gb);
    for (i, &t) in times.iter().enumerate() {
        let (ya, yb) = (a.state_at(t), b.state_at(t));
        assert_eq!(ya.len(), yb.len());
        for (j, (u, v)) in ya.iter().zip(&yb).enumerate() {
            assert_close(&format!("{label}: y[{j}] at t = {t}"), *u, *v, 1.0);
        }
        assert_close(&format!("{label}: Fx at t = {t}"), ga[i].x, gb[i].x, peak);
        assert_close(&format!("{label}: Fy at t = {t}"), ga[i].y, gb[i].y, peak);
        // Sampling (the integrator's kernel where it applies) against one
        // full evaluation at the same instant.
        let g = a.grf_at(t);
        assert_close(
            &format!("{label}: sampled Fx at t = {t}"),
            ga[i].x,
            g.x,
            peak,
        );
        assert_close(
            &format!("{label}: sampled Fy at t = {t}"),
            ga[i].y,
            g.y,
            peak,
        );
        // One evaluation of each path at the same state: every reported
        // quantity, and the integrator's entry point's derivative.
        let (da, db) = (a.dynamics(), b.dynamics());
        let mut dya = vec![0.0; ya.len()];
        let mut dyb = vec![0.0; ya.len()];
        let mut dyc = vec![0.0; ya.len()];
        let ea = da.evaluate(t, &yb, &mut dya);
        let eb = db.evaluate(t, &yb, &mut dyb);
        let event = da.eval(t, &yb, &mut dyc);
        let f = |x: f64, y: f64, what: &str, floor: f64| {
            assert_close(&format!("{label}: {what} at t = {t}"), x, y, floor)
        };
        for (j, ((u, v), w)) in dya.iter().zip(&dyb).zip(&dyc).enumerate() {
            f(*u, *v, &format!("dy[{j}]"), 1.0);
            f(*w, *v, &format!("eval dy[{j}]"), 1.0);
        }
        // The take-off event: the vertical GRF under the ground-force
        // criterion with an extra mass, else the leg force.
        let expected = match db.takeoff() {
            TakeOff::GroundForce => eb.grf.y,
            TakeOff::LegForce => eb.leg_force,
        };
        f(event, expected, "event", peak);
        f(db.takeoff_event(t, &yb), expected, "takeoff_event", peak);
        f(ea.grf.x, eb.grf.x, "grf.x", peak);
        f(ea.grf.y, eb.grf.y, "grf.y", peak);
        f(ea.leg_force, eb.leg_force, "leg force", peak);
        f(ea.normal_force, eb.normal_force, "normal force", peak);
        f(ea.leg.length, eb.leg.length, "leg length", 1.0);
        f(ea.leg.rate, eb.leg.rate, "leg rate", 1.0);
        f(ea.leg.angle, eb.leg.angle, "leg angle", 1.0);
        f(ea.leg.angle_rate, eb.leg.angle_rate, "leg angle rate", 1.0);
        f(ea.rest.value, eb.rest.value, "rest length", 1.0);
        f(ea.rest.rate, eb.rest.rate, "rest rate", 1.0);
        f(ea.pivot.pos.x, eb.pivot.pos.x, "pivot x", 1.0);
        f(ea.pivot.vel.x, eb.pivot.vel.x, "pivot vx", 1.0);
        f(ea.leg.e_r.x, eb.leg.e_r.x, "e_r.x", 1.0);
        f(ea.leg.e_r.y, eb.leg.e_r.y, "e_r.y", 1.0);
    }
    let sa = serde_json::to_value(a.summary()).unwrap();
    let sb = serde_json::to_value(b.summary()).unwrap();
    assert_json_close(&format!("{label}: summary"), &sa, &sb);
}

fn paper_params(model: &Model) -> Vec<f64> {
    let mut p = model.defaults();
    model.set(&mut p, "k", 15_000.0).unwrap();
    p
}

#[test]
fn every_preset_agrees_with_the_generic_path() {
    for (name, effects) in PRESETS {
        let (fused, generic) = both(effects);
        let p = paper_params(&fused);
        compare(&fused, &generic, &p, name);
        // The presets themselves (built by name) take the fused path.
        let preset = Model::preset(name).unwrap();
        let sim = preset.simulate(&p, &SimSettings::DEFAULT).unwrap();
        assert!(sim.dynamics().uses_fused_path(), "{name}");
    }
}

#[test]
fn presets_agree_across_the_sweep_grid() {
    for (name, effects) in PRESETS {
        let (fused, generic) = both(effects);
        for angle in [40.0, 55.0, 70.0, 85.0] {
            for k in [5_000.0, 20_000.0, 50_000.0] {
                let mut p = fused.defaults();
                fused.set(&mut p, "k", k).unwrap();
                fused.set(&mut p, "angle_of_attack_deg", angle).unwrap();
                compare(&fused, &generic, &p, &format!("{name} {angle}° {k} N/m"));
            }
        }
    }
}

#[test]
fn every_combination_of_built_ins_agrees_with_the_generic_path() {
    let optional = [
        "leg-lengthening",
        "swing-mass",
        "cop-shift",
        "leg-damping",
        "stiffening-spring",
    ];
    for mask in 0..1u32 << optional.len() {
        let mut names = vec!["leg-spring"];
        names.extend(
            optional
                .iter()
                .enumerate()
                .filter(|(i, _)| mask & (1 << i) != 0)
                .map(|(_, n)| *n),
        );
        let (fused, generic) = both(&names);
        let p = paper_params(&fused);
        compare(&fused, &generic, &p, &names.join("+"));
    }
}

#[test]
fn effect_order_and_coupling_exponents_agree() {
    // The leg-force terms are summed in model order; the coupling's |Δ|^ν has
    // three code paths (ν = 3, other integers, real ν) and an elastic part.
    let orders: [&[&str]; 4] = [
        &[
            "stiffening-spring",
            "leg-damping",
            "leg-spring",
            "swing-mass",
        ],
        &[
            "swing-mass",
            "leg-damping",
            "cop-shift",
            "leg-spring",
            "leg-lengthening",
            "stiffening-spring",
        ],
        &["leg-damping", "stiffening-spring", "leg-spring"],
        &[
            "cop-shift",
            "leg-lengthening",
            "swing-mass",
            "leg-spring",
            "stiffening-spring",
            "leg-damping",
        ],
    ];
    for names in orders {
        let (fused, generic) = both(names);
        let p = paper_params(&fused);
        compare(&fused, &generic, &p, &names.join("+"));
    }
    let (fused, generic) = both(&["leg-spring", "leg-lengthening", "swing-mass"]);
    for (c, nu) in [(0.0, 4.0), (5e7, 3.4), (5e7, 3.0), (2e7, 2.0), (1e6, 5.5)] {
        let mut p = paper_params(&fused);
        fused.set(&mut p, "c", c).unwrap();
        fused.set(&mut p, "nu", nu).unwrap();
        compare(&fused, &generic, &p, &format!("two-mass c {c} nu {nu}"));
    }
}

#[test]
fn user_effects_and_energy_tracking_take_the_generic_path() {
    // A model with any effect of unknown kind, or with the energy tracked
    // (which needs every effect's power), is evaluated through the hooks.
    let reg = Registry::builtin();
    let mixed = Model::new(
        "mixed",
        vec![
            reg.get("leg-spring").unwrap(),
            Arc::new(Hidden(reg.get("leg-lengthening").unwrap())),
        ],
    )
    .unwrap();
    let p = paper_params(&mixed);
    let sim = mixed.simulate(&p, &SimSettings::DEFAULT).unwrap();
    assert!(!sim.dynamics().uses_fused_path());
    let preset = Model::preset("two-mass").unwrap();
    let p = paper_params(&preset);
    let sim = preset.simulate(&p, &SimSettings::PRECISE).unwrap();
    assert!(!sim.dynamics().uses_fused_path());
    // And the mixed model is the all-built-in one to 1e-11.
    let (fused, _) = both(&["leg-spring", "leg-lengthening"]);
    let pf = paper_params(&fused);
    let a = fused.simulate(&pf, &SimSettings::DEFAULT).unwrap();
    let b = mixed.simulate(&pf, &SimSettings::DEFAULT).unwrap();
    compare_sims(&a, &b, "leg-spring+hidden leg-lengthening");
}

#[test]
fn the_kernels_agree_bit_for_bit() {
    // The built-ins' kernel and the hooks' run the same arithmetic in the
    // same order: the same steps, states and forces to the last bit, for
    // every preset and every combination of built-ins.
    let optional = [
        "leg-lengthening",
        "swing-mass",
        "cop-shift",
        "leg-damping",
        "stiffening-spring",
    ];
    for mask in 0..1u32 << optional.len() {
        let mut names = vec!["leg-spring"];
        names.extend(
            optional
                .iter()
                .enumerate()
                .filter(|(i, _)| mask & (1 << i) != 0)
                .map(|(_, n)| *n),
        );
        let (fused, generic) = both(&names);
        let p = paper_params(&fused);
        let s = SimSettings::DEFAULT;
        let (a, b) = (
            fused.simulate(&p, &s).unwrap(),
            generic.simulate(&p, &s).unwrap(),
        );
        let label = names.join("+");
        assert!(a.dynamics().uses_fused_path() && !b.dynamics().uses_fused_path());
        assert_eq!(
            a.solution().evaluations(),
            b.solution().evaluations(),
            "{label}"
        );
        assert_eq!(a.end_time().to_bits(), b.end_time().to_bits(), "{label}");
        let times: Vec<f64> = a.solution().step_times().map(|(_, t1)| t1).collect();
        let (mut ga, mut gb) = (vec![Vec2::ZERO; times.len()], vec![Vec2::ZERO; times.len()]);
        a.sample_grf(&times, &mut ga);
        b.sample_grf(&times, &mut gb);
        for (i, &t) in times.iter().enumerate() {
            let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(bits(a.state_at(t)), bits(b.state_at(t)), "{label}: t = {t}");
            assert_eq!(ga[i], gb[i], "{label}: GRF at t = {t}");
        }
    }
}
