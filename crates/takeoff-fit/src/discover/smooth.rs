//! A Gaussian-kernel smoother whose bandwidth is chosen by leave-one-block-out
//! cross-validation over time blocks.
//!
//! Written by hand: the job is a Nadaraya–Watson average on an irregular
//! mask of a few hundred samples, with the bandwidth picked by blocked
//! cross-validation so that coloured noise (correlated over a few samples)
//! is not mistaken for signal; no registry crate does the blocked choice,
//! and the arithmetic is twenty lines.

/// The bandwidths tried (s): from a little more than an impact peak's rise
/// to a third of a short stance.
pub const BANDWIDTHS_S: [f64; 7] = [0.002, 0.003, 0.005, 0.008, 0.012, 0.018, 0.027];

/// Length of a cross-validation block (s): longer than the correlation time
/// of force-plate noise (lag-1 0.1–0.2 at 1 kHz, measured on real plates,
/// fixtures/realistic/README.md), so a left-out block is not predicted from
/// its own correlated neighbours.
pub const BLOCK_S: f64 = 0.010;

/// A smoothed series.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    /// The bandwidth chosen (s), the Gaussian kernel's standard deviation.
    pub bandwidth_s: f64,
    /// The smoothed values, one per input sample.
    pub values: Vec<f64>,
    /// Per sample, √(Σw²)/Σw: the factor from one sample's noise standard
    /// deviation to the smoothed value's (white noise).
    pub noise_gain: Vec<f64>,
    /// Cross-validated mean squared error per bandwidth of [`BANDWIDTHS_S`].
    pub cv_mse: Vec<f64>,
}

/// Kernel average of `y` at `t[i]` with bandwidth `h`, leaving out the
/// samples for which `skip` is true; (value, Σw, Σw²).
fn average(
    t: &[f64],
    y: &[f64],
    i: usize,
    h: f64,
    skip: &dyn Fn(usize) -> bool,
) -> (f64, f64, f64) {
    let (mut sw, mut sw2, mut swy) = (0.0, 0.0, 0.0);
    let reach = 4.0 * h;
    // Samples are in time order: walk out from i both ways until 4 h.
    let mut visit = |j: usize| {
        if skip(j) {
            return;
        }
        let u = (t[j] - t[i]) / h;
        let w = (-0.5 * u * u).exp();
        sw += w;
        sw2 += w * w;
        swy += w * y[j];
    };
    let mut j = i;
    loop {
        if t[i] - t[j] > reach {
            break;
        }
        visit(j);
        if j == 0 {
            break;
        }
        j -= 1;
    }
    for j in i + 1..t.len() {
        if t[j] - t[i] > reach {
            break;
        }
        visit(j);
    }
    if sw > 0.0 {
        (swy / sw, sw, sw2)
    } else {
        (f64::NAN, 0.0, 0.0)
    }
}

/// Smooths `y` sampled at the ascending times `t` (s) with the bandwidth of
/// [`BANDWIDTHS_S`] that predicts left-out blocks of [`BLOCK_S`] best.
/// Returns `None` for fewer than 8 samples.
pub fn smooth(t: &[f64], y: &[f64]) -> Option<Smoothed> {
    let n = t.len();
    if n < 8 || y.len() != n {
        return None;
    }
    let t0 = t[0];
    let block = |j: usize| ((t[j] - t0) / BLOCK_S).floor() as i64;
    let cv_mse: Vec<f64> = BANDWIDTHS_S
        .iter()
        .map(|&h| {
            let (mut s, mut m) = (0.0, 0usize);
            for i in 0..n {
                let b = block(i);
                let (v, sw, _) = average(t, y, i, h, &|j| block(j) == b);
                if sw > 1e-6 && v.is_finite() {
                    s += (y[i] - v).powi(2);
                    m += 1;
                }
            }
            if m > 0 {
                s / m as f64
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let best = (0..BANDWIDTHS_S.len())
        .min_by(|&a, &b| cv_mse[a].total_cmp(&cv_mse[b]))
        .unwrap_or(0);
    let mut s = smooth_with(t, y, BANDWIDTHS_S[best]);
    s.cv_mse = cv_mse;
    Some(s)
}

/// Smooths `y` at the ascending times `t` with the bandwidth `h` (s);
/// `cv_mse` is left empty.
pub fn smooth_with(t: &[f64], y: &[f64], h: f64) -> Smoothed {
    let n = t.len().min(y.len());
    let mut values = Vec::with_capacity(n);
    let mut noise_gain = Vec::with_capacity(n);
    for i in 0..n {
        let (v, sw, sw2) = average(t, y, i, h, &|_| false);
        values.push(v);
        noise_gain.push(if sw > 0.0 { sw2.sqrt() / sw } else { 1.0 });
    }
    Smoothed {
        bandwidth_s: h,
        values,
        noise_gain,
        cv_mse: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }

    #[test]
    fn a_smooth_bump_is_kept_and_white_noise_averaged_out() {
        // A 400 N Gaussian bump (sd σ = 15 ms) at 1 kHz plus uniform noise of
        // sd 10 N (±17.3 N). Source: a Gaussian of sd σ smoothed by a
        // Gaussian kernel of sd h keeps its area and has the sd √(σ² + h²),
        // so its peak is 400 σ/√(σ² + h²) (379.5 N at h = 5 ms); the
        // smoothed peak within 8 N of that, and the residual noise below a
        // third of the sample noise.
        let t: Vec<f64> = (0..250).map(|i| i as f64 * 1e-3).collect();
        let mut seed = 7;
        let truth: Vec<f64> = t
            .iter()
            .map(|&x| 400.0 * (-0.5 * ((x - 0.1) / 0.015).powi(2)).exp())
            .collect();
        let y: Vec<f64> = truth.iter().map(|v| v + 34.64 * lcg(&mut seed)).collect();
        let s = smooth(&t, &y).unwrap();
        let peak = s.values.iter().cloned().fold(f64::MIN, f64::max);
        let h = s.bandwidth_s;
        let expected = 400.0 * 0.015 / (0.015f64.powi(2) + h * h).sqrt();
        assert!(
            (peak - expected).abs() < 8.0,
            "{peak} at h {h}: expected {expected}"
        );
        assert!(h <= 0.008, "a 15 ms bump is not smoothed away: h {h}");
        let truth: Vec<f64> = t
            .iter()
            .map(|&x| expected * (-0.5 * (x - 0.1).powi(2) / (0.015f64.powi(2) + h * h)).exp())
            .collect();
        let rms = (s
            .values
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / 250.0)
            .sqrt();
        assert!(rms < 10.0 / 3.0, "{rms}");
        // Over 2 ms of kernel (sd) at 1 kHz the white-noise gain is
        // 1/√(2√π · 2) ≈ 0.38; at every bandwidth tried it is below 0.4.
        assert!(s.noise_gain[125] < 0.4, "{}", s.noise_gain[125]);
    }

    #[test]
    fn the_cross_validated_error_is_a_mean_in_the_signal_s_squared_units() {
        // Source: for white noise of variance σ² about a constant, a left-out
        // sample is predicted by a kernel mean of an effective n_w ≥ 1
        // others (outside its block), so its expected squared error is
        // σ² (1 + 1/n_w): between σ² and 2 σ² at every bandwidth tried; here
        // σ = 10 (uniform, ±17.3) over 250 samples, within the sampling
        // error of such a mean (20%).
        let t: Vec<f64> = (0..250).map(|i| i as f64 * 1e-3).collect();
        let mut seed = 11;
        let y: Vec<f64> = t.iter().map(|_| 50.0 + 34.64 * lcg(&mut seed)).collect();
        let s = smooth(&t, &y).unwrap();
        assert_eq!(s.cv_mse.len(), BANDWIDTHS_S.len());
        for (h, e) in BANDWIDTHS_S.iter().zip(&s.cv_mse) {
            assert!(*e > 0.8 * 100.0 && *e < 2.0 * 1.2 * 100.0, "h {h}: {e}");
        }
    }

    #[test]
    fn too_few_samples_give_none() {
        assert!(smooth(&[0.0, 1.0], &[1.0, 2.0]).is_none());
    }
}
