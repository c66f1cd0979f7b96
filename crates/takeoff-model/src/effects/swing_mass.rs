//! `swing-mass`: a distal mass m2 coupled to the leg by nonlinear
//! visco-elastic elements (paper Eqs. 6–9), which produces the passive
//! impact peak.
//!
//! Geometry (Fig. 7): the body mass m1 glides on a massless rod from the
//! pivot; m2 is attached to the rod at the fixed distance r2(t0) = λ r1(t0)
//! from the pivot, displaced from that attachment point by Δq along the rod
//! and Δs across it. Each direction has the coupling force
//!
//! F(Δ, Δ̇) = −(c sgn Δ + d Δ̇) |Δ|^ν        (Eq. 6, applied as Eq. 9 with |Δ|)
//!
//! with the same c, d, ν in both directions, as the paper assumes. The leg
//! applies F_q e_r + F_s e_t to m2 (Δ̇ is measured in the rotating leg frame);
//! its reaction loads the rod, whose torque balance the core resolves.
//!
//! Masses: μ = m2/m1 with m1 + m2 = m, so m2 = m μ/(1 + μ). At touch-down both
//! masses are on the leg line and the whole-body c.g. is where it was measured;
//! m2 moves with speed `v2` at `v2_angle_deg` below the horizontal (forward),
//! and m1 with the velocity that keeps the total momentum.
//!
//! Energy: the c-part is elastic, storing c |Δ|^(ν+1)/(ν+1) per direction; the
//! d-part dissipates d Δ̇² |Δ|^ν per direction.

use crate::decoded::{Builtin, Coupling};
use crate::effect::{
    BodySpec, Effect, EnergyTerms, Hooks, Leg, Own, Pivot, Point, Setup, Snapshot,
};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;

/// The paper's distal swing mass with nonlinear visco-elastic coupling.
#[derive(Debug, Clone, Copy, Default)]
pub struct SwingMass;

const PARAMS: [ParamSpec; 7] = [
    ParamSpec {
        name: "mu",
        unit: "1",
        description: "mass ratio m2/m1 (m1 + m2 = m)",
        default: 0.269,
        default_source: "Table 1 model mean (0.269)",
        // Down to a vanishing swing mass, so that the limit μ → 0 (the
        // spring–mass model with lengthening) can be approached.
        lower: 1e-9,
        upper: 1.0,
        typical: (0.08, 0.5),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
    ParamSpec {
        name: "lambda",
        unit: "1",
        description: "position of the swing mass on the leg at touch-down, r2/r1",
        default: 0.252,
        default_source: "Table 1 model mean (0.252)",
        lower: 0.05,
        upper: 0.95,
        typical: (0.1, 0.45),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "c",
        unit: "N/m^nu",
        description: "elastic constant of the coupling",
        default: 0.0,
        default_source: "not in Table 1; 0 (purely viscous coupling)",
        lower: 0.0,
        upper: 2e8,
        typical: (0.0, 5e7),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "d",
        unit: "N s/m^(nu+1)",
        description: "viscous constant of the coupling (Table 1 gives log10 d)",
        // Table 1: log d = 7.45 ± 0.55, i.e. d = 10^7.45 in SI.
        default: 28_183_829.312_644_54,
        default_source: "Table 1 model mean (log10 d = 7.45)",
        lower: 1e5,
        upper: 1e10,
        typical: (1e6, 1e9),
        scale: Scale::Log,
        neutral: None,
    },
    ParamSpec {
        name: "nu",
        unit: "1",
        description: "exponent of the coupling (paper: about 2.5-4.5)",
        default: 3.0,
        default_source: "paper Sec. 3.3 (2.5-4.5); 3",
        lower: 1.0,
        upper: 6.0,
        typical: (2.0, 5.0),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "v2",
        unit: "m/s",
        description: "speed of the swing mass at touch-down",
        default: 5.31,
        default_source: "Table 1 model mean (5.31 m/s)",
        lower: 0.0,
        upper: 15.0,
        typical: (2.0, 9.0),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "v2_angle_deg",
        unit: "deg",
        description: "direction of the swing mass's velocity at touch-down, below the horizontal",
        default: 32.7,
        default_source: "Table 1 model mean (32.7 deg)",
        lower: -30.0,
        upper: 90.0,
        typical: (0.0, 70.0),
        scale: Scale::Linear,
        neutral: None,
    },
];

/// The first step (s) that keeps the GRF within 1e-6 of its peak when the
/// coupling exponent ν is not an integer: |Δ|^ν grows from touch-down as
/// t^ν, whose higher derivatives are unbounded at t = 0, and Hairer's
/// starting step (a few ms) then errs by up to 1e-5 of the peak, which the
/// error estimate does not see (issue 15: ν = 2.25 gave 9.7e-6). Measured
/// on 100 random two-mass cases with ν in 2–3.3 against a 1e-13 reference
/// (`tests/edge_cases.rs`): a first step of 1e-3 s leaves 28 above 1e-6
/// (worst 8.3e-6), 1e-4 s none (worst 8.1e-7), at 4% more evaluations;
/// shorter steps gain nothing. An integer ν is smooth (a polynomial in t)
/// and keeps the heuristic's step; see [`first_step_for`] for the steps in
/// between.
const FIRST_STEP_NON_INTEGER_NU: f64 = 1e-4;

/// The first-step bound for the exponent `nu`: [`FIRST_STEP_NON_INTEGER_NU`]
/// from 0.05 to 0.5 from the nearest integer, growing as (0.05/δ)² closer
/// to it at a distance δ (the non-smooth part of t^(n+δ) = t^n e^(δ ln t)
/// is of order δ), and none at an integer. Continuous in ν: a bound
/// switched on by "ν is not an integer" made the simulation jump where a
/// fit's finite differences step off ν = 3, which moved the demo's fit; a
/// bound growing as (0.25/δ)² left a GRF error of 2.8e-6 near an integer.
fn first_step_for(nu: f64) -> Option<f64> {
    let delta = (nu - nu.round()).abs();
    (delta > 0.0).then(|| FIRST_STEP_NON_INTEGER_NU * (0.05 / delta).powi(2).max(1.0))
}

/// |x|^ν, with a fast path for integer exponents (the default ν = 3) and
/// [`crate::fastmath`] (to ~2e-14 relative) for the rest.
#[inline]
fn abs_pow(x: f64, nu: f64) -> f64 {
    // The partner lane (1) stays on the fast path; its value never reaches x's.
    abs_pow2([x, 1.0], nu)[0]
}

/// [|x0|^ν, |x1|^ν], the pair the coupling needs (one per direction), in
/// one pass of [`crate::fastmath::pow2`].
#[inline(always)]
fn abs_pow2(x: [f64; 2], nu: f64) -> [f64; 2] {
    let a = [x[0].abs(), x[1].abs()];
    // An integer ν by a truncating conversion (one instruction; `fract`
    // is a library call on plain x86-64).
    let n = nu as i32;
    if nu == 3.0 {
        [a[0] * a[0] * a[0], a[1] * a[1] * a[1]]
    } else if n as f64 == nu && n.unsigned_abs() < 32 {
        [a[0].powi(n), a[1].powi(n)]
    } else {
        crate::fastmath::pow2(a, nu)
    }
}

/// sgn x (0 at x = 0); copysign instead of two comparisons keeps the hot
/// path free of unpredictable branches.
#[inline(always)]
fn sgn(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        1f64.copysign(x)
    }
}

/// c sgn x + d ẋ, the coupling's factor of |x|^ν: without the sign function
/// when c = 0 (the presets' purely viscous coupling; Table 1 gives no c),
/// the same value but for the sign of a zero.
#[inline(always)]
fn rate_factor(x: f64, xd: f64, c: f64, d: f64) -> f64 {
    if c == 0.0 {
        d * xd
    } else {
        c * sgn(x) + d * xd
    }
}

/// The coupling force of paper Eq. 6 for displacement `x` (m) and rate `xd` (m/s):
/// F = −(c sgn x + d ẋ) |x|^ν (N).
#[inline]
pub fn coupling_force(x: f64, xd: f64, c: f64, d: f64, nu: f64) -> f64 {
    -rate_factor(x, xd, c, d) * abs_pow(x, nu)
}

/// The coupling forces in both directions, (F_q, F_s) for displacements
/// `dq`, `ds` and rates `dq_dot`, `ds_dot`: the same values as two calls of
/// [`coupling_force`], with the two powers taken together.
#[inline(always)]
fn coupling_forces(
    dq: f64,
    ds: f64,
    dq_dot: f64,
    ds_dot: f64,
    c: f64,
    d: f64,
    nu: f64,
) -> (f64, f64) {
    let [pq, ps] = abs_pow2([dq, ds], nu);
    (
        -rate_factor(dq, dq_dot, c, d) * pq,
        -rate_factor(ds, ds_dot, c, d) * ps,
    )
}

/// Displacements of m2 from its attachment point in the leg frame, and their
/// rates measured in the rotating frame: (Δq, Δs, Δq̇, Δṡ).
#[inline]
fn displacements(p: &[f64], snap: &Snapshot<'_>, m2: &Point) -> [f64; 4] {
    let lambda = p[1];
    displacements_at(lambda * snap.setup.leg0, &snap.pivot, &snap.leg, m2)
}

/// [`displacements`] for the attachment distance `a0` = λ r1(t0) (m).
///
/// With P = (p2 − C)·e_r and S = (p2 − C)·e_t, m2's coordinates in the leg
/// frame about the pivot C: Δq = P − a0 and Δs = S (the attachment point
/// a0 e_r has no e_t part); with de_r/dt = α̇ e_t and de_t/dt = −α̇ e_r,
/// Δq̇ = (v2 − v_C)·e_r + α̇ S and Δṡ = (v2 − v_C)·e_t − α̇ P (the
/// attachment's own velocity a0 α̇ e_t cancels against the frame's rotation).
#[inline(always)]
fn displacements_at(a0: f64, pivot: &Pivot, leg: &Leg, m2: &Point) -> [f64; 4] {
    let rel = m2.pos - pivot.pos;
    let rel_vel = m2.vel - pivot.vel;
    let p = rel.dot(leg.e_r);
    let s = rel.dot(leg.e_t);
    let dq_dot = rel_vel.dot(leg.e_r) + leg.angle_rate * s;
    let ds_dot = rel_vel.dot(leg.e_t) - leg.angle_rate * p;
    [p - a0, s, dq_dot, ds_dot]
}

/// The force the leg applies to m2 (N): the forces hook's arithmetic for the
/// attachment distance `a0` = λ r1(t0), shared with the built-ins' kernel
/// ([`Coupling::force`]) so that both agree bit for bit.
#[inline(always)]
fn swing_force(a0: f64, c: f64, d: f64, nu: f64, pivot: &Pivot, leg: &Leg, m2: &Point) -> Vec2 {
    let [dq, ds, dq_dot, ds_dot] = displacements_at(a0, pivot, leg, m2);
    let (fq, fs) = coupling_forces(dq, ds, dq_dot, ds_dot, c, d, nu);
    fq * leg.e_r + fs * leg.e_t
}

impl Coupling {
    /// The force the leg applies to m2 at `m2` (N), as the `forces` hook
    /// computes it.
    #[inline(always)]
    pub(crate) fn force(&self, pivot: &Pivot, leg: &Leg, m2: &Point) -> Vec2 {
        swing_force(self.a0, self.c, self.d, self.nu, pivot, leg, m2)
    }
}

impl Effect for SwingMass {
    fn name(&self) -> &'static str {
        "swing-mass"
    }
    fn description(&self) -> &'static str {
        "Distal swing mass (paper Eqs. 6-9): m2 = m mu/(1+mu) attached to the leg at lambda r1(t0), \
         coupled radially and tangentially by F = -(c sgn D + d dD/dt)|D|^nu; produces the passive peak."
    }
    fn signature(&self) -> &'static str {
        "a distal mass decelerated at touch-down produces such an impact peak"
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
    fn validate(&self, p: &[f64]) -> Result<(), String> {
        if p[0] <= 0.0 {
            return Err("mu must be positive: a swing mass of zero mass has no dynamics".into());
        }
        Ok(())
    }
    fn bodies(&self) -> usize {
        1
    }
    fn body(&self, p: &[f64], _index: usize) -> BodySpec {
        let (mu, lambda, v2, angle) = (p[0], p[1], p[5], p[6].to_radians());
        BodySpec {
            mass_share: mu / (1.0 + mu),
            leg_fraction: lambda,
            velocity: Vec2::new(v2 * angle.cos(), -v2 * angle.sin()),
        }
    }
    #[inline]
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        own: &Own<'_>,
        _leg_force: &mut f64,
        body_forces: &mut [Vec2],
    ) {
        let (c, d, nu) = (p[2], p[3], p[4]);
        let a0 = p[1] * snap.setup.leg0;
        body_forces[0] = swing_force(a0, c, d, nu, &snap.pivot, &snap.leg, &own.bodies[0]);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>) -> EnergyTerms {
        let (c, d, nu) = (p[2], p[3], p[4]);
        let [dq, ds, dq_dot, ds_dot] = displacements(p, snap, &own.bodies[0]);
        let [sq, ss] = abs_pow2([dq, ds], nu + 1.0);
        let stored = c * (sq + ss) / (nu + 1.0);
        let [pq, ps] = abs_pow2([dq, ds], nu);
        let power = -d * (dq_dot * dq_dot * pq + ds_dot * ds_dot * ps);
        EnergyTerms { stored, power }
    }
    fn output_names(&self) -> &[&'static str] {
        &["swing_dq_m", "swing_ds_m"]
    }
    fn first_step(&self, p: &[f64]) -> Option<f64> {
        first_step_for(p[4])
    }
    fn builtin(&self, p: &[f64], setup: &Setup) -> Option<Builtin> {
        Some(Builtin::SwingMass(Coupling {
            a0: p[1] * setup.leg0,
            c: p[2],
            d: p[3],
            nu: p[4],
        }))
    }
    fn outputs(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>) -> Vec<(&'static str, f64)> {
        let [dq, ds, _, _] = displacements(p, snap, &own.bodies[0]);
        vec![("swing_dq_m", dq), ("swing_ds_m", ds)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coupling_force_opposes_displacement_and_motion() {
        // Source: Eq. 6 by hand. c = 1e6, d = 0, nu = 3, x = 0.01 → F = −1e6·1e-6 = −1 N.
        assert!((coupling_force(0.01, 0.0, 1e6, 0.0, 3.0) + 1.0).abs() < 1e-12);
        assert!((coupling_force(-0.01, 0.0, 1e6, 0.0, 3.0) - 1.0).abs() < 1e-12);
        // Viscous part: d = 1e7, x = 0.02, ẋ = 2 → F = −1e7·2·8e-6 = −160 N, either sign of x.
        assert!((coupling_force(0.02, 2.0, 0.0, 1e7, 3.0) + 160.0).abs() < 1e-9);
        assert!((coupling_force(-0.02, 2.0, 0.0, 1e7, 3.0) + 160.0).abs() < 1e-9);
        assert_eq!(coupling_force(0.0, 5.0, 1e6, 1e7, 3.0), 0.0);
    }

    #[test]
    fn integer_fast_path_agrees_with_powf() {
        for &x in &[0.013, -0.2, 1.7] {
            assert!((abs_pow(x, 3.0) - x.abs().powf(3.0)).abs() < 1e-15);
            assert!((abs_pow(x, 4.0) - x.abs().powf(4.0)).abs() < 1e-14);
            assert!((abs_pow(x, 2.5) - x.abs().powf(2.5)).abs() < 1e-15);
            assert!((abs_pow(x, 3.37) / x.abs().powf(3.37) - 1.0).abs() < 1e-14);
        }
    }
}
