//! Physical invariants of the equations of motion: energy, impulse and
//! momentum, time reversal, convergence order, limits between models, and the
//! exact location of take-off. Every expected number states its source.

mod common;

use common::{rel, simulate};
use takeoff_model::integrate::{integrate, Limits, Method, OdeSystem, Stop};
use takeoff_model::{Dynamics, Model, SimSettings, Vec2, GRAVITY};

#[test]
fn spring_mass_conserves_energy_to_1e9() {
    // Source: the spring–mass model (Eq. 5) is conservative; E = ½mv² + mgy + ½kΔr².
    let sim = simulate("spring-mass", &[], &SimSettings::PRECISE);
    assert!(sim.took_off());
    let e0 = sim.dynamics().energy(0.0, sim.solution().y_start());
    let te = sim.takeoff_time().unwrap();
    for i in 0..=50 {
        let t = te * i as f64 / 50.0;
        let (de, w) = sim.energy_balance(t).unwrap();
        assert_eq!(w, 0.0, "no non-conservative work in the spring-mass model");
        assert!(
            de.abs() / e0 < 1e-9,
            "t = {t}: relative energy drift {}",
            de / e0
        );
    }
}

#[test]
fn energy_balance_closes_for_lengthening_and_coupling() {
    // Source: dE/dt = F_leg dℓ/dt (actuated rest length) − d Σ Δ̇²|Δ|^ν
    // (coupling dissipation), derived in docs/physics.md. c > 0 exercises the
    // elastic part of the coupling too.
    for (preset, overrides) in [
        ("spring-mass-lengthening", vec![]),
        ("two-mass", vec![]),
        ("two-mass", vec![("c", 5e7), ("nu", 3.4)]),
    ] {
        let sim = simulate(preset, &overrides, &SimSettings::PRECISE);
        assert!(sim.took_off(), "{preset}");
        let e0 = sim.dynamics().energy(0.0, sim.solution().y_start());
        let te = sim.takeoff_time().unwrap();
        let mut max_work: f64 = 0.0;
        for i in 0..=40 {
            let t = te * i as f64 / 40.0;
            let (de, w) = sim.energy_balance(t).unwrap();
            max_work = max_work.max(w.abs());
            assert!(
                (de - w).abs() / e0 < 1e-7,
                "{preset} {overrides:?} t = {t}: ΔE {de} vs W {w}"
            );
        }
        // The balance is not trivially zero: real work is done.
        assert!(max_work > 10.0, "{preset}: work {max_work} J");
    }
}

#[test]
fn energy_balance_closes_for_the_effects_beyond_the_paper() {
    // Source: as above; damping feeds F_d ṙ, the stiffening spring stores
    // k2 Δr³/3, a moving centre of pressure does the work F_G · ẋ_C.
    let registry = takeoff_model::Registry::builtin();
    for (extra, overrides) in [
        ("leg-damping", vec![("b", 300.0)]),
        ("stiffening-spring", vec![("k2", 8e4)]),
        (
            "cop-shift",
            vec![("cop_shift_m", 0.06), ("cop_shift_time_s", 0.05)],
        ),
    ] {
        let model =
            Model::from_effect_names(&["leg-spring", "leg-lengthening", extra], &registry).unwrap();
        let mut p = common::paper_params(&model);
        for (n, v) in &overrides {
            model.set(&mut p, n, *v).unwrap();
        }
        let sim = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        assert!(sim.took_off(), "{extra}: {:?}", sim.outcome());
        let e0 = sim.dynamics().energy(0.0, sim.solution().y_start());
        let te = sim.takeoff_time().unwrap();
        for i in 0..=40 {
            let t = te * i as f64 / 40.0;
            let (de, w) = sim.energy_balance(t).unwrap();
            assert!(
                (de - w).abs() / e0 < 1e-7,
                "{extra} t = {t}: ΔE {de} vs W {w}"
            );
        }
        // Newton holds with the moving pivot too.
        let j = sim.impulse(0.0, te) - Vec2::new(0.0, 75.0 * GRAVITY * te);
        let dv = sim.final_cg().vel - Vec2::new(8.2, 0.0);
        assert!(
            (j - 75.0 * dv).norm() / sim.impulse(0.0, te).norm() < 1e-9,
            "{extra}"
        );
    }
}

#[test]
fn energy_balance_closes_for_a_swing_mass_on_a_moving_pivot_and_for_a_discovered_force() {
    // Source: as above. The swing mass's couplings store c|Δ|^(ν+1)/(ν+1)
    // and dissipate d Δ̇²|Δ|^ν with Δ measured from the moving pivot C (a
    // displacement taken from the origin instead is wrong once C moves); a
    // discovered force A·g(z) along the leg does the work A g(z) ṙ.
    let registry = takeoff_model::Registry::builtin();
    let moving = Model::from_effect_names(
        &["leg-spring", "leg-lengthening", "swing-mass", "cop-shift"],
        &registry,
    )
    .unwrap();
    let base = Model::from_effect_names(&["leg-spring", "leg-lengthening"], &registry).unwrap();
    let spec = |variable, shape, amplitude| takeoff_model::DiscoveredSpec {
        variable,
        shape,
        amplitude,
        amplitude_limit: 1e7,
        note: String::new(),
    };
    use takeoff_model::effects::discovered::{Shape, Variable};
    let rate = spec(Variable::LegCompressionRate, Shape::Linear, 400.0);
    let bump = spec(
        Variable::Time,
        Shape::Bump {
            centre: 0.05,
            width: 0.02,
        },
        600.0,
    );
    let mut cases = vec![(
        "swing mass, moving pivot",
        moving,
        vec![("cop_shift_m", 0.08)],
    )];
    for (what, s) in [("discovered rate", rate), ("discovered bump", bump)] {
        let effect = std::sync::Arc::new(takeoff_model::Discovered::new(s).unwrap());
        cases.push((what, base.with_effect(effect).unwrap(), vec![]));
    }
    for (what, model, overrides) in cases {
        let mut p = common::paper_params(&model);
        for (n, v) in &overrides {
            model.set(&mut p, n, *v).unwrap();
        }
        let sim = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        assert!(sim.took_off(), "{what}: {:?}", sim.outcome());
        let e0 = sim.dynamics().energy(0.0, sim.solution().y_start());
        let te = sim.takeoff_time().unwrap();
        let mut max_work = 0.0f64;
        for i in 0..=40 {
            let t = te * i as f64 / 40.0;
            let (de, w) = sim.energy_balance(t).unwrap();
            max_work = max_work.max(w.abs());
            assert!(
                (de - w).abs() / e0 < 1e-7,
                "{what} t = {t}: ΔE {de} vs W {w}"
            );
        }
        // The non-conservative work is large enough for the check to see a
        // wrong power (at least 1 J against a tolerance of about 1e-4 J).
        assert!(max_work > 1.0, "{what}: work {max_work} J");
    }
}

#[test]
fn every_effect_names_the_outputs_it_reports_in_order() {
    // Source: the contract of `Effect::output_names`: the names of
    // `Effect::outputs`, in order. Only the swing mass reports (its two
    // displacements); every other built-in effect reports nothing.
    let model = common::all_effects();
    let declared: Vec<&str> = model
        .effects()
        .iter()
        .flat_map(|e| e.output_names().iter().copied())
        .collect();
    assert_eq!(declared, ["swing_dq_m", "swing_ds_m"]);
    let (d, y0) = Dynamics::new(model.clone(), model.defaults(), false);
    let reported: Vec<&str> = d.outputs(0.0, &y0).iter().map(|o| o.0).collect();
    assert_eq!(reported, declared);
    for e in model.effects() {
        if e.name() != "swing-mass" {
            assert!(e.output_names().is_empty(), "{}", e.name());
        }
    }
}

#[test]
fn impulse_equals_momentum_change_for_all_presets() {
    // Source: Newton, ∫(F_G − m g ŷ) dt = m Δv_cg. The GRF is integrated by
    // Gauss–Legendre quadrature on the dense output, independently of the
    // integrator's momentum.
    for preset in ["spring-mass", "spring-mass-lengthening", "two-mass"] {
        let sim = simulate(preset, &[], &SimSettings::PRECISE);
        let te = sim.takeoff_time().unwrap();
        let m = 75.0;
        let j = sim.impulse(0.0, te) - Vec2::new(0.0, m * GRAVITY * te);
        let d0 = sim
            .dynamics()
            .centre_of_gravity(sim.solution().y_start())
            .vel;
        let d1 = sim.final_cg().vel;
        let dp = m * (d1 - d0);
        let scale = sim.impulse(0.0, te).norm();
        assert!((j - dp).norm() / scale < 1e-9, "{preset}: {j:?} vs {dp:?}");
        // And the touch-down momentum is the measured one (8.2, 0) m/s.
        assert!(
            (d0 - Vec2::new(8.2, 0.0)).norm() < 1e-12,
            "{preset}: {d0:?}"
        );
    }
}

#[test]
fn grf_equals_mass_times_acceleration_of_the_dense_solution() {
    // Source: F_G = Σ m_i (a_i + g ŷ), with a_i from central differences of
    // the interpolated velocities; checks the force bookkeeping (normal force
    // from the leg's torque balance, coupling reactions).
    let sim = simulate("two-mass", &[("c", 3e7)], &SimSettings::PRECISE);
    let dynamics = sim.dynamics();
    let m1 = dynamics.setup().body_mass;
    let m2 = dynamics.extra_masses()[0];
    let h = 1e-5;
    for i in 1..50 {
        let t = 0.002 * i as f64;
        let (ya, yb) = (sim.state_at(t - h), sim.state_at(t + h));
        let a1 = Vec2::new(yb[2] - ya[2], yb[3] - ya[3]) * (0.5 / h);
        let a2 = Vec2::new(yb[6] - ya[6], yb[7] - ya[7]) * (0.5 / h);
        let g = Vec2::new(0.0, GRAVITY);
        let from_motion = m1 * (a1 + g) + m2 * (a2 + g);
        let from_forces = sim.grf_at(t);
        assert!(
            (from_motion - from_forces).norm() < 2e-3 * from_forces.norm().max(100.0),
            "t = {t}: {from_motion:?} vs {from_forces:?}"
        );
    }
}

#[test]
fn spring_mass_runs_backwards_to_its_touchdown_state() {
    // Source: the conservative spring–mass equations are time-reversible.
    let sim = simulate("spring-mass", &[], &SimSettings::PRECISE);
    let te = sim.takeoff_time().unwrap();
    let (dynamics, y0) = Dynamics::new(sim.model().clone(), sim.params().to_vec(), false);
    let back = integrate(
        &dynamics,
        te,
        &sim.solution().y_end()[..4],
        0.0,
        Method::PRECISE,
        &Limits::DEFAULT,
    );
    // Backwards the leg force grows from zero and returns to zero at touch-down.
    let t_back = match back.stop() {
        Stop::Event { t } | Stop::Reached { t } => t,
        other => panic!("{other:?}"),
    };
    assert!(t_back.abs() < 1e-9, "ended at {t_back}");
    let mut y = [0.0; 4];
    back.state_at(0.0, &mut y);
    for j in 0..4 {
        assert!(
            (y[j] - y0[j]).abs() < 1e-9,
            "component {j}: {} vs {}",
            y[j],
            y0[j]
        );
    }
}

/// Error at t = 0.08 s of a fixed-step integration against a tight reference.
fn fixed_step_error(preset: &str, method: Method) -> f64 {
    let model = Model::preset(preset).unwrap();
    let p = common::paper_params(&model);
    let (dynamics, y0) = Dynamics::new(model, p, false);
    let lim = Limits::DEFAULT;
    struct NoEvent<'a>(&'a Dynamics);
    impl OdeSystem for NoEvent<'_> {
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            self.0.eval(t, y, dy);
            1.0
        }
    }
    let sys = NoEvent(&dynamics);
    let reference = integrate(&sys, 0.0, &y0, 0.08, Method::PRECISE, &lim);
    let run = integrate(&sys, 0.0, &y0, 0.08, method, &lim);
    run.y_end()
        .iter()
        .zip(reference.y_end())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn integrators_converge_at_their_order() {
    // Source: RK4 is 4th order, Dormand–Prince's propagating formula 5th
    // order (Hairer et al., Sec. II.1 and II.5). Measured (docs/physics.md):
    // RK4 on the two-mass model 3.99, 4.00; DP5 on the spring–mass model with
    // lengthening 5.64 then 4.97 as the step halves (pre-asymptotic above 5).
    let rk4 = |dt| Method::Rk4 { dt };
    let e: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|&dt| fixed_step_error("two-mass", rk4(dt)))
        .collect();
    for w in e.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!((p - 4.0).abs() < 0.15, "rk4 order {p:.3} from {e:?}");
    }
    let dp5 = |dt| Method::FixedDormandPrince { dt };
    let e: Vec<f64> = [8e-3, 4e-3, 2e-3]
        .iter()
        .map(|&dt| fixed_step_error("spring-mass-lengthening", dp5(dt)))
        .collect();
    let (p1, p2) = ((e[0] / e[1]).log2(), (e[1] / e[2]).log2());
    assert!(p1 > 4.7 && p1 < 6.0, "dp5 coarse order {p1:.3} from {e:?}");
    assert!((p2 - 5.0).abs() < 0.3, "dp5 order {p2:.3} from {e:?}");
}

#[test]
fn two_mass_tends_to_spring_mass_lengthening_as_mu_vanishes() {
    // Source: with m2 → 0 the swing mass carries no momentum and the two-mass
    // model reduces to the spring–mass model with leg lengthening (Sec. 3.2).
    // The nonlinear coupling stops a vanishing m2 within Δ ∝ μ^(1/4), so its
    // force peak shrinks like μ^(3/4) (docs/physics.md): μ = 1e-9 puts the
    // GRF difference near 2e-7 of the peak.
    let a = simulate("two-mass", &[("mu", 1e-9)], &SimSettings::PRECISE);
    let b = simulate("spring-mass-lengthening", &[], &SimSettings::PRECISE);
    let (ta, tb) = (a.takeoff_time().unwrap(), b.takeoff_time().unwrap());
    assert!(rel(ta, tb, 0.0) < 1e-6, "contact {ta} vs {tb}");
    let peak = b.summary().peak_force_n;
    for i in 0..130 {
        let t = i as f64 * 1e-3;
        let (fa, fb) = (a.grf_at(t), b.grf_at(t));
        assert!((fa - fb).norm() / peak < 1e-6, "t = {t}: {fa:?} vs {fb:?}");
    }
    let (xa, xb) = (a.jump_distance().unwrap(), b.jump_distance().unwrap());
    assert!(rel(xa, xb, 0.0) < 1e-6, "x_jump {xa} vs {xb}");
}

#[test]
fn take_off_time_of_a_vertical_bounce_is_located_to_1e9_s() {
    // Source: analytic. Vertical landing (α0 = 90°, vx = 0, vy = v0 < 0) on a
    // linear spring: y = r0 − g/ω² (1 − cos ωt) + (v0/ω) sin ωt, so the leg is
    // relaxed again at t_E = (2/ω)(π − atan(|v0| ω / g)), ω² = k/m.
    let (m, k, v0): (f64, f64, f64) = (75.0, 20_000.0, -1.5);
    let sim = simulate(
        "spring-mass",
        &[
            ("angle_of_attack_deg", 90.0),
            ("vx_m_s", 0.0),
            ("vy_m_s", v0),
            ("k", k),
        ],
        &SimSettings::PRECISE,
    );
    let w = (k / m).sqrt();
    let expected = 2.0 / w * (std::f64::consts::PI - (v0.abs() * w / GRAVITY).atan());
    let got = sim.takeoff_time().unwrap();
    assert!(
        (got - expected).abs() < 1e-9,
        "t_E {got} vs analytic {expected}"
    );
    // With the default tolerances the event is still located on the
    // interpolant, far inside a step.
    let coarse = simulate(
        "spring-mass",
        &[
            ("angle_of_attack_deg", 90.0),
            ("vx_m_s", 0.0),
            ("vy_m_s", v0),
            ("k", k),
        ],
        &SimSettings::DEFAULT,
    );
    assert!((coarse.takeoff_time().unwrap() - expected).abs() < 1e-8);
    // Take-off velocity mirrors touch-down: +|v0| up (energy conservation).
    assert!((sim.final_cg().vel.y - v0.abs()).abs() < 1e-9);
}
