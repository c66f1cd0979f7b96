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

/// Noise standard deviation from the high-frequency content of a smooth
/// signal plus white noise: the second difference of white noise of SD σ has
/// SD σ√6, while a smooth signal sampled finely contributes almost nothing.
pub fn noise_from_second_differences(v: &[f64]) -> f64 {
    if v.len() < 5 {
        return f64::NAN;
    }
    let d2: Vec<f64> = v.windows(3).map(|w| w[0] - 2.0 * w[1] + w[2]).collect();
    // A robust scale (median absolute deviation × 1.4826) ignores the few
    // large second differences at the impact's corners.
    let mut a: Vec<f64> = d2.iter().map(|x| x.abs()).collect();
    a.sort_by(f64::total_cmp);
    let mad = a[a.len() / 2];
    1.4826 * mad / 6f64.sqrt()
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

/// The passive phase of a measured vertical force sampled every `dt` from
/// touch-down: smoothed over about 3 ms (not at all below 500 Hz, where the
/// impact is only a few samples wide), a peak of at least 20% of the largest
/// force, and a dip deeper than twice the smoothed noise (`noise_sd` / √k,
/// N) as well as 2% of the peak. Returns (peak index, trough index) into `fy`.
pub fn measured_passive_phase(fy: &[f64], dt: f64, noise_sd: f64) -> Option<(usize, usize)> {
    let k = ((0.003 / dt).round() as usize).max(1) | 1;
    let smooth = moving_average(fy, k);
    let peak = smooth.iter().cloned().fold(0.0, f64::max);
    let dip = 2.0 * noise_sd / (k as f64).sqrt();
    let (p, t) = takeoff_model::signal::passive_phase_thresholds(
        smooth.len(),
        |i| smooth[i],
        0.2 * peak,
        dip,
    )?;
    // Report the raw samples' maximum near the smoothed peak.
    let (a, b) = (p.saturating_sub(k), (p + k + 1).min(fy.len()));
    let raw = (a..b).max_by(|&x, &y| fy[x].total_cmp(&fy[y])).unwrap_or(p);
    Some((raw, t))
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
        // The noise of a smooth signal is recovered from its second differences.
        let noisy: Vec<f64> = s.iter().zip(&w).map(|(a, b)| 100.0 * a + 0.5 * b).collect();
        let est = noise_from_second_differences(&noisy);
        assert!((est / 0.5 - 1.0).abs() < 0.15, "{est}");
    }
}
