//! The [`Effect`] trait: one physical ingredient of a take-off model.
//!
//! A model is the body mass m1 on a massless leg pinned at a pivot (the point
//! of force application; the ball of the foot unless an effect moves it),
//! plus a list of effects. At every evaluation of the equations of motion the
//! core calls each effect's hooks in a fixed order:
//!
//! 1. [`Effect::pivot`]: where the leg meets the ground, and how fast that point moves;
//! 2. the core computes the leg's geometry (length r, angle α and their rates);
//! 3. [`Effect::rest_length`]: the relaxed leg length ℓ and its rate;
//! 4. [`Effect::forces`]: the force along the leg on m1, and forces that the leg
//!    applies to the effect's own point masses (if it declared any);
//! 5. the core balances the torque on the massless leg, which fixes the normal
//!    force on m1, and computes every acceleration and the ground reaction force;
//! 6. [`Effect::state_derivatives`]: derivatives of the effect's own internal state.
//!
//! All quantities are SI (m, s, kg, N, rad) inside the hooks. Parameters arrive
//! in the units the effect declared in its [`ParamSpec`]s (for example m/deg),
//! and the effect converts them.

use crate::decoded::Builtin;
use crate::param::ParamSpec;
use crate::vec2::Vec2;
use std::fmt;

/// Position and velocity of a point, relative to the fixed origin at the ball
/// of the foot at touch-down (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Point {
    /// Position (m).
    pub pos: Vec2,
    /// Velocity (m/s).
    pub vel: Vec2,
}

/// The point where the leg meets the ground (the centre of pressure).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pivot {
    /// Position (m); starts at the origin unless an effect moves it.
    pub pos: Vec2,
    /// Velocity (m/s).
    pub vel: Vec2,
}

/// Geometry of the leg: the line from the pivot to the body mass m1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Length r (m).
    pub length: f64,
    /// Rate of change of the length, ṙ (m/s; + lengthening).
    pub rate: f64,
    /// Leg angle α (rad): between the ground ahead of the foot and the line to
    /// the body, α0 < 90° at touch-down, growing through 90° during stance.
    pub angle: f64,
    /// α̇ (rad/s).
    pub angle_rate: f64,
    /// Unit vector from the pivot to the body, (−cos α, sin α).
    pub e_r: Vec2,
    /// Unit vector of increasing α, (sin α, cos α). Note e_r × e_t = −1.
    pub e_t: Vec2,
}

/// The relaxed leg length ℓ and its rate of change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestLength {
    /// ℓ (m).
    pub value: f64,
    /// dℓ/dt (m/s).
    pub rate: f64,
}

/// Constants fixed at touch-down, the same for the whole stance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// Total body mass m (kg).
    pub mass: f64,
    /// Mass of the body point m1 (kg): m minus every effect's point masses.
    pub body_mass: f64,
    /// Distance from the pivot to m1 at touch-down, r1(t0) (m). The leg is
    /// relaxed at touch-down, so ℓ starts here.
    pub leg0: f64,
    /// Leg angle of m1 at touch-down (rad).
    pub angle0: f64,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
}

/// A point mass that an effect adds to the model (for example the swing mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodySpec {
    /// Share of the total mass, m_i / m, in (0, 1).
    pub mass_share: f64,
    /// Initial distance from the pivot as a fraction of r1(t0), on the leg line
    /// (the paper's λ for the swing mass).
    pub leg_fraction: f64,
    /// Initial absolute velocity (m/s).
    pub velocity: Vec2,
}

/// Everything an effect can read when it computes forces.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Time since touch-down (s).
    pub t: f64,
    /// Touch-down constants.
    pub setup: &'a Setup,
    /// The pivot.
    pub pivot: Pivot,
    /// The body mass m1.
    pub body: Point,
    /// The leg from the pivot to m1.
    pub leg: Leg,
    /// The relaxed leg length after every effect's [`Effect::rest_length`].
    pub rest: RestLength,
}

impl Snapshot<'_> {
    /// Leg shortening Δr = ℓ − r (m; + compressed).
    pub fn shortening(&self) -> f64 {
        self.rest.value - self.leg.length
    }
    /// Rate of leg shortening d(ℓ − r)/dt (m/s).
    pub fn shortening_rate(&self) -> f64 {
        self.rest.rate - self.leg.rate
    }
}

/// The effect's own point masses and internal state.
#[derive(Debug, Clone, Copy)]
pub struct Own<'a> {
    /// The effect's point masses, in the order of [`Effect::body`].
    pub bodies: &'a [Point],
    /// The effect's internal state variables.
    pub state: &'a [f64],
    /// The masses of the effect's bodies (kg).
    pub masses: &'a [f64],
}

/// Energy bookkeeping of one effect at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyTerms {
    /// Energy stored in the effect's elastic elements (J).
    pub stored: f64,
    /// Power the effect feeds into the mechanical system that is not the rate
    /// of change of `stored` (W): work of an actuator (+) or dissipation (−).
    pub power: f64,
}

/// Which hooks an effect implements. The core calls only those, which keeps
/// the equations of motion fast; the default (all of them) is always correct.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hooks {
    /// [`Effect::pivot`] moves the point of force application.
    pub pivot: bool,
    /// [`Effect::rest_length`] changes the relaxed leg length.
    pub rest_length: bool,
    /// [`Effect::forces`] applies forces.
    pub forces: bool,
    /// [`Effect::state_derivatives`] integrates internal state.
    pub states: bool,
}

impl Hooks {
    /// Every hook (the safe default).
    pub const ALL: Hooks = Hooks {
        pivot: true,
        rest_length: true,
        forces: true,
        states: true,
    };
    /// No hook: start from this and switch on the ones you implement.
    pub const NONE: Hooks = Hooks {
        pivot: false,
        rest_length: false,
        forces: false,
        states: false,
    };
}

/// One physical ingredient of a take-off model.
///
/// Implement it to add physics without touching the crate: declare the
/// parameters, then override the hooks you need (all have no-op defaults).
/// See `examples/custom_effect.rs`.
pub trait Effect: Send + Sync + fmt::Debug {
    /// Unique kebab-case name (`leg-spring`).
    fn name(&self) -> &'static str;

    /// One paragraph: the physics, the equation and its source.
    fn description(&self) -> &'static str;

    /// The residual signature this effect explains when a fit lacks it, as a
    /// clause a diagnosis can quote ("a decelerating distal mass produces such
    /// a peak"). Empty when unknown.
    fn signature(&self) -> &'static str {
        ""
    }

    /// The parameters, in the order in which [`Effect::forces`] receives them.
    fn params(&self) -> &[ParamSpec];

    /// The definition of an effect made from data rather than code (a force
    /// the diagnosis discovered), so that a result document can rebuild the
    /// model it was fitted with. `None` for effects defined in code.
    fn discovered_spec(&self) -> Option<&crate::effects::discovered::DiscoveredSpec> {
        None
    }

    /// Which hooks this effect implements (default: all, which is always
    /// correct; naming fewer only saves time).
    fn hooks(&self) -> Hooks {
        Hooks::ALL
    }

    /// Extra validation of a parameter vector beyond the declared bounds
    /// (combinations that make no sense). Return a sentence saying what is wrong.
    fn validate(&self, _p: &[f64]) -> Result<(), String> {
        Ok(())
    }

    /// Number of point masses the effect adds.
    fn bodies(&self) -> usize {
        0
    }

    /// Declaration of point mass `index` for parameters `p`.
    ///
    /// # Panics
    /// Implementations may panic when `index >= self.bodies()`; the core never
    /// asks for one that does not exist.
    fn body(&self, _p: &[f64], _index: usize) -> BodySpec {
        unreachable!("effect declares no bodies")
    }

    /// Number of internal state variables (for example an activation).
    fn states(&self) -> usize {
        0
    }

    /// Initial values of the internal state at touch-down.
    fn initial_states(&self, _p: &[f64], _setup: &Setup, _out: &mut [f64]) {}

    /// Moves the point of force application. `pivot` starts at rest at the
    /// origin; an effect may overwrite it as a function of time.
    fn pivot(&self, _p: &[f64], _t: f64, _pivot: &mut Pivot) {}

    /// Modifies the relaxed leg length. `rest` starts at ℓ = r1(t0), dℓ/dt = 0.
    fn rest_length(&self, _p: &[f64], _leg: &Leg, _setup: &Setup, _rest: &mut RestLength) {}

    /// Adds this effect's force along the leg on m1 to `leg_force` (N, +
    /// pushes m1 away from the pivot) and writes the forces that the leg
    /// applies to this effect's own bodies into `body_forces` (N).
    fn forces(
        &self,
        _p: &[f64],
        _snap: &Snapshot<'_>,
        _own: &Own<'_>,
        _leg_force: &mut f64,
        _body_forces: &mut [Vec2],
    ) {
    }

    /// Writes the time derivatives of the internal state.
    fn state_derivatives(&self, _p: &[f64], _snap: &Snapshot<'_>, _own: &Own<'_>, _d: &mut [f64]) {}

    /// Stored energy and non-conservative power (used by the energy balance).
    fn energy(&self, _p: &[f64], _snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        EnergyTerms::default()
    }

    /// The effect's own quantities worth reporting at an instant, as
    /// (name with unit, value) pairs, e.g. the swing mass's displacements.
    fn outputs(
        &self,
        _p: &[f64],
        _snap: &Snapshot<'_>,
        _own: &Own<'_>,
    ) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// Names of the quantities [`Effect::outputs`] reports, in order.
    fn output_names(&self) -> &[&'static str] {
        &[]
    }

    /// The longest first step (s) the adaptive integrator may take with
    /// parameters `p`, for an effect whose force is not smooth at touch-down
    /// (the error estimate does not see such a start); `None`, the default,
    /// leaves the first step to the integrator's heuristic.
    fn first_step(&self, _p: &[f64]) -> Option<f64> {
        None
    }

    /// This effect as a built-in, its parameters `p` decoded for the setup
    /// (`None`, the default, for every other effect). Only the crate's own effects may return `Some`: the core then
    /// evaluates their physics with its compiled kernel instead of the hooks.
    /// Not part of the public API.
    #[doc(hidden)]
    fn builtin(&self, _p: &[f64], _setup: &Setup) -> Option<Builtin> {
        None
    }
}
