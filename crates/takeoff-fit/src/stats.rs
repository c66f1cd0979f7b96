//! Small statistics for residual analysis: noise floor, whiteness tests,
//! distribution tails.

/// Sample mean.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Root mean square.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Sample standard deviation (n − 1).
pub fn sd(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len().max(2) - 1) as f64).sqrt()
}

/// Robust standard deviation: the median absolute deviation from the
/// median × 1.4826 (the normal distribution's factor), which a few outliers
/// (a spike, an impact's corner) do not move.
pub fn robust_sd(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let med = median(v);
    let a: Vec<f64> = v.iter().map(|x| (x - med).abs()).collect();
    1.4826 * median(&a)
}

/// Median (the mean of the middle two of an even count).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut a = v.to_vec();
    a.sort_by(f64::total_cmp);
    let n = a.len();
    if n % 2 == 1 {
        a[n / 2]
    } else {
        0.5 * (a[n / 2 - 1] + a[n / 2])
    }
}

/// `v` (sampled at times `t`) less its least-squares straight line: a
/// plate's drift removed before its noise is measured.
pub fn detrended(t: &[f64], v: &[f64]) -> Vec<f64> {
    let (mt, mv) = (mean(t), mean(v));
    let stt: f64 = t.iter().map(|x| (x - mt).powi(2)).sum();
    let stv: f64 = t.iter().zip(v).map(|(x, y)| (x - mt) * (y - mv)).sum();
    let b = if stt > 0.0 { stv / stt } else { 0.0 };
    t.iter()
        .zip(v)
        .map(|(x, y)| y - mv - b * (x - mt))
        .collect()
}

/// The standard normal quantile z with P(Z ≤ z) = `p`, by bisection on
/// [`normal_sf`] (to 1e-10; `p` in (0, 1)).
pub fn normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (-10.0, 10.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if 1.0 - normal_sf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The SD of zero-mean normal noise of which a share `zero_share` of the
/// samples fell inside ±`threshold` (a plate that writes exact zeros below
/// `threshold`): σ = threshold / z, z the (1 + share)/2 quantile
/// (a censored-normal estimate; the non-zero samples alone are the tails,
/// whose SD is not the noise).
pub fn censored_normal_sd(zero_share: f64, threshold: f64) -> Option<f64> {
    (zero_share > 0.0 && zero_share < 1.0 && threshold > 0.0)
        .then(|| threshold / normal_quantile((1.0 + zero_share) / 2.0))
}

/// Noise SD from second differences of a residual `v` (measured − a smooth
/// fitted model, so the signal's curvature is not in it) with a robust
/// scale, corrected for AR(1) colour of lag-1 `rho`: the second difference
/// of AR(1) noise of SD σ has SD σ √(6 − 8ρ + 2ρ²) (√6 when white).
pub fn noise_from_residual_second_differences(v: &[f64], rho: f64) -> f64 {
    if v.len() < 5 {
        return f64::NAN;
    }
    let d2: Vec<f64> = v.windows(3).map(|w| w[0] - 2.0 * w[1] + w[2]).collect();
    robust_sd(&d2) / (6.0 - 8.0 * rho + 2.0 * rho * rho).sqrt()
}

/// The smallest step between distinct values of `v` (a plate's or a file's
/// resolution), if there are two distinct values.
pub fn resolution(v: &[f64]) -> Option<f64> {
    let mut a = v.to_vec();
    a.sort_by(f64::total_cmp);
    a.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 1e-12)
        .min_by(f64::total_cmp)
}

/// The longest correlation time a residual is counted with (s): a lag-1
/// autocorrelation above exp(−dt / 5 ms) is the shape of a misfit, not a
/// process whose correlation these samples can measure, and is counted as a
/// correlation time of 5 ms (one independent value per 10 ms), so that the
/// shortest structure the diagnosis names (an impact peak 10–15 ms wide)
/// counts as at least one independent value. The diagnosis's ΔBIC, the
/// profiles and the missing force's term fits all count with it.
pub const MAX_CORRELATION_S: f64 = 0.005;

/// The largest lag-1 autocorrelation counted at sampling interval `dt`
/// (s): exp(−dt / [`MAX_CORRELATION_S`]).
pub fn max_lag1(dt: f64) -> f64 {
    (-dt / MAX_CORRELATION_S).exp()
}

/// Effective sample size of `n` samples of a series with lag-1
/// autocorrelation `rho` (AR(1)): n (1 − ρ)/(1 + ρ), ρ clamped to [0, 0.999]
/// (a negative ρ is not taken as extra information), at least 1.
pub fn effective_samples(n: usize, rho: f64) -> f64 {
    let r = if rho.is_finite() {
        rho.clamp(0.0, 0.999)
    } else {
        0.0
    };
    (n as f64 * (1.0 - r) / (1.0 + r)).max(1.0)
}

/// Centred moving average over `k` samples (odd; shorter at the ends).
pub fn moving_average(v: &[f64], k: usize) -> Vec<f64> {
    let h = k / 2;
    (0..v.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(h), (i + h + 1).min(v.len()));
            v[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect()
}

/// Smallest passive (impact) peak of a measured vertical force, in body
/// weights: below it an early maximum is the first rise's wiggle, not an
/// impact (the Fukuchi et al. 2017 heel strikes peak at 1.3–2.0 BW; a
/// zero-thresholded plate's first samples wiggle at a few newtons).
pub const PASSIVE_PEAK_MIN_BW: f64 = 1.0;

/// Smallest dip after a measured passive peak, in body weights, whatever
/// the noise: 3% BW (20 N for a 69 kg runner; the shallowest heel-strike
/// dips of Fukuchi et al. 2017 are 0.05–0.06 BW).
pub const PASSIVE_DIP_MIN_BW: f64 = 0.03;

/// Smallest dip after a measured passive peak, in (smoothed) noise SDs of
/// the noise floor, whose in-contact estimate on real 300 Hz plates is 3–8×
/// the sensor's noise: one such SD (the heel-strike dip of Fukuchi's RBDS008
/// stance 1 is 43 N against a floor of 37 N).
pub const PASSIVE_DIP_NOISE_SDS: f64 = 1.0;

/// The passive (impact) peak of a measured vertical force `fy` sampled every
/// `dt` from touch-down, with noise SD `noise_sd` (N) and body weight `bw`
/// (N), searched among the first `search` samples. Smoothed over about 3 ms
/// above 500 Hz (not below, where an impact is only a few samples wide), it
/// is the first local maximum of at least [`PASSIVE_PEAK_MIN_BW`] whose
/// dip — the fall to a trough before the force exceeds the peak again,
/// measured against the lower of the peak and the highest force after the
/// trough (the second rise, to the active peak) — is at least
/// [`PASSIVE_DIP_MIN_BW`] and [`PASSIVE_DIP_NOISE_SDS`] smoothed noise SDs
/// (`noise_sd`/√k). Works without
/// noise (`noise_sd` 0: the body-weight rules alone). Returns (index of the
/// raw peak, index of the trough) into `fy`.
pub fn measured_passive_peak(
    fy: &[f64],
    dt: f64,
    noise_sd: f64,
    bw: f64,
    search: usize,
) -> Option<(usize, usize)> {
    let k = if dt < 1.0 / 500.0 {
        ((0.003 / dt).round() as usize).max(1) | 1
    } else {
        1
    };
    let s = moving_average(fy, k);
    let noise = if noise_sd.is_finite() {
        noise_sd.max(0.0)
    } else {
        0.0
    };
    let min_dip = (PASSIVE_DIP_MIN_BW * bw).max(PASSIVE_DIP_NOISE_SDS * noise / (k as f64).sqrt());
    let n = s.len();
    // The highest force still to come after each sample: a dip counts only
    // up to the rise that follows it (the active peak may be lower than an
    // impact, as in a long-jump take-off).
    let mut later = vec![f64::NEG_INFINITY; n + 1];
    for j in (0..n).rev() {
        later[j] = later[j + 1].max(s[j]);
    }
    for p in 1..search.min(n.saturating_sub(1)) {
        if !(s[p] >= s[p - 1] && s[p] > s[p + 1] && s[p] >= PASSIVE_PEAK_MIN_BW * bw) {
            continue;
        }
        // The deepest dip before the force exceeds the peak again, measured
        // against the lower of the peak and the highest force after the dip.
        let (mut trough, mut depth) = (p, f64::NEG_INFINITY);
        let mut j = p + 1;
        while j < n && s[j] <= s[p] {
            let d = s[p].min(later[j + 1]) - s[j];
            if d > depth {
                (trough, depth) = (j, d);
            }
            j += 1;
        }
        if depth < min_dip {
            continue;
        }
        let (a, b) = (p.saturating_sub(k), (p + k + 1).min(fy.len()));
        let raw = (a..b).max_by(|&x, &y| fy[x].total_cmp(&fy[y])).unwrap_or(p);
        return Some((raw, trough));
    }
    None
}

/// Autocorrelation of `v` at lags 1..=`h` (biased estimator, mean removed).
pub fn autocorrelation(v: &[f64], h: usize) -> Vec<f64> {
    let n = v.len();
    let m = mean(v);
    let c0: f64 = v.iter().map(|x| (x - m).powi(2)).sum();
    (1..=h)
        .map(|k| {
            if k >= n || c0 == 0.0 {
                return 0.0;
            }
            (0..n - k).map(|i| (v[i] - m) * (v[i + k] - m)).sum::<f64>() / c0
        })
        .collect()
}

/// Ljung–Box statistic Q = n(n+2) Σ ρ_k²/(n − k) over lags 1..=h; under
/// whiteness Q ~ χ²(h).
pub fn ljung_box(v: &[f64], h: usize) -> f64 {
    let n = v.len() as f64;
    autocorrelation(v, h)
        .iter()
        .enumerate()
        .map(|(i, r)| r * r / (n - (i + 1) as f64))
        .sum::<f64>()
        * n
        * (n + 2.0)
}

/// Upper tail P(χ²(k) > x) by the Wilson–Hilferty cube-root normal
/// approximation (accurate to about 1e-3 for k ≥ 3; good enough for tests at
/// the 1% level).
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let z = ((x / k).powf(1.0 / 3.0) - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    normal_sf(z)
}

/// Upper tail of the standard normal distribution, P(Z > z) (Abramowitz &
/// Stegun 7.1.26 for erfc, |error| < 1.5e-7).
pub fn normal_sf(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let erfc = |x: f64| {
        let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
        let y = t
            * (0.254_829_592
                + t * (-0.284_496_736
                    + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))))
            * (-x * x).exp();
        if x >= 0.0 {
            y
        } else {
            2.0 - y
        }
    };
    0.5 * erfc(x)
}

/// Upper tail of the F distribution, P(F(d1, d2) > f), from the χ²
/// approximation for large d2 (d2 is hundreds of samples here): d1·F ≈ χ²(d1).
pub fn f_sf(f: f64, d1: f64, d2: f64) -> f64 {
    // Paulson's normal approximation, valid for moderate d1 and large d2.
    if f <= 0.0 {
        return 1.0;
    }
    let a = 2.0 / (9.0 * d1);
    let b = 2.0 / (9.0 * d2);
    let c = f.powf(1.0 / 3.0);
    let z = ((1.0 - b) * c - (1.0 - a)) / (b * c * c + a).sqrt();
    normal_sf(z)
}

/// Wald–Wolfowitz runs test on the signs of `v`: the z statistic of the
/// number of runs (negative z: fewer runs than chance, i.e. structure).
pub fn runs_z(v: &[f64]) -> f64 {
    let signs: Vec<bool> = v.iter().filter(|x| **x != 0.0).map(|x| *x > 0.0).collect();
    let n1 = signs.iter().filter(|s| **s).count() as f64;
    let n2 = signs.len() as f64 - n1;
    if n1 == 0.0 || n2 == 0.0 {
        return f64::NEG_INFINITY;
    }
    let runs = 1.0 + signs.windows(2).filter(|w| w[0] != w[1]).count() as f64;
    let n = n1 + n2;
    let mu = 2.0 * n1 * n2 / n + 1.0;
    let var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
    (runs - mu) / var.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn tails_match_tables() {
        // Source: standard tables. P(Z > 1.96) = 0.0250; P(χ²(10) > 23.21) = 0.01;
        // P(F(2, 400) > 4.66) ≈ 0.01.
        assert!((normal_sf(1.96) - 0.025).abs() < 1e-4);
        assert!((normal_sf(-1.0) - 0.841_344_7).abs() < 1e-6);
        assert!((chi2_sf(23.21, 10.0) - 0.01).abs() < 1e-3);
        assert!((f_sf(4.66, 2.0, 400.0) - 0.01).abs() < 2e-3);
    }

    #[test]
    fn white_noise_passes_and_a_smooth_signal_fails() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let w: Vec<f64> = (0..400).map(|_| crate::synth::normal(&mut rng)).collect();
        assert!(chi2_sf(ljung_box(&w, 10), 10.0) > 0.01);
        assert!(runs_z(&w).abs() < 2.6);
        let s: Vec<f64> = (0..400).map(|i| (i as f64 * 0.03).sin()).collect();
        assert!(chi2_sf(ljung_box(&s, 10), 10.0) < 1e-6);
        assert!(runs_z(&s) < -10.0);
        // The noise of a smooth signal is recovered from its second differences
        // (white noise: no colour correction).
        let noisy: Vec<f64> = s.iter().zip(&w).map(|(a, b)| 100.0 * a + 0.5 * b).collect();
        let est = noise_from_residual_second_differences(&noisy, 0.0);
        assert!((est / 0.5 - 1.0).abs() < 0.15, "{est}");
    }

    #[test]
    fn the_censored_normal_sd_inverts_the_share_of_zeros() {
        // Source: the normal distribution. With σ = 10, P(|X| < 15) =
        // 2Φ(1.5) − 1 = 0.866 386; the estimate from that share and the
        // threshold 15 must give σ back.
        let share = 1.0 - 2.0 * normal_sf(1.5);
        assert!((share - 0.866_386).abs() < 1e-5, "{share}");
        let sd = censored_normal_sd(share, 15.0).unwrap();
        assert!((sd - 10.0).abs() < 1e-6, "{sd}");
        // All zeros, or none: no estimate.
        assert!(censored_normal_sd(1.0, 15.0).is_none());
        assert!(censored_normal_sd(0.0, 15.0).is_none());
        // The quantile inverts the tail (z of 0.975 is 1.959 964).
        assert!((normal_quantile(0.975) - 1.959_964).abs() < 1e-5);
    }

    #[test]
    fn the_residual_noise_is_corrected_for_ar1_colour() {
        // AR(1) noise of SD 1 and lag-1 0.5: the second difference has SD
        // √(6 − 8ρ + 2ρ²) = √2.5; uncorrected, the white formula reads
        // √(2.5/6) = 0.65 of the SD; corrected, within 10% of 1.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let rho: f64 = 0.5;
        let mut x = 0.0;
        let v: Vec<f64> = (0..4000)
            .map(|_| {
                x = rho * x + (1.0 - rho * rho).sqrt() * crate::synth::normal(&mut rng);
                x
            })
            .collect();
        let white = noise_from_residual_second_differences(&v, 0.0);
        let corrected = noise_from_residual_second_differences(&v, rho);
        assert!((white - 0.645).abs() < 0.06, "{white}");
        assert!((corrected - 1.0).abs() < 0.1, "{corrected}");
    }

    #[test]
    fn the_second_difference_noise_needs_five_samples_and_is_by_hand() {
        // Source: the formula, by hand. 0, 1, 0, 0, 2 has second
        // differences −2, 1, 2: median 1, absolute deviations 3, 0, 1,
        // median 1, so 1.4826 / √6 = 0.605 269 when white; four samples are
        // too few.
        let v = [0.0, 1.0, 0.0, 0.0, 2.0];
        let got = noise_from_residual_second_differences(&v, 0.0);
        assert!((got - 1.4826 / 6f64.sqrt()).abs() < 1e-12, "{got}");
        assert!((got - 0.605_269).abs() < 1e-6, "{got}");
        assert!(noise_from_residual_second_differences(&v[..4], 0.0).is_nan());
    }

    #[test]
    fn autocorrelation_and_ljung_box_by_hand() {
        // Source: the biased estimator, by hand. 1, −1, 1, −1: mean 0,
        // c0 = 4; lags 1–3: −3/4, 2/4, −1/4; lag 4 and beyond (no pairs) 0.
        let v = [1.0, -1.0, 1.0, -1.0];
        assert_eq!(autocorrelation(&v, 5), vec![-0.75, 0.5, -0.25, 0.0, 0.0]);
        // A constant has no variance to correlate: 0, not NaN.
        assert_eq!(autocorrelation(&[3.0; 6], 2), vec![0.0, 0.0]);
        // Q = n (n + 2) Σ ρ_k² / (n − k) = 4 × 6 × (0.5625/3 + 0.25/2) = 7.5.
        assert!(
            (ljung_box(&v, 2) - 7.5).abs() < 1e-12,
            "{}",
            ljung_box(&v, 2)
        );
    }

    #[test]
    fn detrending_removes_a_drift_and_the_resolution_is_the_smallest_step() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 1e-3).collect();
        let v: Vec<f64> = t.iter().map(|t| 3.0 + 40.0 * t).collect();
        assert!(detrended(&t, &v).iter().all(|r| r.abs() < 1e-12));
        assert_eq!(resolution(&[0.0, 0.5, 0.5, 2.0, 1.25]), Some(0.5));
        assert_eq!(resolution(&[1.0, 1.0]), None);
        // AR(1) effective samples: n(1 − ρ)/(1 + ρ); ρ < 0 counts as 0.
        assert!((effective_samples(300, 0.5) - 100.0).abs() < 1e-9);
        assert_eq!(effective_samples(300, -0.3), 300.0);
    }

    #[test]
    fn the_passive_peak_needs_a_body_weight_and_a_real_dip() {
        // A two-hump force of 1 kN body weight at 1 kHz: an impact of 2 BW
        // at 10 ms, a trough of 1.5 BW at 20 ms, an active peak of 2.5 BW.
        let bw = 1000.0;
        let f = |t: f64| {
            let imp = 2000.0 * (-((t - 0.010) / 0.004).powi(2)).exp();
            let act = 2500.0 * (std::f64::consts::PI * t / 0.2).sin().powi(2);
            imp.max(act)
        };
        let fy: Vec<f64> = (0..200).map(|i| f(i as f64 * 1e-3)).collect();
        let (p, tr) = measured_passive_peak(&fy, 1e-3, 0.0, bw, 80).unwrap();
        assert!((p as i64 - 10).abs() <= 1, "{p}");
        assert!(tr > p && fy[tr] < fy[p] - 0.03 * bw);
        // The trough between the humps is about 150 N (at 17 ms), a dip of
        // 1.85 BW: noise of 300 N SD (one smoothed SD: 173 N) does not hide
        // it. An impact of 0.9 BW is below the 1 BW floor.
        assert!(measured_passive_peak(&fy, 1e-3, 300.0, bw, 80).is_some());
        let low: Vec<f64> = fy.iter().map(|v| v * 0.45).collect();
        assert!(measured_passive_peak(&low, 1e-3, 0.0, bw, 80).is_none());
        // A rise without a dip has no passive peak.
        let rise: Vec<f64> = (0..200).map(|i| 2500.0 * (i as f64 / 200.0)).collect();
        assert!(measured_passive_peak(&rise, 1e-3, 0.0, bw, 80).is_none());
    }

    #[test]
    fn sd_and_the_moving_average_by_hand() {
        // 1, 2, 3, 4: mean 2.5, Σ(x − m)² = 5, over n − 1 = 3.
        assert!((sd(&[1.0, 2.0, 3.0, 4.0]) - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        // A 3-sample window, shorter at the ends.
        let m = moving_average(&[3.0, 6.0, 9.0, 0.0, 3.0], 3);
        assert_eq!(m, vec![4.5, 6.0, 5.0, 4.0, 1.5]);
        assert_eq!(moving_average(&[1.0, 5.0], 1), vec![1.0, 5.0]);
    }

    #[test]
    fn a_passive_peak_needs_its_dip_and_is_smoothed_over_3_ms_above_500_hz() {
        // 1 kHz, body weight 700 N, piecewise linear: up to 1400 N (2 BW)
        // at sample 20, down by `depth` at 30, flat to 35, up to the active
        // peak of 2100 N at 60, down to 0 at 100.
        let bw = 700.0;
        let record = |depth: f64| -> Vec<f64> {
            let knots = [
                (0.0, 0.0),
                (20.0, 1400.0),
                (30.0, 1400.0 - depth),
                (35.0, 1400.0 - depth),
                (60.0, 2100.0),
                (100.0, 0.0),
            ];
            (0..100)
                .map(|i| {
                    let x = i as f64;
                    let w = knots
                        .windows(2)
                        .find(|w| x >= w[0].0 && x <= w[1].0)
                        .unwrap();
                    let (a, b) = (w[0], w[1]);
                    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
                })
                .collect()
        };
        // The smallest dip is 3% BW (21 N) without noise: 40 N is a peak,
        // 10 N is not.
        let deep = record(40.0);
        let (peak, trough) = measured_passive_peak(&deep, 0.001, 0.0, bw, 40).unwrap();
        assert_eq!(peak, 20);
        assert!((30..=35).contains(&trough), "trough at {trough}");
        assert!(measured_passive_peak(&record(10.0), 0.001, 0.0, bw, 40).is_none());
        // With noise the dip must also reach one smoothed noise SD: at
        // 1 kHz the smoothing is 3 samples, so 100 N of noise asks for
        // 100/√3 = 57.7 N: the 40 N dip no longer counts, 70 N does.
        assert!(measured_passive_peak(&deep, 0.001, 100.0, bw, 40).is_none());
        assert!(measured_passive_peak(&record(70.0), 0.001, 100.0, bw, 40).is_some());
    }

    #[test]
    fn a_flat_topped_impact_peaks_at_the_last_sample_of_its_top() {
        // At 300 Hz (no smoothing) a plate of 1 N resolution records an
        // impact whose top is two equal samples: 1400, 1400 N at samples 5
        // and 6 of a rise to 1400 N, a dip to 1200 N and the active peak.
        // Only the last of the top falls on its other side: it is the peak.
        let bw = 700.0;
        let fy = [
            0.0, 300.0, 700.0, 1000.0, 1300.0, 1400.0, 1400.0, 1300.0, 1200.0, 1250.0, 1500.0,
            1800.0, 2000.0, 1800.0, 1200.0, 500.0, 0.0,
        ];
        let (peak, trough) = measured_passive_peak(&fy, 1.0 / 300.0, 0.0, bw, 10).unwrap();
        assert_eq!((peak, trough), (6, 8));
    }

    #[test]
    fn the_f_tail_meets_the_table_at_small_denominators_too() {
        // Source: F tables: F(5, 20) exceeds 2.711 with probability 0.05.
        assert!(
            (f_sf(2.711, 5.0, 20.0) - 0.05).abs() < 3e-3,
            "{}",
            f_sf(2.711, 5.0, 20.0)
        );
    }
}
