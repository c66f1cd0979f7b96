//! Physical constants pinned to their sourced literal values, and analytic
//! checks that use the literal, never the crate's own constant: a wrong
//! constant stays self-consistent inside the crate (every invariant that
//! takes g from `GRAVITY` still holds), so only a test that knows the value
//! independently can catch it.

mod common;

use common::simulate;
use takeoff_model::{SimSettings, Vec2, GRAVITY};

/// Standard acceleration of gravity, m/s², exact by definition (3rd CGPM,
/// 1901; ISO 80000-3:2019, item 3-9.a "standard acceleration of free fall").
const STANDARD_GRAVITY: f64 = 9.806_65;

#[test]
fn gravity_is_the_standard_acceleration_of_free_fall() {
    // Not 9.81 (a rounding), not 9.8: the value the paper's era and ISO use.
    assert_eq!(
        GRAVITY, STANDARD_GRAVITY,
        "GRAVITY must be standard gravity 9.80665 m/s^2 (ISO 80000-3), not {GRAVITY}"
    );
}

#[test]
fn the_flight_after_take_off_falls_with_standard_gravity() {
    // Source: ballistics with g = 9.80665 m/s² from the take-off state:
    // t = (vy + sqrt(vy² + 2 g y)) / g, x_JUMP = x + vx t. The model's
    // jump distance must be that flight, with the literal g.
    for preset in ["spring-mass", "spring-mass-lengthening", "two-mass"] {
        let sim = simulate(preset, &[], &SimSettings::DEFAULT);
        let cg = sim.final_cg();
        let (y, vy) = (cg.pos.y, cg.vel.y);
        let t = (vy + (vy * vy + 2.0 * STANDARD_GRAVITY * y).sqrt()) / STANDARD_GRAVITY;
        let expected = cg.pos.x + cg.vel.x * t;
        let got = sim.jump_distance().unwrap();
        // 9.81 instead of 9.80665 moves a 5.8 m jump by about 1 mm (2e-4).
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{preset}: x_JUMP {got} m, ballistics with g = 9.80665 m/s^2 give {expected} m"
        );
    }
}

#[test]
fn the_stance_impulse_balances_the_weight_at_standard_gravity() {
    // Source: Newton, ∫(F_G − m g ŷ) dt = m Δv, with the literal g: the
    // weight's impulse over a 0.12 s stance of 75 kg is 88.26 N s; with 9.81
    // it would be 0.03 N s more, 300 times the quadrature's error here.
    for preset in ["spring-mass", "two-mass"] {
        let sim = simulate(preset, &[], &SimSettings::PRECISE);
        let te = sim.takeoff_time().unwrap();
        let m = 75.0;
        let v0 = sim
            .dynamics()
            .centre_of_gravity(sim.solution().y_start())
            .vel;
        let dp = m * (sim.final_cg().vel - v0);
        let j = sim.impulse(0.0, te) - Vec2::new(0.0, m * STANDARD_GRAVITY * te);
        assert!(
            (j - dp).norm() < 1e-4,
            "{preset}: impulse minus weight {j:?} N s, momentum change {dp:?} N s"
        );
    }
}
