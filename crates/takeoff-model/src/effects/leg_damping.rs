//! `leg-damping`: a linear viscous element in parallel with the leg spring.
//!
//! Force along the leg on the body mass: F_d = b · d(ℓ − r)/dt, resisting
//! compression and extension alike. It adds force while the leg shortens,
//! removes it while the leg lengthens (so the jumper takes off earlier and
//! with less energy), and, because the leg is compressing at touch-down, it
//! loads the leg at once: a step of b · |ṙ(0)| in the GRF at touch-down.
//!
//! Residual signature when it is missing from a fit: the measured force rises
//! faster than the model's at touch-down, exceeds it in the compression half
//! and falls short in the extension half (force–length loop, Fig. 8D, wider
//! than a spring's); the measured contact is shorter.
//!
//! Energy: it stores none and feeds F_d · ṙ into the system (the work its
//! force does on the body mass; negative overall).

use crate::decoded::{Builtin, LegForce};
use crate::effect::{Effect, EnergyTerms, Hooks, Own, Setup, Snapshot};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;

/// Viscous leg damping with coefficient `b` (N s/m).
#[derive(Debug, Clone, Copy, Default)]
pub struct LegDamping;

const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "b",
    unit: "N s/m",
    description: "viscous damping coefficient of the leg",
    // No value in the paper (its leg is purely elastic); 100 N s/m is a
    // moderate leg damping for running models.
    default: 100.0,
    default_source: "not in the paper; a moderate running-model value",
    lower: 0.0,
    upper: 3_000.0,
    typical: (0.0, 800.0),
    scale: Scale::Linear,
    neutral: Some(0.0),
}];

/// Adds the damper's force b d(ℓ − r)/dt for the shortening rate `dr_dt`
/// (m/s) to `leg_force` (N): the `forces` hook's arithmetic, shared with the
/// built-ins' kernel.
#[inline(always)]
pub(crate) fn add_force(b: f64, dr_dt: f64, leg_force: &mut f64) {
    *leg_force += b * dr_dt;
}

impl Effect for LegDamping {
    fn name(&self) -> &'static str {
        "leg-damping"
    }
    fn description(&self) -> &'static str {
        "Viscous leg damping in parallel with the leg spring: F = b d(l - r)/dt along the leg. \
         Signature when missing: force too low while the leg compresses, too high while it extends."
    }
    fn signature(&self) -> &'static str {
        "a viscous leg adds force while it shortens and removes it while it lengthens"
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
        _b: &mut [Vec2],
    ) {
        add_force(p[0], snap.shortening_rate(), leg_force);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        EnergyTerms {
            stored: 0.0,
            power: p[0] * snap.shortening_rate() * snap.leg.rate,
        }
    }
    fn builtin(&self, p: &[f64], _setup: &Setup) -> Option<Builtin> {
        Some(Builtin::LegForce(LegForce::Damping(p[0])))
    }
}
