//! `leg-spring`: the linear leg spring of the spring–mass model (paper Eq. 5).
//!
//! Force along the leg on the body mass: F = k (ℓ − r), pushing m1 away from
//! the pivot while the leg is shorter than its relaxed length ℓ. The leg is a
//! unilateral contact: take-off is the instant F returns to zero while the leg
//! extends (see [`crate::Outcome::TookOff`]).
//!
//! Energy: the spring stores ½ k (ℓ − r)². When ℓ changes (leg lengthening)
//! the spring does the extra work ∫ F dℓ on the system: that is the
//! non-conservative power F·dℓ/dt reported here.

use crate::decoded::{Builtin, LegForce};
use crate::effect::{Effect, EnergyTerms, Hooks, Own, Setup, Snapshot};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;

/// Linear leg spring with stiffness `k` (N/m).
#[derive(Debug, Clone, Copy, Default)]
pub struct LegSpring;

const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "k",
    unit: "N/m",
    description: "leg stiffness",
    // Table 1, model value: 14.6 ± 3.72 kN/m.
    default: 14_600.0,
    default_source: "Table 1 model mean (14.6 kN/m)",
    lower: 1_000.0,
    upper: 100_000.0,
    typical: (6_000.0, 35_000.0),
    scale: Scale::Linear,
    neutral: None,
}];

/// Adds the spring's force k (ℓ − r) for the shortening `dr` = ℓ − r (m) to
/// `leg_force` (N): the `forces` hook's arithmetic, shared with the built-ins'
/// kernel.
#[inline(always)]
pub(crate) fn add_force(k: f64, dr: f64, leg_force: &mut f64) {
    *leg_force += k * dr;
}

impl Effect for LegSpring {
    fn name(&self) -> &'static str {
        "leg-spring"
    }
    fn description(&self) -> &'static str {
        "Linear leg spring (paper Eq. 5): force along the leg F = k (l - r) on the body mass, \
         zero at touch-down; take-off when it returns to zero."
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            forces: true,
            ..Hooks::NONE
        }
    }
    #[inline]
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        _own: &Own<'_>,
        leg_force: &mut f64,
        _body_forces: &mut [Vec2],
    ) {
        add_force(p[0], snap.shortening(), leg_force);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        let dr = snap.shortening();
        EnergyTerms {
            stored: 0.5 * p[0] * dr * dr,
            power: p[0] * dr * snap.rest.rate,
        }
    }
    fn builtin(&self, p: &[f64], _setup: &Setup) -> Option<Builtin> {
        Some(Builtin::LegForce(LegForce::Spring(p[0])))
    }
}
