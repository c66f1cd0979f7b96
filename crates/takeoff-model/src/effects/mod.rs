//! The built-in effects, one file each, with their physics and tests.

//!
//! The paper's: [`LegSpring`] (Eq. 5), [`LegLengthening`] (Eq. 2),
//! [`SwingMass`] (Eqs. 6–9). Beyond the paper, for finding what a fit is
//! missing: [`CopShift`] (the paper's own remaining difference, Sec. 3.5),
//! [`LegDamping`] and [`StiffeningSpring`].

pub(crate) mod cop_shift;
mod leg_damping;
pub(crate) mod leg_lengthening;
mod leg_spring;
mod stiffening_spring;
pub(crate) mod swing_mass;

use crate::effect::{Leg, RestLength};

pub use cop_shift::CopShift;
pub use leg_damping::LegDamping;
pub use leg_lengthening::LegLengthening;
pub use leg_spring::LegSpring;
pub use stiffening_spring::StiffeningSpring;
pub use swing_mass::{coupling_force, SwingMass};

/// A built-in force along the leg with its constant, as
/// [`crate::effect::Builtin::LegForce`] carries it. Its arithmetic is the
/// effect's own (the functions its `forces` hook calls), so that a model of
/// built-ins and the same model through the hooks agree bit for bit.
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegForce {
    /// [`LegSpring`]: k (ℓ − r), k in N/m.
    Spring(f64),
    /// [`LegDamping`]: b d(ℓ − r)/dt, b in N s/m.
    Damping(f64),
    /// [`StiffeningSpring`]: k2 (ℓ − r)² while compressed, k2 in N/m².
    Stiffening(f64),
}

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
