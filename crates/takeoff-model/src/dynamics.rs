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

use crate::effect::{Effect, Hooks, Leg, Own, Pivot, Point, RestLength, Setup, Snapshot};
use crate::integrate::{integrate, integrate_blocks, Limits, Method, OdeSystem, Solution};
use crate::model::{Model, MAX_BODIES};
use crate::touchdown::{TouchDown, TOUCHDOWN_LEN};
use crate::vec2::{leg_angle, Vec2};
use std::ops::Range;
use std::sync::Arc;

mod fused;
use fused::Fused;

/// Standard gravity (m/s²), ISO 80000-3.
pub const GRAVITY: f64 = 9.806_65;

/// What one evaluation of the equations of motion yields besides the derivative.
#[derive(Debug, Clone, Copy)]
pub struct Eval {
    /// Ground reaction force on the jumper (N).
    pub grf: Vec2,
    /// Force along the leg on the body mass (N, + pushing); the take-off event.
    pub leg_force: f64,
    /// Normal force on the body mass from the leg (N, along e_t).
    pub normal_force: f64,
    /// Leg geometry.
    pub leg: Leg,
    /// Relaxed leg length.
    pub rest: RestLength,
    /// Pivot (centre of pressure).
    pub pivot: Pivot,
}

/// One effect, resolved for the hot path: its own parameters copied out of
/// the parameter vector, and where its bodies and states sit, so that an
/// evaluation of the equations of motion does no index arithmetic of its own.
#[derive(Debug, Clone)]
struct Slot {
    effect: Arc<dyn Effect>,
    /// The effect's parameters (a copy of its range of the parameter vector).
    params: Box<[f64]>,
    /// Indices of the effect's point masses among the extra bodies.
    bodies: Range<usize>,
    /// Positions of the effect's internal states in the state vector.
    states: Range<usize>,
}

impl Slot {
    /// The effect's own bodies, states and masses.
    #[inline(always)]
    fn own<'a>(&self, y: &'a [f64], bodies: &'a [Point], masses: &'a [f64]) -> Own<'a> {
        if self.bodies.is_empty() && self.states.is_empty() {
            // Most effects own nothing: skip the slicing.
            return Own {
                bodies: &[],
                state: &[],
                masses: &[],
            };
        }
        Own {
            bodies: &bodies[self.bodies.clone()],
            state: &y[self.states.clone()],
            masses: &masses[self.bodies.clone()],
        }
    }
}

/// A model with its parameters fixed and its touch-down setup resolved.
#[derive(Debug, Clone)]
pub struct Dynamics {
    model: Model,
    /// Every effect, in model order (energy and outputs).
    slots: Box<[Slot]>,
    /// The effects that implement each hook, in model order: the equations of
    /// motion call only these.
    pivot_slots: Box<[Slot]>,
    rest_slots: Box<[Slot]>,
    force_slots: Box<[Slot]>,
    state_slots: Box<[Slot]>,
    params: Vec<f64>,
    setup: Setup,
    masses: [f64; MAX_BODIES],
    inv_masses: [f64; MAX_BODIES],
    inv_body_mass: f64,
    n_bodies: usize,
    track_energy: bool,
    dim: usize,
    /// The fused evaluation, when every effect is a built-in and energy is
    /// not tracked (chosen once, here; `None` takes the generic path).
    fused: Option<Fused>,
}

impl Dynamics {
    /// Resolves the touch-down setup for `params` (already checked) and
    /// returns the dynamics with the initial state.
    pub fn new(model: Model, params: Vec<f64>, track_energy: bool) -> (Dynamics, Vec<f64>) {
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
        let pick = |f: fn(&Hooks) -> bool| -> Box<[Slot]> {
            slots
                .iter()
                .filter(|s| f(&s.effect.hooks()))
                .cloned()
                .collect()
        };
        let pivot_slots = pick(|h| h.pivot);
        let rest_slots = pick(|h| h.rest_length);
        let force_slots = pick(|h| h.forces);
        // An effect without states has nothing to integrate, whatever its hooks say.
        let state_slots: Box<[Slot]> = pick(|h| h.states)
            .into_vec()
            .into_iter()
            .filter(|s| !s.states.is_empty())
            .collect();
        let mut inv_masses = [0.0; MAX_BODIES];
        for i in 0..nb {
            inv_masses[i] = 1.0 / masses[i];
        }
        let fused = Fused::new(&slots, &setup, &masses[..nb], track_energy);
        let dynamics = Dynamics {
            model,
            slots: slots.into(),
            pivot_slots,
            rest_slots,
            force_slots,
            state_slots,
            params,
            setup,
            masses,
            inv_masses,
            inv_body_mass: 1.0 / m1,
            n_bodies: nb,
            track_energy,
            dim,
            fused,
        };
        (dynamics, y0)
    }

    /// True when the equations of motion take the fused path for models
    /// built only from the built-in effects (for tests and benchmarks).
    #[doc(hidden)]
    pub fn uses_fused_path(&self) -> bool {
        self.fused.is_some()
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
        &self.setup
    }

    /// Masses of the extra point masses (kg), in state order.
    pub fn extra_masses(&self) -> &[f64] {
        &self.masses[..self.n_bodies]
    }

    /// Number of extra point masses.
    pub fn n_bodies(&self) -> usize {
        self.n_bodies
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
        let mut pos = self.setup.body_mass * b.pos;
        let mut vel = self.setup.body_mass * b.vel;
        for i in 0..self.n_bodies {
            let p = self.extra_body(y, i);
            pos += self.masses[i] * p.pos;
            vel += self.masses[i] * p.vel;
        }
        let inv = 1.0 / self.setup.mass;
        Point {
            pos: inv * pos,
            vel: inv * vel,
        }
    }

    /// Mechanical energy of a state: kinetic + gravitational + every effect's
    /// stored energy (J).
    pub fn energy(&self, t: f64, y: &[f64]) -> f64 {
        let g = self.setup.gravity;
        let b = self.body(y);
        let mut e =
            0.5 * self.setup.body_mass * b.vel.dot(b.vel) + self.setup.body_mass * g * b.pos.y;
        for i in 0..self.n_bodies {
            let p = self.extra_body(y, i);
            e += 0.5 * self.masses[i] * p.vel.dot(p.vel) + self.masses[i] * g * p.pos.y;
        }
        let mut bodies = [Point::default(); MAX_BODIES];
        let snap = self.snapshot(t, y, &mut bodies);
        let bodies = &bodies[..self.n_bodies];
        for slot in self.slots.iter() {
            let own = slot.own(y, bodies, &self.masses);
            e += slot.effect.energy(&slot.params, &snap, &own).stored;
        }
        e
    }

    /// Accumulated non-conservative work W (J) of a state, when tracked.
    pub fn work(&self, y: &[f64]) -> Option<f64> {
        self.track_energy.then(|| y[self.dim - 1])
    }

    /// Every effect's reported outputs at a state.
    pub fn outputs(&self, t: f64, y: &[f64]) -> Vec<(&'static str, f64)> {
        let mut out = Vec::new();
        let mut bodies = [Point::default(); MAX_BODIES];
        let snap = self.snapshot(t, y, &mut bodies);
        let bodies = &bodies[..self.n_bodies];
        for slot in self.slots.iter() {
            let own = slot.own(y, bodies, &self.masses);
            out.extend(slot.effect.outputs(&slot.params, &snap, &own));
        }
        out
    }

    /// The pivot at time `t`: at rest at the origin unless an effect moves it.
    #[inline(always)]
    fn pivot(&self, t: f64) -> Pivot {
        if let Some(f) = &self.fused {
            return f.pivot(t);
        }
        let mut pivot = Pivot::default();
        for slot in self.pivot_slots.iter() {
            slot.effect.pivot(&slot.params, t, &mut pivot);
        }
        pivot
    }

    /// The snapshot (pivot, leg, rest length) of a state; writes the extra
    /// bodies' points into `bodies` (the caller's array, which saves a copy).
    #[inline(always)]
    fn snapshot(&self, t: f64, y: &[f64], bodies: &mut [Point; MAX_BODIES]) -> Snapshot<'_> {
        let pivot = self.pivot(t);
        let body = point(y, 0);
        let rel = body.pos - pivot.pos;
        let vrel = body.vel - pivot.vel;
        let r = rel.norm();
        let inv_r = 1.0 / r;
        let e_r = inv_r * rel;
        let e_t = Vec2::new(e_r.y, -e_r.x);
        let leg = Leg {
            length: r,
            rate: vrel.dot(e_r),
            // α from the ground ahead of the foot (−x) to the leg. Only
            // effects that read it need it (leg lengthening does), but any
            // effect may, so it is always computed, with an atan2 that agrees
            // with the library's to a few ulp at a third of the cost.
            angle: leg_angle(rel),
            angle_rate: vrel.dot(e_t) * inv_r,
            e_r,
            e_t,
        };
        let mut rest = RestLength {
            value: self.setup.leg0,
            rate: 0.0,
        };
        for slot in self.rest_slots.iter() {
            slot.effect
                .rest_length(&slot.params, &leg, &self.setup, &mut rest);
        }
        // (≤ MAX_BODIES by construction; saying so lets the compiler drop
        // the bounds checks in these small loops.)
        let nb = self.n_bodies.min(MAX_BODIES);
        let yb = &y[4..4 + 4 * nb];
        for (i, b) in bodies[..nb].iter_mut().enumerate() {
            *b = point(yb, 4 * i);
        }
        // Built last, in the caller's place.
        Snapshot {
            t,
            setup: &self.setup,
            pivot,
            body,
            leg,
            rest,
        }
    }

    /// Evaluates the equations of motion: writes dy/dt and returns the
    /// forces and geometry of the instant.
    #[inline(always)]
    pub fn evaluate(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Eval {
        match &self.fused {
            Some(f) if f.has_swing() => f.evaluate::<true, true, false>(t, y, dy),
            Some(f) => f.evaluate::<true, false, false>(t, y, dy),
            None => self.evaluate_generic(t, y, dy),
        }
    }

    /// The ground reaction force on the jumper at state `y` (N), and the
    /// derivative into `dy`: [`Dynamics::evaluate`]'s `grf` by the cheapest
    /// path (for the presets' two-mass shape, the integrator's kernel, equal
    /// to rounding), for sampling the GRF at many instants.
    #[inline]
    pub(crate) fn grf(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Vec2 {
        match &self.fused {
            Some(f) if f.has_swing() && f.is_plain() => f.two_mass_plain_grf(y, dy),
            Some(f) if f.has_swing() => f.evaluate::<false, true, false>(t, y, dy).grf,
            Some(f) => f.evaluate::<false, false, false>(t, y, dy).grf,
            None => self.evaluate_generic(t, y, dy).grf,
        }
    }

    /// [`Dynamics::evaluate`] through the effects' hooks (any model).
    #[inline(always)]
    fn evaluate_generic(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Eval {
        let g = self.setup.gravity;
        let nb = self.n_bodies.min(MAX_BODIES);
        let mut bodies = [Point::default(); MAX_BODIES];
        let snap = &self.snapshot(t, y, &mut bodies);
        let bodies = &bodies[..nb];
        let mut leg_force = 0.0;
        let mut forces = [Vec2::ZERO; MAX_BODIES];
        for slot in self.force_slots.iter() {
            let own = slot.own(y, bodies, &self.masses);
            slot.effect.forces(
                &slot.params,
                snap,
                &own,
                &mut leg_force,
                &mut forces[slot.bodies.clone()],
            );
        }
        // Moment balance of the massless leg about the pivot.
        let c = snap.pivot.pos;
        let mut moment = 0.0;
        for i in 0..nb {
            moment += (bodies[i].pos - c).cross(forces[i]);
        }
        let leg = &snap.leg;
        // e_r × e_t = −1 in this frame (x forward, α measured from −x).
        let normal = if nb > 0 { moment / leg.length } else { 0.0 };
        let f1 = leg_force * leg.e_r + normal * leg.e_t;
        let mut grf = f1;
        let inv_m1 = self.inv_body_mass;
        let d = &mut dy[..4 + 4 * nb];
        d[0] = snap.body.vel.x;
        d[1] = snap.body.vel.y;
        d[2] = f1.x * inv_m1;
        d[3] = f1.y * inv_m1 - g;
        for i in 0..nb {
            let (b, f, inv_m) = (&bodies[i], forces[i], self.inv_masses[i]);
            grf += f;
            let o = 4 + 4 * i;
            d[o] = b.vel.x;
            d[o + 1] = b.vel.y;
            d[o + 2] = f.x * inv_m;
            d[o + 3] = f.y * inv_m - g;
        }
        for slot in self.state_slots.iter() {
            let own = slot.own(y, bodies, &self.masses);
            let d = &mut dy[slot.states.clone()];
            // What an effect leaves unwritten is zero.
            d.fill(0.0);
            slot.effect.state_derivatives(&slot.params, snap, &own, d);
        }
        if self.track_energy {
            // Non-conservative power: each effect's, plus the work of the
            // ground force at a moving point of application.
            let mut power = grf.dot(snap.pivot.vel);
            for slot in self.slots.iter() {
                let own = slot.own(y, bodies, &self.masses);
                power += slot.effect.energy(&slot.params, snap, &own).power;
            }
            dy[self.dim - 1] = power;
        }
        Eval {
            grf,
            leg_force,
            normal_force: normal,
            leg: snap.leg,
            rest: snap.rest,
            pivot: snap.pivot,
        }
    }

    /// Touch-down parameters of this dynamics.
    pub fn touchdown(&self) -> TouchDown {
        TouchDown::from_slice(&self.params[..TOUCHDOWN_LEN])
    }
}

#[inline(always)]
fn point(y: &[f64], o: usize) -> Point {
    // One bounds check for the four components.
    let [x, y, vx, vy] = *<&[f64; 4]>::try_from(&y[o..o + 4]).expect("four components");
    Point {
        pos: Vec2::new(x, y),
        vel: Vec2::new(vx, vy),
    }
}

impl Dynamics {
    /// Integrates the stance from `y0` (see [`crate::integrate::integrate`]).
    ///
    /// A model of built-in effects is integrated through `FusedSystem`, a
    /// system type of its own: the stepper is then compiled with the fused
    /// equations of motion inlined and its state size fixed, with no
    /// per-evaluation dispatch (what the generic path goes through
    /// [`Dynamics`]'s own `eval` for). Both give the same numbers, to rounding.
    pub fn integrate(&self, y0: &[f64], t_end: f64, method: Method, limits: &Limits) -> Solution {
        let Some(f) = &self.fused else {
            return integrate(self, 0.0, y0, t_end, method, limits);
        };
        macro_rules! run {
            ($swing:literal, $plain:literal, $blocks:literal) => {
                integrate_blocks::<_, $blocks>(
                    &FusedSystem::<$swing, $plain> {
                        dynamics: self,
                        fused: f,
                    },
                    0.0,
                    y0,
                    t_end,
                    method,
                    limits,
                )
            };
        }
        match (f.has_swing(), f.is_plain()) {
            (true, true) => run!(true, true, 2),
            (true, false) => run!(true, false, 2),
            (false, true) => run!(false, true, 1),
            (false, false) => run!(false, false, 1),
        }
    }
}

/// The equations of motion of a fused model as an [`OdeSystem`]; `SWING`
/// is whether it has the swing mass (8 states, else 4), `PLAIN` whether the
/// pivot is fixed and the leg force the spring's alone.
struct FusedSystem<'a, const SWING: bool, const PLAIN: bool> {
    dynamics: &'a Dynamics,
    fused: &'a Fused,
}

impl<const SWING: bool, const PLAIN: bool> OdeSystem for FusedSystem<'_, SWING, PLAIN> {
    fn dim(&self) -> usize {
        self.dynamics.dim
    }
    #[inline(always)]
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        if SWING && PLAIN {
            self.fused.two_mass_plain(y, dy)
        } else {
            self.fused
                .evaluate::<false, SWING, PLAIN>(t, y, dy)
                .leg_force
        }
    }
    fn check(&self, t: f64, y: &[f64]) -> Option<&'static str> {
        self.dynamics.check(t, y)
    }
}

impl OdeSystem for Dynamics {
    fn dim(&self) -> usize {
        self.dim
    }
    #[inline]
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        // Only the derivative and the event function (the leg force) are
        // needed here, which lets the fused path skip the leg angle when no
        // effect reads it.
        match &self.fused {
            Some(f) if f.has_swing() && f.is_plain() => f.two_mass_plain(y, dy),
            Some(f) if f.has_swing() => f.evaluate::<false, true, false>(t, y, dy).leg_force,
            Some(f) => f.evaluate::<false, false, false>(t, y, dy).leg_force,
            None => self.evaluate_generic(t, y, dy).leg_force,
        }
    }
    fn check(&self, t: f64, y: &[f64]) -> Option<&'static str> {
        let b = point(y, 0);
        if b.pos.y <= 0.0 {
            return Some("the body mass reached the ground: the leg collapsed");
        }
        let pivot = self.pivot(t);
        if (b.pos - pivot.pos).norm() < 0.2 * self.setup.leg0 {
            return Some("the leg shortened to less than 20% of its length: it collapsed");
        }
        None
    }
}
