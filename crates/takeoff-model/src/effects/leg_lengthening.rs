//! `leg-lengthening`: the relaxed leg length grows with the leg angle
//! (paper Eq. 2): ℓ(α) = ℓ0 + ε (α − α0), with ε in m/deg as in Table 1.
//!
//! ℓ0 is the body mass's distance from the pivot at touch-down, so the leg is
//! relaxed at touch-down. The lengthening is an actuation (the jumper
//! straightens the knee): it feeds the work ∫ k (ℓ − r) dℓ into the system,
//! booked by the leg spring.

use crate::decoded::Builtin;
use crate::effect::{Effect, Hooks, Leg, RestLength, Setup};
use crate::param::{ParamSpec, Scale};

/// Leg lengthening with constant `eps` (m/deg).
#[derive(Debug, Clone, Copy, Default)]
pub struct LegLengthening;

const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "eps",
    unit: "m/deg",
    description: "leg lengthening per degree of leg rotation",
    // Table 1, model value: 3.36 ± 1.44 × 10⁻³ m/deg.
    default: 3.36e-3,
    default_source: "Table 1 model mean (3.36e-3 m/deg)",
    lower: -5e-3,
    upper: 2e-2,
    typical: (0.0, 8e-3),
    scale: Scale::Linear,
    neutral: Some(0.0),
}];

/// Degrees per radian: ε is declared per degree, the leg angle is in radians.
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// ε in m/rad from the parameter in m/deg.
#[inline(always)]
pub(crate) fn eps_per_rad(eps_per_deg: f64) -> f64 {
    eps_per_deg * DEG_PER_RAD
}

/// The rest-length hook's arithmetic (ε in m/rad), shared with the
/// built-ins' kernel (`dynamics/builtin.rs`) so that both agree bit for bit.
#[inline(always)]
pub(crate) fn lengthen(eps: f64, leg: &Leg, angle0: f64, rest: &mut RestLength) {
    rest.value += eps * (leg.angle - angle0);
    rest.rate += eps * leg.angle_rate;
}

impl Effect for LegLengthening {
    fn name(&self) -> &'static str {
        "leg-lengthening"
    }
    fn description(&self) -> &'static str {
        "Leg lengthening (paper Eq. 2): the relaxed leg length grows linearly with the leg angle, \
         l = l0 + eps (alpha - alpha0), eps in m/deg."
    }
    fn signature(&self) -> &'static str {
        "a leg that lengthens as it rotates keeps pushing later into the stance: a longer, higher active phase"
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            rest_length: true,
            ..Hooks::NONE
        }
    }
    #[inline]
    fn rest_length(&self, p: &[f64], leg: &Leg, setup: &Setup, rest: &mut RestLength) {
        lengthen(eps_per_rad(p[0]), leg, setup.angle0, rest);
    }
    fn builtin(&self, p: &[f64], _setup: &Setup) -> Option<Builtin> {
        Some(Builtin::Lengthening(eps_per_rad(p[0])))
    }
}
