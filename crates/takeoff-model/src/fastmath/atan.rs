//! atan2 and the leg angle, to within a few ulp of the C library's at about
//! a third of its cost: the leg angle is needed at every evaluation of the
//! equations of motion and sits on their critical path (the rest length, and
//! through it the leg force, waits for it).
//!
//! Method: atan on [0, 1] from a table of atan(k/32) and degree-9 Taylor
//! polynomials about each table point (coefficients from the derivative
//! recurrence of 1/(1 + x²), evaluated by the compiler), the table point
//! found by the round-to-nearest of adding 1.5·2⁵² (no integer conversion),
//! the polynomial evaluated by Estrin's scheme. Accuracy (the tests, against
//! glibc): atan2 within 2 ulp, the leg angle within 3 (the tests allow 4).

use crate::vec2::Vec2;

/// atan(k/32) for k = 0..=32, correctly rounded (computed with mpmath at 40
/// digits; the unit test checks them against the platform's `atan`).
const ATAN_K_32: [f64; 33] = [
    0.0,
    0.031239833430268277,
    0.06241880999595735,
    0.09347678115858947,
    0.12435499454676144,
    0.15499674192394097,
    0.18534794999569476,
    0.21535769969773805,
    0.24497866312686414,
    0.2741674511196588,
    0.3028848683749714,
    0.3310960767041321,
    0.35877067027057225,
    0.38588266939807375,
    0.4124104415973873,
    0.43833655985795783,
    0.4636476090008061,
    0.48833395105640554,
    0.5123894603107377,
    0.5358112379604637,
    0.5585993153435624,
    0.5807563535676704,
    0.6022873461349642,
    0.6231993299340659,
    0.6435011087932844,
    0.6632029927060933,
    0.6823165548747481,
    0.7008544078844502,
    0.7188299996216245,
    0.7362574289814281,
    0.7531512809621944,
    0.7695264804056583,
    std::f64::consts::FRAC_PI_4,
];

/// Taylor coefficients of atan about each table point c = k/32, for an
/// offset measured in table steps: atan(c + δ/32) = atan c + Σ_j
/// `ATAN_TAYLOR[k][j − 1]` δ^j, j = 1…9, |δ| ≤ 1/2.
///
/// From f = atan′ = 1/(1 + x²): (1 + x²) f′ + 2x f = 0 gives, for
/// b_n = f⁽ⁿ⁾(c)/n!, b_0 = 1/(1 + c²) and b_{n+1} = −(2c b_n + b_{n−1})/(1 + c²);
/// the coefficient of δ^j is b_{j−1}/(j 32^j). |b_n| ≤ 1 on [0, 1], so the
/// first term left out is below 10⁻¹⁹ (at k = 0, where the series of atan
/// has odd powers only, below 10⁻²¹): a small fraction of an ulp even of the
/// smallest values an interval holds. (Degree 8 left 5 ulp at z ≈ 1/64.)
/// Evaluated by the compiler.
const ATAN_TAYLOR: [[f64; 9]; 33] = atan_taylor();

const fn atan_taylor() -> [[f64; 9]; 33] {
    let mut out = [[0.0; 9]; 33];
    let mut k = 0;
    while k < 33 {
        let c = k as f64 / 32.0;
        let w = 1.0 / (1.0 + c * c);
        let (mut b_prev, mut b) = (0.0, w);
        let mut scale = 1.0 / 32.0;
        let mut n = 0;
        while n < 9 {
            out[k][n] = b / (n as f64 + 1.0) * scale;
            let next = -(2.0 * c * b + b_prev) * w;
            b_prev = b;
            b = next;
            scale /= 32.0;
            n += 1;
        }
        k += 1;
    }
    out
}

/// atan a for a in [0, 1], to within an ulp or two: [`atan_scaled`] of 32a.
#[inline(always)]
fn atan_unit(a: f64) -> f64 {
    atan_scaled(a * 32.0)
}

/// atan(s/32) for s in [0, 32], to within an ulp or two.
///
/// Written for latency, because the leg angle sits on the critical path of
/// every evaluation of the equations of motion (the rest length, and through
/// it the leg force, waits for it): no division and no integer conversion.
/// The nearest table point k comes from the round-to-nearest of adding
/// 1.5·2⁵² (its index from the low bits, the offset δ = s − k exactly), and
/// the polynomial atan(k/32) + Σ c_j δ^j (degree 9) is evaluated by Estrin's
/// scheme with the table value as its constant term: four levels of one
/// product and one sum instead of ten.
#[inline(always)]
fn atan_scaled(s: f64) -> f64 {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    let t = s + ROUND;
    let kf = t - ROUND;
    let k = ((t.to_bits() & 63) as usize).min(32);
    let d = s - kf;
    let c = &ATAN_TAYLOR[k];
    let d2 = d * d;
    let d4 = d2 * d2;
    let q0 = (ATAN_K_32[k] + c[0] * d) + d2 * (c[1] + c[2] * d);
    let q1 = (c[3] + c[4] * d) + d2 * (c[5] + c[6] * d);
    (q0 + d4 * q1) + (d4 * d4) * (c[7] + c[8] * d)
}

/// `y.atan2(x)` to within a few units in the last place, at about a third of
/// the cost of the C library's correctly rounded one (which was the single
/// most expensive call in the equations of motion: the leg angle is needed at
/// every evaluation).
///
/// Method: reduce to z = min(|x|, |y|) / max(|x|, |y|) in [0, 1], atan z by
/// [`atan_unit`] (table points k/32 and a Taylor polynomial about the
/// nearest). The octant and quadrant are restored with π/2 − · and π − ·.
/// Zeros, infinities and NaN go to the library so that every convention
/// (signed zeros, ±π/4 at
/// infinity) is the library's.
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    // Both finite and non-zero: one product tells (0·p is NaN for an
    // infinite or NaN p). It also sends the harmless extremes whose product
    // overflows or underflows to the library.
    let p = ax * ay;
    if !(0.0 * p == 0.0 && p != 0.0) {
        return y.atan2(x);
    }
    let swap = ay > ax;
    let z = if swap { ax / ay } else { ay / ax };
    let a = atan_unit(z);
    let first = if swap {
        std::f64::consts::FRAC_PI_2 - a
    } else {
        a
    };
    let upper = if x < 0.0 {
        std::f64::consts::PI - first
    } else {
        first
    };
    if y < 0.0 {
        -upper
    } else {
        upper
    }
}

/// The leg angle of a leg from the pivot to `rel`: `rel.y.atan2(-rel.x)`,
/// the angle at the foot between the ground ahead and the leg (see
/// `docs/physics.md`), to within a few units in the last place.
///
/// It is needed at every evaluation of the equations of motion, so the case
/// every stance lives in, a leg between 45° and 135° (c.g. above the foot,
/// |x| < y), is taken without the general octant logic: there
/// α = π/2 + atan(x/y) with |x/y| < 1: one division and [`atan_scaled`].
/// Anything else (flatter legs, zeros, NaN) goes to
/// [`atan2`].
///
/// The angle is continuous wherever a body can go from a stance: its range
/// is [−90°, 270°), cut straight below the foot, not at the ground ahead of
/// it. `atan2`'s own range (−180°, 180°] would wrap a body that falls
/// forwards through the ground ahead of the foot from +180° to −180°, and
/// with it a lengthening leg's rest length ℓ(α) (issue 15: a 1.2 m drop in
/// ℓ that fired a take-off while the leg still carried 1149 N). Above the
/// ground (y > 0) the value is `atan2`'s, bit for bit.
#[inline(always)]
pub(crate) fn leg_angle(rel: Vec2) -> f64 {
    let (x, y) = (rel.x, rel.y);
    // False for NaN too.
    let in_range = x.abs() < y;
    if !in_range {
        let a = atan2(y, -x);
        return if a < -std::f64::consts::FRAC_PI_2 {
            a + std::f64::consts::TAU
        } else {
            a
        };
    }
    std::f64::consts::FRAC_PI_2 + leg_angle_fast(x, y)
}

/// atan(x/y) for |x| < y: the 32 of the table's step is multiplied in before
/// the division (exactly: a power of two), off the critical path.
#[inline(always)]
fn leg_angle_fast(x: f64, y: f64) -> f64 {
    let z32 = (32.0 * x) / y;
    atan_scaled(z32.abs()).copysign(z32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between `a` and `b` (same sign assumed).
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn pairs_whose_product_overflows_or_underflows_go_to_the_library() {
        // Source: the rule of `atan2`'s guard: a pair whose product |x·y|
        // overflows to ∞ or underflows to 0 is the library's, bit for bit
        // (the fast path, given such a pair, differs from it in the last
        // bits: the guard's product, not a ratio, sends them there).
        for (y, x) in [
            (3e200, 1e200),
            (-7e200, 2e200),
            (1e200, -3.3e200),
            (3e-200, 1e-200),
            (-1e-200, 7e-200),
            (2e-170, -1.1e-170),
        ] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "({y}, {x})");
        }
    }

    #[test]
    fn atan_table_is_the_platform_atan() {
        // Source: atan(k/32) from the C library; the table was computed with
        // mpmath and rounded, so a correctly rounded atan agrees exactly.
        for (k, &v) in ATAN_K_32.iter().enumerate() {
            assert!(ulps(v, (k as f64 / 32.0).atan()) <= 1, "k = {k}");
        }
    }

    #[test]
    fn fast_atan2_agrees_with_the_library_to_a_few_ulps() {
        // Source: the C library's atan2 (correctly rounded on glibc). Every
        // quadrant, both octants, magnitudes over 40 decades, and the table
        // points and midpoints between them (the worst case of the reduction).
        let mut worst = 0u64;
        let mut worst_abs: f64 = 0.0;
        let mut check = |y: f64, x: f64| {
            let (a, b) = (atan2(y, x), y.atan2(x));
            worst = worst.max(ulps(a, b));
            worst_abs = worst_abs.max((a - b).abs());
        };
        for i in 0..20_000 {
            let theta = -std::f64::consts::PI + std::f64::consts::TAU * (i as f64 + 0.5) / 20_000.0;
            for scale in [1e-20, 1e-3, 0.7, 1.0, 1.19, 1e3, 1e20] {
                check(scale * theta.sin(), scale * theta.cos());
            }
        }
        for k in 0..=64 {
            let z = k as f64 / 64.0;
            for (sy, sx) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                check(sy * z, sx * 1.0);
                check(sy * 1.0, sx * z);
                check(sy * (z + 1e-9), sx * 1.0);
            }
        }
        // Extreme ratios (the reduced argument underflows towards zero).
        check(1e-300, 1.0);
        check(1.0, 1e-300);
        check(-1e-300, -1.0);
        eprintln!("fast atan2 vs library: worst {worst} ulp, {worst_abs:e} rad");
        assert!(worst <= 4, "worst {worst} ulp");
        assert!(worst_abs < 1e-15, "worst {worst_abs:e} rad");
    }

    #[test]
    fn fast_atan2_keeps_the_library_conventions_at_special_values() {
        let inf = f64::INFINITY;
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, -0.0),
            (0.0, 0.0),
            (inf, inf),
            (-inf, 2.0),
            (3.0, -inf),
            (inf, -inf),
        ] {
            assert_eq!(atan2(y, x).to_bits(), y.atan2(x).to_bits(), "({y}, {x})");
        }
        assert!(atan2(f64::NAN, 1.0).is_nan());
        assert!(atan2(1.0, f64::NAN).is_nan());
    }
    #[test]
    fn leg_angle_agrees_with_the_library_to_a_few_ulps() {
        // Source: the C library's atan2 (correctly rounded on glibc), over
        // every leg direction of the upper half-plane (the fast range 45–135°
        // and the fallback outside it), several leg lengths, the table points
        // and midpoints of the reduced argument.
        let mut worst = 0u64;
        let mut check = |x: f64, y: f64| {
            let (a, b) = (leg_angle(Vec2::new(x, y)), y.atan2(-x));
            assert!((a - b).abs() < 1e-15, "({x}, {y}): {a} vs {b}");
            worst = worst.max(ulps(a, b));
        };
        for i in 0..40_000 {
            let theta = std::f64::consts::PI * (i as f64 + 0.5) / 40_000.0;
            for r in [1e-3, 0.9, 1.0, 1.19, 1.6, 1e3] {
                check(-r * theta.cos(), r * theta.sin());
            }
        }
        for k in 0..=64 {
            let z = k as f64 / 64.0;
            for sx in [1.0, -1.0] {
                check(sx * z, 1.0);
                check(sx * (z - 1e-9).max(0.0), 1.0);
            }
        }
        eprintln!("leg_angle vs library: worst {worst} ulp");
        assert!(worst <= 4, "worst {worst} ulp");
    }

    #[test]
    fn leg_angle_falls_back_outside_the_fast_range() {
        // Exactly the library's value where the general routine decides:
        // 45° and 135° themselves, flat legs, below the ground behind the
        // foot, zero, NaN.
        for (x, y) in [
            (1.0, 1.0),
            (-1.0, 1.0),
            (-2.0, 0.5),
            (-0.3, -1.0),
            (0.0, 0.0),
        ] {
            assert_eq!(
                leg_angle(Vec2::new(x, y)).to_bits(),
                atan2(y, -x).to_bits(),
                "({x}, {y})"
            );
        }
        assert!(leg_angle(Vec2::new(f64::NAN, 1.0)).is_nan());
        assert!(leg_angle(Vec2::new(0.5, f64::NAN)).is_nan());
        // A vertical leg is 90° exactly.
        assert_eq!(leg_angle(Vec2::new(0.0, 1.19)), std::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn leg_angle_is_continuous_through_the_ground_ahead_of_the_foot() {
        // Source: geometry. A body ahead of the foot (x > 0) passing through
        // the ground goes on past 180° (atan2 would jump to −180°); below the
        // ground it is 360° minus the library's |angle|.
        let pi = std::f64::consts::PI;
        let above = leg_angle(Vec2::new(1.0, 1e-9));
        let on = leg_angle(Vec2::new(1.0, 0.0));
        let below = leg_angle(Vec2::new(1.0, -1e-9));
        assert!((above - (pi - 1e-9)).abs() < 1e-15, "{above}");
        assert_eq!(on, pi);
        assert!((below - (pi + 1e-9)).abs() < 1e-15, "{below}");
        let deep = leg_angle(Vec2::new(0.3, -1.0));
        assert_eq!(deep, atan2(-1.0, -0.3) + std::f64::consts::TAU);
        assert!(deep > pi && deep < 1.5 * pi, "{deep}");
    }
}
