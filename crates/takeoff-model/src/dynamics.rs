//! The equations of motion of a model with fixed parameters.
//!
//! State layout (absolute Cartesian coordinates, origin at the ball of the
//! foot at touch-down): `[x1, y1, vx1, vy1]` for the body mass m1, then
//! `[x, y, vx, vy]` for each point mass an effect adds, then the effects'
//! internal states, then (when energy tracking is on) the accumulated
//! non-conservative work W.
//!
//! Newton in absolute coordinates (derived in `docs/physics.md`, where it is
//! shown equal to the paper's polar Eqs. 8a–d once r2 is read as the swing
//! mass's current radial position):
//!
//! - every extra mass i receives from the leg the force F_i its effect
//!   computes: m_i a_i = F_i − m_i g ŷ;
//! - the leg is massless and pinned at the pivot C, so the moments about C of
//!   all forces it carries cancel: the body mass receives the force along the
//!   leg F_leg e_r plus the normal force N e_t with
//!   N r1 (e_r × e_t) = −Σ (p_i − C) × F_i, i.e. N = Σ (p_i − C) × F_i / r1;
//! - m1 a1 = F_leg e_r + N e_t − m1 g ŷ;
//! - the ground reaction force on the jumper is what the leg transmits:
//!   GRF = F_leg e_r + N e_t + Σ F_i = Σ m (a + g ŷ).
//!
//! These are written once, in `dynamics/body.rs`, generic over the model's
//! terms: the effects' hooks (`dynamics/hooks.rs`, any model) or the
//! built-ins' decoded parameters (`dynamics/builtin.rs`). [`Dynamics::new`]
//! chooses the kernel once; `with_terms!` is the one place it is matched.

use crate::effect::{Pivot, Point, Setup};
use crate::integrate::{integrate, integrate_blocks, Limits, Method, OdeSystem, Solution};
use crate::model::{Model, MAX_BODIES};
use crate::outcome::{Collapse, TakeOff};
use crate::touchdown::{TouchDown, TOUCHDOWN_LEN};
use crate::vec2::Vec2;

mod body;
mod builtin;
mod hooks;

pub use body::Eval;
use body::{equations, point, snapshot, Core, Terms};
use builtin::{Builtins, Shaped};
use hooks::{Hooked, Slot};

/// Standard gravity (m/s²), ISO 80000-3.
pub const GRAVITY: f64 = 9.806_65;

/// Which compiled kernel of the equations of motion a dynamics runs, chosen
/// once when it is built: the hooks of any model, or the built-ins' terms
/// for the model's shape.
#[derive(Debug, Clone)]
enum Kernel {
    /// Through the effects' hooks ([`Dynamics::hooked`]).
    Hooks,
    /// Built-ins, one body, fixed pivot, the spring alone.
    One(Shaped<false, true>),
    /// Built-ins, one body, any pivot and leg forces.
    OneAny(Shaped<false, false>),
    /// Built-ins with the swing mass, fixed pivot, the spring alone.
    Two(Shaped<true, true>),
    /// Built-ins with the swing mass, any pivot and leg forces.
    TwoAny(Shaped<true, false>),
}

/// Runs `$body` with `$terms` bound to the dynamics' kernel's [`Terms`]: the
/// one place the kernel is matched, each arm compiled for its own terms.
macro_rules! with_terms {
    ($d:expr, |$terms:ident| $body:expr) => {
        match &$d.kernel {
            Kernel::Hooks => {
                let $terms = &$d.hooked;
                $body
            }
            Kernel::One($terms) => $body,
            Kernel::OneAny($terms) => $body,
            Kernel::Two($terms) => $body,
            Kernel::TwoAny($terms) => $body,
        }
    };
}

/// A model with its parameters fixed and its touch-down setup resolved.
#[derive(Debug, Clone)]
pub struct Dynamics {
    model: Model,
    params: Vec<f64>,
    core: Core,
    /// Every effect through its hooks (energy, outputs, and the equations of
    /// motion when the kernel is [`Kernel::Hooks`]).
    hooked: Hooked,
    kernel: Kernel,
    n_bodies: usize,
    track_energy: bool,
}

impl Dynamics {
    /// Resolves the touch-down setup for `params` (already checked) and
    /// returns the dynamics with the initial state, with the default
    /// take-off criterion ([`TakeOff::GroundForce`]).
    pub fn new(model: Model, params: Vec<f64>, track_energy: bool) -> (Dynamics, Vec<f64>) {
        Dynamics::with_takeoff(model, params, track_energy, TakeOff::default())
    }

    /// [`Dynamics::new`] with the take-off criterion `takeoff`.
    pub fn with_takeoff(
        model: Model,
        params: Vec<f64>,
        track_energy: bool,
        takeoff: TakeOff,
    ) -> (Dynamics, Vec<f64>) {
        let td = TouchDown::from_slice(&params);
        let m = td.mass_kg;
        let a0 = td.angle_of_attack_deg.to_radians();
        let cg = Vec2::new(-td.leg_length_m * a0.cos(), td.leg_length_m * a0.sin());
        let v_cg = Vec2::new(td.vx_m_s, td.vy_m_s);

        let mut pivot = Pivot::default();
        for (e, r) in model.effects().iter().zip(model.param_ranges()) {
            e.pivot(&params[r.clone()], 0.0, &mut pivot);
        }
        let rel = cg - pivot.pos;
        let r_cg = rel.norm();
        let dir = (1.0 / r_cg) * rel;

        let nb = model.n_bodies();
        let mut masses = [0.0; MAX_BODIES];
        let mut fractions = [0.0; MAX_BODIES];
        let mut vels = [Vec2::ZERO; MAX_BODIES];
        for ((e, pr), br) in model
            .effects()
            .iter()
            .zip(model.param_ranges())
            .zip(model.body_ranges())
        {
            for (k, i) in br.clone().enumerate() {
                let spec = e.body(&params[pr.clone()], k);
                masses[i] = m * spec.mass_share;
                fractions[i] = spec.leg_fraction;
                vels[i] = spec.velocity;
            }
        }
        let m_extra: f64 = masses[..nb].iter().sum();
        let m1 = m - m_extra;
        // Whole-body c.g. on the leg line at r_cg: m r_cg = m1 r1 + Σ m_i λ_i r1.
        let weighted: f64 = masses[..nb]
            .iter()
            .zip(&fractions[..nb])
            .map(|(a, b)| a * b)
            .sum();
        let r1 = m * r_cg / (m1 + weighted);
        let mut p_total = m * v_cg;
        for i in 0..nb {
            p_total -= masses[i] * vels[i];
        }
        let v1 = (1.0 / m1) * p_total;
        let setup = Setup {
            mass: m,
            body_mass: m1,
            leg0: r1,
            angle0: dir.y.atan2(-dir.x),
            gravity: GRAVITY,
        };
        let dim = 4 + 4 * nb + model.n_states() + usize::from(track_energy);
        let mut y0 = vec![0.0; dim];
        let p1 = pivot.pos + r1 * dir;
        y0[..4].copy_from_slice(&[p1.x, p1.y, v1.x, v1.y]);
        for i in 0..nb {
            let pi = pivot.pos + (fractions[i] * r1) * dir;
            y0[4 + 4 * i..8 + 4 * i].copy_from_slice(&[pi.x, pi.y, vels[i].x, vels[i].y]);
        }
        let s0 = 4 + 4 * nb;
        for ((e, pr), sr) in model
            .effects()
            .iter()
            .zip(model.param_ranges())
            .zip(model.state_ranges())
        {
            e.initial_states(
                &params[pr.clone()],
                &setup,
                &mut y0[s0 + sr.start..s0 + sr.end],
            );
        }
        let slots: Vec<Slot> = model
            .effects()
            .iter()
            .zip(model.param_ranges())
            .zip(model.body_ranges().iter().zip(model.state_ranges()))
            .map(|((e, pr), (br, sr))| Slot {
                effect: e.clone(),
                params: params[pr.clone()].into(),
                bodies: br.clone(),
                states: s0 + sr.start..s0 + sr.end,
            })
            .collect();
        let mut inv_masses = [0.0; MAX_BODIES];
        for i in 0..nb {
            inv_masses[i] = 1.0 / masses[i];
        }
        let kernel = match Builtins::new(&slots, &setup, track_energy) {
            None => Kernel::Hooks,
            Some(b) => match (b.has_swing(), b.is_plain()) {
                (false, true) => Kernel::One(Shaped(b)),
                (false, false) => Kernel::OneAny(Shaped(b)),
                (true, true) => Kernel::Two(Shaped(b)),
                (true, false) => Kernel::TwoAny(Shaped(b)),
            },
        };
        let dynamics = Dynamics {
            model,
            params,
            core: Core {
                setup,
                masses,
                inv_masses,
                inv_body_mass: 1.0 / m1,
                dim,
                // With no extra mass the two criteria coincide (F_G is the
                // leg force along the leg), and the leg force is the event.
                ground_event: takeoff == TakeOff::GroundForce && nb > 0,
                first_step: first_step(&slots),
            },
            hooked: Hooked::new(slots, nb, track_energy),
            kernel,
            n_bodies: nb,
            track_energy,
        };
        (dynamics, y0)
    }

    /// True when the equations of motion take the built-ins' kernel (a model
    /// built only from the built-in effects, energy not tracked), false for
    /// the hooks' (for tests and benchmarks; the name is the one they know).
    #[doc(hidden)]
    pub fn uses_fused_path(&self) -> bool {
        !matches!(self.kernel, Kernel::Hooks)
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameter vector.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// Touch-down constants.
    pub fn setup(&self) -> &Setup {
        &self.core.setup
    }

    /// Masses of the extra point masses (kg), in state order.
    pub fn extra_masses(&self) -> &[f64] {
        &self.core.masses[..self.n_bodies]
    }

    /// Number of extra point masses.
    pub fn n_bodies(&self) -> usize {
        self.n_bodies
    }

    /// The take-off event function at state `y`: the vertical GRF (N) under
    /// [`TakeOff::GroundForce`] with an extra mass, else the leg force (N).
    /// The stance ends where it crosses from positive to non-positive.
    pub fn takeoff_event(&self, t: f64, y: &[f64]) -> f64 {
        let mut dy = [0.0; crate::integrate::MAX_DIM];
        let e = self.evaluate(t, y, &mut dy[..y.len()]);
        event(&self.core, &e)
    }

    /// The take-off criterion in force: [`TakeOff::LegForce`] where the two
    /// coincide (no extra mass).
    pub fn takeoff(&self) -> TakeOff {
        if self.core.ground_event {
            TakeOff::GroundForce
        } else {
            TakeOff::LegForce
        }
    }

    /// True when the last state variable is the accumulated non-conservative work.
    pub fn tracks_energy(&self) -> bool {
        self.track_energy
    }

    /// The body mass m1's point in a state vector.
    pub fn body(&self, y: &[f64]) -> Point {
        point(y, 0)
    }

    /// Extra point mass `i` in a state vector.
    pub fn extra_body(&self, y: &[f64], i: usize) -> Point {
        point(y, 4 + 4 * i)
    }

    /// Whole-body centre of gravity (position, velocity) of a state.
    pub fn centre_of_gravity(&self, y: &[f64]) -> Point {
        let b = self.body(y);
        let mut pos = self.core.setup.body_mass * b.pos;
        let mut vel = self.core.setup.body_mass * b.vel;
        for i in 0..self.n_bodies {
            let p = self.extra_body(y, i);
            pos += self.core.masses[i] * p.pos;
            vel += self.core.masses[i] * p.vel;
        }
        let inv = 1.0 / self.core.setup.mass;
        Point {
            pos: inv * pos,
            vel: inv * vel,
        }
    }

    /// Mechanical energy of a state: kinetic + gravitational + every effect's
    /// stored energy (J).
    pub fn energy(&self, t: f64, y: &[f64]) -> f64 {
        let g = self.core.setup.gravity;
        let b = self.body(y);
        let mut e = 0.5 * self.core.setup.body_mass * b.vel.dot(b.vel)
            + self.core.setup.body_mass * g * b.pos.y;
        for i in 0..self.n_bodies {
            let p = self.extra_body(y, i);
            e += 0.5 * self.core.masses[i] * p.vel.dot(p.vel) + self.core.masses[i] * g * p.pos.y;
        }
        let mut bodies = [Point::default(); MAX_BODIES];
        let snap = snapshot(&self.core, &self.hooked, t, y, true, &mut bodies);
        let (bodies, masses) = (&bodies[..self.n_bodies], &self.core.masses[..self.n_bodies]);
        for slot in self.hooked.slots.iter() {
            let own = slot.own(y, bodies, masses);
            e += slot.effect.energy(&slot.params, &snap, &own).stored;
        }
        e
    }

    /// Accumulated non-conservative work W (J) of a state, when tracked.
    pub fn work(&self, y: &[f64]) -> Option<f64> {
        self.track_energy.then(|| y[self.core.dim - 1])
    }

    /// Every effect's reported outputs at a state.
    pub fn outputs(&self, t: f64, y: &[f64]) -> Vec<(&'static str, f64)> {
        let mut out = Vec::new();
        let mut bodies = [Point::default(); MAX_BODIES];
        let snap = snapshot(&self.core, &self.hooked, t, y, true, &mut bodies);
        let (bodies, masses) = (&bodies[..self.n_bodies], &self.core.masses[..self.n_bodies]);
        for slot in self.hooked.slots.iter() {
            let own = slot.own(y, bodies, masses);
            out.extend(slot.effect.outputs(&slot.params, &snap, &own));
        }
        out
    }

    /// The pivot at time `t`: at rest at the origin unless an effect moves it.
    #[inline(always)]
    fn pivot(&self, t: f64) -> Pivot {
        with_terms!(self, |terms| terms.pivot(t))
    }

    /// Evaluates the equations of motion: writes dy/dt and returns the
    /// forces and geometry of the instant.
    #[inline(always)]
    pub fn evaluate(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Eval {
        with_terms!(self, |terms| equations::<_, true>(
            &self.core, terms, t, y, dy
        ))
    }

    /// The ground reaction force on the jumper at state `y` (N), and the
    /// derivative into `dy`: [`Dynamics::evaluate`]'s `grf` without the
    /// parts only a full evaluation needs (the leg angle, when no effect
    /// reads it), for sampling the GRF at many instants.
    #[inline]
    pub(crate) fn grf(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Vec2 {
        with_terms!(self, |terms| equations::<_, false>(
            &self.core, terms, t, y, dy
        )
        .grf)
    }

    /// Touch-down parameters of this dynamics.
    pub fn touchdown(&self) -> TouchDown {
        TouchDown::from_slice(&self.params[..TOUCHDOWN_LEN])
    }
}

impl Dynamics {
    /// Integrates the stance from `y0` (see [`crate::integrate::integrate`]).
    ///
    /// Each kernel is integrated through a system type of its own
    /// (`System`): the stepper is compiled with that kernel's equations of
    /// motion inlined (and, for the built-ins, its state size fixed), with no
    /// per-evaluation dispatch. [`Dynamics`]'s own [`OdeSystem`] impl gives
    /// the same numbers through the one dispatch per evaluation.
    pub fn integrate(&self, y0: &[f64], t_end: f64, method: Method, limits: &Limits) -> Solution {
        with_terms!(self, |terms| {
            let sys = System {
                core: self.core.clone(),
                terms: terms.stepper(),
            };
            run(&sys, 0.0, y0, t_end, method, limits)
        })
    }
}

/// Integrates `sys` in the state size its terms fix, or in the one its
/// dimension needs.
fn run<T: Terms>(
    sys: &System<T>,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    method: Method,
    limits: &Limits,
) -> Solution {
    match T::BLOCKS {
        1 => integrate_blocks::<_, 1>(sys, t0, y0, t_end, method, limits),
        2 => integrate_blocks::<_, 2>(sys, t0, y0, t_end, method, limits),
        _ => integrate(sys, t0, y0, t_end, method, limits),
    }
}

/// The equations of motion of one kernel as an [`OdeSystem`]: the stepper
/// is compiled with the evaluation inlined, with no per-evaluation dispatch.
/// It holds its constants by value (a copy per simulation), so that the
/// stepper reads them through its one reference to the system: through a
/// second reference, the compiler reloaded and retested them at every
/// evaluation (4% of a spring–mass take-off's instructions).
struct System<T: Terms> {
    core: Core,
    terms: T,
}

impl<T: Terms> OdeSystem for System<T> {
    fn dim(&self) -> usize {
        self.core.dim
    }
    #[inline(always)]
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        event(
            &self.core,
            &equations::<_, false>(&self.core, &self.terms, t, y, dy),
        )
    }
    fn check(&self, t: f64, y: &[f64]) -> Option<Collapse> {
        collapse(&self.core.setup, self.terms.pivot(t), y)
    }
    fn at_event(&self, t: f64, y: &[f64]) -> Option<Collapse> {
        if !self.core.ground_event {
            // (No evaluation where the answer is known.)
            return None;
        }
        let mut dy = [0.0; crate::integrate::MAX_DIM];
        let e = equations::<_, true>(&self.core, &self.terms, t, y, &mut dy[..y.len()]);
        lifted(&self.core, &e)
    }
    fn first_step(&self) -> f64 {
        self.core.first_step
    }
}

/// The longest first step of a model's effects (s; unbounded when none
/// asks for one, [`crate::Effect::first_step`]).
fn first_step(slots: &[Slot]) -> f64 {
    slots
        .iter()
        .filter_map(|s| s.effect.first_step(&s.params))
        .fold(f64::INFINITY, f64::min)
}

/// The take-off event function of an evaluation: the vertical GRF under the
/// ground-force criterion (with an extra mass), else the leg force.
#[inline(always)]
fn event(core: &Core, e: &Eval) -> f64 {
    if core.ground_event {
        e.grf.y
    } else {
        e.leg_force
    }
}

/// At a take-off event under the ground-force criterion: whether the ground
/// let go while the leg was still being compressed (its force positive and
/// growing, dΔr/dt > 0), which is the swing mass's rebound lifting the foot
/// in mid-stance (the paper's criterion pulled on the ground there), not a
/// take-off.
fn lifted(core: &Core, e: &Eval) -> Option<Collapse> {
    let compressing = e.leg_force > 0.0 && e.rest.rate - e.leg.rate > 0.0;
    (core.ground_event && compressing).then_some(Collapse::FootLifted)
}

/// Whether the leg collapsed at state `y` with the pivot `pivot`.
fn collapse(setup: &Setup, pivot: Pivot, y: &[f64]) -> Option<Collapse> {
    let b = point(y, 0);
    if b.pos.y <= 0.0 {
        return Some(Collapse::BodyOnGround);
    }
    if (b.pos - pivot.pos).norm() < 0.2 * setup.leg0 {
        return Some(Collapse::LegShortened);
    }
    None
}

impl OdeSystem for Dynamics {
    fn dim(&self) -> usize {
        self.core.dim
    }
    #[inline]
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        // Only the derivative and the event function (the leg force) are
        // needed here, which lets a kernel skip the leg angle when no effect
        // reads it.
        let e = with_terms!(self, |terms| equations::<_, false>(
            &self.core, terms, t, y, dy
        ));
        event(&self.core, &e)
    }
    fn check(&self, t: f64, y: &[f64]) -> Option<Collapse> {
        collapse(&self.core.setup, self.pivot(t), y)
    }
    fn at_event(&self, t: f64, y: &[f64]) -> Option<Collapse> {
        if !self.core.ground_event {
            return None;
        }
        let mut dy = [0.0; crate::integrate::MAX_DIM];
        lifted(&self.core, &self.evaluate(t, y, &mut dy[..y.len()]))
    }
    fn first_step(&self) -> f64 {
        self.core.first_step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A setup with a leg of 1.25 m (not 1 m, where 0.2 L0 and 0.2/L0 agree).
    fn setup() -> Setup {
        Setup {
            mass: 70.0,
            body_mass: 70.0,
            leg0: 1.25,
            angle0: 1.0,
            gravity: GRAVITY,
        }
    }

    /// A state with m1 at `pos`, at rest.
    fn state(pos: Vec2) -> [f64; 4] {
        [pos.x, pos.y, 0.0, 0.0]
    }

    #[test]
    fn the_dynamics_checks_the_leg_from_where_the_centre_of_pressure_is() {
        // Source: cop-shift's pivot at t = 0 is cop_shift_m = 0.2 m behind
        // the ball, (−0.2, 0); 0.2 r1(t0) = 0.238 m for the 1.19 m leg. A
        // body at (−0.2, 0.2) is 0.2 m from the pivot (collapsed) and
        // 0.283 m from the ball (standing, were the pivot not moved); by
        // 0.06 s (cop_shift_time_s) the pivot is back at the ball.
        let registry = crate::Registry::builtin();
        let model = Model::from_effect_names(&["leg-spring", "cop-shift"], &registry).unwrap();
        let mut p = model.defaults();
        model.set(&mut p, "cop_shift_m", 0.2).unwrap();
        model.set(&mut p, "cop_shift_time_s", 0.06).unwrap();
        let (d, mut y) = Dynamics::new(model, p, false);
        y[0] = -0.2;
        y[1] = 0.2;
        assert_eq!(OdeSystem::check(&d, 0.0, &y), Some(Collapse::LegShortened));
        assert_eq!(OdeSystem::check(&d, 0.06, &y), None);
    }

    #[test]
    fn the_leg_collapses_below_a_fifth_of_its_length_from_a_moving_pivot() {
        // The rule (collapse): m1 on or below the ground, or closer to the
        // pivot than 0.2 r1(t0) = 0.25 m. The pivot is away from the origin
        // (a moving centre of pressure), so the distance must be taken from
        // it.
        let pivot = Pivot {
            pos: Vec2::new(0.5, 0.0),
            vel: Vec2::ZERO,
        };
        let s = setup();
        let near = state(Vec2::new(0.5, 0.24));
        assert_eq!(collapse(&s, pivot, &near), Some(Collapse::LegShortened));
        let clear = state(Vec2::new(0.5, 0.26));
        assert_eq!(collapse(&s, pivot, &clear), None);
        // 0.6 from the origin but 0.1 from the pivot: shortened.
        let off = state(Vec2::new(0.6, 0.0001));
        assert_eq!(collapse(&s, pivot, &off), Some(Collapse::LegShortened));
        // 0.52 from the pivot, 0.15 from the origin: standing.
        let far = state(Vec2::new(0.0, 0.15));
        assert_eq!(collapse(&s, pivot, &far), None);
        // On the ground, however far from the pivot.
        let down = state(Vec2::new(2.0, 0.0));
        assert_eq!(collapse(&s, pivot, &down), Some(Collapse::BodyOnGround));
        let below = state(Vec2::new(2.0, -1e-9));
        assert_eq!(collapse(&s, pivot, &below), Some(Collapse::BodyOnGround));
    }

    #[test]
    fn the_first_step_is_bounded_only_when_an_effect_asks() {
        let spring = Model::preset("spring-mass").unwrap();
        let (d, _) = Dynamics::new(spring.clone(), spring.defaults(), false);
        assert_eq!(OdeSystem::first_step(&d), f64::INFINITY);
        // The two-mass model with a non-integer ν asks for a bounded first
        // step (swing_mass::first_step_for); the core passes it on.
        let two = Model::preset("two-mass").unwrap();
        let mut p = two.defaults();
        two.set(&mut p, "nu", 3.3).unwrap();
        // ν = 3.3 is 0.3 from an integer: FIRST_STEP_NON_INTEGER_NU, 1e-4 s.
        let asked = two
            .effects()
            .iter()
            .zip(two.param_ranges())
            .find_map(|(e, r)| e.first_step(&p[r.clone()]));
        assert_eq!(asked, Some(1e-4));
        let (d, _) = Dynamics::new(two.clone(), p.clone(), false);
        assert_eq!(OdeSystem::first_step(&d), 1e-4);
        // Closer to an integer than 0.05 the bound grows as (0.05/δ)²:
        // ν = 3.02 gives 1e-4 · 2.5² = 6.25e-4 s.
        two.set(&mut p, "nu", 3.02).unwrap();
        let (d, _) = Dynamics::new(two.clone(), p.clone(), false);
        let h = OdeSystem::first_step(&d);
        assert!((h - 6.25e-4).abs() < 1e-15, "{h}");
        // An integer ν is smooth: no bound.
        two.set(&mut p, "nu", 3.0).unwrap();
        let (d, _) = Dynamics::new(two, p, false);
        assert_eq!(OdeSystem::first_step(&d), f64::INFINITY);
    }

    #[test]
    fn outputs_are_exactly_what_the_effects_report() {
        // No effect of the spring–mass model reports anything.
        let spring = Model::preset("spring-mass").unwrap();
        let (d, y0) = Dynamics::new(spring.clone(), spring.defaults(), false);
        assert!(d.outputs(0.0, &y0).is_empty(), "{:?}", d.outputs(0.0, &y0));
        // The swing mass reports its displacements, zero at touch-down
        // (it starts on its attachment point; to rounding of r1 λ).
        let two = Model::preset("two-mass").unwrap();
        let (d, y0) = Dynamics::new(two.clone(), two.defaults(), false);
        let out = d.outputs(0.0, &y0);
        let names: Vec<_> = out.iter().map(|o| o.0).collect();
        assert_eq!(names, ["swing_dq_m", "swing_ds_m"]);
        assert!(out.iter().all(|o| o.1.abs() < 1e-15), "{out:?}");
    }
}
