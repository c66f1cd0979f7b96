//! The model's edge cases found by an independent re-implementation
//! (issue 15): a body falling through the ground ahead of the foot, a steep
//! leg's short stance, the accuracy with a non-integer coupling exponent,
//! and when the foot leaves the ground. Each asserts numbers from a stated
//! source: geometry, independent equations, a tight-tolerance reference.

mod common;

use common::{rel, simulate};
use takeoff_model::integrate::{integrate, Limits, Method, OdeSystem, Stop};
use takeoff_model::{Collapse, Model, Outcome, SimSettings, Simulation, TakeOff, Vec2, GRAVITY};

/// The default settings with the paper's take-off criterion (the leg force
/// returns to zero).
const PAPER: SimSettings = SimSettings {
    takeoff: TakeOff::LegForce,
    ..SimSettings::DEFAULT
};

/// The ground-force criterion (docs/physics.md §2.6), the default.
const GROUND: SimSettings = SimSettings::DEFAULT;

/// A reference an order of magnitude tighter than [`Method::PRECISE`].
const TIGHT: SimSettings = SimSettings {
    method: Method::DormandPrince {
        rtol: 1e-13,
        atol: 1e-15,
    },
    ..SimSettings::DEFAULT
};

/// Simulates `preset` from its defaults (not the tests' k = 15 kN/m) with
/// `set` overriding.
fn run(preset: &str, set: &[(&str, f64)], settings: &SimSettings) -> Simulation {
    let model = Model::preset(preset).unwrap();
    let mut p = model.defaults();
    for (n, v) in set {
        model.set(&mut p, n, *v).unwrap();
    }
    model.simulate(&p, settings).unwrap()
}

/// The collapsing body: soft (1 kN/m), slow (3 m/s), falling
/// (−1 m/s), flat (50°), heavy (90 kg).
const FALLING: [(&str, f64); 5] = [
    ("k", 1000.0),
    ("vx_m_s", 3.0),
    ("vy_m_s", -1.0),
    ("angle_of_attack_deg", 50.0),
    ("mass_kg", 90.0),
];

#[test]
fn a_body_falling_through_the_ground_ahead_of_the_foot_collapses() {
    // Source: geometry. The body reaches the ground ahead of the foot with
    // the leg still loaded; before issue 15 the leg angle wrapped from +180°
    // to −180° there, the rest length ℓ(α) dropped by 1.2 m and a take-off
    // was reported at 431.5 ms with the c.g. at −4e-14 m.
    let sim = run("spring-mass-lengthening", &FALLING, &SimSettings::DEFAULT);
    let Outcome::Collapsed { time_s, reason } = *sim.outcome() else {
        panic!("{:?}", sim.outcome());
    };
    assert_eq!(reason, Collapse::BodyOnGround);
    // The step that crossed the ground: the leg angle past 180°, not wrapped,
    // and the leg still pushing (the rest length kept growing with α).
    let end = sim.instant(time_s);
    assert!(end.cg.pos.y <= 0.0, "{}", end.cg.pos.y);
    assert!(
        end.leg_angle_deg > 180.0 && end.leg_angle_deg < 190.0,
        "{}",
        end.leg_angle_deg
    );
    assert!(end.leg_force_n > 1000.0, "{}", end.leg_force_n);
    // The rest length is continuous through the ground: ε (α − α0) with α
    // past 180° (ε = 3.36 mm/deg).
    let l0 = sim.dynamics().setup().leg0;
    let expected = l0 + 3.36e-3 * (end.leg_angle_deg - 50.0);
    assert!(rel(end.rest_length_m, expected, 1.0) < 1e-9);
    // With the swing mass: the paper's criterion collapses the same way
    // (before: "took off" at 843 ms with the c.g. at −0.011 m); the
    // ground-force one sees the ground let go at 25.9 ms while the leg is still being
    // compressed (the swing mass's rebound), which is not a take-off either.
    let two = run("two-mass", &FALLING, &PAPER);
    assert!(
        matches!(
            two.outcome(),
            Outcome::Collapsed {
                reason: Collapse::BodyOnGround,
                ..
            }
        ),
        "{:?}",
        two.outcome()
    );
    let lifted = run("two-mass", &FALLING, &GROUND);
    let Outcome::Collapsed { time_s, reason } = *lifted.outcome() else {
        panic!("{:?}", lifted.outcome());
    };
    assert_eq!(reason, Collapse::FootLifted);
    assert!((time_s - 0.02586).abs() < 1e-4, "{time_s}");
    assert!(lifted.instant(time_s).fy_n.abs() < 1e-6);
}

#[test]
fn no_cell_of_a_soft_slow_grid_takes_off_from_below_the_ground() {
    // Source: geometry and the event's definition. 192 cells of k 1–5 kN/m,
    // vx 2–5 m/s, vy −1–0 m/s, α0 40–70° (90 kg); before issue 15, 27 of
    // the 174 take-offs of spring-mass-lengthening happened on the ground at
    // the wrap of the leg angle (the issue's own grid: 14 of 192 cells).
    // Every take-off now happens above the ground, with the leg angle in
    // (0°, 180°) and the leg force back at zero.
    let (mut took_off, mut collapsed, mut slow) = (0, 0, 0);
    for k in [1000.0, 2000.0, 3000.0, 5000.0] {
        for vx in [2.0, 3.0, 4.0, 5.0] {
            for vy in [-1.0, -0.5, 0.0] {
                for a in [40.0, 50.0, 60.0, 70.0] {
                    let set = [
                        ("k", k),
                        ("vx_m_s", vx),
                        ("vy_m_s", vy),
                        ("angle_of_attack_deg", a),
                        ("mass_kg", 90.0),
                    ];
                    let sim = run("spring-mass-lengthening", &set, &SimSettings::DEFAULT);
                    let label = format!("k {k} vx {vx} vy {vy} a {a}: {:?}", sim.outcome());
                    match sim.outcome() {
                        Outcome::TookOff { time_s } => {
                            took_off += 1;
                            let i = sim.instant(*time_s);
                            assert!(i.cg.pos.y > 0.0, "{label}");
                            assert!(i.leg_angle_deg > 0.0 && i.leg_angle_deg < 180.0, "{label}");
                            let peak = sim.summary().peak_force_n;
                            assert!(i.leg_force_n.abs() < 1e-9 * peak, "{label}");
                        }
                        Outcome::Collapsed { .. } => collapsed += 1,
                        // A soft leg that swings the body round slowly.
                        Outcome::TimeLimit { .. } => slow += 1,
                        other => panic!("{label}: {other:?}"),
                    }
                }
            }
        }
    }
    eprintln!("soft, slow grid: {took_off} took off, {collapsed} collapsed, {slow} time limit");
    assert_eq!(took_off + collapsed + slow, 192);
    assert_eq!((took_off, collapsed, slow), (147, 44, 1));
}

/// The spring–mass model in polar coordinates about the foot: the
/// independent equations of a point mass on a massless spring leg,
/// r̈ = r α̇² + (k/m)(r0 − r) − g sin α, α̈ = −(2 ṙ α̇ + g cos α)/r; the
/// event is the leg force k (r0 − r).
struct PolarSpringMass {
    k_over_m: f64,
    r0: f64,
}

impl OdeSystem for PolarSpringMass {
    fn dim(&self) -> usize {
        4
    }
    fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        let [r, rd, a, ad] = [y[0], y[1], y[2], y[3]];
        dy[0] = rd;
        dy[1] = r * ad * ad + self.k_over_m * (self.r0 - r) - GRAVITY * a.sin();
        dy[2] = ad;
        dy[3] = -(2.0 * rd * ad + GRAVITY * a.cos()) / r;
        self.r0 - r
    }
}

/// The spring–mass take-off time at α0 (deg) from the polar equations, at
/// tight tolerances and with a first step far below the stance.
fn polar_takeoff(alpha0_deg: f64, k: f64, m: f64, r0: f64, vx: f64) -> f64 {
    let a = alpha0_deg.to_radians();
    // e_r = (−cos α, sin α), e_t = (sin α, cos α); v = (vx, 0).
    let (rd, ad) = (-vx * a.cos(), vx * a.sin() / r0);
    let sys = PolarSpringMass {
        k_over_m: k / m,
        r0,
    };
    let lim = Limits {
        max_step: 1e-5,
        ..Limits::DEFAULT
    };
    let sol = integrate(&sys, 0.0, &[r0, rd, a, ad], 1.0, TIGHT.method, &lim);
    let Stop::Event { t } = sol.stop() else {
        panic!("{:?}", sol.stop());
    };
    t
}

#[test]
fn a_steep_legs_short_stance_is_resolved_not_called_never_loaded() {
    // Source: independent equations (the polar spring–mass model above).
    // At α0 ≥ about 88° the stance lasts 3–9 ms, and the first 10 ms step
    // used to swallow it: "never loaded" at 10 ms. The true take-off at 89°
    // is at 6.1238 ms (the independent value: 6.125 ms).
    for (alpha0, expected_ms) in [
        (88.0, 12.2245),
        (89.0, 6.1252),
        (89.5, 3.0642),
        (89.9, 0.6129),
    ] {
        let sim = run(
            "spring-mass",
            &[("angle_of_attack_deg", alpha0)],
            &SimSettings::DEFAULT,
        );
        let t = sim
            .takeoff_time()
            .unwrap_or_else(|| panic!("α0 {alpha0}: {:?}", sim.outcome()));
        let reference = polar_takeoff(alpha0, 14_600.0, 75.0, 1.19, 8.2);
        assert!(
            (t - reference).abs() < 1e-8,
            "α0 {alpha0}: {t} vs {reference}"
        );
        assert!((reference * 1e3 - expected_ms).abs() < 1e-3, "{reference}");
    }
    // A leg that is really never loaded is still called so: the body moves
    // away from the foot at touch-down (vertical leg, upwards).
    let away = run(
        "spring-mass",
        &[
            ("angle_of_attack_deg", 90.0),
            ("vx_m_s", 0.0),
            ("vy_m_s", 1.0),
        ],
        &SimSettings::DEFAULT,
    );
    let Outcome::NeverLoaded { time_s } = *away.outcome() else {
        panic!("{:?}", away.outcome());
    };
    assert!(time_s <= 1e-5, "{time_s}");
}

/// GRF error of `sim` against `reference`: the largest difference over
/// 1 kHz samples as a share of the reference's peak.
fn grf_error(sim: &Simulation, reference: &Simulation) -> f64 {
    let end = reference.end_time().min(sim.end_time());
    let times: Vec<f64> = (0..=(end * 1e3) as usize)
        .map(|i| i as f64 * 1e-3)
        .collect();
    let mut a = vec![Vec2::ZERO; times.len()];
    let mut b = vec![Vec2::ZERO; times.len()];
    sim.sample_grf(&times, &mut a);
    reference.sample_grf(&times, &mut b);
    let peak = b.iter().map(|f| f.norm()).fold(0.0, f64::max);
    a.iter()
        .zip(&b)
        .map(|(x, y)| (*x - *y).norm())
        .fold(0.0, f64::max)
        / peak
}

#[test]
fn the_default_tolerance_gives_the_grf_to_1e6_for_any_coupling_exponent() {
    // Source: the same model at rtol 1e-13, atol 1e-15. Before issue 15 the
    // default gave 9.7e-6 of the peak at ν = 2.25 (2.3e-6 at 2.5 and 2.75)
    // and 69 of these 100 random cases exceeded 1e-6 (worst 1.05e-5):
    // |Δ|^ν is not smooth at touch-down for a non-integer ν. The swing
    // mass's bounded first step (`Effect::first_step`) brings all below.
    for nu in [2.0, 2.25, 2.5, 2.75, 3.0, 3.3, 4.0] {
        let e = grf_error(
            &simulate("two-mass", &[("nu", nu)], &SimSettings::DEFAULT),
            &simulate("two-mass", &[("nu", nu)], &TIGHT),
        );
        assert!(e < 1e-6, "ν {nu}: {e:e}");
    }
    let mut seed: u64 = 12345;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let set = [
            ("nu", 2.0 + 1.3 * rnd()),
            ("k", 10_000.0 + 30_000.0 * rnd()),
            ("angle_of_attack_deg", 55.0 + 15.0 * rnd()),
            ("d", 10f64.powf(6.9 + 1.1 * rnd())),
            ("mu", 0.1 + 0.3 * rnd()),
        ];
        let (a, b) = (
            simulate("two-mass", &set, &SimSettings::DEFAULT),
            simulate("two-mass", &set, &TIGHT),
        );
        assert_eq!(a.took_off(), b.took_off(), "{set:?}");
        if a.took_off() {
            worst = worst.max(grf_error(&a, &b));
        }
    }
    eprintln!("100 random two-mass cases, ν 2–3.3: worst GRF error {worst:.2e} of the peak");
    assert!(worst < 1e-6, "{worst:e}");
}

/// The smallest vertical GRF over the stance, sampled every 0.05 ms (N).
fn min_fy(sim: &Simulation) -> f64 {
    let n = (sim.end_time() / 5e-5) as usize;
    (0..=n)
        .map(|i| sim.grf_at(i as f64 * 5e-5).y)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_foot_leaves_when_the_ground_can_no_longer_push() {
    // Source: the criterion (docs/physics.md §2.6) and the polar equations
    // (`tests/polar_reference.rs` checks the take-off time against them).
    // At the paper's means the paper's criterion ends the two-mass stance
    // at 120.64 ms with the coupling still pressing: Fy 83.2 N, then 0. The
    // ground-force criterion goes on until the vertical GRF reaches zero,
    // 1.40 ms later.
    let paper = simulate("two-mass", &[], &PAPER);
    let ground = simulate("two-mass", &[], &GROUND);
    let (tp, tg) = (
        paper.takeoff_time().unwrap(),
        ground.takeoff_time().unwrap(),
    );
    let before = |s: &Simulation, t: f64| s.grf_at(t * (1.0 - 1e-12));
    assert!((before(&paper, tp).y - 83.16).abs() < 0.01);
    assert!(
        before(&ground, tg).y.abs() < 1e-6,
        "{:?}",
        before(&ground, tg)
    );
    assert!((tg - tp - 1.40e-3).abs() < 0.01e-3, "{tp} {tg}");
    // Continuous: the last 1 kHz sample before take-off and the force at
    // take-off differ by the force's slope times the gap, not by a step.
    let fy = |t: f64| ground.grf_at(t).y;
    let slope = (fy(tg - 1e-4) - fy(tg - 2e-4)) / 1e-4;
    assert!(slope < 0.0);
    assert!(
        (fy(tg - 1e-4) + slope * 1e-4).abs() < 1.0,
        "{}",
        fy(tg - 1e-4)
    );
    // Never negative, at the means and on the Fig. 5 grid's corners; the
    // leg is in tension at the end (the ground lets go after it relaxes),
    // and the distance changes by the last 1.4 ms of push: −1.6 mm.
    assert!(min_fy(&ground) >= -1e-9);
    let end = ground.instant(tg);
    assert!(end.leg_force_n < 0.0, "{}", end.leg_force_n);
    let dx = ground.jump_distance().unwrap() - paper.jump_distance().unwrap();
    assert!(dx.abs() < 5e-3, "{dx}");
    for (k, a) in [
        (5_000.0, 40.0),
        (5_000.0, 85.0),
        (50_000.0, 40.0),
        (50_000.0, 85.0),
    ] {
        let set = [("k", k), ("angle_of_attack_deg", a)];
        let s = simulate("two-mass", &set, &GROUND);
        if let Some(t) = s.takeoff_time() {
            assert!(min_fy(&s) >= -1e-9, "{set:?}");
            assert!(before(&s, t).y.abs() < 1e-6, "{set:?}");
        }
    }
    // Without a swing mass the two criteria are the same (F_G = F_leg e_r),
    // bit for bit.
    for preset in ["spring-mass", "spring-mass-lengthening"] {
        let (a, b) = (
            simulate(preset, &[], &GROUND),
            simulate(preset, &[], &PAPER),
        );
        assert_eq!(
            a.takeoff_time().map(f64::to_bits),
            b.takeoff_time().map(f64::to_bits),
            "{preset}"
        );
    }
}

#[test]
fn a_swing_mass_that_pulls_on_the_ground_in_mid_stance_lifts_the_foot() {
    // Source: the criterion. A slow, flat two-mass stance whose swing mass
    // rebounds after the impact: under the paper's criterion the GRF pulls
    // on the ground (−27.1 N at 20.2 ms) while the leg is still being
    // compressed; the ground cannot pull, so the foot leaves there, which is
    // a failed stance, not a take-off.
    let set = [
        ("vx_m_s", 0.700_175_136_913_904_4),
        ("vy_m_s", -1.237_126_856_235_408_7),
        ("angle_of_attack_deg", 60.016_189_950_854_624),
        ("k", 21_067.864_244_746_29),
        ("eps", 0.002_657_421_676_011_034_6),
        ("mu", 0.274_747_815_678_047_6),
        ("d", 60_724_217.632_707_41),
    ];
    let paper = run("two-mass", &set, &PAPER);
    assert!(paper.took_off());
    let m = min_fy(&paper);
    assert!((m + 27.1).abs() < 0.5, "{m}");
    let ground = run("two-mass", &set, &GROUND);
    let Outcome::Collapsed { time_s, reason } = *ground.outcome() else {
        panic!("{:?}", ground.outcome());
    };
    assert_eq!(reason, Collapse::FootLifted);
    assert!((time_s - 0.019084).abs() < 1e-5, "{time_s}");
    assert!(min_fy(&ground) >= -1e-9);
}

/// The jump at take-off of the default two-mass stance at the paper's means,
/// and the take-off time.
fn takeoff_step() -> (Simulation, f64, Vec2) {
    let s = simulate("two-mass", &[], &GROUND);
    let tg = s.takeoff_time().unwrap();
    let end = s.grf_at(tg);
    (s, tg, end)
}

#[test]
fn a_force_step_is_recorded_through_a_box_one_period_wide() {
    // Source: the formula of docs/physics.md §4.3, by hand. At 1 kHz a
    // sample a fraction u of a period after a step holds the share
    // u + 1/2 of its window after the step (between −1/2 and +1/2).
    let period = 1e-3;
    let (s, tg, end) = takeoff_step();
    // The pinned foot's horizontal force at take-off (physics §2.6), Fy 0.
    assert!((end.x + 196.0).abs() < 1.0, "{end:?}");
    assert!(end.y.abs() < 1e-6, "{end:?}");
    assert_eq!(s.steps(), vec![(tg, -end)]);
    let us = [-0.6, -0.4, -0.1, 0.0, 0.1, 0.4, 0.6];
    let times: Vec<f64> = us.iter().map(|u| tg + u * period).collect();
    let mut rec = vec![Vec2::ZERO; times.len()];
    s.sample_record(&times, period, &mut rec);
    // In contact: the force, less the share of the window after take-off
    // times the force it ends with; after: the share before it.
    let expected = [
        s.grf_at(times[0]).x,
        s.grf_at(times[1]).x - 0.1 * end.x,
        s.grf_at(times[2]).x - 0.4 * end.x,
        0.5 * end.x,
        0.4 * end.x,
        0.1 * end.x,
        0.0,
    ];
    for ((u, r), e) in us.iter().zip(&rec).zip(expected) {
        assert!((r.x - e).abs() < 1e-9, "u = {u}: {} vs {e}", r.x);
    }
    // A leg damper steps at touch-down: the sample 0.3 of a period before it
    // holds 0.2 of the jump, the one 0.2 after it misses 0.3 of it.
    let d = simulate("spring-mass", &[], &GROUND);
    let m = Model::preset("spring-mass")
        .unwrap()
        .with_effect(std::sync::Arc::new(takeoff_model::LegDamping))
        .unwrap();
    let mut p = m.defaults();
    m.set(&mut p, "b", 1500.0).unwrap();
    let damped = m.simulate(&p, &GROUND).unwrap();
    let j0 = damped.grf_at(0.0);
    assert!(j0.norm() > 1000.0, "{j0:?}");
    let times = [-0.3 * period, 0.2 * period, 0.0];
    let mut rec = [Vec2::ZERO; 3];
    damped.sample_record(&times, period, &mut rec);
    assert!((rec[0] - j0 * 0.2).norm() < 1e-9, "{:?}", rec[0]);
    let f = damped.grf_at(times[1]);
    assert!((rec[1] - (f - j0 * 0.3)).norm() < 1e-9, "{:?}", rec[1]);
    // A sample at the instant of touch-down holds half the jump (the point
    // sample there is already in contact).
    assert!((rec[2] - j0 * 0.5).norm() < 1e-9, "{:?}", rec[2]);
    // A period that is not positive and finite samples points, also at the
    // step (no box of zero, negative, infinite or undefined width).
    let (s, tg, _) = takeoff_step();
    let times: Vec<f64> = (0..9).map(|i| tg + (i as f64 - 4.0) * 2e-4).collect();
    let mut point = vec![Vec2::ZERO; times.len()];
    s.sample_grf(&times, &mut point);
    for bad in [0.0, -1e-3, f64::INFINITY, f64::NAN] {
        let mut rec = vec![Vec2::ZERO; times.len()];
        s.sample_record(&times, bad, &mut rec);
        assert_eq!(rec, point, "period {bad}");
    }
    // Without a step the record is the point sample, bit for bit.
    assert!(d.steps().is_empty(), "{:?}", d.steps());
    let times: Vec<f64> = (0..300).map(|i| i as f64 * period - 0.01).collect();
    let (mut a, mut b) = (vec![Vec2::ZERO; 300], vec![Vec2::ZERO; 300]);
    d.sample_grf(&times, &mut a);
    d.sample_record(&times, period, &mut b);
    assert_eq!(a, b);
}

#[test]
fn the_record_of_a_step_is_continuous_in_the_take_off_time() {
    // Source: the formula (docs/physics.md §4.3). Sliding a 1 kHz sample
    // grid across the take-off in 1 µs steps, a point sample switches the
    // whole −196 N step at once; the record changes by at most the step's
    // share of a microsecond (0.2 N) plus the force's slope times it.
    let period = 1e-3;
    let (s, tg, _) = takeoff_step();
    let grid = |shift: f64| -> Vec<f64> {
        (0..5)
            .map(|i| tg - 2.0 * period + i as f64 * period + shift)
            .collect()
    };
    let (mut worst_point, mut worst_record) = (0.0f64, 0.0f64);
    let mut last: Option<(Vec<Vec2>, Vec<Vec2>)> = None;
    for k in 0..=1000 {
        let times = grid(k as f64 * 1e-6);
        let (mut a, mut b) = (vec![Vec2::ZERO; 5], vec![Vec2::ZERO; 5]);
        s.sample_grf(&times, &mut a);
        s.sample_record(&times, period, &mut b);
        if let Some((pa, pb)) = &last {
            for i in 0..5 {
                worst_point = worst_point.max((a[i] - pa[i]).norm());
                worst_record = worst_record.max((b[i] - pb[i]).norm());
            }
        }
        last = Some((a, b));
    }
    assert!(worst_point > 190.0, "{worst_point}");
    assert!(worst_record < 0.5, "{worst_record}");
}
