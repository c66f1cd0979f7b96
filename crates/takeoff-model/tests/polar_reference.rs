//! The two-mass model integrated in the paper's polar coordinates (Eqs. 8a–d
//! as derived in docs/physics.md, with r2 read as the swing mass's current
//! radial position r2(t0) + Δq) must match the crate's Cartesian formulation.
//! Two independent derivations of the same mechanics agreeing is the check.

mod common;

use takeoff_model::effects::coupling_force;
use takeoff_model::integrate::{integrate, Limits, Method, OdeSystem};
use takeoff_model::{Dynamics, Model, GRAVITY};

/// State: [r1, ṙ1, α, α̇, Δq, Δq̇, Δs, Δṡ].
struct Polar {
    m1: f64,
    m2: f64,
    k: f64,
    eps_rad: f64,
    l0: f64,
    alpha0: f64,
    r20: f64,
    c: f64,
    d: f64,
    nu: f64,
    /// The event: the vertical GRF (the ground-force criterion) instead of
    /// the leg force (the paper's).
    ground: bool,
}

impl OdeSystem for Polar {
    fn dim(&self) -> usize {
        8
    }
    fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        let [r1, r1d, al, ald, q, qd, s, sd] = [y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]];
        let g = GRAVITY;
        let ell = self.l0 + self.eps_rad * (al - self.alpha0);
        let fq = coupling_force(q, qd, self.c, self.d, self.nu);
        let fs = coupling_force(s, sd, self.c, self.d, self.nu);
        let a = self.r20 + q; // the paper's "r2": current radial position of m2
                              // (8a)
        let r1dd = ald * ald * r1 - self.k / self.m1 * (r1 - ell) - g * al.sin();
        // (8b)
        let aldd = -(a * fs - s * fq) / (self.m1 * r1 * r1) - (2.0 * r1d * ald + g * al.cos()) / r1;
        // (8c)
        let qdd = s * aldd + a * ald * ald + 2.0 * sd * ald + fq / self.m2 - g * al.sin();
        // (8d)
        let sdd = -a * aldd + s * ald * ald - 2.0 * qd * ald + fs / self.m2 - g * al.cos();
        dy.copy_from_slice(&[r1d, r1dd, ald, aldd, qd, qdd, sd, sdd]);
        if !self.ground {
            return self.k * (ell - r1);
        }
        // The GRF is Σ m (p̈ + g ŷ), with the accelerations in the leg frame
        // (docs/physics.md §2.4): p̈1 = (r̈1 − r1 α̇²) e_r + (r1 α̈ + 2 ṙ1 α̇) e_t,
        // p̈2 = (ä − 2ḃα̇ − bα̈ − aα̇²) e_r + (b̈ + 2ȧα̇ + aα̈ − bα̇²) e_t,
        // a = r2(t0) + Δq, b = Δs; the vertical parts of e_r, e_t are
        // sin α, cos α.
        let a1r = r1dd - r1 * ald * ald;
        let a1t = r1 * aldd + 2.0 * r1d * ald;
        let a2r = qdd - 2.0 * sd * ald - s * aldd - a * ald * ald;
        let a2t = sdd + 2.0 * qd * ald + a * aldd - s * ald * ald;
        let (sa, ca) = (al.sin(), al.cos());
        self.m1 * (a1r * sa + a1t * ca + g) + self.m2 * (a2r * sa + a2t * ca + g)
    }
}

#[test]
fn cartesian_model_matches_the_polar_equations_8a_to_8d() {
    // The paper's take-off (the leg force returns to zero) and the
    // ground-force criterion (the vertical GRF does, docs/physics.md §2.6,
    // the default): the polar equations with either event function end
    // where the Cartesian model does.
    let paper = takeoff_model::SimSettings {
        takeoff: takeoff_model::TakeOff::LegForce,
        ..takeoff_model::SimSettings::PRECISE
    };
    let ground = takeoff_model::SimSettings::PRECISE;
    let (t_leg, x_leg) = polar_against_cartesian(&paper, false);
    let (t_ground, x_ground) = polar_against_cartesian(&ground, true);
    // The ground lets go after the leg relaxes (the coupling still presses).
    assert!(t_ground > t_leg, "{t_ground} vs {t_leg}");
    eprintln!("take-off {t_leg} s / {t_ground} s, x_JUMP {x_leg} m / {x_ground} m");
}

/// Integrates the polar equations 8a–d with the event of `settings`'s
/// criterion (`ground`: the vertical GRF) and compares them with the
/// Cartesian model's stance; returns its take-off time and x_JUMP.
fn polar_against_cartesian(settings: &takeoff_model::SimSettings, ground: bool) -> (f64, f64) {
    let model = Model::preset("two-mass").unwrap();
    let mut p = common::paper_params(&model);
    model.set(&mut p, "c", 2e7).unwrap();
    model.set(&mut p, "nu", 3.3).unwrap();
    let get = |n: &str| p[model.index_of(n).unwrap()];
    let (dynamics, y0) = Dynamics::new(model.clone(), p.clone(), false);
    let setup = *dynamics.setup();
    let lambda = get("lambda");
    // Convert the Cartesian touch-down state to polar coordinates.
    let (x1, y1, vx1, vy1) = (y0[0], y0[1], y0[2], y0[3]);
    let r1 = (x1 * x1 + y1 * y1).sqrt();
    let al = y1.atan2(-x1);
    let (er, et) = ((-al.cos(), al.sin()), (al.sin(), al.cos()));
    let r1d = vx1 * er.0 + vy1 * er.1;
    let ald = (vx1 * et.0 + vy1 * et.1) / r1;
    let r20 = lambda * r1;
    // m2 starts at the attachment point: Δq = Δs = 0; rates in the rotating frame.
    let (vx2, vy2) = (y0[6], y0[7]);
    let qd = vx2 * er.0 + vy2 * er.1;
    let sd = vx2 * et.0 + vy2 * et.1 - ald * r20;
    let polar = Polar {
        m1: setup.body_mass,
        m2: dynamics.extra_masses()[0],
        k: get("k"),
        eps_rad: get("eps").to_degrees(),
        l0: setup.leg0,
        alpha0: setup.angle0,
        r20,
        c: get("c"),
        d: get("d"),
        nu: get("nu"),
        ground,
    };
    let yp0 = [r1, r1d, al, ald, 0.0, qd, 0.0, sd];
    let ref_sol = integrate(&polar, 0.0, &yp0, 1.0, Method::PRECISE, &Limits::DEFAULT);
    let cart = model.simulate(&p, settings).unwrap();
    let (tp, tc) = (ref_sol.t_end(), cart.takeoff_time().unwrap());
    assert!((tp - tc).abs() < 1e-9, "take-off {tp} vs {tc}");
    let mut yp = [0.0; 8];
    for i in 0..=100 {
        let t = tc * i as f64 / 100.0;
        ref_sol.state_at(t, &mut yp);
        let yc = cart.state_at(t);
        let (x, y) = (-yp[0] * yp[2].cos(), yp[0] * yp[2].sin());
        assert!(
            (x - yc[0]).abs() < 1e-9 && (y - yc[1]).abs() < 1e-9,
            "m1 at t = {t}"
        );
        // m2 = (r20 + Δq) e_r + Δs e_t
        let (er, et) = ((-yp[2].cos(), yp[2].sin()), (yp[2].sin(), yp[2].cos()));
        let a = r20 + yp[4];
        let (x2, y2) = (a * er.0 + yp[6] * et.0, a * er.1 + yp[6] * et.1);
        assert!(
            (x2 - yc[4]).abs() < 1e-9 && (y2 - yc[5]).abs() < 1e-9,
            "m2 at t = {t}"
        );
    }
    // The GRF's vertical part at the take-off: zero under the ground-force
    // criterion, what the coupling still carries under the paper's.
    let fy = cart.grf_at(tc * (1.0 - 1e-12)).y;
    if ground {
        assert!(fy.abs() < 1e-6, "Fy at take-off {fy}");
    } else {
        // (1.03 N with this elastic coupling; 83 N at the paper's means.)
        assert!(fy > 1.0, "Fy at take-off {fy}");
    }
    (tc, cart.jump_distance().unwrap())
}

#[test]
fn reading_r2_as_a_constant_breaks_energy_conservation() {
    // The trap in the printed equations: with r2 = λ r1(t0) constant in
    // 8b–d, the system loses or gains energy even without dissipation.
    // Demonstrated here so that docs/physics.md's claim is checked.
    struct Literal(Polar);
    impl OdeSystem for Literal {
        fn dim(&self) -> usize {
            8
        }
        fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            let p = &self.0;
            let [r1, r1d, al, ald, q, qd, s, sd] = [y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]];
            let g = GRAVITY;
            let fq = coupling_force(q, qd, p.c, p.d, p.nu);
            let fs = coupling_force(s, sd, p.c, p.d, p.nu);
            let r2 = p.r20; // literal reading
            let r1dd = ald * ald * r1 - p.k / p.m1 * (r1 - p.l0) - g * al.sin();
            let aldd =
                -(r2 * fs - s * fq) / (p.m1 * r1 * r1) - (2.0 * r1d * ald + g * al.cos()) / r1;
            let qdd = s * aldd + r2 * ald * ald + 2.0 * sd * ald + fq / p.m2 - g * al.sin();
            let sdd = -r2 * aldd + s * ald * ald - 2.0 * qd * ald + fs / p.m2 - g * al.cos();
            dy.copy_from_slice(&[r1d, r1dd, ald, aldd, qd, qdd, sd, sdd]);
            p.k * (p.l0 - r1)
        }
    }
    let energy = |p: &Polar, y: &[f64], literal: bool| {
        let [r1, r1d, al, ald, q, qd, s, sd] = [y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]];
        let a = p.r20 + q;
        let _ = literal;
        // Velocity of m2 in the leg frame: (q̇ − s α̇) e_r + (ṡ + a α̇) e_t.
        let v2r = qd - s * ald;
        let v2t = sd + a * ald;
        let y2 = a * al.sin() + s * al.cos();
        let ke =
            0.5 * p.m1 * (r1d * r1d + r1 * r1 * ald * ald) + 0.5 * p.m2 * (v2r * v2r + v2t * v2t);
        let pe = GRAVITY * (p.m1 * r1 * al.sin() + p.m2 * y2)
            + 0.5 * p.k * (p.l0 - r1).powi(2)
            + p.c * (q.abs().powf(p.nu + 1.0) + s.abs().powf(p.nu + 1.0)) / (p.nu + 1.0);
        ke + pe
    };
    // Conservative coupling (d = 0, c > 0) and no lengthening: E must be constant.
    let mk = || Polar {
        m1: 59.1,
        m2: 15.9,
        k: 15_000.0,
        eps_rad: 0.0,
        l0: 1.2,
        alpha0: 65f64.to_radians(),
        r20: 0.3,
        // A linear, undamped coupling (ν = 1): Δ of a few cm.
        c: 2e5,
        d: 0.0,
        nu: 1.0,
        ground: false,
    };
    let al: f64 = 65f64.to_radians();
    let y0 = [
        1.2,
        8.2 * -al.cos(),
        al,
        8.2 * al.sin() / 1.2,
        0.0,
        -2.0,
        0.0,
        -1.0,
    ];
    let lim = Limits::DEFAULT;
    let correct = mk();
    let e0 = energy(&correct, &y0, false);
    let sol = integrate(&correct, 0.0, &y0, 0.05, Method::PRECISE, &lim);
    let drift_correct = (energy(&correct, sol.y_end(), false) - e0).abs() / e0;
    let literal = Literal(mk());
    let sol = integrate(&literal, 0.0, &y0, 0.05, Method::PRECISE, &lim);
    let drift_literal = (energy(&literal.0, sol.y_end(), true) - e0).abs() / e0;
    eprintln!("energy drift over 50 ms: corrected {drift_correct:e}, literal {drift_literal:e}");
    assert!(
        drift_correct < 1e-9,
        "corrected equations drift {drift_correct:e}"
    );
    assert!(
        drift_literal > 1e-5,
        "literal reading drifts only {drift_literal:e}"
    );
}

/// The body mass alone on a leg pinned at the foot, in polar coordinates
/// about the foot: [r, ṙ, α, α̇], position (−r cos α, r sin α). Newton in the
/// rotating frame, written from scratch for this check:
///
///   r̈ = r α̇² + F/m − g sin α,   α̈ = −(2 ṙ α̇ + g cos α)/r,
///
/// with the leg force along the leg F = k Δ + b Δ̇ + k2 max(Δ, 0)²,
/// Δ = ℓ(α) − r, ℓ(α) = ℓ0 + ε (α − α0), Δ̇ = ε α̇ − ṙ (the leg's rest length
/// grows with its angle, Eq. 2; the damper sees the rate of the spring's
/// compression, the stiffening term its compression).
struct PointPolar {
    m: f64,
    k: f64,
    b: f64,
    k2: f64,
    eps_rad: f64,
    l0: f64,
    alpha0: f64,
}

impl PointPolar {
    fn force(&self, y: &[f64]) -> f64 {
        let (r, rd, al, ald) = (y[0], y[1], y[2], y[3]);
        let dr = self.l0 + self.eps_rad * (al - self.alpha0) - r;
        let drd = self.eps_rad * ald - rd;
        self.k * dr + self.b * drd + self.k2 * dr.max(0.0).powi(2)
    }
}

impl OdeSystem for PointPolar {
    fn dim(&self) -> usize {
        4
    }
    fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        let (r, rd, al, ald) = (y[0], y[1], y[2], y[3]);
        let f = self.force(y);
        let g = GRAVITY;
        dy[0] = rd;
        dy[1] = r * ald * ald + f / self.m - g * al.sin();
        dy[2] = ald;
        dy[3] = -(2.0 * rd * ald + g * al.cos()) / r;
        // Take-off: the leg force (and with it the vertical GRF, F sin α)
        // returns to zero.
        f
    }
}

#[test]
fn damping_stiffening_and_lengthening_match_the_polar_equations() {
    // Source: the independent polar equations above. The Cartesian model
    // with leg-spring, leg-lengthening, leg-damping and stiffening-spring
    // (b = 300 N s/m, k2 = 2e5 N/m², ε = 3.36 mm/deg) must give the same
    // stance: the take-off time to 1e-9 s, the body's path to 1e-9 m and the
    // GRF F (−cos α, sin α) to 1e-6 of its peak, each effect alone and all
    // together, at a flat and a steep angle of attack.
    let base = Model::preset("spring-mass-lengthening").unwrap();
    let damping = std::sync::Arc::new(takeoff_model::LegDamping);
    let stiffening = std::sync::Arc::new(takeoff_model::StiffeningSpring);
    let models = [
        base.with_effect(damping.clone()).unwrap(),
        base.with_effect(stiffening.clone()).unwrap(),
        base.with_effect(damping)
            .unwrap()
            .with_effect(stiffening)
            .unwrap(),
    ];
    for model in &models {
        for angle in [58.0, 72.0] {
            let mut p = common::paper_params(model);
            model.set(&mut p, "angle_of_attack_deg", angle).unwrap();
            let value = |n: &str, v: f64| model.index_of(n).map_or(0.0, |_| v);
            let (b, k2) = (value("b", 300.0), value("k2", 2e5));
            if b > 0.0 {
                model.set(&mut p, "b", b).unwrap();
            }
            if k2 > 0.0 {
                model.set(&mut p, "k2", k2).unwrap();
            }
            let get = |n: &str| p[model.index_of(n).unwrap()];
            let (dynamics, y0) = Dynamics::new(model.clone(), p.clone(), false);
            let setup = *dynamics.setup();
            let (x, y, vx, vy) = (y0[0], y0[1], y0[2], y0[3]);
            let r = (x * x + y * y).sqrt();
            let al = y.atan2(-x);
            let (er, et) = ((-al.cos(), al.sin()), (al.sin(), al.cos()));
            let polar = PointPolar {
                m: get("mass_kg"),
                k: get("k"),
                b,
                k2,
                eps_rad: get("eps").to_degrees(),
                l0: setup.leg0,
                alpha0: setup.angle0,
            };
            let yp0 = [r, vx * er.0 + vy * er.1, al, (vx * et.0 + vy * et.1) / r];
            let reference = integrate(&polar, 0.0, &yp0, 1.0, Method::PRECISE, &Limits::DEFAULT);
            let cart = model
                .simulate(&p, &takeoff_model::SimSettings::PRECISE)
                .unwrap();
            let name = format!("{} at {angle} deg", model.name());
            let (tp, tc) = (reference.t_end(), cart.takeoff_time().unwrap());
            assert!((tp - tc).abs() < 1e-9, "{name}: take-off {tp} vs {tc}");
            let mut yp = [0.0; 4];
            let mut peak = 0.0f64;
            let mut worst = 0.0f64;
            for i in 0..=200 {
                let t = tc * i as f64 / 200.0;
                reference.state_at(t, &mut yp);
                let yc = cart.state_at(t);
                let (x, y) = (-yp[0] * yp[2].cos(), yp[0] * yp[2].sin());
                assert!(
                    (x - yc[0]).abs() < 1e-9 && (y - yc[1]).abs() < 1e-9,
                    "{name}: body at t = {t}"
                );
                let f = polar.force(&yp);
                let grf = (-f * yp[2].cos(), f * yp[2].sin());
                let g = cart.grf_at(t);
                peak = peak.max(f.abs());
                worst = worst.max((grf.0 - g.x).abs().max((grf.1 - g.y).abs()));
            }
            assert!(
                worst < 1e-6 * peak,
                "{name}: GRF off by {worst} N of {peak} N"
            );
            // The effects do something: the stance differs from the base
            // model's by more than the tolerance.
            let q: Vec<f64> = base
                .params()
                .iter()
                .map(|s| p[model.index_of(s.name).unwrap()])
                .collect();
            let plain = base.simulate(&q, &takeoff_model::SimSettings::PRECISE);
            let plain = plain.unwrap().takeoff_time().unwrap();
            assert!((plain - tc).abs() > 1e-4, "{name}: {plain} vs {tc}");
        }
    }
}
