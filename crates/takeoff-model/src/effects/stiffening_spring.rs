//! `stiffening-spring`: a leg spring whose stiffness grows with compression.
//!
//! Adds F = k2 · Δr² (Δr = ℓ − r > 0) along the leg to the linear spring's
//! k · Δr, so the tangent stiffness is k + 2 k2 Δr: soft at touch-down and
//! take-off, stiff at maximum compression.
//!
//! Residual signature when it is missing from a fit: around the active peak
//! the measured force is higher and narrower than a linear spring's (positive
//! residual at mid-stance, negative on its flanks); the force–length curve
//! (Fig. 8D) bends upwards.
//!
//! Energy: stores k2 Δr³ / 3; a changing rest length makes it do the extra
//! work k2 Δr² dℓ/dt, reported as non-conservative power.

use crate::decoded::{Builtin, LegForce};
use crate::effect::{Effect, EnergyTerms, Hooks, Own, Setup, Snapshot};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;

/// Quadratic stiffening of the leg spring with coefficient `k2` (N/m²).
#[derive(Debug, Clone, Copy, Default)]
pub struct StiffeningSpring;

const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "k2",
    unit: "N/m^2",
    description: "quadratic stiffening: extra force k2 dr^2 at compression dr",
    // Not in the paper. 5e4 N/m² doubles the tangent stiffness of a
    // 15 kN/m leg at 15 cm compression.
    default: 50_000.0,
    default_source: "not in the paper; doubles a 15 kN/m leg's stiffness at 15 cm",
    lower: 0.0,
    upper: 1_000_000.0,
    typical: (0.0, 300_000.0),
    scale: Scale::Linear,
    neutral: Some(0.0),
}];

/// Adds the stiffening force k2 (ℓ − r)² for the shortening `dr` = ℓ − r (m)
/// to `leg_force` (N) while the leg is compressed (nothing is added
/// otherwise): the `forces` hook's arithmetic, shared with the built-ins'
/// kernel.
#[inline(always)]
pub(crate) fn add_force(k2: f64, dr: f64, leg_force: &mut f64) {
    if dr > 0.0 {
        *leg_force += k2 * dr * dr;
    }
}

impl Effect for StiffeningSpring {
    fn name(&self) -> &'static str {
        "stiffening-spring"
    }
    fn description(&self) -> &'static str {
        "Stiffening leg spring: extra force k2 dr^2 along the leg while compressed (dr = l - r > 0). \
         Signature when missing: active peak higher and narrower than a linear spring's."
    }
    fn signature(&self) -> &'static str {
        "a leg that stiffens with compression makes the active peak higher and narrower"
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
        add_force(p[0], snap.shortening(), leg_force);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        let dr = snap.shortening().max(0.0);
        EnergyTerms {
            stored: p[0] * dr * dr * dr / 3.0,
            power: p[0] * dr * dr * snap.rest.rate,
        }
    }
    fn builtin(&self, p: &[f64], _setup: &Setup) -> Option<Builtin> {
        Some(Builtin::LegForce(LegForce::Stiffening(p[0])))
    }
}
