//! Parameter uncertainty: the Jacobian-based covariance (which assumes white
//! residuals) and a moving-block bootstrap (which does not).
//!
//! Force-plate residuals of a mechanical model are not white: they are
//! smooth, correlated over tens of milliseconds. The covariance
//! σ² (JᵀJ)⁻¹ then understates the uncertainty. The block bootstrap resamples
//! the residuals in blocks long enough to keep that correlation, adds them to
//! the fitted forces, refits, and takes percentiles; the report shows it first.

use crate::problem::FitProblem;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Central-difference Jacobian of the residuals with respect to the search
/// coordinates of the free parameters listed in `cols` (indices into the
/// free list), at search point `s`. Step: 1e-4 of each parameter's range.
pub fn jacobian(problem: &FitProblem, s: &[f64], cols: &[usize]) -> DMatrix<f64> {
    let columns: Vec<DVector<f64>> = cols
        .par_iter()
        .map(|&j| {
            let (lo, hi) = problem.search_range(j);
            let h = 1e-4 * (hi - lo);
            let mut a = s.to_vec();
            let mut b = s.to_vec();
            a[j] = (s[j] - h).max(lo);
            b[j] = (s[j] + h).min(hi);
            let ra = DVector::from_vec(problem.evaluate_search(&a).residuals);
            let rb = DVector::from_vec(problem.evaluate_search(&b).residuals);
            (rb - ra) / (b[j] - a[j])
        })
        .collect();
    if columns.is_empty() {
        return DMatrix::zeros(problem.n_residuals(), 0);
    }
    DMatrix::from_columns(&columns)
}

/// Covariance of the search coordinates, σ² (JᵀJ)⁻¹ by SVD with
/// σ² = SSR/(m − p). The columns are scaled to unit norm first, so that the
/// singularity test measures the conditioning of the problem, not the units
/// of the parameters. Returns `None` when JᵀJ is numerically singular (some
/// combination of parameters is not determined by the data).
pub fn covariance(j: &DMatrix<f64>, ssr: f64) -> Option<DMatrix<f64>> {
    let (m, p) = j.shape();
    if p == 0 || m <= p {
        return None;
    }
    let sigma2 = ssr / (m - p) as f64;
    let scale: Vec<f64> = (0..p).map(|c| j.column(c).norm()).collect();
    if scale.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return None;
    }
    let jn = DMatrix::from_fn(m, p, |r, c| j[(r, c)] / scale[c]);
    let jtj = jn.transpose() * &jn;
    let svd = jtj.clone().svd(true, true);
    let smax = svd.singular_values.max();
    if smax.is_nan() || smax <= 0.0 || svd.singular_values.min() < smax * 1e-12 {
        return None;
    }
    let inv = svd.pseudo_inverse(smax * 1e-14).ok()?;
    Some(DMatrix::from_fn(p, p, |a, b| {
        inv[(a, b)] * sigma2 / (scale[a] * scale[b])
    }))
}

/// Correlation matrix of a covariance matrix.
pub fn correlation(cov: &DMatrix<f64>) -> DMatrix<f64> {
    let n = cov.nrows();
    DMatrix::from_fn(n, n, |a, b| {
        cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt()
    })
}

/// Moving-block bootstrap. Each replicate resamples the residuals in blocks
/// of `block` samples with replacement (the same blocks for Fx and Fy, so
/// their correlation is kept), adds them to the fitted forces, and refits by
/// Gauss–Newton with the Jacobian `jac` of the fit (columns: the free
/// parameters `cols`, in search coordinates): a first step from the
/// linearisation, then `corrections` steps on the true model (one simulation
/// each). Each replicate has its own generator seeded from (`seed`, index),
/// so the result does not depend on the number of threads. Returns the
/// search coordinates of every replicate; `None` if JᵀJ is singular.
#[allow(clippy::too_many_arguments)]
pub fn block_bootstrap(
    problem: &FitProblem,
    best: &[f64],
    residuals: &[f64],
    jac: &DMatrix<f64>,
    cols: &[usize],
    replicates: usize,
    block: usize,
    corrections: usize,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Option<Vec<Vec<f64>>> {
    let n = problem.n_samples();
    let m = 2 * n;
    let block = block.clamp(1, n);
    if cols.is_empty() || jac.ncols() != cols.len() {
        return None;
    }
    // Solve the normal equations through the pseudo-inverse of J (SVD), with
    // the columns scaled to unit norm first: unscaled, the tolerance
    // 1e-12 |J| (set by the largest column, eps's ~1e3 per m/deg) cut off the
    // direction of a parameter whose column is small in its own units (the
    // coupling's c, ~1e-9 per N/m^nu), which then never moved, a zero-width
    // interval ([5.527e7, 5.527e7] on RBDS008's stance). The step of column
    // k is then (J_n⁺ r)_k / |J_k|.
    let p = cols.len();
    let scale: Vec<f64> = (0..p)
        .map(|c| jac.column(c).norm())
        .map(|s| if s.is_finite() && s > 0.0 { s } else { 1.0 })
        .collect();
    let jn = DMatrix::from_fn(m, p, |r, c| jac[(r, c)] / scale[c]);
    let pinv = jn.clone().pseudo_inverse(1e-12 * jn.norm()).ok()?;
    // Each component's resampled residual is centred on its mean: the
    // residual is orthogonal to J at the optimum, but a constant offset is
    // not, so uncentred blocks shift every replicate by J⁺ (r̄ 1), the
    // bias that put an estimate outside its own interval.
    let mean_x = residuals[..n].iter().sum::<f64>() / n as f64;
    let mean_y = residuals[n..].iter().sum::<f64>() / n as f64;
    let bw = problem.body_weight();
    let w = problem.weights();
    // Fitted forces (N) = measured + residual in newtons.
    let to_n = |r: f64, wc: f64| r * bw / wc.max(1e-300);
    let fit_x: Vec<f64> = (0..n)
        .map(|i| problem.fx()[i] + to_n(residuals[i], w.fx))
        .collect();
    let fit_y: Vec<f64> = (0..n)
        .map(|i| problem.fy()[i] + to_n(residuals[n + i], w.fy))
        .collect();
    let out = (0..replicates)
        .into_par_iter()
        .map(|b| {
            let mut rng = ChaCha8Rng::seed_from_u64(
                seed ^ (0x9E37_79B9_7F4A_7C15u64.wrapping_mul(b as u64 + 1)),
            );
            // Resampled residuals e* (weighted units), Fx then Fy.
            let e = resample(residuals, n, block, [mean_x, mean_y], &mut rng);
            // Synthetic data y* = fit − e* (residual = model − data), so the
            // residual of the fitted parameters on y* is e*.
            let data_x: Vec<f64> = (0..n).map(|i| fit_x[i] - to_n(e[i], w.fx)).collect();
            let data_y: Vec<f64> = (0..n).map(|i| fit_y[i] - to_n(e[n + i], w.fy)).collect();
            let mut s = best.to_vec();
            let mut r = DVector::from_vec(e);
            for step in 0..=corrections {
                let ds = &pinv * &r;
                for (k, &j) in cols.iter().enumerate() {
                    let (lo, hi) = problem.search_range(j);
                    s[j] = (s[j] - ds[k] / scale[k]).clamp(lo, hi);
                }
                if step < corrections {
                    let p = problem.with_data(data_x.clone(), data_y.clone());
                    r = DVector::from_vec(p.evaluate_search(&s).residuals);
                }
            }
            progress();
            s
        })
        .collect::<Vec<Vec<f64>>>();
    // The residual lacks the noise the fit absorbed (r = (I − H) ε): its
    // block sums along the smooth sensitivities are smaller than the
    // noise's, so the replicates spread too little (measured with white
    // noise on spring-mass-lengthening trials: 0.84 of the Jacobian's
    // interval, and 80% coverage of a "95%" interval). The same resampling
    // of white noise projected as the fit projects it measures that loss
    // per parameter, γ = (JᵀJ)⁻¹ₖₖ / its bootstrap variance, and each
    // replicate's deviation from the best is stretched by √γ.
    let loss = projection_loss(&jn, &pinv, n, block, replicates.max(50), seed);
    let out = out
        .into_iter()
        .map(|mut s| {
            for (k, &j) in cols.iter().enumerate() {
                let (lo, hi) = problem.search_range(j);
                s[j] = (best[j] + loss[k].sqrt() * (s[j] - best[j])).clamp(lo, hi);
            }
            s
        })
        .collect();
    Some(out)
}

/// The residual `r` (Fx samples, then Fy; `n` each) resampled in moving
/// blocks of `block` samples (the same blocks for both components), each
/// component centred on `mean`.
fn resample(r: &[f64], n: usize, block: usize, mean: [f64; 2], rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut e = vec![0.0; 2 * n];
    let mut filled = 0;
    while filled < n {
        let start = rng.random_range(0..=n - block);
        for i in start..start + block {
            if filled == n {
                break;
            }
            e[filled] = r[i] - mean[0];
            e[n + filled] = r[n + i] - mean[1];
            filled += 1;
        }
    }
    e
}

/// Per column of the unit-norm Jacobian `jn` (pseudo-inverse `pinv`), the
/// factor γ ≥ 1 by which the block bootstrap of a residual understates the
/// variance: white noise z is projected as a fit projects it, (I − H) z,
/// resampled in blocks of `block`, mapped by J⁺; γ = (JᵀJ)⁻¹ₖₖ over the
/// variance of those steps (`draws` of them, seeded by `seed`). Capped at 4.
fn projection_loss(
    jn: &DMatrix<f64>,
    pinv: &DMatrix<f64>,
    n: usize,
    block: usize,
    draws: usize,
    seed: u64,
) -> Vec<f64> {
    let p = jn.ncols();
    let sums: Vec<f64> = (0..draws)
        .into_par_iter()
        .map(|b| {
            let mut rng = ChaCha8Rng::seed_from_u64(
                seed ^ 0x0005_EED0_FA11 ^ (0xD1B5_4A32_D192_ED03u64.wrapping_mul(b as u64 + 1)),
            );
            let z = DVector::from_fn(2 * n, |_, _| crate::synth::normal(&mut rng));
            let r = &z - jn * (pinv * &z);
            let e = resample(r.as_slice(), n, block, [0.0, 0.0], &mut rng);
            let d = pinv * DVector::from_vec(e);
            d.iter().map(|v| v * v).collect::<Vec<f64>>()
        })
        .reduce(
            || vec![0.0; p],
            |a, b| a.iter().zip(&b).map(|(x, y)| x + y).collect(),
        );
    (0..p)
        .map(|k| {
            let truth: f64 = pinv.row(k).iter().map(|v| v * v).sum();
            let boot = sums[k] / draws as f64;
            if boot > 0.0 && truth.is_finite() {
                (truth / boot).clamp(1.0, 4.0)
            } else {
                1.0
            }
        })
        .collect()
}

/// The `q`-quantile (0–1) of `v` by linear interpolation between order
/// statistics: the percentile interval's, which the normal bootstrap
/// interval replaced (fit/finish.rs says why); kept for comparisons.
#[allow(dead_code)]
pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    let pos = q * (n - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    if i + 1 < n {
        v[i] * (1.0 - f) + v[i + 1] * f
    } else {
        v[n - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covariance_of_a_straight_line_fit_matches_the_textbook() {
        // Source: ordinary least squares y = a + b x on x = 0..4: with
        // σ² = SSR/(n − 2), var(b) = σ²/Σ(x − x̄)², Σ(x − x̄)² = 10.
        let j = DMatrix::from_fn(5, 2, |i, c| if c == 0 { 1.0 } else { i as f64 });
        let cov = covariance(&j, 3.0).unwrap();
        let sigma2 = 3.0 / 3.0;
        assert!((cov[(1, 1)] - sigma2 / 10.0).abs() < 1e-12);
        // var(a) = σ² (1/n + x̄²/Sxx) = 1 (0.2 + 4/10) = 0.6
        assert!((cov[(0, 0)] - 0.6).abs() < 1e-12);
        let rho = correlation(&cov);
        assert!(
            (rho[(0, 1)] + (0.2f64 / 0.6).sqrt() * 0.0 - cov[(0, 1)] / (0.6f64 * 0.1).sqrt()).abs()
                < 1e-12
        );
        // Singular design: two identical columns.
        let bad = DMatrix::from_fn(5, 2, |_, _| 1.0);
        assert!(covariance(&bad, 1.0).is_none());
    }

    #[test]
    fn quantiles_interpolate() {
        let mut v = vec![4.0, 1.0, 3.0, 2.0, 5.0];
        assert_eq!(quantile(&mut v, 0.5), 3.0);
        assert_eq!(quantile(&mut v, 0.25), 2.0);
        assert!((quantile(&mut v, 0.1) - 1.4).abs() < 1e-12);
        // The ends are the extremes (q = 1 has no upper neighbour).
        assert_eq!(quantile(&mut v, 1.0), 5.0);
        assert_eq!(quantile(&mut v, 0.0), 1.0);
        assert!(quantile(&mut [], 0.5).is_nan());
    }

    #[test]
    fn each_seed_draws_its_own_projection_loss_and_the_same_seed_the_same() {
        // Source: by construction: γ is a Monte Carlo estimate (50 draws of
        // white noise) whose draws the seed decides, every bit of it: seeds
        // 0, 1 and 2 give three different estimates (of one γ strictly
        // between its caps, for a slow sine over the samples of Fx and Fy
        // resampled in blocks of 10 of 60), the same seed the same one.
        let n = 60;
        let col = DVector::from_fn(2 * n, |i, _| ((i % n) as f64 * 0.05).sin() + 0.5);
        let jn = DMatrix::from_column_slice(2 * n, 1, (&col / col.norm()).as_slice());
        let pinv = jn.transpose();
        let gamma = |seed: u64| projection_loss(&jn, &pinv, n, 10, 50, seed)[0];
        let g: Vec<f64> = [0, 1, 2].iter().map(|&s| gamma(s)).collect();
        for (i, a) in g.iter().enumerate() {
            assert!(*a > 1.0 && *a < 4.0, "γ {a} at a cap");
            for b in &g[i + 1..] {
                assert_ne!(a, b, "{g:?}");
            }
        }
        assert_eq!(gamma(2), g[2]);
    }
}
