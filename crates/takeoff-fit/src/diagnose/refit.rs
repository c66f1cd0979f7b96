//! The best screened candidates refitted with the whole model, judged by
//! ΔBIC at the residual's effective sample size, a practical gain, the
//! identification of the added parameters and the effect's signature, then
//! ranked.

use super::phases::whiteness;
use super::screen::{Baseline, Screened};
use super::signature;
use super::{Candidate, DiagnoseOptions};
use crate::fit::{FitArtefacts, FitOutcome, FitProgress};
use crate::nested::{fit_extending, Parent};
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::stats;

/// The candidates [`refit_best`] refits, in its order: the `opts.refit_top`
/// of the largest positive screen gain (ties: the earlier one), or of any
/// gain when the residual is structured.
pub(super) fn plan(
    screened: &[Screened],
    baseline: &Baseline,
    opts: &DiagnoseOptions,
) -> Vec<usize> {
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
    order
        .into_iter()
        .take(opts.refit_top)
        .filter(|&c| {
            let s = &screened[c];
            // A structured residual gets its refits even when the screen
            // (the effect's own parameters alone, the others held) removes
            // nothing: the fitted parameters may have absorbed the missing
            // effect (a hidden leg damping pushes the two-mass fit's c to its
            // bound), and only the refit of all can take it back.
            s.model.is_some()
                && s.start.is_some()
                && !(s.candidate.screen_gain.is_nan()
                    || (s.candidate.screen_gain <= 0.0 && !baseline.structured))
        })
        .collect()
}

/// Refits the candidates of [`plan`] (`planned`) and judges each against
/// the fit `result` of `problem` (whose optimum's artefacts are
/// `artefacts`). `of` counts every refit of the diagnosis (these and the
/// touch-down state's), for [`FitProgress::Candidate`].
#[allow(clippy::too_many_arguments)]
pub(super) fn refit_best(
    problem: &FitProblem,
    result: &FitResult,
    artefacts: &FitArtefacts,
    screened: &mut [Screened],
    planned: &[usize],
    of: usize,
    baseline: &Baseline,
    noise: f64,
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) {
    for (n, &c) in planned.iter().enumerate() {
        let s = &mut screened[c];
        let Some(me) = s.model.take() else {
            continue;
        };
        let Some((start, _)) = s.start.clone() else {
            continue;
        };
        let name = me
            .effect_names()
            .into_iter()
            .find(|e| *e == s.candidate.effect)
            .unwrap_or("effect");
        progress(FitProgress::Candidate {
            name,
            index: n + 1,
            of,
        });
        let e_params = super::added_params(problem.model(), &me);
        let mut all_free: Vec<&str> = result.free.iter().map(String::as_str).collect();
        all_free.extend(e_params.iter().copied());
        let Ok(full) = problem.with_model(me.clone(), start.clone(), &all_free) else {
            continue;
        };
        let seed = opts.seed.wrapping_add(1000 + c as u64);
        let parent = Parent {
            model: problem.model(),
            values: artefacts.params(),
            cost: artefacts.cost(),
        };
        let r1 = refit(&full, &parent, &[start], seed, opts, progress);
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

/// The whole extended model fitted once, nested never worse
/// ([`crate::nested::fit_extending`]): a [`crate::fit()`] (its GA's starts)
/// whose warm starts are the parent's optimum with the new parameters at
/// their neutral values and the screen's optimum `extra`, in case the new
/// effect moves the optimum of the old parameters into another basin; the
/// best is kept, and never above the parent's cost. Without
/// `opts.global_refit` only the warm starts are refined. A note of the
/// guarantee's fallback joins the candidate's judgement.
pub(super) fn refit(
    full: &FitProblem,
    parent: &Parent,
    extra: &[Vec<f64>],
    seed: u64,
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> (FitOutcome, Option<String>) {
    let mut fo = opts.fit.clone();
    fo.seed = seed;
    fo.lm_starts = fo.lm_starts.min(opts.refit_starts.max(1));
    let e = fit_extending(
        full,
        std::slice::from_ref(parent),
        extra,
        &fo,
        opts.global_refit,
        progress,
    );
    (e.outcome, e.note)
}

/// Writes the refit `r1` of `full` (which added the free parameters
/// `e_params`: an effect's own, or touch-down parameters freed) into
/// `cand`, judged against the fit `result` (docs/diagnosis.md):
///
/// * ΔBIC with the effective sample size of the refit's residual,
///   n_eff ln(SSR₁/SSR₀) + q ln n_eff, n_eff = Σ n(1 − ρ₁)/(1 + ρ₁) over
///   Fx and Fy (ρ₁ the lag-1 autocorrelation): below −10;
/// * a practical gain: the RMSE falls by at least 5% of the RMSE, or by
///   3% of the noise floor when the refit brings it within 15% of the floor;
/// * the effect's physical signature in the record ([`signature::check`]);
/// * every added parameter identified and interior (not on a bound other
///   than its natural value, a finite Jacobian interval narrower than half
///   its bounds) — reported always, required when the effect has no
///   signature beyond its gain (a parameter pushed to its bound while
///   another effect is still missing does not undo a reproduced impact).
#[allow(clippy::too_many_arguments)]
pub(super) fn judge(
    cand: &mut Candidate,
    full: &FitProblem,
    e_params: &[&str],
    r1: (FitOutcome, Option<String>),
    result: &FitResult,
    baseline: &Baseline,
    noise: f64,
    opts: &DiagnoseOptions,
) {
    let (r1, nested_note) = r1;
    let m = baseline.m();
    let ssr0 = baseline.r0.norm_squared();
    let p0 = result.n_free as f64;
    let q = e_params.len() as f64;
    let ssr1 = r1.artefacts.cost();
    let (fstat, dof) = f_statistic(ssr0, ssr1, m, p0, q);
    let p = stats::f_sf(fstat, q, dof);
    let f1 = r1.artefacts.forces();
    let n1 = full.n_samples();
    let rx1: Vec<f64> = (0..n1).map(|i| f1[i].x - full.fx()[i]).collect();
    let ry1: Vec<f64> = (0..n1).map(|i| f1[i].y - full.fy()[i]).collect();
    let w1 = whiteness(&rx1, &ry1, opts.white_alpha);
    let after = &r1.result;
    // Residuals are in body weights × weights; the noise floor in newtons.
    let noise_w = noise / full.body_weight();
    let dbn = delta_bic_at_noise(ssr0, ssr1, noise_w, q, m);
    // The rule's ΔBIC: the residual's own variance and its effective samples.
    // A lag-1 above exp(−dt/5 ms) is counted as a correlation time of 5 ms
    // ([`stats::MAX_CORRELATION_S`]).
    let n_eff = effective_residuals(n1, w1.lag1_fx, w1.lag1_fy, full.measurement().dt());
    let dbe = delta_bic(n_eff, ssr0, ssr1, q);
    let practical = PracticalGain::of(result.rmse_n, after.rmse_n, noise, opts);
    let PracticalGain {
        gain,
        min_gain,
        near_floor,
    } = practical;
    // Identified and interior.
    let specs = full.model().params();
    let mut weak = Vec::new();
    for &name in e_params {
        let Some(pr) = after.parameters.get(name) else {
            continue;
        };
        let spec = specs.iter().find(|s| s.name == name);
        let span = spec.map_or(f64::INFINITY, |s| s.upper - s.lower);
        weak.extend(weakness(name, pr.at_bound, pr.stderr, span));
    }
    // The signature, and where the gain lies, from the refit's residual.
    let t = full.times();
    let gains = signature::Gains::of(
        t,
        full.fx(),
        full.fy(),
        &baseline.forces,
        f1,
        &baseline.bounds,
        baseline.measured_active_s,
    );
    let model_y: Vec<f64> = f1.iter().map(|v| v.y).collect();
    let (refit_passive, _) = super::phases::model_peaks(
        t,
        &model_y,
        opts.passive_s,
        full.measurement().contact_time_s,
        full.measurement().dt(),
    );
    // The change every report quotes, the same one the signature's words give.
    let delta_rmse_n = after.rmse_n - result.rmse_n;
    let (present, why) = signature::check(
        &cand.effect,
        &signature::Evidence {
            measured_passive: baseline.measured_passive,
            refit_passive,
            gains: &gains,
            bw: full.body_weight(),
            delta_rmse_n,
        },
    );
    cand.delta_rmse_n = Some(delta_rmse_n);
    cand.delta_bic = Some(dbe);
    cand.delta_bic_noise = Some(dbn);
    cand.effective_samples = Some(n_eff);
    cand.min_gain_n = Some(min_gain);
    cand.f_test_p = Some(p);
    cand.residual_white_after = Some(w1.white);
    cand.rmse_after_n = Some(after.rmse_n);
    cand.fitted = e_params
        .iter()
        .map(|n| (n.to_string(), after.parameters.value(n).unwrap_or(f64::NAN)))
        .collect();
    cand.identified = Some(weak.is_empty());
    cand.signature_present = present;
    let bic_ok = dbe < opts.bic_threshold;
    let gain_ok = practical.ok();
    // Parameters on a bound or not identified are reported (their values
    // are not findings); they bar significance when the effect has no
    // physical signature to check (the gain is then the only evidence).
    let has_signature = signature::has_signature(&cand.effect);
    cand.significant = significant(bic_ok, gain_ok, present, has_signature, weak.is_empty());
    let mut reasons = Vec::new();
    reasons.extend(nested_note.clone());
    cand.nested_note = nested_note;
    if !bic_ok {
        reasons.push(format!(
            "ΔBIC not below {:.0} (residual lag-1 {:.2} in Fx, {:.2} in Fy)",
            opts.bic_threshold, w1.lag1_fx, w1.lag1_fy
        ));
    }
    if !gain_ok {
        reasons.push(format!(
            "the RMSE falls by {gain:.1} N, less than {min_gain:.1} N ({})",
            if near_floor {
                format!("{:.0}% of the noise floor", 100.0 * opts.min_gain)
            } else {
                format!("{:.0}% of the RMSE", 100.0 * opts.min_gain_share)
            }
        ));
    }
    if !weak.is_empty() {
        reasons.push(format!(
            "{}: {}",
            weak.join(", "),
            if has_signature {
                "these values are not findings"
            } else {
                "not identified, and the effect has no signature beyond its gain"
            }
        ));
    }
    // The swing mass's "improves the shape" already says where.
    let head = if why.contains(&gains.words()) {
        String::new()
    } else {
        format!("{}; ", gains.words())
    };
    cand.judgement = format!(
        "{head}{why}{}",
        if reasons.is_empty() {
            String::new()
        } else {
            format!("; {}", reasons.join("; "))
        }
    );
    cand.refit = Some(Box::new(r1));
}

/// The practical-gain rule of [`judge`]: the RMSE must fall by at least
/// `min_gain_share` of it (5%), or by `min_gain` of the noise floor (3%)
/// when the refit brings it to the floor ([`super::phases::near_floor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PracticalGain {
    /// How far the RMSE falls (N).
    pub gain: f64,
    /// How far it must fall (N).
    pub min_gain: f64,
    /// The refit's RMSE is at the noise floor.
    pub near_floor: bool,
}

impl PracticalGain {
    /// The rule for an RMSE going from `rmse0` to `rmse1` (N) over a noise
    /// floor of `noise` (N).
    pub(super) fn of(rmse0: f64, rmse1: f64, noise: f64, opts: &DiagnoseOptions) -> PracticalGain {
        let near_floor = super::phases::near_floor(rmse1, noise);
        let min_gain = if near_floor {
            opts.min_gain * noise
        } else {
            opts.min_gain_share * rmse0
        };
        PracticalGain {
            gain: rmse0 - rmse1,
            min_gain,
            near_floor,
        }
    }

    /// Whether the fall meets the rule.
    pub(super) fn ok(&self) -> bool {
        self.gain >= self.min_gain
    }
}

/// The F statistic of adding `q` parameters to `p0` fitted ones, the
/// residual sum of squares going from `ssr0` to `ssr1` over `m` residuals,
/// and its denominator's degrees of freedom m − p0 − q (at least 1).
pub(super) fn f_statistic(ssr0: f64, ssr1: f64, m: usize, p0: f64, q: f64) -> (f64, f64) {
    let dof = (m as f64 - p0 - q).max(1.0);
    (((ssr0 - ssr1).max(0.0) / q) / (ssr1 / dof), dof)
}

/// The rule of [`judge`]: significant when the ΔBIC, the practical gain and
/// the effect's signature all say so, and its parameters are identified
/// unless the effect has a signature to check.
pub(super) fn significant(
    bic_ok: bool,
    gain_ok: bool,
    present: bool,
    has_signature: bool,
    identified: bool,
) -> bool {
    bic_ok && gain_ok && present && (has_signature || identified)
}

/// The effective number of residuals of `n` samples in each of Fx and Fy
/// whose lag-1 autocorrelations are `lag1_fx`, `lag1_fy`, sampled every
/// `dt` s: Σ n(1 − ρ)/(1 + ρ), with ρ at most exp(−dt / 5 ms) (see
/// [`judge`]).
pub(super) fn effective_residuals(n: usize, lag1_fx: f64, lag1_fy: f64, dt: f64) -> f64 {
    let rho_max = stats::max_lag1(dt);
    stats::effective_samples(n, lag1_fx.min(rho_max))
        + stats::effective_samples(n, lag1_fy.min(rho_max))
}

/// Why an added parameter's refitted value is not a finding, if it is not:
/// on a bound (`at_bound`), or without a finite standard error `stderr`
/// below a quarter of its bounds' `span` (a 95% interval wider than half
/// of them).
pub(super) fn weakness(
    name: &str,
    at_bound: bool,
    stderr: Option<f64>,
    span: f64,
) -> Option<String> {
    if at_bound {
        Some(format!("{name} on its bound"))
    } else if !stderr.is_some_and(|e| e.is_finite() && 4.0 * e < span) {
        Some(format!(
            "{name} not identified (Jacobian interval wider than half its bounds)"
        ))
    } else {
        None
    }
}

/// The ΔBIC reported as `delta_bic_noise`: the variance taken as the noise
/// floor's `sigma²` (in the residuals' units) and every one of the `m`
/// residuals counted, (SSR₁ − SSR₀)/σ² + q ln m.
pub(super) fn delta_bic_at_noise(ssr0: f64, ssr1: f64, sigma: f64, q: f64, m: usize) -> f64 {
    (ssr1 - ssr0) / (sigma * sigma).max(1e-300) + q * (m as f64).ln()
}

/// The change of the Bayesian information criterion when a candidate adds
/// `q` parameters and takes the residual sum of squares from `ssr0` to
/// `ssr1`, at `n_eff` effective samples: n ln(SSR₁/SSR₀) + q ln n (Schwarz
/// 1978; the variance profiled out, so the likelihood term is n ln SSR).
/// Negative favours the candidate; the rule asks for less than
/// `bic_threshold` (−10, "very strong" on Kass & Raftery's scale).
pub(crate) fn delta_bic(n_eff: f64, ssr0: f64, ssr1: f64, q: f64) -> f64 {
    n_eff * (ssr1.max(1e-300) / ssr0.max(1e-300)).ln() + q * n_eff.ln()
}

/// Ranks: significant refits by the rule's ΔBIC, then the other refits by
/// it, then the rest by screen gain; ties by name.
pub(super) fn rank(cands: &mut [Candidate]) {
    cands.sort_by(|a, b| {
        let key = |c: &Candidate| (!c.significant, c.delta_bic.is_none());
        key(a)
            .cmp(&key(b))
            .then_with(|| match (a.delta_bic, b.delta_bic) {
                (Some(x), Some(y)) => x.partial_cmp(&y).unwrap_or(std::cmp::Ordering::Equal),
                _ => b
                    .screen_gain
                    .partial_cmp(&a.screen_gain)
                    .unwrap_or(std::cmp::Ordering::Equal),
            })
            .then_with(|| a.effect.cmp(&b.effect))
    });
}

#[cfg(test)]
mod tests {
    use super::{delta_bic, delta_bic_at_noise, PracticalGain};
    use crate::DiagnoseOptions;

    #[test]
    fn the_practical_gain_is_5_percent_of_the_rmse_or_3_percent_of_the_floor_at_it() {
        // Source: by hand, the defaults min_gain_share 5%, min_gain 3%.
        let opts = DiagnoseOptions::new(1);
        let of = |a: f64, b: f64| PracticalGain::of(a, b, 5.0, &opts);
        // Far from a 5 N floor: 5% of 40 N is 2 N.
        let far = of(40.0, 30.0);
        assert!(!far.near_floor);
        assert!((far.min_gain - 2.0).abs() < 1e-12 && (far.gain - 10.0).abs() < 1e-12);
        assert!(far.ok());
        assert!(of(40.0, 37.99).ok());
        assert!(!of(40.0, 38.01).ok());
        // To 5.74 N, within 15% of the floor: 3% of 5 N = 0.15 N, not 5% of
        // the RMSE (0.29 N).
        let at = of(5.90, 5.74);
        assert!(
            at.near_floor && (at.min_gain - 0.15).abs() < 1e-12,
            "{at:?}"
        );
        assert!(at.ok());
        assert!(!of(5.88, 5.74).ok());
        // To 5.76 N the refit is not at the floor: 5% of 6 N = 0.3 N.
        let above = of(6.0, 5.76);
        assert!(
            !above.near_floor && (above.min_gain - 0.3).abs() < 1e-12,
            "{above:?}"
        );
        assert!(!above.ok());
    }

    #[test]
    fn the_f_statistic_by_hand() {
        // Source: by hand. SSR 2 → 1 adding one parameter to two over 103
        // residuals: 100 degrees of freedom, F = (1/1)/(1/100) = 100.
        use super::f_statistic;
        let (f, dof) = f_statistic(2.0, 1.0, 103, 2.0, 1.0);
        assert_eq!(dof, 100.0);
        assert!((f - 100.0).abs() < 1e-12, "{f}");
        // Two parameters: half of it. A refit that is worse: 0.
        assert!((f_statistic(2.0, 1.0, 104, 2.0, 2.0).0 - 50.0).abs() < 1e-12);
        assert_eq!(f_statistic(1.0, 1.5, 103, 2.0, 1.0).0, 0.0);
        // More parameters than residuals: one degree of freedom.
        assert_eq!(f_statistic(2.0, 1.0, 3, 2.0, 2.0).1, 1.0);
    }

    #[test]
    fn significance_needs_every_criterion_and_fails_when_exactly_one_does() {
        use super::significant;
        // (ΔBIC, gain, signature present, has a signature, identified)
        assert!(significant(true, true, true, true, true));
        assert!(
            !significant(false, true, true, true, true),
            "ΔBIC alone fails"
        );
        assert!(
            !significant(true, false, true, true, true),
            "the gain alone fails"
        );
        assert!(
            !significant(true, true, false, true, true),
            "the signature alone fails"
        );
        // Not identified: enough when the effect has a signature to check,
        // not when its gain is the only evidence.
        assert!(significant(true, true, true, true, false));
        assert!(!significant(true, true, true, false, false));
        assert!(significant(true, true, true, false, true));
    }

    #[test]
    fn the_effective_residuals_count_a_correlation_time_of_at_most_5_ms() {
        // Source: by hand. 100 samples a component: white, 200; lag-1 0.5,
        // 2 × 100/3; lag-1 0.99 at 1 kHz is taken as exp(−0.2) = 0.8187,
        // 2 × 100 × 0.1813/1.8187 = 19.93.
        use super::effective_residuals;
        assert!((effective_residuals(100, 0.0, 0.0, 1e-3) - 200.0).abs() < 1e-12);
        assert!((effective_residuals(100, 0.5, 0.0, 1e-3) - (100.0 / 3.0 + 100.0)).abs() < 1e-9);
        let r: f64 = (-0.2f64).exp();
        let capped = 200.0 * (1.0 - r) / (1.0 + r);
        assert!((effective_residuals(100, 0.99, 0.99, 1e-3) - capped).abs() < 1e-9);
        assert!((capped - 19.93).abs() < 0.01, "{capped}");
        // At 300 Hz the cap is exp(−0.667) = 0.513: 0.5 is below it.
        assert!((effective_residuals(100, 0.5, 0.5, 1.0 / 300.0) - 200.0 / 3.0).abs() < 1e-9);
    }

    #[test]
    fn an_added_parameter_is_a_finding_inside_its_bounds_with_a_quarter_span_se() {
        // Source: by hand. Bounds 0–1000: a standard error below 250 (a 95%
        // interval ±490, narrower than half the bounds) is identified.
        use super::weakness;
        assert_eq!(weakness("b", false, Some(249.0), 1000.0), None);
        let w = weakness("b", false, Some(251.0), 1000.0).unwrap();
        assert!(w.starts_with("b not identified"), "{w}");
        assert!(weakness("b", false, None, 1000.0).is_some());
        assert!(weakness("b", false, Some(f64::NAN), 1000.0).is_some());
        assert!(weakness("b", false, Some(f64::INFINITY), f64::INFINITY).is_some());
        assert_eq!(
            weakness("b", true, Some(1.0), 1000.0).unwrap(),
            "b on its bound"
        );
    }

    #[test]
    fn the_delta_bic_at_the_noise_floor_counts_every_residual() {
        // Source: by hand. SSR 2 → 1.5 at σ = 0.1: −0.5/0.01 = −50, plus
        // 2 ln 100 = 9.2103 for two parameters and 100 residuals.
        let d = delta_bic_at_noise(2.0, 1.5, 0.1, 2.0, 100);
        assert!((d - (-50.0 + 2.0 * 100f64.ln())).abs() < 1e-12, "{d}");
        assert!((d + 40.7897).abs() < 1e-4, "{d}");
        // No change: the penalty alone.
        assert!((delta_bic_at_noise(1.0, 1.0, 0.1, 1.0, 50) - 50f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn delta_bic_adds_the_penalty_of_the_new_parameters() {
        // Source: by hand. n = 100, q = 2: the penalty is 2 ln 100 = 9.2103.
        // Halving the SSR: 100 ln 0.5 + 9.2103 = −60.104 (strong evidence).
        let strong = delta_bic(100.0, 2.0, 1.0, 2.0);
        assert!((strong - (-60.1044)).abs() < 1e-3, "{strong}");
        // 5% less SSR: 100 ln 0.95 = −5.129, plus the penalty: +4.081, not
        // below the rule's −10 although the fit improved (a penalty with the
        // wrong sign would give −14.34 and pass the rule).
        let weak = delta_bic(100.0, 1.0, 0.95, 2.0);
        assert!(
            (weak - 4.0810).abs() < 1e-3,
            "ΔBIC {weak}: the penalty q ln n must be added"
        );
        assert!(weak > -10.0);
        // At the threshold: ln(SSR₁/SSR₀) = (−10 − 9.2103)/100 puts ΔBIC on
        // −10 exactly; 1% of that SSR ratio to either side falls either side.
        let at = ((-10.0 - 2.0 * 100f64.ln()) / 100.0).exp();
        assert!((delta_bic(100.0, 1.0, at, 2.0) + 10.0).abs() < 1e-9);
        assert!(delta_bic(100.0, 1.0, 0.99 * at, 2.0) < -10.0);
        assert!(delta_bic(100.0, 1.0, 1.01 * at, 2.0) > -10.0);
        // No change, no new parameter: zero.
        assert_eq!(delta_bic(50.0, 3.0, 3.0, 0.0), 0.0);
    }

    #[test]
    fn significant_refits_rank_first_by_their_delta_bic_then_the_rest() {
        use super::super::Candidate;
        use super::rank;
        let cand = |effect: &str, significant: bool, bic: Option<f64>, screen: f64| {
            let mut c = Candidate::unscreened(effect);
            c.significant = significant;
            c.delta_bic = bic;
            c.screen_gain = screen;
            c
        };
        let mut cands = vec![
            // (Screen gains opposite to the ΔBIC order and to the names':
            // among refits the ΔBIC decides.)
            cand("e-unrefitted-small", false, None, 0.1),
            cand("d-refitted", false, Some(-50.0), 0.0),
            cand("c-significant-weak", true, Some(-12.0), 0.5),
            cand("b-unrefitted-large", false, None, 0.9),
            cand("a-significant-strong", true, Some(-80.0), 0.2),
        ];
        rank(&mut cands);
        let order: Vec<&str> = cands.iter().map(|c| c.effect.as_str()).collect();
        assert_eq!(
            order,
            [
                "a-significant-strong",
                "c-significant-weak",
                "d-refitted",
                "b-unrefitted-large",
                "e-unrefitted-small"
            ]
        );
    }
}
