//! Explicit Runge–Kutta integration with dense output and event location.
//!
//! Written by hand on purpose: a take-off is simulated millions of times in a
//! fit, with a state of 4–16 variables. The integrator keeps that state in
//! fixed-size stack arrays (no allocation per step), locates the take-off
//! event on the step's own interpolant, runs forwards or backwards in time,
//! and stores the dense-output coefficients so that ground reaction forces
//! can be sampled at any force-plate instant afterwards. The Rust ODE crates
//! we looked at either allocate per step for dynamically sized states or
//! bring a generic vector/matrix layer whose overhead dominates at this size.
//!
//! Methods (a closed choice, see [`Method`]):
//! - Dormand–Prince 5(4) with the PI step-size controller and the 4th-order
//!   continuous extension of Hairer, Nørsett & Wanner, *Solving Ordinary
//!   Differential Equations I*, 2nd ed., Sec. II.5 and II.6 (the DOPRI5 code).
//! - the same tableau at a fixed step (to measure its order of convergence);
//! - the classical fourth-order Runge–Kutta method at a fixed step, the method
//!   the paper used (Sec. 2.3), with cubic Hermite dense output.

use crate::error::SettingsError;
use crate::fastmath::{exp_coarse, ln_coarse};
use crate::outcome::Collapse;
use serde::{Deserialize, Serialize};

/// Largest state dimension the integrator supports. A model with more state
/// variables is rejected when it is built ([`crate::ModelError::TooManyStates`]).
pub const MAX_DIM: usize = 32;

/// The integration method and its settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4). Tolerances apply per component to
    /// positions (m), velocities (m/s) and any effect state.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// Dormand–Prince 5th-order tableau at a fixed step `dt` (s).
    FixedDormandPrince {
        /// Step (s).
        dt: f64,
    },
    /// Classical fourth-order Runge–Kutta at a fixed step `dt` (s), as in the paper.
    Rk4 {
        /// Step (s).
        dt: f64,
    },
}

impl Method {
    /// Default for simulations, fits and sweeps: ground reaction forces
    /// accurate to 1e-6 of their peak, which is all a fit or a sweep needs
    /// (two-mass model: 4e-7 at the paper's means, at most 7e-7 over the
    /// Fig. 5 grid of angle of attack × stiffness; the spring–mass models
    /// below 6e-7 but for the stiffest, steepest corner of that grid,
    /// 1.2e-6, a 29 ms bounce taken in four steps; measured in
    /// `docs/performance-history.md`). With a non-integer coupling exponent
    /// this holds through the swing mass's bounded first step
    /// ([`OdeSystem::first_step`]; 8.1e-7 at worst over 100 random two-mass
    /// cases with ν in 2–3.3, `tests/edge_cases.rs`).
    ///
    /// The tolerance is essentially absolute (0.4 µm, 0.4 µm/s per step):
    /// positions are O(1 m) and velocities O(5–10 m/s), and a relative
    /// tolerance would loosen the velocities, on which the swing mass's
    /// damping and so the force depend most: it needs fewer evaluations
    /// than a relative tolerance for the same worst-case error.
    pub const DEFAULT: Method = Method::DormandPrince {
        rtol: 1e-8,
        atol: 4e-7,
    };

    /// Tight tolerances for reference solutions and invariant tests.
    pub const PRECISE: Method = Method::DormandPrince {
        rtol: 1e-12,
        atol: 1e-14,
    };

    /// Checks that the settings make sense.
    pub fn validate(&self) -> Result<(), SettingsError> {
        match *self {
            Method::DormandPrince { rtol, atol } => {
                if !(rtol > 0.0 && rtol < 1.0 && atol > 0.0 && atol.is_finite()) {
                    return Err(SettingsError::Tolerances { rtol, atol });
                }
            }
            Method::FixedDormandPrince { dt } | Method::Rk4 { dt } => {
                if !(dt > 0.0 && dt.is_finite()) {
                    return Err(SettingsError::FixedStep { dt });
                }
            }
        }
        Ok(())
    }
}

/// A first-order system `y' = f(t, y)` with one scalar event function.
///
/// `eval` writes the derivative into `dy` and returns the event function's
/// value at `(t, y)`; integration stops where it crosses from positive to
/// non-positive (for a take-off: the leg force returning to zero).
pub trait OdeSystem {
    /// Number of state variables (at most [`MAX_DIM`]).
    fn dim(&self) -> usize;
    /// Evaluates the derivative and returns the event function.
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64;
    /// A terminal condition checked after every accepted step (the leg
    /// collapsing). Returning `Some(reason)` ends the integration.
    fn check(&self, _t: f64, _y: &[f64]) -> Option<Collapse> {
        None
    }
    /// A terminal condition checked at the located event instead of the
    /// event (for a take-off: the foot lifted while the leg was still being
    /// compressed). [`OdeSystem::check`] is checked there too.
    fn at_event(&self, _t: f64, _y: &[f64]) -> Option<Collapse> {
        None
    }
    /// The longest first step (s) of the adaptive method: the system's own
    /// bound where its equations are not smooth at the start (unbounded by
    /// default: Hairer's starting-step heuristic decides).
    fn first_step(&self) -> f64 {
        f64::INFINITY
    }
}

/// Limits that keep any input from hanging the integrator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Integration stops (outcome `TimeLimit`) when |t − t0| exceeds this (s).
    pub max_duration: f64,
    /// Integration stops (outcome `StepLimit`) after this many steps.
    pub max_steps: usize,
    /// Smallest step (s) the adaptive method may take before giving up.
    pub min_step: f64,
    /// Largest step (s).
    pub max_step: f64,
}

impl Limits {
    /// Defaults suited to a stance of 0.05–0.5 s.
    pub const DEFAULT: Limits = Limits {
        max_duration: 1.0,
        max_steps: 200_000,
        min_step: 1e-12,
        max_step: 0.01,
    };
}

/// Why an integration ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Stop {
    /// The event function crossed zero at `t`.
    Event {
        /// Located event time (s).
        t: f64,
    },
    /// The system's own terminal check fired.
    Terminal {
        /// Time of the step at which it fired (s).
        t: f64,
        /// Reason given by the system.
        reason: Collapse,
    },
    /// The duration limit was reached.
    TimeLimit {
        /// Time reached (s).
        t: f64,
    },
    /// The step count limit was reached.
    StepLimit {
        /// Time reached (s).
        t: f64,
    },
    /// The adaptive step fell below the minimum.
    StepTooSmall {
        /// Time reached (s).
        t: f64,
    },
    /// A derivative or state became NaN or infinite.
    NonFinite {
        /// Time of the last good state (s).
        t: f64,
    },
    /// The event function went negative before it was ever positive (for a
    /// take-off: the leg was never loaded).
    NegativeStart {
        /// Time of the step at which it was seen (s).
        t: f64,
    },
    /// The integration reached its requested end time without an event.
    Reached {
        /// End time (s).
        t: f64,
    },
}

/// The dense solution of one integration: the accepted steps with their
/// interpolation coefficients.
#[derive(Debug, Clone)]
pub struct Solution {
    dim: usize,
    /// Start time of each step.
    t0: Vec<f64>,
    /// Signed length of each step.
    h: Vec<f64>,
    /// Blocks per step (see [`LANES`]): `dim` rounded up to whole blocks, and
    /// for more than four blocks up to [`BLOCKS`] (the stepper's sizes).
    blocks: usize,
    /// The dense-output coefficients, `blocks` entries per step: for each
    /// block of the state, its part of the five coefficient vectors r1…r5
    /// (see [`dense_eval`]). Interleaved by block so that a step's
    /// coefficients are written in one piece and read with SIMD.
    coef: Vec<[Block; 5]>,
    /// Initial time and state.
    t_start: f64,
    y_start: Vec<f64>,
    /// End time (after truncation at an event) and its state.
    t_end: f64,
    y_end: Vec<f64>,
    /// Why it stopped.
    stop: Stop,
    /// Number of right-hand-side evaluations.
    evaluations: usize,
    /// Number of rejected steps.
    rejected: usize,
}

impl Solution {
    /// An empty solution at (t0, y0) with `blocks` blocks per step.
    fn starting(dim: usize, blocks: usize, t0: f64, y0: &[f64]) -> Solution {
        // A two-mass stance at the default tolerance takes about 60 steps.
        const STEPS_GUESS: usize = 96;
        Solution {
            dim,
            blocks,
            t0: Vec::with_capacity(STEPS_GUESS),
            h: Vec::with_capacity(STEPS_GUESS),
            coef: Vec::with_capacity(STEPS_GUESS * blocks),
            t_start: t0,
            y_start: y0.to_vec(),
            t_end: t0,
            y_end: y0.to_vec(),
            stop: Stop::Reached { t: t0 },
            evaluations: 0,
            rejected: 0,
        }
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// Time at which integration started.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }
    /// Time at which integration ended (the event time if an event fired).
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// State at the start.
    pub fn y_start(&self) -> &[f64] {
        &self.y_start
    }
    /// State at the end.
    pub fn y_end(&self) -> &[f64] {
        &self.y_end
    }
    /// Why integration ended.
    pub fn stop(&self) -> Stop {
        self.stop
    }
    /// Number of accepted steps.
    pub fn steps(&self) -> usize {
        self.t0.len()
    }
    /// Number of rejected steps.
    pub fn rejected_steps(&self) -> usize {
        self.rejected
    }
    /// Number of right-hand-side evaluations, including event location.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
    /// Start times of the accepted steps, and their end times, in order.
    pub fn step_times(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.t0
            .iter()
            .zip(&self.h)
            .map(|(&t, &h)| (t, t + h))
            .enumerate()
            .map(move |(i, (a, b))| {
                if i + 1 == self.t0.len() {
                    (a, self.t_end)
                } else {
                    (a, b)
                }
            })
    }

    /// Start time of step `i`.
    pub fn step_start(&self, i: usize) -> f64 {
        self.t0[i]
    }

    /// Index of the step that contains `t` (clamped to the solution's span).
    pub fn step_index(&self, t: f64) -> usize {
        let n = self.t0.len();
        if n <= 1 {
            return 0;
        }
        let forward = self.h[0] > 0.0;
        // Binary search on the step start times (monotone in the direction of integration).
        let (mut lo, mut hi) = (0usize, n - 1);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            let after = if forward {
                self.t0[mid] <= t
            } else {
                self.t0[mid] >= t
            };
            if after {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        lo
    }

    /// Interpolated state at time `t`, written into `out` (length `dim`).
    /// Times outside the solution's span are clamped to its ends.
    pub fn state_at(&self, t: f64, out: &mut [f64]) {
        if self.t0.is_empty() {
            out.copy_from_slice(&self.y_start);
            return;
        }
        let (lo, hi) = if self.t_end >= self.t_start {
            (self.t_start, self.t_end)
        } else {
            (self.t_end, self.t_start)
        };
        let t = t.clamp(lo, hi);
        let i = self.step_index(t);
        self.state_in_step(i, t, out);
    }

    /// Interpolated state at `t` using step `i`'s coefficients.
    pub fn state_in_step(&self, i: usize, t: f64, out: &mut [f64]) {
        let nb = self.blocks;
        let theta = (t - self.t0[i]) / self.h[i];
        dense_eval(
            &self.coef[i * nb..(i + 1) * nb],
            theta,
            &mut out[..self.dim],
        );
    }
}

/// Evaluates the continuous extension
/// `y(θ) = r1 + θ (r2 + (1−θ)(r3 + θ (r4 + (1−θ) r5)))` (Hairer's form).
/// `c` holds one step's coefficients by block; `out` is the state (its last
/// block may be partial).
#[inline]
fn dense_eval(c: &[[Block; 5]], theta: f64, out: &mut [f64]) {
    let th1 = 1.0 - theta;
    for (o, [r1, r2, r3, r4, r5]) in out.chunks_mut(LANES).zip(c) {
        for (l, o) in o.iter_mut().enumerate() {
            *o = r1[l] + theta * (r2[l] + th1 * (r3[l] + theta * (r4[l] + th1 * r5[l])));
        }
    }
}

// Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error estimate: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (DOPRI5 `d` coefficients).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The stage arithmetic works on blocks of this many components, the state
/// padded with zeros to whole blocks (the system never sees or writes the
/// padding, so it stays zero in every vector). Fixed-width blocks let the
/// compiler keep the arithmetic in SIMD registers, without remainder loops or
/// bounds checks. The two-mass model's 8 states are exactly two blocks.
const LANES: usize = 4;
/// Blocks in a vector of [`MAX_DIM`] components.
const BLOCKS: usize = MAX_DIM / LANES;
const _: () = assert!(MAX_DIM % LANES == 0);

type Block = [f64; LANES];

/// `out = y + h Σ_s a_s k_s`, component by component. `NB` (the state's
/// blocks) is a compile-time constant, so the loops unroll into straight SIMD
/// code.
///
/// The last stage vector is the one the evaluation just produced, and the
/// next evaluation waits for this sum: so everything else is summed first,
/// `(y + h Σ_{s<S} a_s k_s) + (h a_S) k_S`, and only one product and one
/// addition stand between an evaluation and the next.
#[inline(always)]
fn stage<const S: usize, const NB: usize>(
    out: &mut [Block; NB],
    y: &[Block; NB],
    h: f64,
    a: [f64; S],
    k: [&[Block; NB]; S],
) {
    let last = h * a[S - 1];
    for b in 0..NB {
        let mut base = y[b];
        if S > 1 {
            let mut acc = [0.0; LANES];
            for (l, acc) in acc.iter_mut().enumerate() {
                *acc = a[0] * k[0][b][l];
            }
            for s in 1..S - 1 {
                for (l, acc) in acc.iter_mut().enumerate() {
                    *acc += a[s] * k[s][b][l];
                }
            }
            for (l, base) in base.iter_mut().enumerate() {
                *base += h * acc[l];
            }
        }
        for (l, base) in base.iter().enumerate() {
            out[b][l] = base + last * k[S - 1][b][l];
        }
    }
}

/// The square of Hairer's error norm of a Dormand–Prince step: the mean
/// square over the `n` components of the error estimate (5th minus embedded
/// 4th order) scaled by `atol + rtol max(|y|, |y_new|)`. The padding
/// contributes exactly zero (a zero error over `atol`). Squared, because the
/// controller needs only its logarithm and its comparison with 1.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn error_norm<const NB: usize>(
    n: usize,
    y: &[Block; NB],
    ynew: &[Block; NB],
    k: [&[Block; NB]; 6],
    h: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    let [k1, k3, k4, k5, k6, k7] = k;
    let mut sum = [0.0; LANES];
    for b in 0..NB {
        for (l, acc) in sum.iter_mut().enumerate() {
            let sk = atol + rtol * y[b][l].abs().max(ynew[b][l].abs());
            let e = h
                * (E1 * k1[b][l]
                    + E3 * k3[b][l]
                    + E4 * k4[b][l]
                    + E5 * k5[b][l]
                    + E6 * k6[b][l]
                    + E7 * k7[b][l]);
            *acc += (e / sk) * (e / sk);
        }
    }
    sum.iter().sum::<f64>() / n as f64
}

/// True when every component is finite: 0·x is ±0 for a finite x and NaN
/// for an infinite or NaN one, so one branch-free sum tells.
#[inline(always)]
fn blocks_finite<const NB: usize>(v: &[Block; NB]) -> bool {
    let mut acc = [0.0; LANES];
    for b in v {
        for (a, x) in acc.iter_mut().zip(b) {
            *a += 0.0 * x;
        }
    }
    acc.iter().sum::<f64>() == 0.0
}

/// Appends one step's dense-output coefficients to `coef`, block by block:
/// r1 = y, r2 = y_new − y, r3 = h k1 − r2, r4 = r2 − h k7 − r3 and `r5`
/// (Hairer's form, see [`dense_eval`]).
#[inline(always)]
fn push_dense<const NB: usize>(
    coef: &mut Vec<[Block; 5]>,
    y: &[Block; NB],
    ynew: &[Block; NB],
    k1: &[Block; NB],
    k7: &[Block; NB],
    r5: &[Block; NB],
    h: f64,
) {
    let mut step = [[[0.0; LANES]; 5]; NB];
    for (b, r) in step.iter_mut().enumerate() {
        for l in 0..LANES {
            let d = ynew[b][l] - y[b][l];
            let bspl = h * k1[b][l] - d;
            r[0][l] = y[b][l];
            r[1][l] = d;
            r[2][l] = bspl;
            r[3][l] = d - h * k7[b][l] - bspl;
            r[4][l] = r5[b][l];
        }
    }
    coef.extend_from_slice(&step);
}

/// The shortest first step (s) that a stance is looked for in: a leg whose
/// event function is negative at the end of a step before it was ever
/// positive is tried again with a tenth of the step, down to this.
const START_FLOOR: f64 = 1e-6;

/// The PI step-size controller of Hairer's DOPRI5: β = 0.04, safety 0.9.
const BETA: f64 = 0.04;
/// The controller's exponent of the current error, 1/5 − 0.75 β.
const EXPO: f64 = 0.2 - BETA * 0.75;
/// ln 1e-4: the previous error enters the controller as at least 1e-4.
const LN_ERR_FLOOR: f64 = -4.0 * std::f64::consts::LN_10;

/// Integrates `sys` from `(t0, y0)` towards `t_end` (which may lie before
/// `t0`: integration then runs backwards). Stops at the first event crossing
/// (positive to non-positive) after the start, located on the interpolant to
/// about 1e-13 s.
///
/// # Panics
/// If `y0.len() != sys.dim()` or the dimension exceeds [`MAX_DIM`]; both are
/// checked when a model is built, so they indicate a programming error.
pub fn integrate<S: OdeSystem>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    method: Method,
    limits: &Limits,
) -> Solution {
    let n = sys.dim();
    assert!(n <= MAX_DIM, "state dimension {n} exceeds MAX_DIM");
    assert_eq!(y0.len(), n, "initial state has the wrong length");
    // The stepper is compiled for a fixed number of blocks, so that its
    // vector arithmetic has no loop bounds to test (a third of its cost
    // when the count was a run-time value). The presets need one block
    // (spring–mass: 4 states) or two (two-mass: 8); a larger model runs in
    // the next size up, its padding zero.
    match n.div_ceil(LANES) {
        0 | 1 => integrate_blocks::<S, 1>(sys, t0, y0, t_end, method, limits),
        2 => integrate_blocks::<S, 2>(sys, t0, y0, t_end, method, limits),
        3 => integrate_blocks::<S, 3>(sys, t0, y0, t_end, method, limits),
        4 => integrate_blocks::<S, 4>(sys, t0, y0, t_end, method, limits),
        _ => integrate_blocks::<S, BLOCKS>(sys, t0, y0, t_end, method, limits),
    }
}

/// The vectors of one step: the stage derivatives k1…k7 (k1 at the step's
/// start, k7 at its end, which is the next step's k1), the stage state, the
/// step's end state and the dense output's last vector.
struct Work<const NB: usize> {
    k1: [Block; NB],
    k2: [Block; NB],
    k3: [Block; NB],
    k4: [Block; NB],
    k5: [Block; NB],
    k6: [Block; NB],
    k7: [Block; NB],
    ytmp: [Block; NB],
    ynew: [Block; NB],
    r5: [Block; NB],
}

/// The system's view of a vector: its first n components.
#[inline(always)]
fn sys_in<const NB: usize>(v: &[Block; NB], n: usize) -> &[f64] {
    &v.as_flattened()[..n]
}

/// The system's view of a vector to write: its first n components.
#[inline(always)]
fn sys_out<const NB: usize>(v: &mut [Block; NB], n: usize) -> &mut [f64] {
    &mut v.as_flattened_mut()[..n]
}

/// One classical Runge–Kutta step of `hh` from (t, y), the derivative at
/// (t, y) in `w.k1`: the end state into `w.ynew`, its derivative into
/// `w.k7`, `w.r5` zero (the cubic Hermite continuous extension in the
/// DOPRI5 form); returns the event function at the end. Four evaluations.
#[inline(always)]
fn rk4_step<S: OdeSystem, const NB: usize>(
    sys: &S,
    n: usize,
    t: f64,
    hh: f64,
    y: &[Block; NB],
    w: &mut Work<NB>,
) -> f64 {
    let half = 0.5 * hh;
    stage(&mut w.ytmp, y, half, [1.0], [&w.k1]);
    sys.eval(t + half, sys_in(&w.ytmp, n), sys_out(&mut w.k2, n));
    stage(&mut w.ytmp, y, half, [1.0], [&w.k2]);
    sys.eval(t + half, sys_in(&w.ytmp, n), sys_out(&mut w.k3, n));
    stage(&mut w.ytmp, y, hh, [1.0], [&w.k3]);
    sys.eval(t + hh, sys_in(&w.ytmp, n), sys_out(&mut w.k4, n));
    stage(
        &mut w.ynew,
        y,
        hh / 6.0,
        [1.0, 2.0, 2.0, 1.0],
        [&w.k1, &w.k2, &w.k3, &w.k4],
    );
    let g = sys.eval(t + hh, sys_in(&w.ynew, n), sys_out(&mut w.k7, n));
    w.r5 = [[0.0; LANES]; NB];
    g
}

/// One Dormand–Prince 5(4) step of `hh` from (t, y), the derivative at
/// (t, y) in `w.k1`: the stages into `w.k2`…`w.k7`, the 5th-order end state
/// into `w.ynew`; returns the event function at the end. Six evaluations
/// (the first same as last: k7 is the next step's k1).
#[inline(always)]
fn dp5_step<S: OdeSystem, const NB: usize>(
    sys: &S,
    n: usize,
    t: f64,
    hh: f64,
    y: &[Block; NB],
    w: &mut Work<NB>,
) -> f64 {
    stage(&mut w.ytmp, y, hh, [A21], [&w.k1]);
    sys.eval(t + C2 * hh, sys_in(&w.ytmp, n), sys_out(&mut w.k2, n));
    stage(&mut w.ytmp, y, hh, [A31, A32], [&w.k1, &w.k2]);
    sys.eval(t + C3 * hh, sys_in(&w.ytmp, n), sys_out(&mut w.k3, n));
    stage(&mut w.ytmp, y, hh, [A41, A42, A43], [&w.k1, &w.k2, &w.k3]);
    sys.eval(t + C4 * hh, sys_in(&w.ytmp, n), sys_out(&mut w.k4, n));
    stage(
        &mut w.ytmp,
        y,
        hh,
        [A51, A52, A53, A54],
        [&w.k1, &w.k2, &w.k3, &w.k4],
    );
    sys.eval(t + C5 * hh, sys_in(&w.ytmp, n), sys_out(&mut w.k5, n));
    stage(
        &mut w.ytmp,
        y,
        hh,
        [A61, A62, A63, A64, A65],
        [&w.k1, &w.k2, &w.k3, &w.k4, &w.k5],
    );
    sys.eval(t + hh, sys_in(&w.ytmp, n), sys_out(&mut w.k6, n));
    stage(
        &mut w.ynew,
        y,
        hh,
        [A71, A73, A74, A75, A76],
        [&w.k1, &w.k3, &w.k4, &w.k5, &w.k6],
    );
    sys.eval(t + hh, sys_in(&w.ynew, n), sys_out(&mut w.k7, n))
}

/// The 4th-order continuous extension's last vector of an accepted
/// Dormand–Prince step into `w.r5` (Hairer's CONTD5).
#[inline(always)]
fn dp5_dense<const NB: usize>(hh: f64, w: &mut Work<NB>) {
    let zero = [[0.0; LANES]; NB];
    stage(
        &mut w.r5,
        &zero,
        hh,
        [D1, D3, D4, D5, D6, D7],
        [&w.k1, &w.k3, &w.k4, &w.k5, &w.k6, &w.k7],
    );
}

/// The PI step-size controller of the adaptive method, with its memory.
struct Controller {
    rtol: f64,
    atol: f64,
    min_step: f64,
    /// ln of the previous accepted step's error.
    ln_err_old: f64,
    /// Whether the last attempt was rejected (the next step may then not grow).
    last_rejected: bool,
}

/// What the controller makes of a step attempt.
enum Verdict {
    /// Accept the step; the next one takes this size.
    Accept(f64),
    /// Reject it and retry with this size.
    Retry(f64),
    /// Reject it: the step would fall below its minimum.
    TooSmall,
}

impl Controller {
    fn new(rtol: f64, atol: f64, min_step: f64) -> Controller {
        Controller {
            rtol,
            atol,
            min_step,
            ln_err_old: LN_ERR_FLOOR,
            last_rejected: false,
        }
    }

    /// A step of `hh` that blew up (non-finite values inside it): retry a
    /// quarter as long while it is above the minimum step.
    #[inline(always)]
    fn blown_up(&mut self, hh: f64) -> Option<f64> {
        if hh.abs() > self.min_step {
            self.last_rejected = true;
            return Some(hh * 0.25);
        }
        None
    }

    /// Judges the Dormand–Prince step of `hh` from `y` in `w`.
    #[inline(always)]
    fn judge<const NB: usize>(
        &mut self,
        n: usize,
        hh: f64,
        y: &[Block; NB],
        w: &Work<NB>,
    ) -> Verdict {
        // err² and ln err = ln(err²)/2: the controller needs no root.
        let err2 = error_norm(
            n,
            y,
            &w.ynew,
            [&w.k1, &w.k3, &w.k4, &w.k5, &w.k6, &w.k7],
            hh,
            self.rtol,
            self.atol,
        );
        // The controller's powers err^EXPO and err_old^BETA are taken as
        // exp/ln, with the previous step's logarithm kept: two `powf` per
        // step cost more than the rest of its bookkeeping.
        let ln_err = 0.5 * ln_coarse(err2);
        if err2 > 1.0 || !err2.is_finite() {
            let fac = if err2.is_finite() {
                // 0.9 / err^EXPO
                (0.9 * exp_coarse(-EXPO * ln_err)).clamp(0.2, 1.0)
            } else {
                0.1
            };
            let h = hh * fac;
            self.last_rejected = true;
            if h.abs() < self.min_step {
                return Verdict::TooSmall;
            }
            return Verdict::Retry(h);
        }
        // h_new = h / fac with fac = err^EXPO / err_old^BETA / 0.9 in
        // [1/10, 5], taken as one exponential of the negated logarithm (no
        // division on the way to the next step).
        let grow = (0.9 * exp_coarse(BETA * self.ln_err_old - EXPO * ln_err)).clamp(0.2, 10.0);
        let mut hnew = hh * grow;
        if self.last_rejected && hnew.abs() > hh.abs() {
            hnew = hh;
        }
        self.ln_err_old = ln_err.max(LN_ERR_FLOOR);
        self.last_rejected = false;
        Verdict::Accept(hnew)
    }
}

/// [`integrate`] with the state in `NB` blocks (`n ≤ NB · LANES`), for a
/// caller that knows its size: the loop over steps, which sizes each step,
/// takes it ([`rk4_step`], [`dp5_step`]), lets the [`Controller`] judge it,
/// stores its dense output and watches the event and the system's check.
///
/// # Panics
/// If `n > NB · LANES` or `y0.len() != n`.
pub(crate) fn integrate_blocks<S: OdeSystem, const NB: usize>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    method: Method,
    limits: &Limits,
) -> Solution {
    let n = sys.dim();
    assert!(n <= NB * LANES, "state dimension {n} exceeds {NB} blocks");
    assert_eq!(y0.len(), n, "initial state has the wrong length");
    let dir = if t_end >= t0 { 1.0 } else { -1.0 };
    let t_final = {
        let span = (t_end - t0).abs().min(limits.max_duration);
        t0 + dir * span
    };
    let mut sol = Solution::starting(n, NB, t0, y0);

    let zero: [Block; NB] = [[0.0; LANES]; NB];
    let mut y = zero;
    y.as_flattened_mut()[..n].copy_from_slice(y0);
    let mut w = Work {
        k1: zero,
        k2: zero,
        k3: zero,
        k4: zero,
        k5: zero,
        k6: zero,
        k7: zero,
        ytmp: zero,
        ynew: zero,
        r5: zero,
    };
    let mut g_prev = sys.eval(t0, sys_in(&y, n), sys_out(&mut w.k1, n));
    sol.evaluations += 1;
    if !blocks_finite(&w.k1) || !blocks_finite(&y) {
        sol.stop = Stop::NonFinite { t: t0 };
        return sol;
    }
    let mut t = t0;

    let (adaptive, rtol, atol, mut h, rk4) = match method {
        Method::DormandPrince { rtol, atol } => {
            let h0 = initial_step(
                sys,
                t0,
                sys_in(&y, n),
                sys_in(&w.k1, n),
                dir,
                rtol,
                atol,
                limits,
            );
            sol.evaluations += 1;
            // The system may cap the first step (a coupling |Δ|^ν with a
            // non-integer ν is not smooth at touch-down).
            let h0 = dir * h0.abs().min(sys.first_step()).max(limits.min_step * 10.0);
            (true, rtol, atol, h0, false)
        }
        Method::FixedDormandPrince { dt } => (false, 0.0, 0.0, dir * dt, false),
        Method::Rk4 { dt } => (false, 0.0, 0.0, dir * dt, true),
    };
    // (Consulted only when `adaptive`.)
    let mut control = Controller::new(rtol, atol, limits.min_step);
    // An event crossing counts only once the event function has been positive
    // (a leg starts relaxed: its force is exactly zero at touch-down).
    let mut armed = g_prev > 0.0;

    loop {
        if sol.t0.len() >= limits.max_steps {
            sol.stop = Stop::StepLimit { t };
            break;
        }
        let remaining = t_final - t;
        if remaining * dir <= 1e-15 * t.abs().max(1.0) {
            sol.stop = if (t_end - t0).abs() > limits.max_duration {
                Stop::TimeLimit { t }
            } else {
                Stop::Reached { t }
            };
            break;
        }
        // The step: what the controller asks for, up to the end and the
        // largest step.
        let mut hh = h;
        if (hh * dir) > remaining * dir {
            hh = remaining;
        }
        if adaptive && hh.abs() > limits.max_step {
            hh = dir * limits.max_step;
        }

        let g_new;
        if rk4 {
            g_new = rk4_step(sys, n, t, hh, &y, &mut w);
            sol.evaluations += 4;
            if !blocks_finite(&w.ynew) || !blocks_finite(&w.k7) {
                sol.stop = Stop::NonFinite { t };
                break;
            }
        } else {
            g_new = dp5_step(sys, n, t, hh, &y, &mut w);
            sol.evaluations += 6;
            if !blocks_finite(&w.ynew) || !blocks_finite(&w.k7) {
                // A blow-up inside the step: retry smaller before giving up.
                if let Some(retry) = adaptive.then(|| control.blown_up(hh)).flatten() {
                    h = retry;
                    sol.rejected += 1;
                    continue;
                }
                sol.stop = Stop::NonFinite { t };
                break;
            }
            if adaptive {
                match control.judge(n, hh, &y, &w) {
                    Verdict::Accept(next) => h = next,
                    Verdict::Retry(retry) => {
                        h = retry;
                        sol.rejected += 1;
                        continue;
                    }
                    Verdict::TooSmall => {
                        sol.rejected += 1;
                        sol.stop = Stop::StepTooSmall { t };
                        break;
                    }
                }
            }
            if adaptive && !armed && g_new < 0.0 && hh.abs() > START_FLOOR {
                // The event function is negative at the end of a step
                // before it was ever positive: either the leg was never
                // loaded, or its whole stance fits inside the step (a steep
                // leg's few milliseconds inside the first 10 ms step, issue
                // 15). Only a shorter step tells: retry a tenth as long,
                // down to a microsecond, below which the leg counts as
                // never loaded.
                h = hh * 0.1;
                control.last_rejected = true;
                sol.rejected += 1;
                continue;
            }
            dp5_dense(hh, &mut w);
        }

        // Accept the step.
        let base = sol.coef.len();
        push_dense(&mut sol.coef, &y, &w.ynew, &w.k1, &w.k7, &w.r5, hh);
        sol.t0.push(t);
        sol.h.push(hh);

        if armed && g_new <= 0.0 {
            // The event lies inside this step: find it on the interpolant.
            let coef = &sol.coef[base..base + NB];
            let te = locate_event(sys, coef, n, t, hh, g_prev, g_new, &mut sol.evaluations);
            sol.t_end = te;
            let mut ye = [0.0; MAX_DIM];
            dense_eval(coef, (te - t) / hh, &mut ye[..n]);
            sol.y_end = ye[..n].to_vec();
            // A body on the ground (or a collapsed leg, or a foot lifted by
            // the swing mass while the leg is still compressed) at the event
            // is a collapse, not a take-off.
            let ye = &ye[..n];
            sol.stop = match sys.check(te, ye).or_else(|| sys.at_event(te, ye)) {
                Some(reason) => Stop::Terminal { t: te, reason },
                None => Stop::Event { t: te },
            };
            return sol;
        }
        if g_new > 0.0 {
            armed = true;
        } else if !armed && g_new < 0.0 {
            sol.stop = Stop::NegativeStart { t: t + hh };
            t += hh;
            y = w.ynew;
            break;
        }
        g_prev = g_new;
        t += hh;
        y = w.ynew;
        w.k1 = w.k7;
        if let Some(reason) = sys.check(t, sys_in(&y, n)) {
            sol.stop = Stop::Terminal { t, reason };
            break;
        }
    }
    sol.t_end = t;
    sol.y_end = y.as_flattened()[..n].to_vec();
    sol
}

/// Hairer's starting-step heuristic (HINIT in DOPRI5), one extra evaluation.
#[allow(clippy::too_many_arguments)]
fn initial_step<S: OdeSystem>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    dir: f64,
    rtol: f64,
    atol: f64,
    limits: &Limits,
) -> f64 {
    let n = y0.len();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for j in 0..n {
        let sk = atol + rtol * y0[j].abs();
        dnf += (f0[j] / sk).powi(2);
        dny += (y0[j] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(limits.max_step);
    let mut y1 = [0.0; MAX_DIM];
    let mut f1 = [0.0; MAX_DIM];
    for j in 0..n {
        y1[j] = y0[j] + dir * h * f0[j];
    }
    sys.eval(t0 + dir * h, &y1[..n], &mut f1[..n]);
    let mut der2 = 0.0;
    for j in 0..n {
        let sk = atol + rtol * y0[j].abs();
        der2 += ((f1[j] - f0[j]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 5.0)
    };
    dir * (100.0 * h)
        .min(h1)
        .min(limits.max_step)
        .max(limits.min_step * 10.0)
}

/// Finds the event time inside a step by the Anderson–Björck variant of
/// regula falsi on the interpolated event function, to 1e-14 relative in
/// time. (Illinois, which halves the stale end's value, took about 13
/// evaluations of the event per take-off; Anderson–Björck scales it by
/// 1 − g_new/g_old and keeps the bracket.)
#[allow(clippy::too_many_arguments)]
fn locate_event<S: OdeSystem>(
    sys: &S,
    coef: &[[Block; 5]],
    n: usize,
    t: f64,
    h: f64,
    g0: f64,
    g1: f64,
    evaluations: &mut usize,
) -> f64 {
    let mut y = [0.0; MAX_DIM];
    let mut dy = [0.0; MAX_DIM];
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let (mut ga, mut gb) = (g0, g1);
    if gb == 0.0 {
        // Exactly zero at the step end: still search for an earlier crossing
        // below, but the end is a valid answer.
        gb = -f64::MIN_POSITIVE;
    }
    // Which end the previous iterate replaced (−1: a, +1: b).
    let mut side = 0i8;
    // The stale end's value is scaled by 1 − g_c/g_replaced when the same end
    // is replaced twice running (by 1/2 when that factor is not positive).
    let scale = |g_new: f64, g_old: f64| {
        let m = 1.0 - g_new / g_old;
        if m > 0.0 {
            m
        } else {
            0.5
        }
    };
    for _ in 0..100 {
        if (b - a) * h.abs() < 1e-14 * (1.0 + t.abs()) {
            break;
        }
        let c = (a * gb - b * ga) / (gb - ga);
        let c = if c.is_finite() && c > a && c < b {
            c
        } else {
            0.5 * (a + b)
        };
        dense_eval(coef, c, &mut y[..n]);
        let gc = sys.eval(t + c * h, &y[..n], &mut dy[..n]);
        *evaluations += 1;
        if gc > 0.0 {
            if side == -1 {
                gb *= scale(gc, ga);
            }
            a = c;
            ga = gc;
            side = -1;
        } else if gc == 0.0 {
            // Exactly on the event: the crossing is here (the event function
            // is positive at a and, being smooth, cannot cross before c by
            // more than its rounding). Searching on would only bisect
            // towards c, since the secant through a zero end stands still:
            // about twenty evaluations that leave the answer where it is.
            b = c;
            break;
        } else {
            if side == 1 {
                ga *= scale(gc, gb);
            }
            b = c;
            gb = gc;
            side = 1;
        }
    }
    t + b * h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator y'' = -y with event y = 0 crossing downwards.
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = y[1];
            dy[1] = -y[0];
            y[0]
        }
    }

    #[test]
    fn event_of_the_oscillator_is_at_pi() {
        // Source: analytic, y = sin t crosses zero downwards at t = pi.
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let sol = integrate(&Oscillator, 0.0, &[0.0, 1.0], 10.0, Method::PRECISE, &lim);
        match sol.stop() {
            Stop::Event { t } => assert!((t - std::f64::consts::PI).abs() < 1e-11, "t = {t}"),
            other => panic!("no event: {other:?}"),
        }
    }

    #[test]
    fn dense_output_matches_the_analytic_solution_between_steps() {
        // Source: analytic, y = sin t.
        let lim = Limits {
            max_duration: 10.0,
            max_step: 0.5,
            ..Limits::DEFAULT
        };
        let sol = integrate(&Oscillator, 0.0, &[0.0, 1.0], 3.0, Method::PRECISE, &lim);
        let mut y = [0.0; 2];
        for i in 0..300 {
            let t = i as f64 * 0.01;
            sol.state_at(t, &mut y);
            assert!(
                (y[0] - t.sin()).abs() < 1e-10,
                "t {t}: {} vs {}",
                y[0],
                t.sin()
            );
        }
    }

    #[test]
    fn backwards_integration_returns_to_the_start() {
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        struct NoEvent;
        impl OdeSystem for NoEvent {
            fn dim(&self) -> usize {
                2
            }
            fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
                dy[0] = y[1];
                dy[1] = -y[0];
                1.0
            }
        }
        let fwd = integrate(&NoEvent, 0.0, &[0.3, 1.0], 2.0, Method::PRECISE, &lim);
        let back = integrate(&NoEvent, 2.0, fwd.y_end(), 0.0, Method::PRECISE, &lim);
        assert!((back.t_end()).abs() < 1e-15);
        assert!((back.y_end()[0] - 0.3).abs() < 1e-11);
        assert!((back.y_end()[1] - 1.0).abs() < 1e-11);
    }

    #[test]
    fn an_event_function_that_reaches_exactly_zero_ends_the_search_there() {
        // y = sin t with the event y quantised to steps of 2⁻¹⁰ (as a leg
        // force rounded to a multiple of k·ulp(ℓ)): it is exactly zero for
        // |sin t| < 2⁻¹¹, around t = π. Source: analytic, the crossing lies
        // in [π − 2⁻¹¹, π + 2⁻¹¹] (asin of the quantum, to first order).
        struct Quantised;
        impl OdeSystem for Quantised {
            fn dim(&self) -> usize {
                2
            }
            fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
                dy[0] = y[1];
                dy[1] = -y[0];
                (y[0] * 1024.0).round() / 1024.0
            }
        }
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let method = Method::DormandPrince {
            rtol: 1e-8,
            atol: 1e-10,
        };
        let exact = integrate(&Oscillator, 0.0, &[0.0, 1.0], 10.0, method, &lim);
        let sol = integrate(&Quantised, 0.0, &[0.0, 1.0], 10.0, method, &lim);
        let Stop::Event { t } = sol.stop() else {
            panic!("no event: {:?}", sol.stop());
        };
        assert!(
            (t - std::f64::consts::PI).abs() <= 1.0 / 2048.0 + 1e-9,
            "t = {t}"
        );
        // The same steps as the unquantised event; the search ends at the
        // first exact zero instead of bisecting towards it (which took 20 or
        // more evaluations beyond the regula falsi's few).
        assert_eq!(sol.steps(), exact.steps());
        let extra = sol.evaluations() as i64 - exact.evaluations() as i64;
        assert!(
            extra <= 4,
            "{} vs {} evaluations",
            sol.evaluations(),
            exact.evaluations()
        );
    }

    /// y' = −50 (y − cos t), an event function that never crosses: a fast
    /// transient that rejects the steps a loose first guess makes.
    struct Relaxing;
    impl OdeSystem for Relaxing {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = -50.0 * (y[0] - t.cos());
            1.0
        }
        fn first_step(&self) -> f64 {
            0.5
        }
    }

    #[test]
    fn every_evaluation_and_rejected_step_is_counted() {
        // Source: the schemes' stage counts. Dormand–Prince with FSAL takes
        // 6 new evaluations per attempted step (accepted or rejected), after
        // the start's 1 and the initial-step heuristic's 1; RK4 takes 4 per
        // step after the start's 1; no event, so no search.
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let method = Method::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        };
        let limits = Limits {
            max_step: 1.0,
            ..lim
        };
        let sol = integrate(&Relaxing, 0.0, &[3.0], 2.0, method, &limits);
        assert!(
            matches!(sol.stop(), Stop::Reached { .. }),
            "{:?}",
            sol.stop()
        );
        let attempted = sol.steps() + sol.rejected_steps();
        assert!(
            sol.rejected_steps() >= 2,
            "{} rejected",
            sol.rejected_steps()
        );
        assert_eq!(sol.evaluations(), 2 + 6 * attempted);
        let fixed = integrate(&Relaxing, 0.0, &[3.0], 1.0, Method::Rk4 { dt: 0.01 }, &lim);
        assert_eq!(fixed.steps(), 100);
        assert_eq!(fixed.rejected_steps(), 0);
        assert_eq!(fixed.evaluations(), 1 + 4 * 100);
        // Analytic: the transient (3 − 2500/2501) e^(−50 t) has died by
        // t = 2, leaving the forced response y = (2500 cos t + 50 sin t)/2501.
        let exact = (2500.0 * 2f64.cos() + 50.0 * 2f64.sin()) / 2501.0;
        assert!(
            (sol.y_end()[0] - exact).abs() < 1e-9,
            "{} vs {exact}",
            sol.y_end()[0]
        );
    }

    #[test]
    fn rk4_converges_at_fourth_order_on_a_forced_problem() {
        // Source: analytic (the forced response above, with its transient
        // (3 − 2500/2501) e^(−50 t) kept), and RK4's global error O(dt⁴):
        // halving dt divides the error by about 16. The forcing depends on
        // t, so each stage's time is checked, not only its state.
        let exact = |t: f64| {
            (2500.0 * t.cos() + 50.0 * t.sin()) / 2501.0
                + (3.0 - 2500.0 / 2501.0) * (-50.0 * t).exp()
        };
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let error = |dt: f64| {
            let sol = integrate(&Relaxing, 0.0, &[3.0], 0.5, Method::Rk4 { dt }, &lim);
            (sol.y_end()[0] - exact(0.5)).abs()
        };
        let (coarse, fine) = (error(0.004), error(0.002));
        let order = (coarse / fine).log2();
        assert!(coarse < 1e-6, "error {coarse} at dt = 4 ms");
        assert!(
            (order - 4.0).abs() < 0.3,
            "observed order {order} ({coarse} vs {fine})"
        );
    }

    /// An event function that falls below zero at once: a leg never loaded.
    struct NeverLoaded;
    impl OdeSystem for NeverLoaded {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, t: f64, _y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = 1.0;
            -t
        }
    }

    #[test]
    fn a_start_that_is_never_positive_stops_after_the_step_that_shows_it() {
        // Fixed steps: the first step of 10 ms shows g < 0 before it was
        // ever positive; integration stops at its end, t = 10 ms, y = 0.01.
        let lim = Limits {
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let sol = integrate(
            &NeverLoaded,
            0.0,
            &[0.0],
            1.0,
            Method::Rk4 { dt: 0.01 },
            &lim,
        );
        assert_eq!(sol.stop(), Stop::NegativeStart { t: 0.01 });
        assert_eq!(sol.t_end(), 0.01);
        assert!((sol.y_end()[0] - 0.01).abs() < 1e-15);
        // Adaptive: shorter steps are tried down to START_FLOOR, and the
        // stop is at the end of the last, at most START_FLOOR after t0.
        let sol = integrate(&NeverLoaded, 0.0, &[0.0], 1.0, Method::DEFAULT, &lim);
        let Stop::NegativeStart { t } = sol.stop() else {
            panic!("{:?}", sol.stop());
        };
        assert!(t > 0.0 && t <= START_FLOOR, "t = {t}");
        assert_eq!(sol.t_end(), t);
    }

    /// y' = −y, and an event function that never crosses.
    struct Decay;
    impl OdeSystem for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = -y[0];
            1.0
        }
    }

    #[test]
    fn the_starting_step_is_hairers_by_hand() {
        // Source: HINIT (Hairer, Nørsett & Wanner, Solving ODE I, §II.4) by
        // hand for y' = −y, y0 = 1, rtol 1e-6, atol 1e-9: sk = 1.001e-6,
        // d0 = d1 = 1/sk, h0 = 0.01 d0/d1 = 0.01; the Euler step gives
        // f1 = −0.99, d2 = |f1 − f0|/sk/h0 = 1/sk = 999 000.999…;
        // h1 = (0.01/max(d1, d2))^(1/5) = (1.001e-8)^(1/5)
        // = 0.025 123 886 1…, below 100 h0 = 1 (and the largest step, 1 s).
        let lim = Limits {
            max_step: 1.0,
            ..Limits::DEFAULT
        };
        let h = initial_step(&Decay, 0.0, &[1.0], &[-1.0], 1.0, 1e-6, 1e-9, &lim);
        let expected = 1.001e-8f64.powf(0.2);
        assert!((h - 0.025_123_886_1).abs() < 1e-10, "h = {h}");
        assert!((h - expected).abs() < 1e-15, "h = {h} vs {expected}");
        // Backwards: the same step, negative.
        let back = initial_step(&Decay, 0.0, &[1.0], &[-1.0], -1.0, 1e-6, 1e-9, &lim);
        assert!((back + expected).abs() < 1e-15, "h = {back}");
        // A state at zero has no scale: h0 = 1e-6, then h1 = (0.01/d1)^(1/5)
        // with d1 = 0 and d2 = 0 (f is zero along the Euler step from y = 0)
        // falls to max(1e-6 · 1e-3, 1e-6) = 1e-6, below 100 h0 = 1e-4.
        let h = initial_step(&Decay, 0.0, &[0.0], &[0.0], 1.0, 1e-6, 1e-9, &lim);
        assert_eq!(h, 1e-6);
        // Bounded by the largest step, and below by 10 × the smallest.
        let tight = Limits {
            max_step: 1e-3,
            ..lim
        };
        let h = initial_step(&Decay, 0.0, &[1.0], &[-1.0], 1.0, 1e-6, 1e-9, &tight);
        assert_eq!(h, 1e-3);
        let floor = Limits {
            min_step: 0.01,
            ..lim
        };
        let h = initial_step(&Decay, 0.0, &[1.0], &[-1.0], 1.0, 1e-6, 1e-9, &floor);
        assert_eq!(h, 0.1);
    }

    /// A constant state and an event function of time alone, cos t.
    struct Clock;
    impl OdeSystem for Clock {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, t: f64, _y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = 0.0;
            t.cos()
        }
    }

    #[test]
    fn an_event_of_time_is_found_at_its_time_in_few_evaluations() {
        // Source: analytic, cos t crosses zero at π/2. The event search must
        // evaluate the event at the time of its trial point (not only the
        // state there), and the Anderson–Björck steps converge
        // superlinearly: a handful of evaluations, where bisection to
        // 1e-14 would take about 45.
        let lim = Limits {
            max_duration: 10.0,
            max_step: 0.7,
            ..Limits::DEFAULT
        };
        let sol = integrate(&Clock, 0.0, &[1.0], 5.0, Method::DEFAULT, &lim);
        let Stop::Event { t } = sol.stop() else {
            panic!("no event: {:?}", sol.stop());
        };
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-13, "t = {t}");
        let search = sol.evaluations() - 2 - 6 * (sol.steps() + sol.rejected_steps());
        assert!(
            (1..=8).contains(&search),
            "{search} evaluations to locate the event"
        );
    }

    #[test]
    fn settings_outside_their_ranges_are_refused_one_condition_at_a_time() {
        // Source: the ranges of [`Method`]'s docs: 0 < rtol < 1, 0 < atol <
        // ∞, 0 < dt < ∞. Each case breaks exactly one condition, so that a
        // rule joined with `||` instead of `&&` lets it through.
        let dp = |rtol: f64, atol: f64| Method::DormandPrince { rtol, atol }.validate();
        assert!(dp(1e-6, 1e-9).is_ok());
        for (rtol, atol) in [
            (0.0, 1e-9),
            (-1e-6, 1e-9),
            (1.0, 1e-9),
            (2.0, 1e-9),
            (f64::NAN, 1e-9),
            (1e-6, 0.0),
            (1e-6, -1e-9),
            (1e-6, f64::INFINITY),
            (1e-6, f64::NAN),
        ] {
            assert!(
                matches!(dp(rtol, atol), Err(SettingsError::Tolerances { .. })),
                "rtol {rtol}, atol {atol} accepted"
            );
        }
        for dt in [1e-4, 0.01] {
            assert!(Method::Rk4 { dt }.validate().is_ok());
            assert!(Method::FixedDormandPrince { dt }.validate().is_ok());
        }
        for dt in [0.0, -1e-4, f64::INFINITY, f64::NAN] {
            for method in [Method::Rk4 { dt }, Method::FixedDormandPrince { dt }] {
                assert!(
                    matches!(method.validate(), Err(SettingsError::FixedStep { .. })),
                    "{method:?} accepted"
                );
            }
        }
    }

    #[test]
    fn a_solution_knows_its_start_and_a_long_span_stops_at_the_time_limit() {
        // Source: the limits' definition. From t0 = 0.25 s, y' = −y: a span
        // of 2 s against a 1 s limit stops at 1.25 s as a time limit; a span
        // of 0.5 s inside the limit is reached, at 0.75 s, with y = e^(−1/2).
        let lim = Limits {
            max_duration: 1.0,
            max_step: 0.1,
            ..Limits::DEFAULT
        };
        let long = integrate(&Decay, 0.25, &[1.0], 2.25, Method::PRECISE, &lim);
        assert_eq!(long.t_start(), 0.25);
        let Stop::TimeLimit { t } = long.stop() else {
            panic!("a 2 s span under a 1 s limit: {:?}", long.stop());
        };
        assert!((t - 1.25).abs() < 1e-12, "t = {t}");
        assert!((long.y_end()[0] - (-1f64).exp()).abs() < 1e-10);
        let short = integrate(&Decay, 0.25, &[1.0], 0.75, Method::PRECISE, &lim);
        assert_eq!(short.t_start(), 0.25);
        let Stop::Reached { t } = short.stop() else {
            panic!("a 0.5 s span under a 1 s limit: {:?}", short.stop());
        };
        assert!((t - 0.75).abs() < 1e-12, "t = {t}");
        assert!((short.y_end()[0] - (-0.5f64).exp()).abs() < 1e-10);
    }

    /// y' = 1, with a derivative that is NaN from t = 0.3 s on (a model
    /// that blows up there), and an event function that never crosses.
    struct BlowsUp;
    impl OdeSystem for BlowsUp {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, t: f64, _y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = if t < 0.3 { 1.0 } else { f64::NAN };
            1.0
        }
    }

    #[test]
    fn a_blow_up_is_approached_by_shorter_steps_before_it_is_reported() {
        // Source: the controller's rule: a step that meets a non-finite value
        // is retried a quarter as long while it is longer than the smallest
        // step (1e-9 s here), so the report comes within a few smallest steps
        // of the blow-up at 0.3 s, with the state y = t still exact. Giving up
        // at the first blow-up would stop up to a whole step (10 ms) early.
        let lim = Limits {
            min_step: 1e-9,
            ..Limits::DEFAULT
        };
        let sol = integrate(&BlowsUp, 0.0, &[0.0], 1.0, Method::DEFAULT, &lim);
        let Stop::NonFinite { t } = sol.stop() else {
            panic!("{:?}", sol.stop());
        };
        assert!(t <= 0.3 && 0.3 - t < 1e-8, "stopped at t = {t}");
        assert!((sol.y_end()[0] - t).abs() < 1e-12);
        assert!(
            sol.rejected_steps() >= 5,
            "{} retries",
            sol.rejected_steps()
        );
    }

    /// y' = 1: finite whatever the state.
    struct Drift;
    impl OdeSystem for Drift {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, _t: f64, _y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = 1.0;
            1.0
        }
    }

    #[test]
    fn a_non_finite_start_stops_at_once_whether_in_the_state_or_its_derivative() {
        // Source: the rule that a start must be finite, state and derivative
        // each on its own: a NaN state whose derivative is finite (y' = 1)
        // stops at t0 after the one evaluation of the start, as does a finite
        // state whose derivative is NaN.
        let lim = Limits::DEFAULT;
        let sol = integrate(&Drift, 0.1, &[f64::NAN], 1.0, Method::DEFAULT, &lim);
        assert_eq!(sol.stop(), Stop::NonFinite { t: 0.1 });
        assert_eq!(sol.evaluations(), 1);
        assert_eq!(sol.steps(), 0);
        let sol = integrate(&BlowsUp, 0.5, &[0.0], 1.0, Method::DEFAULT, &lim);
        assert_eq!(sol.stop(), Stop::NonFinite { t: 0.5 });
        assert_eq!(sol.evaluations(), 1);
    }

    #[test]
    fn the_error_norm_is_the_mean_square_over_the_components_by_hand() {
        // Source: Hairer's norm by hand. Two components, k1 = (1, 2) and the
        // other stages zero, so the error estimate is h E1 k1; with
        // atol = 1, rtol = 0 the scales are 1, and the mean square is
        // (h E1)² (1² + 2²)/2 = 2.5 (h E1)². With rtol = 0.5 and
        // max(|y|, |y_new|) = (2, 3) the scales are 2 and 2.5:
        // (h E1)² ((1/2)² + (2/2.5)²)/2 = 0.445 (h E1)².
        let zero = [[0.0; LANES]; 1];
        let mut k1 = zero;
        k1[0][0] = 1.0;
        k1[0][1] = 2.0;
        let h = 0.01;
        let he = h * E1;
        let k = [&k1, &zero, &zero, &zero, &zero, &zero];
        let e = error_norm(2, &zero, &zero, k, h, 0.0, 1.0);
        assert!((e - 2.5 * he * he).abs() < 1e-12 * he * he, "{e}");
        let mut y = zero;
        y[0][0] = 2.0;
        y[0][1] = -1.0;
        let mut ynew = zero;
        ynew[0][0] = -1.0;
        ynew[0][1] = 3.0;
        let e = error_norm(2, &y, &ynew, k, h, 0.5, 1.0);
        assert!((e - 0.445 * he * he).abs() < 1e-12 * he * he, "{e}");
    }

    /// y' = −50 y: the Euler step of the starting heuristic changes f.
    struct FastDecay;
    impl OdeSystem for FastDecay {
        fn dim(&self) -> usize {
            1
        }
        fn eval(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
            dy[0] = -50.0 * y[0];
            1.0
        }
    }

    #[test]
    fn the_starting_step_follows_the_second_derivative_when_it_dominates() {
        // Source: HINIT by hand for y' = −50 y, y0 = 1, rtol 1e-6, atol 1e-9:
        // sk = 1.001e-6, d0 = 1/sk, d1 = 50/sk, h0 = 0.01 d0/d1 = 2e-4; the
        // Euler step gives y1 = 0.99, f1 = −49.5, so
        // d2 = |f1 − f0|/sk/h0 = 0.5/(2e-4 sk) = 2500/sk > d1, and
        // h1 = (0.01 sk/2500)^(1/5) = (4.004e-12)^(1/5) = 0.005 254 1…,
        // below 100 h0 = 0.02.
        let lim = Limits {
            max_step: 1.0,
            ..Limits::DEFAULT
        };
        let h = initial_step(&FastDecay, 0.0, &[1.0], &[-50.0], 1.0, 1e-6, 1e-9, &lim);
        let expected = (0.01 * 1.001e-6 / 2500.0f64).powf(0.2);
        assert!((expected - 0.005_254_1).abs() < 1e-7, "{expected}");
        assert!(
            (h - expected).abs() < 1e-12 * expected,
            "h = {h} vs {expected}"
        );
    }

    #[test]
    fn a_step_too_small_counts_its_last_rejection_with_its_evaluations() {
        // Source: the schemes' stage counts, as above: 2 + 6 per attempted
        // step, the attempt that falls below the smallest step included. A
        // transient of rate 50/s and a smallest step of 0.1 s: the first
        // steps are rejected down to the floor, and the stop says so.
        let lim = Limits {
            min_step: 0.1,
            max_step: 1.0,
            max_duration: 10.0,
            ..Limits::DEFAULT
        };
        let method = Method::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        };
        let sol = integrate(&Relaxing, 0.0, &[3.0], 2.0, method, &lim);
        assert!(
            matches!(sol.stop(), Stop::StepTooSmall { .. }),
            "{:?}",
            sol.stop()
        );
        assert!(sol.rejected_steps() >= 1);
        assert_eq!(
            sol.evaluations(),
            2 + 6 * (sol.steps() + sol.rejected_steps()),
            "{} steps, {} rejected",
            sol.steps(),
            sol.rejected_steps()
        );
    }
}
