//! The terms of a model made only of built-in effects, in plain fields.
//!
//! The hooks path pays for the effects being trait objects: a virtual call
//! per hook, slot loops, an `Own` per call. When every effect of a model is a
//! built-in ([`crate::Effect::builtin`] decodes its parameters) and energy is
//! not tracked, [`Builtins`] holds the decoded terms and [`Shaped`] compiles
//! the one body of the equations of motion for the model's shape (with or
//! without the swing mass; with a fixed pivot and a lone spring or not), so
//! that the integrator's stepper is compiled with the whole evaluation
//! inlined. The arithmetic is the effects' own functions, in model order, so
//! that the result equals the hooks path's bit for bit.

use super::body::Terms;
use super::hooks::Slot;
use crate::decoded::{Builtin, Coupling, LegForce, Shift};
use crate::effect::{Leg, Pivot, Point, RestLength, Setup, Snapshot};
use crate::effects::leg_lengthening::lengthen;
use crate::vec2::Vec2;

/// Most leg-force terms a model of built-ins can have (one of each kind).
const MAX_LEG_FORCES: usize = 3;

/// A model of built-in effects, resolved into its decoded terms.
#[derive(Debug, Clone, Copy)]
pub(super) struct Builtins {
    /// Centre-of-pressure shift.
    cop: Option<Shift>,
    /// Leg lengthening ε (m/rad).
    eps: Option<f64>,
    /// The leg-force terms in model order (their sum's rounding depends on it).
    leg_forces: [Option<LegForce>; MAX_LEG_FORCES],
    /// The leg spring's k when it is the only leg-force term (the presets).
    spring_only: Option<f64>,
    /// The swing mass's coupling.
    swing: Option<Coupling>,
}

impl Builtins {
    /// The built-in form of `slots` (every effect, in model order), or `None`
    /// when an effect is not a built-in (or does not look like one), a kind
    /// appears twice or the energy is tracked (which needs every effect's
    /// power: the hooks path).
    pub(super) fn new(slots: &[Slot], setup: &Setup, track_energy: bool) -> Option<Builtins> {
        if track_energy {
            return None;
        }
        let mut b = Builtins {
            cop: None,
            eps: None,
            leg_forces: [None; MAX_LEG_FORCES],
            spring_only: None,
            swing: None,
        };
        let mut n_forces = 0;
        for slot in slots {
            let e = &slot.effect;
            let term = e.builtin(&slot.params, setup)?;
            // A guard against an effect that claims to be a built-in it is
            // not: only the swing mass has a body, none has states.
            let bodies = usize::from(matches!(term, Builtin::SwingMass(_)));
            if e.bodies() != bodies || slot.bodies.len() != bodies || e.states() != 0 {
                return None;
            }
            match term {
                Builtin::LegForce(f) => {
                    let same = |g: &Option<LegForce>| {
                        g.is_some_and(|g| std::mem::discriminant(&g) == std::mem::discriminant(&f))
                    };
                    if b.leg_forces.iter().any(same) || n_forces == MAX_LEG_FORCES {
                        return None;
                    }
                    b.leg_forces[n_forces] = Some(f);
                    n_forces += 1;
                }
                Builtin::Lengthening(eps) => {
                    b.eps.replace(eps).is_none().then_some(())?;
                }
                Builtin::CopShift(s) => {
                    b.cop.replace(s).is_none().then_some(())?;
                }
                Builtin::SwingMass(c) => {
                    b.swing.replace(c).is_none().then_some(())?;
                }
            }
        }
        if let [Some(LegForce::Spring(k)), None, None] = b.leg_forces {
            b.spring_only = Some(k);
        }
        Some(b)
    }

    /// True when the model has the swing mass (one extra body).
    pub(super) fn has_swing(&self) -> bool {
        self.swing.is_some()
    }

    /// True when the pivot stays at the foot and the leg force is the
    /// spring's alone (the three presets, and any leg lengthening or swing
    /// mass added to the spring).
    pub(super) fn is_plain(&self) -> bool {
        self.cop.is_none() && self.spring_only.is_some()
    }
}

/// [`Builtins`] compiled for one shape: `SWING` whether the model has the
/// swing mass (8 states, else 4), `PLAIN` whether [`Builtins::is_plain`]
/// (the pivot and the leg force then need no tests).
#[derive(Debug, Clone, Copy)]
pub(super) struct Shaped<const SWING: bool, const PLAIN: bool>(pub(super) Builtins);

impl<const SWING: bool, const PLAIN: bool> Terms for Shaped<SWING, PLAIN> {
    const BLOCKS: usize = if SWING { 2 } else { 1 };
    type Stepper<'a> = Self;

    fn stepper(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn n_bodies(&self) -> usize {
        usize::from(SWING)
    }

    #[inline(always)]
    fn reads_angle(&self) -> bool {
        self.0.eps.is_some()
    }

    #[inline(always)]
    fn pivot(&self, t: f64) -> Pivot {
        let mut pivot = Pivot::default();
        if !PLAIN {
            if let Some(s) = &self.0.cop {
                s.apply(t, &mut pivot);
            }
        }
        pivot
    }

    #[inline(always)]
    fn rest_length(&self, leg: &Leg, setup: &Setup, rest: &mut RestLength) {
        if let Some(eps) = self.0.eps {
            lengthen(eps, leg, setup.angle0, rest);
        }
    }

    #[inline(always)]
    fn forces(
        &self,
        snap: &Snapshot<'_>,
        _y: &[f64],
        bodies: &[Point],
        _masses: &[f64],
        leg_force: &mut f64,
        forces: &mut [Vec2],
    ) {
        let b = &self.0;
        if PLAIN {
            LegForce::Spring(b.spring_only.unwrap_or(0.0)).add(&snap.rest, &snap.leg, leg_force);
        } else if let Some(k) = b.spring_only {
            LegForce::Spring(k).add(&snap.rest, &snap.leg, leg_force);
        } else {
            for f in b.leg_forces.iter().map_while(|f| *f) {
                f.add(&snap.rest, &snap.leg, leg_force);
            }
        }
        if SWING {
            let s = b.swing.as_ref().expect("SWING matches the model");
            forces[0] = s.force(&snap.pivot, &snap.leg, &bodies[0]);
        }
    }

    #[inline(always)]
    fn state_derivatives(
        &self,
        _snap: &Snapshot<'_>,
        _y: &[f64],
        _bodies: &[Point],
        _masses: &[f64],
        _dy: &mut [f64],
    ) {
        // No built-in has internal states.
    }

    #[inline(always)]
    fn power(
        &self,
        _snap: &Snapshot<'_>,
        _y: &[f64],
        _bodies: &[Point],
        _masses: &[f64],
        _grf: Vec2,
    ) -> Option<f64> {
        // Energy tracking takes the hooks path.
        None
    }
}
