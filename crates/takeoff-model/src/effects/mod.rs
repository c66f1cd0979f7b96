//! The built-in effects, one file each, with their physics and tests.

mod leg_lengthening;
mod leg_spring;
mod swing_mass;

pub use leg_lengthening::LegLengthening;
pub use leg_spring::LegSpring;
pub use swing_mass::{coupling_force, SwingMass};
