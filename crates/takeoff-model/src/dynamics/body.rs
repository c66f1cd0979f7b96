//! The equations of motion, written once.
//!
//! [`equations`] is the one body of Newton's laws for the body mass and the
//! extra point masses, with the massless leg's moment balance (derived in
//! `docs/physics.md`; summarised in [`crate::dynamics`]). What differs
//! between models is a small set of [`Terms`]: where the pivot is, how the
//! relaxed leg length changes, which forces the leg carries, what internal
//! states evolve. The body is generic over them and compiled twice over:
//! for any model through the effects' hooks (`super::hooks::Hooked`, one
//! virtual call per hook) and for models of built-in effects through their
//! decoded parameters (`super::builtin::Shaped`, no dispatch at all), the
//! kernel chosen once when the dynamics is built. Both run the same
//! arithmetic in the same order, so they agree bit for bit
//! (`tests/fused.rs`).

use crate::effect::{Leg, Pivot, Point, RestLength, Setup, Snapshot};
use crate::fastmath::leg_angle;
use crate::model::MAX_BODIES;
use crate::vec2::Vec2;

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

/// What the equations of motion hold fixed for a stance, whatever the terms.
#[derive(Debug, Clone)]
pub(super) struct Core {
    /// Touch-down constants.
    pub(super) setup: Setup,
    /// Masses of the extra point masses (kg), in state order.
    pub(super) masses: [f64; MAX_BODIES],
    /// Their inverses (1/kg).
    pub(super) inv_masses: [f64; MAX_BODIES],
    /// 1 / m1 (1/kg).
    pub(super) inv_body_mass: f64,
    /// Length of the state vector.
    pub(super) dim: usize,
    /// The take-off event is the vertical GRF ([`crate::TakeOff::GroundForce`]
    /// with an extra mass), else the leg force.
    pub(super) ground_event: bool,
    /// The longest first step of the adaptive integrator (s).
    pub(super) first_step: f64,
}

/// The model-specific parts of the equations of motion, called in the
/// order of the [`crate::Effect`] hooks.
pub(super) trait Terms {
    /// Blocks of four states the integrator needs when the kernel's state
    /// size is fixed (`0`: decided at run time from the dimension).
    const BLOCKS: usize;
    /// What the integrator's system holds of these terms: a copy where they
    /// are plain numbers (so that the stepper, which reads them through one
    /// reference, may keep them in registers across evaluations), else a
    /// reference.
    type Stepper<'a>: Terms
    where
        Self: 'a;
    /// See [`Terms::Stepper`].
    fn stepper(&self) -> Self::Stepper<'_>;
    /// Number of extra point masses.
    fn n_bodies(&self) -> usize;
    /// True when a term reads the leg angle (otherwise it is computed only
    /// for a full evaluation).
    fn reads_angle(&self) -> bool;
    /// The pivot at time `t` (s).
    fn pivot(&self, t: f64) -> Pivot;
    /// Changes the relaxed leg length, which starts at r1(t0).
    fn rest_length(&self, leg: &Leg, setup: &Setup, rest: &mut RestLength);
    /// Adds the forces along the leg on m1 to `leg_force` (N) and writes the
    /// forces the leg applies to the extra `bodies` into `forces` (N).
    fn forces(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        leg_force: &mut f64,
        forces: &mut [Vec2],
    );
    /// Writes the derivatives of the internal states into `dy`.
    fn state_derivatives(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        dy: &mut [f64],
    );
    /// The non-conservative power (W) when the energy is tracked, given the
    /// ground reaction force `grf`; `None` when it is not.
    fn power(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        grf: Vec2,
    ) -> Option<f64>;
}

impl<T: Terms> Terms for &T {
    const BLOCKS: usize = T::BLOCKS;
    type Stepper<'a>
        = Self
    where
        Self: 'a;
    fn stepper(&self) -> Self {
        self
    }
    #[inline(always)]
    fn n_bodies(&self) -> usize {
        (**self).n_bodies()
    }
    #[inline(always)]
    fn reads_angle(&self) -> bool {
        (**self).reads_angle()
    }
    #[inline(always)]
    fn pivot(&self, t: f64) -> Pivot {
        (**self).pivot(t)
    }
    #[inline(always)]
    fn rest_length(&self, leg: &Leg, setup: &Setup, rest: &mut RestLength) {
        (**self).rest_length(leg, setup, rest)
    }
    #[inline(always)]
    fn forces(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        leg_force: &mut f64,
        forces: &mut [Vec2],
    ) {
        (**self).forces(snap, y, bodies, masses, leg_force, forces)
    }
    #[inline(always)]
    fn state_derivatives(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        dy: &mut [f64],
    ) {
        (**self).state_derivatives(snap, y, bodies, masses, dy)
    }
    #[inline(always)]
    fn power(
        &self,
        snap: &Snapshot<'_>,
        y: &[f64],
        bodies: &[Point],
        masses: &[f64],
        grf: Vec2,
    ) -> Option<f64> {
        (**self).power(snap, y, bodies, masses, grf)
    }
}

/// The snapshot (pivot, leg, rest length) of state `y` at `t`; writes the
/// extra bodies' points into `bodies` (the caller's array, which saves a
/// copy). The leg angle is computed when `angle` is true or a term reads it.
#[inline(always)]
pub(super) fn snapshot<'a, T: Terms>(
    core: &'a Core,
    terms: &T,
    t: f64,
    y: &[f64],
    angle: bool,
    bodies: &mut [Point; MAX_BODIES],
) -> Snapshot<'a> {
    let pivot = terms.pivot(t);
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
        // α from the ground ahead of the foot (−x) to the leg, with an
        // atan2 that agrees with the library's to a few ulp at a third of
        // the cost.
        angle: if angle || terms.reads_angle() {
            leg_angle(rel)
        } else {
            0.0
        },
        angle_rate: vrel.dot(e_t) * inv_r,
        e_r,
        e_t,
    };
    let mut rest = RestLength {
        value: core.setup.leg0,
        rate: 0.0,
    };
    terms.rest_length(&leg, &core.setup, &mut rest);
    // (≤ MAX_BODIES by construction; saying so lets the compiler drop the
    // bounds checks in this small loop.)
    let nb = terms.n_bodies().min(MAX_BODIES);
    let yb = &y[4..4 + 4 * nb];
    for (i, b) in bodies[..nb].iter_mut().enumerate() {
        *b = point(yb, 4 * i);
    }
    Snapshot {
        t,
        setup: &core.setup,
        pivot,
        body,
        leg,
        rest,
    }
}

/// Evaluates the equations of motion: writes dy/dt and returns the forces
/// and geometry of the instant. With `FULL = false` only the derivative and
/// the leg force are needed (the leg angle is then computed only when a term
/// reads it).
///
/// Newton in absolute coordinates: every extra mass i receives from the leg
/// the force F_i its term computes, m_i a_i = F_i − m_i g ŷ; the massless
/// leg's moments about the pivot C cancel, so m1 receives F_leg e_r + N e_t
/// with N = Σ (p_i − C) × F_i / r1; m1 a1 = F_leg e_r + N e_t − m1 g ŷ; the
/// ground reaction force is what the leg transmits, F_leg e_r + N e_t + Σ F_i.
#[inline(always)]
pub(super) fn equations<T: Terms, const FULL: bool>(
    core: &Core,
    terms: &T,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
) -> Eval {
    let g = core.setup.gravity;
    let nb = terms.n_bodies().min(MAX_BODIES);
    let mut bodies = [Point::default(); MAX_BODIES];
    let snap = &snapshot(core, terms, t, y, FULL, &mut bodies);
    let bodies = &bodies[..nb];
    let masses = &core.masses[..nb];
    let mut leg_force = 0.0;
    let mut forces = [Vec2::ZERO; MAX_BODIES];
    terms.forces(snap, y, bodies, masses, &mut leg_force, &mut forces[..nb]);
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
    let inv_m1 = core.inv_body_mass;
    let d = &mut dy[..4 + 4 * nb];
    d[0] = snap.body.vel.x;
    d[1] = snap.body.vel.y;
    d[2] = f1.x * inv_m1;
    d[3] = f1.y * inv_m1 - g;
    for i in 0..nb {
        let (b, f, inv_m) = (&bodies[i], forces[i], core.inv_masses[i]);
        grf += f;
        let o = 4 + 4 * i;
        d[o] = b.vel.x;
        d[o + 1] = b.vel.y;
        d[o + 2] = f.x * inv_m;
        d[o + 3] = f.y * inv_m - g;
    }
    terms.state_derivatives(snap, y, bodies, masses, dy);
    if let Some(power) = terms.power(snap, y, bodies, masses, grf) {
        dy[core.dim - 1] = power;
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

/// The point (position, velocity) at offset `o` of a state vector.
#[inline(always)]
pub(super) fn point(y: &[f64], o: usize) -> Point {
    // One bounds check for the four components.
    let [x, y, vx, vy] = *<&[f64; 4]>::try_from(&y[o..o + 4]).expect("four components");
    Point {
        pos: Vec2::new(x, y),
        vel: Vec2::new(vx, vy),
    }
}
