//! The terms of any model: the effects' hooks, called through the
//! [`Effect`] trait objects in model order.

use super::body::Terms;
use crate::effect::{Effect, Hooks, Leg, Own, Pivot, Point, RestLength, Setup, Snapshot};
use crate::vec2::Vec2;
use std::ops::Range;
use std::sync::Arc;

/// One effect, resolved for the hot path: its own parameters copied out of
/// the parameter vector, and where its bodies and states sit, so that an
/// evaluation of the equations of motion does no index arithmetic of its own.
#[derive(Debug, Clone)]
pub(super) struct Slot {
    pub(super) effect: Arc<dyn Effect>,
    /// The effect's parameters (a copy of its range of the parameter vector).
    pub(super) params: Box<[f64]>,
    /// Indices of the effect's point masses among the extra bodies.
    pub(super) bodies: Range<usize>,
    /// Positions of the effect's internal states in the state vector.
    pub(super) states: Range<usize>,
}

impl Slot {
    /// The effect's own bodies, states and masses.
    #[inline(always)]
    pub(super) fn own<'a>(&self, y: &'a [f64], bodies: &'a [Point], masses: &'a [f64]) -> Own<'a> {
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

/// A model's effects as [`Terms`]: every hook through its trait object.
#[derive(Debug, Clone)]
pub(super) struct Hooked {
    /// Every effect, in model order (energy and outputs).
    pub(super) slots: Box<[Slot]>,
    /// The effects that implement each hook, in model order: the equations
    /// of motion call only these.
    pivot_slots: Box<[Slot]>,
    rest_slots: Box<[Slot]>,
    force_slots: Box<[Slot]>,
    state_slots: Box<[Slot]>,
    n_bodies: usize,
    track_energy: bool,
}

impl Hooked {
    /// The terms of `slots` (every effect, in model order), with `n_bodies`
    /// extra point masses; `track_energy` adds the non-conservative power.
    pub(super) fn new(slots: Vec<Slot>, n_bodies: usize, track_energy: bool) -> Hooked {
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
        Hooked {
            slots: slots.into(),
            pivot_slots,
            rest_slots,
            force_slots,
            state_slots,
            n_bodies,
            track_energy,
        }
    }
}

impl Terms for Hooked {
    const BLOCKS: usize = 0;
    type Stepper<'a> = &'a Hooked;

    fn stepper(&self) -> &Hooked {
        self
    }

    #[inline(always)]
    fn n_bodies(&self) -> usize {
        self.n_bodies
    }

    #[inline(always)]
    fn reads_angle(&self) -> bool {
        // Any effect may read it.
        true
    }

    #[inline(always)]
    fn pivot(&self, t: f64) -> Pivot {
        let mut pivot = Pivot::default();
        for slot in self.pivot_slots.iter() {
            slot.effect.pivot(&slot.params, t, &mut pivot);
        }
        pivot
    }

    #[inline(always)]
    fn rest_length(&self, leg: &Leg, setup: &Setup, rest: &mut RestLength) {
        for slot in self.rest_slots.iter() {
            slot.effect.rest_length(&slot.params, leg, setup, rest);
        }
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
        for slot in self.force_slots.iter() {
            let own = slot.own(y, bodies, masses);
            slot.effect.forces(
                &slot.params,
                snap,
                &own,
                leg_force,
                &mut forces[slot.bodies.clone()],
            );
        }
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
        for slot in self.state_slots.iter() {
            let own = slot.own(y, bodies, masses);
            let d = &mut dy[slot.states.clone()];
            // What an effect leaves unwritten is zero.
            d.fill(0.0);
            slot.effect.state_derivatives(&slot.params, snap, &own, d);
        }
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
        if !self.track_energy {
            return None;
        }
        // Each effect's non-conservative power, plus the work of the ground
        // force at a moving point of application.
        let mut power = grf.dot(snap.pivot.vel);
        for slot in self.slots.iter() {
            let own = slot.own(y, bodies, masses);
            power += slot.effect.energy(&slot.params, snap, &own).power;
        }
        Some(power)
    }
}
