//! One simulated take-off: outcome, dense solution, sampled forces (its
//! summary is in `summary.rs`).

use crate::dynamics::{Dynamics, Eval};
use crate::effect::Point;
use crate::error::ModelError;
use crate::integrate::{Limits, Method, Solution, Stop, MAX_DIM};
use crate::model::Model;
use crate::outcome::{Divergence, Outcome, TakeOff};
use crate::vec2::Vec2;
use serde::{Deserialize, Serialize};

/// Numerical settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimSettings {
    /// Integration method and tolerances.
    pub method: Method,
    /// Time, step and step-count limits (no input can hang a simulation).
    pub limits: Limits,
    /// Integrate the non-conservative work alongside the motion, so that the
    /// energy balance can be checked ([`Simulation::energy_balance`]).
    pub track_energy: bool,
    /// When the foot leaves the ground: [`TakeOff::GroundForce`] unless the
    /// paper's [`TakeOff::LegForce`] is asked for (results written before
    /// the choice existed read as the criterion they were computed with,
    /// the paper's).
    #[serde(default = "TakeOff::legacy")]
    pub takeoff: TakeOff,
}

impl SimSettings {
    /// Defaults for simulation and fitting ([`Method::DEFAULT`], [`Limits::DEFAULT`]).
    pub const DEFAULT: SimSettings = SimSettings {
        method: Method::DEFAULT,
        limits: Limits::DEFAULT,
        track_energy: false,
        takeoff: TakeOff::GroundForce,
    };
    /// Tight tolerances with energy tracking, for verification.
    pub const PRECISE: SimSettings = SimSettings {
        method: Method::PRECISE,
        limits: Limits::DEFAULT,
        track_energy: true,
        takeoff: TakeOff::GroundForce,
    };
}

impl Model {
    /// Simulates one take-off with parameters `params` (in the order of
    /// [`Model::params`]). Parameter errors are `Err`; everything that can
    /// happen during the stance (take-off, collapse, divergence) is an
    /// [`crate::Outcome`] inside the `Ok`.
    pub fn simulate(
        &self,
        params: &[f64],
        settings: &SimSettings,
    ) -> Result<Simulation, ModelError> {
        self.check(params)?;
        settings.method.validate().map_err(ModelError::Settings)?;
        Ok(Simulation::run(self.clone(), params.to_vec(), settings))
    }
}

/// Everything about one instant of the stance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Instant {
    /// Time since touch-down (s).
    pub time_s: f64,
    /// Horizontal ground reaction force on the jumper (N, − braking).
    #[serde(rename = "fx_N")]
    pub fx_n: f64,
    /// Vertical ground reaction force (N).
    #[serde(rename = "fy_N")]
    pub fy_n: f64,
    /// Whole-body c.g. position and velocity (m, m/s).
    pub cg: Point,
    /// Length of the leg spring r: pivot to body mass m1 (m); written
    /// `body_distance_m` (the parameter `leg_length_m` is the c.g.'s distance at
    /// touch-down, another length in the two-mass model).
    #[serde(rename = "body_distance_m")]
    pub leg_length_m: f64,
    /// Relaxed leg length ℓ(α) (m).
    pub rest_length_m: f64,
    /// Leg shortening Δr = ℓ − r (m).
    pub shortening_m: f64,
    /// Leg angle α (deg).
    pub leg_angle_deg: f64,
    /// Force along the leg on the body mass (N).
    #[serde(rename = "leg_force_N")]
    pub leg_force_n: f64,
    /// Dynamic leg stiffness k_dyn = |F_G| / Δr (paper Eq. 4), N/m; `None`
    /// where the leg is not compressed (Δr ≤ 0.1 mm).
    #[serde(rename = "k_dyn_N_per_m")]
    pub k_dyn_n_per_m: Option<f64>,
    /// Centre of pressure (pivot) x position (m).
    pub cop_x_m: f64,
    /// Effect outputs (for example the swing mass's displacements).
    pub outputs: Vec<(&'static str, f64)>,
}

/// What a sample `u` seconds after a force step records of the jump beyond
/// what a point sample there holds: the share of its window (one
/// `period_s` wide, centred on the sample) that lies after the step, less
/// the point sample's 0 or 1 ([`Simulation::sample_record`]); zero beyond
/// half a period. `holds_at_zero`: whether the point sample at the step's
/// own instant already holds the jump (at touch-down it does, at take-off
/// not). Shared with the fit's shapes of a missing force, which must be
/// recorded as the model's force is.
pub fn step_record_share(u: f64, period_s: f64, holds_at_zero: bool) -> f64 {
    if u.is_nan() || u.abs() >= 0.5 * period_s {
        return 0.0;
    }
    let point = if u > 0.0 || (u == 0.0 && holds_at_zero) {
        1.0
    } else {
        0.0
    };
    u / period_s + 0.5 - point
}

/// A simulated take-off.
#[derive(Debug, Clone)]
pub struct Simulation {
    dynamics: Dynamics,
    solution: Solution,
    outcome: Outcome,
}

impl Simulation {
    pub(crate) fn run(model: Model, params: Vec<f64>, settings: &SimSettings) -> Simulation {
        let (dynamics, y0) =
            Dynamics::with_takeoff(model, params, settings.track_energy, settings.takeoff);
        let solution = dynamics.integrate(
            &y0,
            settings.limits.max_duration,
            settings.method,
            &settings.limits,
        );
        let outcome = match solution.stop() {
            Stop::Event { t } => Outcome::TookOff { time_s: t },
            Stop::NegativeStart { t } => Outcome::NeverLoaded { time_s: t },
            Stop::Terminal { t, reason } => Outcome::Collapsed { time_s: t, reason },
            Stop::TimeLimit { t } | Stop::Reached { t } => Outcome::TimeLimit { time_s: t },
            Stop::StepLimit { t } => Outcome::StepLimit { time_s: t },
            Stop::StepTooSmall { t } => Outcome::Diverged {
                time_s: t,
                reason: Divergence::StepTooSmall,
            },
            Stop::NonFinite { t } => Outcome::Diverged {
                time_s: t,
                reason: Divergence::NonFinite,
            },
        };
        Simulation {
            dynamics,
            solution,
            outcome,
        }
    }

    /// How the stance ended.
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }
    /// True when the jumper took off.
    pub fn took_off(&self) -> bool {
        self.outcome.took_off()
    }
    /// Take-off time, if the jumper took off (s).
    pub fn takeoff_time(&self) -> Option<f64> {
        match self.outcome {
            Outcome::TookOff { time_s } => Some(time_s),
            _ => None,
        }
    }
    /// End of the simulated stance, whatever the outcome (s).
    pub fn end_time(&self) -> f64 {
        self.solution.t_end()
    }
    /// The equations of motion with their parameters.
    pub fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
    /// The dense solution.
    pub fn solution(&self) -> &Solution {
        &self.solution
    }
    /// The model.
    pub fn model(&self) -> &Model {
        self.dynamics.model()
    }
    /// The parameter vector.
    pub fn params(&self) -> &[f64] {
        self.dynamics.params()
    }

    /// The interpolated state at `t` (clamped to the stance).
    pub fn state_at(&self, t: f64) -> Vec<f64> {
        let mut y = vec![0.0; self.solution.dim()];
        self.solution.state_at(t, &mut y);
        y
    }

    /// The full evaluation at `t` and the interpolated state there.
    #[inline]
    pub(crate) fn eval_at(&self, t: f64) -> (Eval, [f64; MAX_DIM]) {
        let n = self.solution.dim();
        let mut y = [0.0; MAX_DIM];
        let mut dy = [0.0; MAX_DIM];
        self.solution.state_at(t, &mut y[..n]);
        let e = self.dynamics.evaluate(t, &y[..n], &mut dy[..n]);
        (e, y)
    }

    fn in_contact(&self, t: f64) -> bool {
        t >= 0.0 && t <= self.solution.t_end()
    }

    /// Ground reaction force on the jumper at time `t` (N): zero before
    /// touch-down and after the stance ends.
    pub fn grf_at(&self, t: f64) -> Vec2 {
        if !self.in_contact(t) {
            return Vec2::ZERO;
        }
        self.eval_at(t).0.grf
    }

    /// GRF at many times (N), zero outside the stance. Sorted times are
    /// handled in one pass; any order is accepted.
    pub fn sample_grf(&self, times: &[f64], out: &mut [Vec2]) {
        let n = self.solution.dim();
        let mut y = [0.0; MAX_DIM];
        let mut dy = [0.0; MAX_DIM];
        let mut step = 0usize;
        let steps = self.solution.steps();
        let mut last = f64::NEG_INFINITY;
        for (t, o) in times.iter().zip(out.iter_mut()) {
            let t = *t;
            if !self.in_contact(t) || steps == 0 {
                *o = Vec2::ZERO;
                continue;
            }
            if t < last {
                step = 0;
            }
            last = t;
            // Advance the cursor to the step containing t.
            while step + 1 < steps && self.solution.step_start(step + 1) <= t {
                step += 1;
            }
            self.solution.state_in_step(step, t, &mut y[..n]);
            *o = self.dynamics.grf(t, &y[..n], &mut dy[..n]);
        }
    }

    /// The steps of the GRF at the ends of the stance: (time (s), jump (N))
    /// for touch-down (the force the stance starts with) and, when the foot
    /// took off, for take-off (minus the force it ends with). A jump below
    /// 1e-6 N is no step (the leg force returns to zero within the event's
    /// tolerance) and is left out.
    pub fn steps(&self) -> Vec<(f64, Vec2)> {
        const NO_STEP_N: f64 = 1e-6;
        let mut steps = Vec::with_capacity(2);
        if self.solution.steps() == 0 {
            return steps;
        }
        let start = self.grf_at(0.0);
        if start.norm() > NO_STEP_N {
            steps.push((0.0, start));
        }
        if let Some(t) = self.takeoff_time() {
            let end = self.grf_at(t);
            if end.norm() > NO_STEP_N {
                steps.push((t, -end));
            }
        }
        steps
    }

    /// What a force plate sampling every `period_s` records of this stance
    /// at `times` (N): the GRF sampled at each time, as [`Simulation::sample_grf`],
    /// except that each step of the force ([`Simulation::steps`]: touch-down
    /// with a leg damper, take-off with a swing mass whose pinned foot still
    /// holds a horizontal force) is seen through a box filter one period
    /// wide, as a plate's anti-aliasing filter sees it. A sample within half a
    /// period of a step takes the part of the jump that the window holds, so
    /// the record, and a fit's cost, change continuously with the time of the
    /// step (a point sample would switch the whole jump at one instant:
    /// docs/physics.md §4.3). Where the force is continuous the two agree
    /// exactly. A `period_s` that is not positive and finite samples points.
    pub fn sample_record(&self, times: &[f64], period_s: f64, out: &mut [Vec2]) {
        self.sample_grf(times, out);
        if !(period_s > 0.0 && period_s.is_finite()) {
            return;
        }
        for (ts, jump) in self.steps() {
            // The point sample holds the jump from `ts` on: at touch-down
            // from that instant, at take-off from just after it (the
            // stance's last instant is in contact).
            let at_touchdown = ts == 0.0;
            for (t, o) in times.iter().zip(out.iter_mut()) {
                *o += jump * step_record_share(t - ts, period_s, at_touchdown);
            }
        }
    }

    /// Everything about the instant `t` (clamped to the stance).
    pub fn instant(&self, t: f64) -> Instant {
        let t = t.clamp(0.0, self.solution.t_end());
        let (e, y) = self.eval_at(t);
        let n = self.solution.dim();
        let cg = self.dynamics.centre_of_gravity(&y[..n]);
        let dr = e.rest.value - e.leg.length;
        let f = e.grf.norm();
        Instant {
            time_s: t,
            fx_n: e.grf.x,
            fy_n: e.grf.y,
            cg,
            leg_length_m: e.leg.length,
            rest_length_m: e.rest.value,
            shortening_m: dr,
            leg_angle_deg: e.leg.angle.to_degrees(),
            leg_force_n: e.leg_force,
            k_dyn_n_per_m: (dr > 1e-4).then(|| f / dr),
            cop_x_m: e.pivot.pos.x,
            outputs: self.dynamics.outputs(t, &y[..n]),
        }
    }

    /// The stance sampled every `dt` seconds from touch-down to its end.
    pub fn time_series(&self, dt: f64) -> Vec<Instant> {
        let end = self.solution.t_end();
        let count = (end / dt + 1e-9).floor() as usize;
        (0..=count).map(|i| self.instant(i as f64 * dt)).collect()
    }

    /// Whole-body c.g. at the end of the stance (position, velocity).
    pub fn final_cg(&self) -> Point {
        self.dynamics.centre_of_gravity(self.solution.y_end())
    }

    /// Jump distance x_JUMP (m from the ball of the foot), if the jumper took
    /// off: the c.g. follows a parabola from its take-off state until y = 0.
    pub fn jump_distance(&self) -> Option<f64> {
        if !self.took_off() {
            return None;
        }
        let cg = self.final_cg();
        let g = self.dynamics.setup().gravity;
        let (y, vy) = (cg.pos.y, cg.vel.y);
        let disc = vy * vy + 2.0 * g * y;
        if disc < 0.0 {
            return None;
        }
        let t_flight = (vy + disc.sqrt()) / g;
        Some(cg.pos.x + cg.vel.x * t_flight)
    }

    /// Impulse of the GRF between `a` and `b` (N s), by 5-point
    /// Gauss–Legendre quadrature on every step of the dense solution.
    pub fn impulse(&self, a: f64, b: f64) -> Vec2 {
        let (a, b) = (a.max(0.0), b.min(self.solution.t_end()));
        let mut total = Vec2::ZERO;
        if b <= a {
            return total;
        }
        for (t0, t1) in self.solution.step_times() {
            let (lo, hi) = (t0.max(a), t1.min(b));
            if hi <= lo {
                continue;
            }
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for (x, w) in GAUSS5 {
                total += (w * half) * self.eval_at(mid + x * half).0.grf;
            }
        }
        total
    }

    /// Energy balance at time `t` (requires `track_energy`): returns
    /// (E(t) − E(0), W(t)), the change of mechanical energy and the
    /// non-conservative work done on the system. They agree when the
    /// equations are right.
    pub fn energy_balance(&self, t: f64) -> Option<(f64, f64)> {
        if !self.dynamics.tracks_energy() {
            return None;
        }
        let y0 = self.solution.y_start();
        let y = self.state_at(t);
        let e0 = self.dynamics.energy(0.0, y0);
        let e = self.dynamics.energy(t, &y);
        Some((e - e0, self.dynamics.work(&y).unwrap_or(0.0)))
    }
}

/// Nodes and weights of 5-point Gauss–Legendre quadrature on [−1, 1]
/// (Abramowitz & Stegun, Table 25.4).
const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_47),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_47),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_08),
    (0.906_179_845_938_664, 0.236_926_885_056_189_08),
];
