//! a^ν, two at a time, for the swing mass's coupling with a fitted,
//! non-integer ν.
//!
//! Written by hand because the coupling force |Δ|^ν is evaluated twice per
//! right-hand side, and glibc's `pow` (correctly rounded in nearly all
//! cases, with its special-case handling and a call through the PLT) was
//! about a quarter of a fit's instructions. The crates with an accurate f64
//! `pow` (`libm`, `pxfm`, the CORE-MATH ports) are scalar and cost about what
//! glibc's does; the ones that vectorise transcendentals target f32, AVX2
//! and FMA, or nightly Rust. What pays here is taking the coupling's two
//! powers, which share ν, in one pass on a pair of SSE2 lanes (a scalar
//! version of the algorithm below was *more* instructions than glibc's), and
//! that needs the algorithm written out lane by lane. The coupling does not
//! need correct rounding: the integrator's tolerance is 1e-8, and a relative
//! error of 1e-14 in the force is invisible in every output. What it does
//! need is determinism (the same bits on every run and thread), which plain
//! IEEE arithmetic gives.
//!
//! Method: a^ν = e^{ν ln a}.
//! - ln a: a = 2^e m with m in [√½, √2); ln m = 2 atanh f with
//!   f = (m − 1)/(m + 1), |f| ≤ 0.1716, by its series to f²¹ (the next
//!   term is below 2e-17 of the result); e ln 2 is added with ln 2 split in
//!   two so that e·LN2_HI is exact.
//! - e^y: y = n ln 2 + r with n the nearest integer (the 1.5·2⁵² rounding
//!   trick: `f64::round` is a library call on plain x86-64), |r| ≤ 0.347,
//!   e^r by its Taylor series to r¹³ (next term < 5e-18), 2^n from the
//!   exponent bits.
//!
//! The rounding of ln a and of ν ln a (which reaches ~80 for a displacement
//! of 1 µm) bounds the relative error at about 2 |ν ln a| · 2⁻⁵³: 1.7e-14
//! at most for displacements of 1 µm to 1 m and ν in [1, 6] (measured in
//! the tests against glibc). Arguments outside
//! [2^-1022, 1e150] or with |ν ln a| ≥ 700 go to `f64::powf`, so the
//! function agrees with it at 0, infinity, NaN and for subnormal input.

/// ln 2 rounded to 32 significant bits (its low 21 bits are zero, so n·LN2_HI
/// is exact for |n| < 2²¹): 0.693147180369123816490.
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 − LN2_HI: 1.90821492927058770002e-10.
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// [a0^ν, a1^ν]: two powers with one exponent, computed lane by lane in the
/// same instructions (the coupling needs both displacements' powers; SSE2
/// holds two doubles, so the pair costs about what one would). Every step is
/// written without integer–float conversions, which plain SSE2 cannot do on
/// pairs: the exponent comes out of the bits by the 2⁵² trick and goes back
/// in by integer arithmetic on the rounded 1.5·2⁵² sum.
#[inline(always)]
pub(crate) fn pow2(a: [f64; 2], nu: f64) -> [f64; 2] {
    let ok = |x: f64| (f64::MIN_POSITIVE..=1e150).contains(&x);
    if !(ok(a[0]) && ok(a[1])) {
        return [pow_slow(a[0], nu), pow_slow(a[1], nu)];
    }
    let l = ln_pair(a);
    let y = [nu * l[0], nu * l[1]];
    if !(y[0].abs() < 700.0 && y[1].abs() < 700.0) {
        return [pow_slow(a[0], nu), pow_slow(a[1], nu)];
    }
    exp_pair(y)
}

/// One power outside the fast path's range (or inside it, for a lane whose
/// partner is outside).
#[cold]
fn pow_slow(a: f64, nu: f64) -> f64 {
    if (f64::MIN_POSITIVE..=1e150).contains(&a) {
        let y = nu * ln_pair([a, 1.0])[0];
        if y.abs() < 700.0 {
            return exp_pair([y, 0.0])[0];
        }
    }
    a.powf(nu)
}

/// ln a for positive normal doubles, to about 1 ulp.
#[inline(always)]
fn ln_pair(a: [f64; 2]) -> [f64; 2] {
    const TWO52: f64 = 4_503_599_627_370_496.0;
    let mut out = [0.0; 2];
    for i in 0..2 {
        let bits = a[i].to_bits();
        // The biased exponent as a double: its 11 bits under 2⁵²'s exponent.
        let biased = f64::from_bits(TWO52.to_bits() | (bits >> 52)) - TWO52;
        let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
        let big = m > std::f64::consts::SQRT_2;
        let m = if big { m * 0.5 } else { m };
        let e = biased - if big { 1022.0 } else { 1023.0 };
        let f = (m - 1.0) / (m + 1.0);
        let z = f * f;
        let z2 = z * z;
        let z4 = z2 * z2;
        let z8 = z4 * z4;
        // z (1/3 + z/5 + … + z⁹/21), in Estrin's scheme.
        let c01 = 1.0 / 3.0 + z * (1.0 / 5.0);
        let c23 = 1.0 / 7.0 + z * (1.0 / 9.0);
        let c45 = 1.0 / 11.0 + z * (1.0 / 13.0);
        let c67 = 1.0 / 15.0 + z * (1.0 / 17.0);
        let c89 = 1.0 / 19.0 + z * (1.0 / 21.0);
        let series = ((c01 + z2 * c23) + z4 * (c45 + z2 * c67)) + z8 * c89;
        let two_f = 2.0 * f;
        out[i] = (e * LN2_HI + two_f) + (two_f * (z * series) + e * LN2_LO);
    }
    out
}

/// e^y for |y| < 700, to about 1 ulp.
#[inline(always)]
fn exp_pair(y: [f64; 2]) -> [f64; 2] {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    let mut out = [0.0; 2];
    for i in 0..2 {
        let shifted = y[i] * std::f64::consts::LOG2_E + ROUND;
        // The nearest integer n sits in the low bits of the rounded sum.
        let n_bits = shifted.to_bits().wrapping_sub(ROUND.to_bits());
        let n = shifted - ROUND;
        let r = (y[i] - n * LN2_HI) - n * LN2_LO;
        let r2 = r * r;
        let r4 = r2 * r2;
        let r8 = r4 * r4;
        let p01 = 1.0 + r;
        let p23 = 1.0 / 2.0 + r * (1.0 / 6.0);
        let p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
        let p67 = 1.0 / 720.0 + r * (1.0 / 5_040.0);
        let p89 = 1.0 / 40_320.0 + r * (1.0 / 362_880.0);
        let p1011 = 1.0 / 3_628_800.0 + r * (1.0 / 39_916_800.0);
        let p1213 = 1.0 / 479_001_600.0 + r * (1.0 / 6_227_020_800.0);
        let lo = (p01 + r2 * p23) + r4 * (p45 + r2 * p67);
        let hi = (p89 + r2 * p1011) + r4 * p1213;
        let p = lo + r8 * hi;
        out[i] = p * f64::from_bits(n_bits.wrapping_add(1023) << 52);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One power through the pair (the partner lane, 0.5, stays on the fast
    /// path and cannot affect it).
    fn pow(a: f64, nu: f64) -> f64 {
        pow2([a, 0.5], nu)[0]
    }

    /// Relative error against `f64::powf` (glibc's, correctly rounded in
    /// nearly all cases) over a log-spaced grid of a and a grid of ν.
    fn max_rel_error(a_lo: f64, a_hi: f64, nu_lo: f64, nu_hi: f64) -> f64 {
        let mut worst = 0.0f64;
        for i in 0..=4000 {
            let a = a_lo * (a_hi / a_lo).powf(i as f64 / 4000.0);
            for j in 0..=50 {
                let nu = nu_lo + (nu_hi - nu_lo) * j as f64 / 50.0;
                let exact = a.powf(nu);
                worst = worst.max(((pow(a, nu) - exact) / exact).abs());
            }
        }
        worst
    }

    #[test]
    fn agrees_with_powf_over_the_couplings_range() {
        // The coupling's displacements (1 µm to 1 m) and ν's bounds [1, 6]:
        // |ν ln a| ≤ 83, so the bound of the module doc is ~2e-14.
        // Measured: 1.70e-14.
        let e = max_rel_error(1e-6, 1.0, 1.0, 6.0);
        assert!(e < 2.5e-14, "max relative error {e:e}");
        // Near a = 1 (small ν ln a) a few ulp. Measured: 1.09e-15.
        let e = max_rel_error(0.5, 2.0, 1.0, 6.0);
        assert!(e < 2e-15, "max relative error {e:e}");
        // Far outside the coupling's range it still holds to ~2 |ν ln a| 2^-53
        // (|ν ln a| up to 690). Measured: 1.39e-13.
        let e = max_rel_error(1e-100, 1e100, 0.5, 3.0);
        assert!(e < 2e-13, "max relative error {e:e}");
    }

    #[test]
    fn pairs_equal_single_powers_bit_for_bit() {
        // The lanes never mix, and a lane whose partner leaves the fast
        // path (Δ = 0 at touch-down) takes the same arithmetic alone.
        for &nu in &[1.3, 2.5, 3.37, 5.9] {
            for &(a, b) in &[
                (0.013, 0.2),
                (1e-5, 0.7),
                (0.0, 0.013),
                (0.05, 0.0),
                (1e-310, 0.02),
                (1e-150, 0.3),
            ] {
                let [pa, pb] = pow2([a, b], nu);
                assert_eq!(pa.to_bits(), pow(a, nu).to_bits(), "{a}^{nu}");
                assert_eq!(pb.to_bits(), pow(b, nu).to_bits(), "{b}^{nu}");
            }
        }
    }

    #[test]
    fn special_values_follow_powf() {
        for &nu in &[1.0, 2.5, 3.7, 6.0] {
            assert_eq!(pow(0.0, nu), 0.0);
            assert_eq!(pow(1.0, nu), 1.0);
            assert_eq!(pow(f64::INFINITY, nu), f64::INFINITY);
            assert!(pow(f64::NAN, nu).is_nan());
            let sub = 1e-310;
            assert_eq!(pow(sub, nu), sub.powf(nu));
            assert_eq!(pow(1e200, nu), 1e200f64.powf(nu));
        }
        // Powers of two with exact results, to an ulp.
        assert!((pow(4.0, 2.5) / 32.0 - 1.0).abs() <= f64::EPSILON);
        assert!((pow(0.25, 1.5) / 0.125 - 1.0).abs() <= f64::EPSILON);
    }
}
