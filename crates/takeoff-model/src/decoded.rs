//! The built-in effects with their parameters decoded: the data the
//! equations of motion's compiled kernel for built-ins holds
//! (`dynamics/builtin.rs`). Each effect decodes its own parameters into
//! these ([`crate::Effect::builtin`]) and owns the arithmetic that uses
//! them (in its own file), so that the parameter layout is written once,
//! beside the effect's declarations. Not part of the public API.

/// A built-in effect with its parameters decoded, as the equations of
/// motion of a model made only of built-ins use it (see [`crate::Effect::builtin`]).
/// Each effect decodes its own parameters; the core never reads a built-in's
/// parameter vector by index. Not part of the public API.
#[doc(hidden)]
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Builtin {
    /// A force along the leg on the body mass.
    LegForce(LegForce),
    /// The leg lengthening's ε (m/rad).
    Lengthening(f64),
    /// The centre of pressure's shift.
    CopShift(Shift),
    /// The swing mass's coupling.
    SwingMass(Coupling),
}

/// A built-in force along the leg with its constant, as
/// [`Builtin::LegForce`] carries it. Its arithmetic is the
/// effect's own (the functions its `forces` hook calls), so that a model of
/// built-ins and the same model through the hooks agree bit for bit.
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegForce {
    /// [`crate::LegSpring`]: k (ℓ − r), k in N/m.
    Spring(f64),
    /// [`crate::LegDamping`]: b d(ℓ − r)/dt, b in N s/m.
    Damping(f64),
    /// [`crate::StiffeningSpring`]: k2 (ℓ − r)² while compressed, k2 in N/m².
    Stiffening(f64),
}

/// The shift's parameters as the built-ins' kernel holds them
/// ([`Builtin::CopShift`]).
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Distance behind the ball of the foot at touch-down (m).
    pub(crate) s: f64,
    /// Time over which the centre of pressure rolls forward (s).
    pub(crate) tau: f64,
}

/// The swing mass's coupling as the built-ins' kernel holds it
/// ([`Builtin::SwingMass`]): the parameters the forces need,
/// decoded here, next to their layout.
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// Attachment distance λ r1(t0) (m).
    pub(crate) a0: f64,
    /// Elastic constant c (N/m^ν).
    pub(crate) c: f64,
    /// Viscous constant d (N s/m^(ν+1)).
    pub(crate) d: f64,
    /// Exponent ν.
    pub(crate) nu: f64,
}
