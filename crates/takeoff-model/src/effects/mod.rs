//! The built-in effects, one file each, with their physics and tests.

//!
//! The paper's: [`LegSpring`] (Eq. 5), [`LegLengthening`] (Eq. 2),
//! [`SwingMass`] (Eqs. 6–9). Beyond the paper, for finding what a fit is
//! missing: [`CopShift`] (the paper's own remaining difference, Sec. 3.5),
//! [`LegDamping`] and [`StiffeningSpring`].

pub(crate) mod cop_shift;
pub mod discovered;
mod leg_damping;
pub(crate) mod leg_lengthening;
mod leg_spring;
mod stiffening_spring;
pub(crate) mod swing_mass;

use crate::decoded::LegForce;
use crate::effect::{Leg, RestLength};

pub use cop_shift::CopShift;
pub use discovered::{Discovered, DiscoveredSpec};
pub use leg_damping::LegDamping;
pub use leg_lengthening::LegLengthening;
pub use leg_spring::LegSpring;
pub use stiffening_spring::StiffeningSpring;
pub use swing_mass::{coupling_force, SwingMass};

impl LegForce {
    /// Adds this force to `leg_force` (N) for the relaxed length `rest` and
    /// the leg `leg`.
    #[inline(always)]
    pub(crate) fn add(self, rest: &RestLength, leg: &Leg, leg_force: &mut f64) {
        match self {
            LegForce::Spring(k) => leg_spring::add_force(k, rest.value - leg.length, leg_force),
            LegForce::Damping(b) => leg_damping::add_force(b, rest.rate - leg.rate, leg_force),
            LegForce::Stiffening(k2) => {
                stiffening_spring::add_force(k2, rest.value - leg.length, leg_force)
            }
        }
    }
}
