//! "Experimental" values from the measured forces alone, as in Table 1's
//! right-hand column: the c.g. path from integrating the GRF twice from the
//! given touch-down state, then the leg length r(t) from the ball of the
//! foot, the leg lengthening ε = (r_E − r0)/(α_E − α0) (Eq. 1–2), the leg
//! shortening Δr(t) = ℓ(α) − r, and the stiffness k = F/Δr at maximum
//! shortening (Eq. 3).

use crate::measurement::Measurement;
use serde::{Deserialize, Serialize};
use takeoff_model::{TouchDown, GRAVITY};

/// Values derived from the measurement and the touch-down state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experimental {
    /// Leg stiffness of Eq. 3: |F_G| at maximum shortening / Δr_MAX (N/m).
    #[serde(rename = "k_N_per_m")]
    pub k_n_per_m: f64,
    /// Leg lengthening constant (m/deg).
    pub eps_m_per_deg: f64,
    /// Maximum leg shortening (m).
    pub dr_max_m: f64,
    /// Leg length at take-off r_E (m).
    pub takeoff_leg_length_m: f64,
    /// Leg angle at take-off α_E (deg).
    pub takeoff_leg_angle_deg: f64,
    /// c.g. velocity at take-off from the integrated GRF [vx, vy] (m/s).
    pub takeoff_velocity_m_s: [f64; 2],
    /// Jump distance of the c.g. parabola from that take-off state (m).
    pub x_jump_m: f64,
    /// Vertical impulse of the passive phase as a share of the stance's (trough window).
    pub passive_phase_impulse_share: Option<f64>,
}

/// One sample of the c.g. path integrated from the measured GRF.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathSample {
    /// Time from touch-down (s).
    pub time_s: f64,
    /// c.g. position from the ball of the foot at touch-down [x, y] (m).
    pub pos_m: [f64; 2],
    /// c.g. velocity [vx, vy] (m/s).
    pub vel_m_s: [f64; 2],
    /// Magnitude of the measured GRF |F_G| (N).
    pub force_n: f64,
}

/// The c.g. path over the contact from integrating the measured GRF twice
/// from the touch-down state (the c.g. starts at r0 from the ball of the
/// foot, at the angle of attack). `None` with fewer than 5 contact samples.
pub fn cg_path(m: &Measurement, td: &TouchDown) -> Option<Vec<PathSample>> {
    let mass = td.mass_kg;
    let a0 = td.angle_of_attack_deg.to_radians();
    let (mut x, mut y) = (-td.leg_length_m * a0.cos(), td.leg_length_m * a0.sin());
    let (mut vx, mut vy) = (td.vx_m_s, td.vy_m_s);
    let idx: Vec<usize> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] >= -1e-12 && m.time_s[i] <= m.contact_time_s + 1e-12)
        .collect();
    if idx.len() < 5 {
        return None;
    }
    let sample = |i: usize, x: f64, y: f64, vx: f64, vy: f64| PathSample {
        time_s: m.time_s[i],
        pos_m: [x, y],
        vel_m_s: [vx, vy],
        force_n: (m.fx_n[i].powi(2) + m.fy_n[i].powi(2)).sqrt(),
    };
    let mut path = Vec::with_capacity(idx.len());
    path.push(sample(idx[0], x, y, vx, vy));
    for w in idx.windows(2) {
        let (i, j) = (w[0], w[1]);
        let dt = m.time_s[j] - m.time_s[i];
        let ax0 = m.fx_n[i] / mass;
        let ay0 = m.fy_n[i] / mass - GRAVITY;
        let ax1 = m.fx_n[j] / mass;
        let ay1 = m.fy_n[j] / mass - GRAVITY;
        let (nvx, nvy) = (vx + 0.5 * dt * (ax0 + ax1), vy + 0.5 * dt * (ay0 + ay1));
        // Position from the trapezoid of the velocity (exact for linear acceleration up to O(dt³)).
        x += dt * vx + dt * dt * (ax0 / 3.0 + ax1 / 6.0);
        y += dt * vy + dt * dt * (ay0 / 3.0 + ay1 / 6.0);
        vx = nvx;
        vy = nvy;
        path.push(sample(j, x, y, vx, vy));
    }
    Some(path)
}

/// Noise of the vertical force from the flight samples (more than 10 ms
/// from the contact), or 0 with fewer than 8: the passive-peak detector then
/// holds to its body-weight rules alone. (The second differences of the raw
/// contact samples are not the noise at 300 Hz, where the signal's curvature
/// dominates them; the diagnosis's own floor needs a fitted model.)
fn noise_sd(m: &Measurement) -> f64 {
    let flight: Vec<f64> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] < -0.01 || m.time_s[i] > m.contact_time_s + 0.01)
        .map(|i| m.fy_n[i])
        .collect();
    if flight.len() >= 8 {
        crate::stats::sd(&flight)
    } else {
        0.0
    }
}

/// Integrates the measured GRF over the contact (trapezoidal rule on the
/// samples between touch-down and the detected take-off).
pub fn derive(m: &Measurement, td: &TouchDown) -> Option<Experimental> {
    let a0 = td.angle_of_attack_deg.to_radians();
    let idx: Vec<usize> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] >= -1e-12 && m.time_s[i] <= m.contact_time_s + 1e-12)
        .collect();
    let samples = cg_path(m, td)?;
    let [vx, vy] = samples.last()?.vel_m_s;
    let path: Vec<(f64, f64, f64, f64)> = samples
        .iter()
        .map(|s| (s.time_s, s.pos_m[0], s.pos_m[1], s.force_n))
        .collect();
    let r0 = td.leg_length_m;
    let (_, xe, ye, _) = *path.last()?;
    let r_e = (xe * xe + ye * ye).sqrt();
    let alpha_e = ye.atan2(-xe);
    let dalpha_deg = (alpha_e - a0).to_degrees();
    let eps = if dalpha_deg.abs() > 1e-6 {
        (r_e - r0) / dalpha_deg
    } else {
        0.0
    };
    let mut best = (0.0, 0.0);
    for &(_, x, y, f) in &path {
        let r = (x * x + y * y).sqrt();
        let alpha = y.atan2(-x);
        let dr = r0 + eps * (alpha - a0).to_degrees() - r;
        if dr > best.0 {
            best = (dr, f);
        }
    }
    let t_flight = (vy + (vy * vy + 2.0 * GRAVITY * ye).max(0.0).sqrt()) / GRAVITY;
    let fy: Vec<f64> = idx.iter().map(|&i| m.fy_n[i]).collect();
    let passive = {
        // The diagnosis's detector, over the first 40% of the contact.
        let search = idx
            .iter()
            .take_while(|&&i| m.time_s[i] <= 0.4 * m.contact_time_s)
            .count();
        crate::stats::measured_passive_peak(&fy, m.dt(), noise_sd(m), m.body_weight(), search)
    }
    .map(|(_, trough)| {
        let part: f64 = fy[..=trough].windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
        let all: f64 = fy.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
        part / all
    });
    Some(Experimental {
        k_n_per_m: if best.0 > 0.0 {
            best.1 / best.0
        } else {
            f64::NAN
        },
        eps_m_per_deg: eps,
        dr_max_m: best.0,
        takeoff_leg_length_m: r_e,
        takeoff_leg_angle_deg: alpha_e.to_degrees(),
        takeoff_velocity_m_s: [vx, vy],
        x_jump_m: xe + vx * t_flight,
        passive_phase_impulse_share: passive,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{record, Recording};
    use takeoff_model::{Model, SimSettings};

    /// A noise-free 1 kHz recording of the spring–mass model at `k`, its
    /// touch-down state and the simulation it was made from.
    fn recorded(k: f64, noise_bw: f64) -> (Measurement, TouchDown, takeoff_model::Simulation) {
        let model = Model::preset("spring-mass").unwrap();
        let mut p = model.defaults();
        model.set(&mut p, "k", k).unwrap();
        let rec = Recording {
            noise_bw,
            ..Recording::new(3)
        };
        let trial = record(&model, &p, &rec).unwrap();
        let sim = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        (
            trial.measurement(p[0], "synthetic"),
            TouchDown::from_slice(&p),
            sim,
        )
    }

    #[test]
    fn the_forces_of_a_linear_spring_give_back_its_stiffness_and_its_path() {
        // Source: the model the record was made from. Integrating its GRF
        // twice from the touch-down state retraces its c.g. path (to the
        // scheme's O(dt²) at 1 kHz); Eq. 3 on that path gives k itself (the
        // force of a linear spring is k Δr); no lengthening (ε = 0); the
        // take-off velocity and the flight parabola are the model's.
        let k = 22_000.0;
        let (m, td, sim) = recorded(k, 0.0);
        let e = derive(&m, &td).unwrap();
        assert!((e.k_n_per_m / k - 1.0).abs() < 0.01, "k {}", e.k_n_per_m);
        assert!(e.eps_m_per_deg.abs() < 2e-4, "eps {}", e.eps_m_per_deg);
        let s = sim.summary();
        assert!(
            (e.dr_max_m / s.dr_max_m - 1.0).abs() < 0.01,
            "{} vs {}",
            e.dr_max_m,
            s.dr_max_m
        );
        let v = sim.final_cg().vel;
        let [vx, vy] = e.takeoff_velocity_m_s;
        assert!(
            (vx - v.x).abs() < 0.02 && (vy - v.y).abs() < 0.02,
            "{vx}, {vy} vs {v:?}"
        );
        let jump = sim.jump_distance().unwrap();
        assert!(
            (e.x_jump_m - jump).abs() < 0.02,
            "x_jump {} vs {jump}",
            e.x_jump_m
        );
        assert!((e.takeoff_leg_length_m - td.leg_length_m).abs() < 0.003);
        // The path itself, sample by sample: it starts from the touch-down
        // state at the first sample of the contact (touch-down falls between
        // samples), so it is compared as displacement from there.
        let path = cg_path(&m, &td).unwrap();
        let (p0, c0) = (path[0].pos_m, sim.instant(path[0].time_s).cg.pos);
        for s in path.iter().step_by(10) {
            let cg = sim.instant(s.time_s).cg.pos;
            let (dx, dy) = (
                s.pos_m[0] - p0[0] - (cg.x - c0.x),
                s.pos_m[1] - p0[1] - (cg.y - c0.y),
            );
            let d = dx.hypot(dy);
            assert!(d < 1e-3, "t = {} s: {d} m off the model's c.g.", s.time_s);
        }
    }

    #[test]
    fn a_passive_peak_is_looked_for_in_the_first_40_percent_of_the_contact() {
        // A 300 N bump followed by a 300 N dip (each 4 ms SD, 8% of the
        // contact apart) on the noise-free spring–mass record: at 15% of
        // the contact it is an impact peak with its dip, and the passive
        // phase's impulse share is reported; the same shape at 70% (after
        // the active peak) is not an impact, and there is none.
        let share_with_bump_at = |at: f64| {
            let (mut m, td, _) = recorded(22_000.0, 0.0);
            let tc = m.contact_time_s;
            let g = |t: f64, c: f64| (-0.5 * ((t - c) / 0.004).powi(2)).exp();
            for (f, &t) in m.fy_n.iter_mut().zip(&m.time_s) {
                if (0.0..=tc).contains(&t) {
                    *f += 300.0 * (g(t, at * tc) - g(t, (at + 0.08) * tc));
                }
            }
            derive(&m, &td).unwrap().passive_phase_impulse_share
        };
        let early = share_with_bump_at(0.15);
        assert!(early.is_some_and(|s| s > 0.0 && s < 0.3), "{early:?}");
        assert_eq!(share_with_bump_at(0.70), None);
    }

    #[test]
    fn the_noise_is_measured_on_the_flight_more_than_10_ms_from_the_contact() {
        // 1% body weight of white noise on a 75 kg record: 7.35 N.
        let (m, _, _) = recorded(22_000.0, 0.01);
        let sd = noise_sd(&m);
        let expected = 0.01 * m.body_weight();
        assert!((sd / expected - 1.0).abs() < 0.2, "{sd} vs {expected} N");
        let (m, _, _) = recorded(22_000.0, 0.0);
        assert!(noise_sd(&m) < 1e-9);
    }

    #[test]
    fn the_path_of_a_linearly_changing_force_is_the_exact_cubic() {
        // Source: by hand: under an acceleration linear in time, a(t) = a0
        // + b t, the c.g. moves exactly as x0 + v0 t + a0 t²/2 + b t³/6, and
        // the scheme's step dt·v + dt²(a_i/3 + a_j/6) is that cubic's step
        // (exact to rounding). Here ax = −20 + 200 t and ay = 10 − 100 t
        // (m/s²) over 0.2 s at 1 kHz, from the touch-down state of
        // TouchDown::PAPER_MEAN.
        let td = TouchDown::PAPER_MEAN;
        let mass = td.mass_kg;
        let time_s: Vec<f64> = (0..260).map(|i| (i as f64 - 10.0) / 1000.0).collect();
        let (ax, bx, ay, by) = (-20.0, 200.0, 10.0, -100.0);
        let m = Measurement {
            fx_n: time_s.iter().map(|t| mass * (ax + bx * t)).collect(),
            fy_n: time_s
                .iter()
                .map(|t| mass * (ay + by * t + takeoff_model::GRAVITY))
                .collect(),
            time_s,
            contact_time_s: 0.2,
            mass_kg: mass,
            checksum: "linear".into(),
        };
        let path = cg_path(&m, &td).unwrap();
        assert_eq!(path.len(), 201);
        let a0 = td.angle_of_attack_deg.to_radians();
        let (x0, y0) = (-td.leg_length_m * a0.cos(), td.leg_length_m * a0.sin());
        for s in &path {
            let t = s.time_s;
            let x = x0 + td.vx_m_s * t + ax * t * t / 2.0 + bx * t.powi(3) / 6.0;
            let y = y0 + td.vy_m_s * t + ay * t * t / 2.0 + by * t.powi(3) / 6.0;
            let (vx, vy) = (
                td.vx_m_s + ax * t + bx * t * t / 2.0,
                td.vy_m_s + ay * t + by * t * t / 2.0,
            );
            assert!(
                (s.pos_m[0] - x).abs() < 1e-9,
                "x at {t} s: {} vs {x}",
                s.pos_m[0]
            );
            assert!(
                (s.pos_m[1] - y).abs() < 1e-9,
                "y at {t} s: {} vs {y}",
                s.pos_m[1]
            );
            assert!((s.vel_m_s[0] - vx).abs() < 1e-9, "vx at {t} s");
            assert!((s.vel_m_s[1] - vy).abs() < 1e-9, "vy at {t} s");
        }
    }
}
