//! ln and exp to a few digits, for the integrator's step-size controller.
//!
//! The controller's factor (err^(−1/5) and its PI form) needs no more than a
//! few digits, and the C library's `log` and `exp` were 5% of a two-mass
//! take-off's instructions. Being plain IEEE arithmetic, these are as
//! reproducible as the rest of the integration.

/// ln x for the step-size controller, to about 1e-9 absolute for x in
/// [1e-300, 1e300] (x is clamped to that range: the controller's factor is
/// clamped long before). Written out because the C library's `log` and
/// `exp` were 5% of a two-mass take-off, and a step size needs no more than
/// a few digits; being plain arithmetic it is as reproducible as the rest.
/// The next step waits for the controller, so the series is evaluated by
/// Estrin's scheme (short dependency chains), not Horner's.
///
/// Method: x = 2^e m with m in [√½, √2), ln m = 2 atanh f with
/// f = (m − 1)/(m + 1), |f| < 0.172, by its series to f⁹ (next term < 2e-9).
#[inline(always)]
pub(crate) fn ln_coarse(x: f64) -> f64 {
    let x = x.clamp(1e-300, 1e300);
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let f = (m - 1.0) / (m + 1.0);
    let f2 = f * f;
    let f4 = f2 * f2;
    // 1 + f²/3 + f⁴/5 + f⁶/7 + f⁸/9
    let series =
        (1.0 + f2 * (1.0 / 3.0)) + f4 * ((1.0 / 5.0 + f2 * (1.0 / 7.0)) + f4 * (1.0 / 9.0));
    e as f64 * std::f64::consts::LN_2 + 2.0 * f * series
}

/// e^x for the step-size controller, to about 1e-8 relative for x in
/// [−700, 700] (clamped to it; see [`ln_coarse`]).
///
/// Method: x = n ln 2 + r with n the nearest integer (by adding and
/// subtracting 1.5·2⁵², which rounds; `f64::round` is a library call on
/// plain x86-64), |r| ≤ ln2/2, e^r by its Taylor series to r⁷ (next term
/// < 2e-9) in Estrin's scheme, 2^n from the exponent bits.
#[inline(always)]
pub(crate) fn exp_coarse(x: f64) -> f64 {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    let x = x.clamp(-700.0, 700.0);
    let n = (x * std::f64::consts::LOG2_E + ROUND) - ROUND;
    let r = x - n * std::f64::consts::LN_2;
    let r2 = r * r;
    let r4 = r2 * r2;
    let p01 = 1.0 + r;
    let p23 = 0.5 + r * (1.0 / 6.0);
    let p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let p67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
    let p = (p01 + r2 * p23) + r4 * (p45 + r2 * p67);
    p * f64::from_bits(((n as i64 + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_ln_and_exp_agree_with_the_library() {
        // Source: the C library's log and exp. Errors, relative errors and
        // the arguments the controller forms, over 600 decades.
        let mut x = 1e-300;
        while x < 1e300 {
            for m in [1.0, 1.2345, std::f64::consts::SQRT_2, 1.5, 1.999] {
                let v = x * m;
                assert!((ln_coarse(v) - v.ln()).abs() < 1e-9, "ln {v:e}");
            }
            x *= 7.3;
        }
        for i in -7000..=7000 {
            let v = i as f64 * 0.1;
            let rel = (exp_coarse(v) - v.exp()).abs() / v.exp();
            assert!(rel < 1e-8, "exp {v}: {rel:e}");
        }
        // Zero and the extremes are clamped, never NaN.
        assert!(ln_coarse(0.0).is_finite() && ln_coarse(f64::MAX).is_finite());
        assert!(exp_coarse(-1e9) > 0.0 && exp_coarse(1e9).is_finite());
    }
}
