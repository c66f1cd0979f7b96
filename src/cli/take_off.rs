//! `--take-off`: when the model's foot leaves the ground (docs/physics.md §2.6).

use takeoff_model::TakeOff;

/// The take-off criterion, as the command line names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TakeOffArg {
    /// When the vertical ground reaction force returns to zero: the ground
    /// can no longer push (the default).
    GroundForce,
    /// The paper's criterion: when the leg force returns to zero (with a swing
    /// mass the GRF then drops to zero in one step).
    LegForce,
}

impl From<TakeOffArg> for TakeOff {
    fn from(a: TakeOffArg) -> TakeOff {
        match a {
            TakeOffArg::GroundForce => TakeOff::GroundForce,
            TakeOffArg::LegForce => TakeOff::LegForce,
        }
    }
}
