//! The summary of a simulated take-off: the numbers the paper reports
//! (contact time, take-off state, x_JUMP, Δr_MAX, F_MAX, the passive peak and
//! its impulse share), found on the dense solution: a scan of every step's
//! midpoint and end brackets each maximum, Brent's method refines it.

use crate::dynamics::Eval;
use crate::effect::Point;
use crate::integrate::MAX_DIM;
use crate::outcome::Outcome;
use crate::signal::{brent_max, passive_phase_with};
use crate::simulate::Simulation;
use crate::vec2::Vec2;
use serde::Serialize;

/// Summary of a take-off, the numbers the paper reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// How the stance ended.
    pub outcome: Outcome,
    /// True when the jumper took off.
    pub took_off: bool,
    /// Contact time (s).
    pub contact_time_s: Option<f64>,
    /// Whole-body c.g. velocity at take-off [vx, vy] (m/s).
    pub takeoff_velocity_m_s: Option<[f64; 2]>,
    /// Take-off speed (m/s).
    pub takeoff_speed_m_s: Option<f64>,
    /// Take-off angle above the horizontal (deg).
    pub takeoff_angle_deg: Option<f64>,
    /// c.g. height at take-off (m).
    pub takeoff_height_m: Option<f64>,
    /// Leg angle at take-off α_E (deg).
    pub takeoff_leg_angle_deg: Option<f64>,
    /// c.g. distance from the foot at take-off, r_E (m).
    pub takeoff_leg_length_m: Option<f64>,
    /// Jump distance x_JUMP: where the c.g.'s ballistic path meets y = 0 (m, from the ball of the foot).
    pub x_jump_m: Option<f64>,
    /// Maximum leg shortening Δr_MAX (m).
    pub dr_max_m: f64,
    /// Time of Δr_MAX (s).
    pub dr_max_time_s: f64,
    /// Active peak of the resultant GRF |F_G|, after the passive phase (N).
    #[serde(rename = "f_max_N")]
    pub f_max_n: f64,
    /// Time of the active peak (s).
    pub f_max_time_s: f64,
    /// Largest resultant GRF over the whole stance (N).
    #[serde(rename = "peak_force_N")]
    pub peak_force_n: f64,
    /// Largest vertical GRF (N).
    #[serde(rename = "fy_max_N")]
    pub fy_max_n: f64,
    /// Passive (impact) peak of Fy, if the force has one (N).
    #[serde(rename = "passive_peak_N")]
    pub passive_peak_n: Option<f64>,
    /// Its time (s).
    pub passive_peak_time_s: Option<f64>,
    /// End of the passive phase: the trough of Fy after the passive peak (s).
    pub passive_end_time_s: Option<f64>,
    /// The passive impact's share of the stance's vertical impulse: the
    /// impulse of the passive peak above the rising active force, taken as
    /// the straight line from touch-down to the trough that ends the passive
    /// phase, over the whole vertical impulse (the paper's "about 25% of the
    /// total momentum", Sec. 1).
    pub passive_impulse_share: Option<f64>,
    /// The whole vertical impulse from touch-down to that trough as a share
    /// of the stance's (the passive *phase*, active force included).
    pub passive_phase_impulse_share: Option<f64>,
    /// Impulse of the GRF over the stance [x, y] (N s), from the momentum
    /// change (∫F dt = m Δv_cg + m g t_c ŷ).
    #[serde(rename = "impulse_N_s")]
    pub impulse_n_s: [f64; 2],
    /// Stiffness of paper Eq. 3: |F_G| at the instant of Δr_MAX divided by Δr_MAX (N/m).
    #[serde(rename = "stiffness_eq3_N_per_m")]
    pub stiffness_eq3_n_per_m: f64,
    /// Accepted integration steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

impl Simulation {
    /// Evaluations along increasing times, stepping through the solution
    /// instead of searching it for every time (the same states as
    /// [`Simulation::state_at`]).
    fn cursor(&self) -> Cursor<'_> {
        Cursor { sim: self, step: 0 }
    }

    /// The stance evaluated at touch-down and at every step's midpoint and end
    /// (which bracket the extrema of the smooth signals), once for all the
    /// maxima of the summary.
    fn scan(&self) -> Scan {
        let steps = self.solution().steps();
        let mut scan = Scan::with_capacity(2 * steps + 1);
        let mut cursor = self.cursor();
        scan.push(0.0, &cursor.eval(0.0));
        for (t0, t1) in self.solution().step_times() {
            for t in [0.5 * (t0 + t1), t1] {
                scan.push(t, &cursor.eval(t));
            }
        }
        scan
    }

    /// Where the maximum of `values` (sampled at `scan.t`) over [a, b] lies:
    /// the scan points either side of the largest one in the range, or
    /// `None` when no scan point falls in it.
    fn bracket(scan: &Scan, values: &[f64], a: f64, b: f64) -> Option<(f64, f64)> {
        let first = scan.t.iter().position(|&t| t >= a)?;
        let last = scan.t.iter().rposition(|&t| t <= b)?;
        if first > last {
            return None;
        }
        let mut best = first;
        for i in first..=last {
            if values[i] > values[best] {
                best = i;
            }
        }
        Some((
            scan.t[best.saturating_sub(1).max(first)],
            scan.t[(best + 1).min(last)],
        ))
    }

    /// Maximum of `f(instant eval)` over [a, b]: the largest scan point,
    /// refined by Brent's method between its neighbours.
    fn maximum(
        &self,
        scan: &Scan,
        values: &[f64],
        a: f64,
        b: f64,
        f: impl Fn(&Eval) -> f64,
    ) -> (f64, f64) {
        match Self::bracket(scan, values, a, b) {
            Some((lo, hi)) => brent_max(|t| f(&self.eval_at(t).0), lo, hi, 1e-10),
            None => {
                let t = 0.5 * (a + b);
                (t, f(&self.eval_at(t).0))
            }
        }
    }

    /// The maximum leg shortening (time, Δr_MAX).
    pub fn max_shortening(&self) -> (f64, f64) {
        let scan = self.scan();
        self.maximum(
            &scan,
            &scan.shortening,
            0.0,
            self.solution().t_end(),
            shortening,
        )
    }

    /// The passive-phase window of Fy as sample indices on its 0.25 ms grid
    /// (peak, trough), with the grid step and its last index.
    fn passive_samples(&self) -> Option<(usize, usize, f64, usize)> {
        let end = self.solution().t_end().min(0.08);
        let dt = 2.5e-4;
        let n = (end / dt) as usize;
        if n < 8 {
            return None;
        }
        let mut cursor = self.cursor();
        let (ip, it) = passive_phase_with(n + 1, |i| cursor.eval(i as f64 * dt).grf.y)?;
        Some((ip, it, dt, n))
    }

    /// Refines a passive-phase sample index `i` to the extremum of `sign · Fy`.
    fn passive_refine(&self, i: usize, dt: f64, n: usize, sign: f64) -> (f64, f64) {
        brent_max(
            |t| sign * self.eval_at(t).0.grf.y,
            i.saturating_sub(1) as f64 * dt,
            (i + 1).min(n) as f64 * dt,
            1e-10,
        )
    }

    /// The passive phase of Fy: (peak time, peak force, trough time), if the
    /// vertical force has an impact peak followed by a dip within 80 ms.
    pub fn passive_phase(&self) -> Option<(f64, f64, f64)> {
        let (ip, it, dt, n) = self.passive_samples()?;
        let (tp, fp) = self.passive_refine(ip, dt, n, 1.0);
        let (tt, _) = self.passive_refine(it, dt, n, -1.0);
        Some((tp, fp, tt))
    }

    /// Impulse of the GRF from touch-down to `t` (N s), from the momentum the
    /// integration carries: ∫F dt = m Δv_cg + m g t ŷ (Newton). Exact for the
    /// integrated motion and free, where [`Simulation::impulse`] integrates
    /// the force independently by quadrature.
    fn momentum_impulse(&self, t: f64, cg: Point) -> Vec2 {
        let setup = self.dynamics().setup();
        let v0 = self
            .dynamics()
            .centre_of_gravity(self.solution().y_start())
            .vel;
        setup.mass * (cg.vel - v0) + Vec2::new(0.0, setup.mass * setup.gravity * t)
    }

    /// The numbers a parameter sweep maps, computed as [`Simulation::summary`]
    /// computes them (bit for bit) but without the rest of the summary:
    /// (x_JUMP, Δr_MAX, F_MAX, contact time).
    pub(crate) fn sweep_numbers(&self) -> (Option<f64>, f64, f64, Option<f64>) {
        let end = self.solution().t_end();
        let scan = self.scan();
        let (_, dr_max) = self.maximum(&scan, &scan.shortening, 0.0, end, shortening);
        let active_from = self
            .passive_samples()
            .map(|(_, it, dt, n)| self.passive_refine(it, dt, n, -1.0).0)
            .unwrap_or(0.0);
        let (_, f_max) = self.maximum(&scan, &scan.force, active_from, end, force);
        (
            self.jump_distance(),
            dr_max,
            f_max,
            self.took_off().then_some(end),
        )
    }

    /// The summary of the take-off.
    pub fn summary(&self) -> Summary {
        let end = self.solution().t_end();
        let took_off = self.took_off();
        let cg = self.final_cg();
        let scan = self.scan();
        let (t_dr, dr_max) = self.maximum(&scan, &scan.shortening, 0.0, end, shortening);
        let passive = self.passive_phase();
        let active_from = passive.map(|p| p.2).unwrap_or(0.0);
        let (t_f, f_max) = self.maximum(&scan, &scan.force, active_from, end, force);
        // The overall peak is the active one whenever both searches start
        // from the same bracket (the refinement is deterministic).
        let peak_force = if Self::bracket(&scan, &scan.force, 0.0, end)
            == Self::bracket(&scan, &scan.force, active_from, end)
        {
            f_max
        } else {
            self.maximum(&scan, &scan.force, 0.0, end, force).1
        };
        let (_, fy_max) = self.maximum(&scan, &scan.fy, 0.0, end, |e| e.grf.y);
        let impulse = self.momentum_impulse(end, cg);
        let phase_impulse = passive.map(|(_, _, tt)| {
            let mut y = [0.0; MAX_DIM];
            let n = self.solution().dim();
            self.solution().state_at(tt, &mut y[..n]);
            let cg_tt = self.dynamics().centre_of_gravity(&y[..n]);
            (tt, self.momentum_impulse(tt, cg_tt).y)
        });
        let passive_phase_share = phase_impulse.map(|(_, j)| j / impulse.y);
        // The peak above the straight line from (0, 0) to (t_trough, Fy(t_trough)).
        let passive_share =
            phase_impulse.map(|(tt, j)| (j - 0.5 * tt * self.eval_at(tt).0.grf.y) / impulse.y);
        let f_at_dr = self.eval_at(t_dr).0.grf.norm();
        let end_eval = self.eval_at(end).0;
        let speed = cg.vel.norm();
        Summary {
            outcome: self.outcome().clone(),
            took_off,
            contact_time_s: took_off.then_some(end),
            takeoff_velocity_m_s: took_off.then_some([cg.vel.x, cg.vel.y]),
            takeoff_speed_m_s: took_off.then_some(speed),
            takeoff_angle_deg: took_off.then(|| cg.vel.y.atan2(cg.vel.x).to_degrees()),
            takeoff_height_m: took_off.then_some(cg.pos.y),
            takeoff_leg_angle_deg: took_off.then(|| end_eval.leg.angle.to_degrees()),
            takeoff_leg_length_m: took_off.then(|| (cg.pos - end_eval.pivot.pos).norm()),
            x_jump_m: self.jump_distance(),
            dr_max_m: dr_max,
            dr_max_time_s: t_dr,
            f_max_n: f_max,
            f_max_time_s: t_f,
            peak_force_n: peak_force,
            fy_max_n: fy_max,
            passive_peak_n: passive.map(|p| p.1),
            passive_peak_time_s: passive.map(|p| p.0),
            passive_end_time_s: passive.map(|p| p.2),
            passive_impulse_share: passive_share,
            passive_phase_impulse_share: passive_phase_share,
            impulse_n_s: [impulse.x, impulse.y],
            stiffness_eq3_n_per_m: if dr_max > 0.0 {
                f_at_dr / dr_max
            } else {
                f64::NAN
            },
            steps: self.solution().steps(),
            evaluations: self.solution().evaluations(),
        }
    }
}

/// Leg shortening Δr = ℓ − r of an evaluation.
fn shortening(e: &Eval) -> f64 {
    e.rest.value - e.leg.length
}

/// Resultant ground reaction force |F_G| of an evaluation.
fn force(e: &Eval) -> f64 {
    e.grf.norm()
}

/// The quantities the summary takes maxima of, at the scan times.
struct Scan {
    t: Vec<f64>,
    shortening: Vec<f64>,
    force: Vec<f64>,
    fy: Vec<f64>,
}

impl Scan {
    fn with_capacity(n: usize) -> Scan {
        Scan {
            t: Vec::with_capacity(n),
            shortening: Vec::with_capacity(n),
            force: Vec::with_capacity(n),
            fy: Vec::with_capacity(n),
        }
    }
    fn push(&mut self, t: f64, e: &Eval) {
        self.t.push(t);
        self.shortening.push(shortening(e));
        self.force.push(force(e));
        self.fy.push(e.grf.y);
    }
}

/// See [`Simulation::cursor`].
struct Cursor<'a> {
    sim: &'a Simulation,
    step: usize,
}

impl Cursor<'_> {
    /// The evaluation at `t`, which must not precede the previous call's.
    fn eval(&mut self, t: f64) -> Eval {
        let sol = self.sim.solution();
        let steps = sol.steps();
        if steps == 0 {
            return self.sim.eval_at(t).0;
        }
        let t = t.clamp(sol.t_start(), sol.t_end());
        while self.step + 1 < steps && sol.step_start(self.step + 1) <= t {
            self.step += 1;
        }
        let n = sol.dim();
        let (mut y, mut dy) = ([0.0; MAX_DIM], [0.0; MAX_DIM]);
        sol.state_in_step(self.step, t, &mut y[..n]);
        self.sim.dynamics().evaluate(t, &y[..n], &mut dy[..n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Model, SimSettings};

    fn two_mass(k: f64, angle: f64) -> Simulation {
        let model = Model::preset("two-mass").unwrap();
        let mut p = model.defaults();
        model.set(&mut p, "k", k).unwrap();
        model.set(&mut p, "angle_of_attack_deg", angle).unwrap();
        model.simulate(&p, &SimSettings::DEFAULT).unwrap()
    }

    #[test]
    fn sweep_numbers_are_the_summary_numbers_bit_for_bit() {
        // A cell with a passive phase and one without (a stiff, steep leg).
        for (k, angle) in [(15_000.0, 65.0), (50_000.0, 85.0), (5_000.0, 40.0)] {
            let sim = two_mass(k, angle);
            let s = sim.summary();
            let (x, dr, f, tc) = sim.sweep_numbers();
            assert_eq!(x.map(f64::to_bits), s.x_jump_m.map(f64::to_bits));
            assert_eq!(dr.to_bits(), s.dr_max_m.to_bits());
            assert_eq!(f.to_bits(), s.f_max_n.to_bits());
            assert_eq!(tc, s.contact_time_s);
        }
    }

    #[test]
    fn summary_impulse_from_momentum_matches_quadrature_of_the_force() {
        // Source: Newton; the quadrature integrates the sampled force, the
        // summary takes the momentum the integrator carries. They agree to
        // the integration's accuracy.
        let sim = two_mass(15_000.0, 65.0);
        let s = sim.summary();
        let end = sim.end_time();
        let q = sim.impulse(0.0, end);
        let j = Vec2::new(s.impulse_n_s[0], s.impulse_n_s[1]);
        assert!((j - q).norm() < 1e-6 * q.norm(), "{j:?} vs {q:?}");
        let (_, _, tt) = sim.passive_phase().unwrap();
        let share_q = sim.impulse(0.0, tt).y / q.y;
        let share = s.passive_phase_impulse_share.unwrap();
        assert!((share - share_q).abs() < 1e-6, "{share} vs {share_q}");
        // The peak above the active baseline is that share minus the triangle
        // under the line from touch-down to the trough.
        let tri = 0.5 * tt * sim.grf_at(tt).y / q.y;
        assert!((s.passive_impulse_share.unwrap() - (share_q - tri)).abs() < 1e-6);
    }

    #[test]
    fn summary_maxima_are_true_maxima_of_the_dense_solution() {
        // Source: a 0.05 ms brute-force scan of the same solution; the
        // refined maxima may only exceed it (by the curvature between samples).
        let sim = two_mass(15_000.0, 65.0);
        let s = sim.summary();
        let n = (sim.end_time() / 5e-5) as usize;
        let (mut dr, mut f, mut fy) = (f64::MIN, f64::MIN, f64::MIN);
        for i in 0..=n {
            let e = sim.eval_at(i as f64 * 5e-5).0;
            dr = dr.max(shortening(&e));
            f = f.max(force(&e));
            fy = fy.max(e.grf.y);
        }
        for (got, scan) in [(s.dr_max_m, dr), (s.peak_force_n, f), (s.fy_max_n, fy)] {
            assert!(got >= scan - 1e-9 * scan.abs(), "{got} vs {scan}");
            assert!(got <= scan * (1.0 + 1e-4), "{got} vs {scan}");
        }
    }
}
