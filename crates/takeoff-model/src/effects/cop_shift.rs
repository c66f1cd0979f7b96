//! `cop-shift`: the point of force application (centre of pressure, COP)
//! moves forward along the foot during contact.
//!
//! The paper's remaining systematic difference (Sec. 3.5, Fig. 8B): "the
//! point of centre of pressure shifts during the ground contact". The foot
//! lands heel first, so the COP starts a distance s behind the ball of the
//! foot (the origin) and rolls forward to it over a time τ, arriving smoothly:
//!
//! x_C(t) = −s (1 − t/τ)²  for t < τ,   x_C = 0 afterwards.
//!
//! The leg (and its force) then runs from the COP to the body, so during the
//! roll the GRF points more steeply than from the ball of the foot: the
//! measured force direction in the Fx–Fy plane is steeper early in contact,
//! exactly the deviation of Fig. 8B. Residual signature when it is missing:
//! Fx more negative (braking) than the model's early in stance with a
//! force-angle error that decays over τ.
//!
//! Energy: the ground does the work F_G · ẋ_C on the jumper at a moving
//! point of application; the core accounts for it.

use crate::decoded::{Builtin, Shift};
use crate::effect::{Effect, Hooks, Pivot, Setup};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;

/// Heel-to-ball roll of the centre of pressure: distance `cop_shift_m` over
/// `cop_shift_time_s`.
#[derive(Debug, Clone, Copy, Default)]
pub struct CopShift;

const PARAMS: [ParamSpec; 2] = [
    ParamSpec {
        name: "cop_shift_m",
        unit: "m",
        description: "distance the centre of pressure starts behind the ball of the foot",
        // A few centimetres: heel strike to ball of the foot in a flat-footed plant.
        default: 0.05,
        default_source: "not in the paper; a few cm (heel-to-ball roll)",
        lower: 0.0,
        upper: 0.2,
        typical: (0.0, 0.12),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
    ParamSpec {
        name: "cop_shift_time_s",
        unit: "s",
        description: "time the centre of pressure takes to reach the ball of the foot",
        default: 0.06,
        default_source: "not in the paper; about half the contact time",
        lower: 0.01,
        upper: 0.3,
        typical: (0.02, 0.15),
        scale: Scale::Linear,
        neutral: None,
    },
];

/// The pivot hook's arithmetic, shared with the built-ins' kernel
/// (`dynamics/builtin.rs`) so that both agree bit for bit.
#[inline(always)]
fn shift_pivot(s: f64, tau: f64, t: f64, pivot: &mut Pivot) {
    if t < tau {
        let u = 1.0 - t / tau;
        pivot.pos += Vec2::new(-s * u * u, 0.0);
        pivot.vel += Vec2::new(2.0 * s * u / tau, 0.0);
    }
}

impl Shift {
    /// Moves `pivot` as the `pivot` hook does at time `t` (s).
    #[inline(always)]
    pub(crate) fn apply(&self, t: f64, pivot: &mut Pivot) {
        shift_pivot(self.s, self.tau, t, pivot);
    }
}

impl Effect for CopShift {
    fn name(&self) -> &'static str {
        "cop-shift"
    }
    fn description(&self) -> &'static str {
        "Centre-of-pressure shift: the point of force application starts cop_shift_m behind the ball \
         of the foot and rolls forward to it over cop_shift_time_s. Signature when missing: early GRF \
         steeper than the model's (Fig. 8B), braking force under-predicted."
    }
    fn signature(&self) -> &'static str {
        "a centre of pressure rolling from heel to ball steepens the early force and adds braking"
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            pivot: true,
            ..Hooks::NONE
        }
    }
    #[inline]
    fn pivot(&self, p: &[f64], t: f64, pivot: &mut Pivot) {
        shift_pivot(p[0], p[1], t, pivot);
    }
    fn builtin(&self, p: &[f64], _setup: &Setup) -> Option<Builtin> {
        Some(Builtin::CopShift(Shift { s: p[0], tau: p[1] }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pivot_rolls_from_behind_the_ball_and_arrives_at_rest() {
        // Source: the defining formula; x(0) = −s, x(τ) = 0, ẋ(τ) = 0.
        let p = [0.05, 0.06];
        let at = |t| {
            let mut pv = Pivot::default();
            CopShift.pivot(&p, t, &mut pv);
            pv
        };
        assert!((at(0.0).pos.x + 0.05).abs() < 1e-15);
        assert!((at(0.0).vel.x - 2.0 * 0.05 / 0.06).abs() < 1e-12);
        assert!(at(0.06).pos.x.abs() < 1e-15 && at(0.06).vel.x.abs() < 1e-15);
        assert_eq!(at(0.1).pos, Vec2::ZERO);
        // Velocity is the derivative of position (central difference).
        let h = 1e-7;
        let fd = (at(0.02 + h).pos.x - at(0.02 - h).pos.x) / (2.0 * h);
        assert!((fd - at(0.02).vel.x).abs() < 1e-6);
    }
}
