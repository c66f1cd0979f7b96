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

pub use cop_shift::CopShift;
pub use leg_damping::LegDamping;
pub use leg_lengthening::LegLengthening;
pub use leg_spring::LegSpring;
pub use stiffening_spring::StiffeningSpring;
pub use swing_mass::{coupling_force, SwingMass};
