//! Hand-written elementary functions for the hot path, each with its
//! accuracy bound, its tests against the C library, and the gain that pays
//! for it (instructions measured with callgrind; `docs/performance.md`):
//!
//! | function | where | accuracy | gain |
//! |---|---|---|---|
//! | [`pow2`]: two a^ν with one ν, on SSE2 pairs | the swing mass's coupling, fitted ν | 1.7e-14 relative | GAIN_POW |
//! | `atan2` and [`leg_angle`]: table and Taylor | the leg angle, every evaluation | 2 ulp (leg angle 3) | GAIN_ATAN |
//! | [`ln_coarse`], [`exp_coarse`]: short series | the step-size controller | 1e-9 abs. / 1e-8 rel. | GAIN_LNEXP |
//!
//! All are plain IEEE arithmetic: the same bits on every run and thread.
//! No crate did these: the accurate f64 ones (`libm`, `pxfm`, CORE-MATH
//! ports) are scalar and cost about what glibc does; the vectorised ones
//! target f32, AVX2/FMA or nightly Rust.

mod atan;
mod ln_exp;
mod pow;

pub(crate) use atan::leg_angle;
pub(crate) use ln_exp::{exp_coarse, ln_coarse};
pub(crate) use pow::pow2;
