//! The best screened candidates refitted with the whole model, judged by
//! ΔBIC at the noise floor, a nested F-test and the RMSE gain, then ranked.

use super::phases::whiteness;
use super::screen::{Baseline, Screened};
use super::{Candidate, DiagnoseOptions};
use crate::fit::{fit, refine_from, FitOutcome, FitProgress};
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::stats;

/// Refits the `opts.refit_top` candidates of the largest positive screen
/// gain (ties: the earlier one) and judges each against the fit `result`.
pub(super) fn refit_best(
    problem: &FitProblem,
    result: &FitResult,
    screened: &mut [Screened],
    baseline: &Baseline,
    noise: f64,
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) {
    let mut order: Vec<usize> = (0..screened.len()).collect();
    order.sort_by(|&a, &b| {
        let (sa, sb) = (
            screened[a].candidate.screen_gain,
            screened[b].candidate.screen_gain,
        );
        sb.partial_cmp(&sa)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    for &c in order.iter().take(opts.refit_top) {
        let s = &mut screened[c];
        let Some(me) = s.model.take() else {
            continue;
        };
        let Some((start, _)) = s.start.clone() else {
            continue;
        };
        if s.candidate.screen_gain.is_nan() || s.candidate.screen_gain <= 0.0 {
            continue;
        }
        let e_params: Vec<&str> = me.params()[problem.model().len()..]
            .iter()
            .map(|s| s.name)
            .collect();
        let mut all_free: Vec<&str> = result.free.iter().map(String::as_str).collect();
        all_free.extend(e_params.iter().copied());
        let Ok(full) = problem.with_model(me.clone(), start.clone(), &all_free) else {
            continue;
        };
        let seed = opts.seed.wrapping_add(1000 + c as u64);
        let r1 = refit(&full, &start, seed, opts, progress);
        judge(
            &mut s.candidate,
            &full,
            &e_params,
            r1,
            result,
            baseline,
            noise,
            opts,
        );
    }
}

/// The whole extended model fitted twice: Levenberg–Marquardt from the
/// screen's optimum `start`, and (unless switched off) an independent global
/// fit, in case the new effect moves the optimum of the old parameters into
/// another basin; the one of lower BIC is kept. (Seeding the GA with the old
/// optimum instead lets its elite take over the population too early.)
pub(super) fn refit(
    full: &FitProblem,
    start: &[f64],
    seed: u64,
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> FitOutcome {
    let mut fo = opts.fit.clone();
    fo.seed = seed;
    let local = refine_from(full, start, &fo, progress);
    if !opts.global_refit {
        return local;
    }
    let global = fit(full, &fo, progress);
    if global.result.bic < local.result.bic {
        global
    } else {
        local
    }
}

/// Writes the refit `r1` of `full` (whose effect's own parameters are
/// `e_params`) into `cand`, judged against the fit `result`.
#[allow(clippy::too_many_arguments)]
pub(super) fn judge(
    cand: &mut Candidate,
    full: &FitProblem,
    e_params: &[&str],
    r1: FitOutcome,
    result: &FitResult,
    baseline: &Baseline,
    noise: f64,
    opts: &DiagnoseOptions,
) {
    let m = baseline.m();
    let ssr0 = baseline.r0.norm_squared();
    let p0 = result.n_free as f64;
    let q = e_params.len() as f64;
    let ssr1 = r1.artefacts.cost();
    let dof = (m as f64 - p0 - q).max(1.0);
    let fstat = ((ssr0 - ssr1).max(0.0) / q) / (ssr1 / dof);
    let p = stats::f_sf(fstat, q, dof);
    let f1 = r1.artefacts.forces();
    let n1 = full.n_samples();
    let rx1: Vec<f64> = (0..n1).map(|i| f1[i].x - full.fx()[i]).collect();
    let ry1: Vec<f64> = (0..n1).map(|i| f1[i].y - full.fy()[i]).collect();
    let w1 = whiteness(&rx1, &ry1, opts.white_alpha);
    let after = &r1.result;
    cand.delta_rmse_n = Some(after.rmse_n - result.rmse_n);
    cand.delta_bic = Some(after.bic - result.bic);
    // Residuals are in body weights × weights; the noise floor in newtons.
    let noise_w = noise / full.body_weight();
    let dbn = (ssr1 - ssr0) / (noise_w * noise_w).max(1e-300) + q * (m as f64).ln();
    cand.delta_bic_noise = Some(dbn);
    cand.f_test_p = Some(p);
    cand.residual_white_after = Some(w1.white);
    cand.rmse_after_n = Some(after.rmse_n);
    cand.fitted = e_params
        .iter()
        .map(|n| (n.to_string(), after.parameters.value(n).unwrap_or(f64::NAN)))
        .collect();
    cand.significant = dbn < opts.bic_threshold
        && p < opts.alpha
        && result.rmse_n - after.rmse_n > opts.min_gain * noise;
    cand.refit = Some(Box::new(r1));
}

/// Ranks: significant refits by ΔBIC at the noise floor, then the other
/// refits by it, then the rest by screen gain; ties by name.
pub(super) fn rank(cands: &mut [Candidate]) {
    cands.sort_by(|a, b| {
        let key = |c: &Candidate| (!c.significant, c.delta_bic_noise.is_none());
        key(a)
            .cmp(&key(b))
            .then_with(|| match (a.delta_bic_noise, b.delta_bic_noise) {
                (Some(x), Some(y)) => x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal),
                _ => b
                    .screen_gain
                    .partial_cmp(&a.screen_gain)
                    .unwrap_or(std::cmp::Ordering::Equal),
            })
            .then_with(|| a.effect.cmp(&b.effect))
    });
}
