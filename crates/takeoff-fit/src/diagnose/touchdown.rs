//! The `touchdown-state` candidate: the angle of attack and the vertical
//! velocity at touch-down freed (and the leg length too when that lowers the
//! criterion), refitted from the current optimum and judged by the same rule
//! as the physical effects ([`super::refit::judge`]).
//!
//! Its physical signature ([`Candidate::signature_present`]) is in the record
//! when the touch-down check is inconsistent (an estimate from the record —
//! the contact time's angle, or the refit's α0 or vy — differs from the given
//! value beyond its tolerance, [`crate::touchdown_check`]) or the fitted
//! model's contact time misses the measured one by more than
//! [`CONTACT_MISS_SHARE`] of it (at least [`CONTACT_MISS_SAMPLES`] samples):
//! a wrong angle of attack shows first as a wrong contact time, since a
//! spring-mass stance spans 2 L0 cos α0. Without the signature the candidate
//! is never significant.

use super::refit::{judge, refit};
use super::screen::Baseline;
use super::{Candidate, DiagnoseOptions};
use crate::fit::FitProgress;
use crate::nested::Parent;
use crate::problem::FitProblem;
use crate::result::FitResult;
use crate::touchdown_check::{check, Given, TouchdownCheck};
use takeoff_model::TOUCHDOWN_PARAMS;

/// The candidate's name in `candidates[].effect`.
pub const TOUCHDOWN_STATE: &str = "touchdown-state";

/// A fitted contact time that differs from the measured one by more than
/// this share of it is a miss (1.5%: 1.8 ms of a 123 ms take-off; the
/// controls' fits miss by 0.3 ms, `sidecar-angle-plus6`'s by 2.9 ms).
pub const CONTACT_MISS_SHARE: f64 = 0.015;
/// ... and by at least this many sampling intervals (the measured contact
/// time is known to about one).
pub const CONTACT_MISS_SAMPLES: f64 = 2.0;

/// The refit that frees the leg length too is kept only if the fitted length
/// lies within this share of the given one (10%: 10 cm of a 1 m leg, twice
/// what the contact-time estimate's trade-off of 5 cm ≈ 2° makes of it).
pub const LEG_SHARE: f64 = 0.10;

// The touch-down parameters, as the model declares them (TOUCHDOWN_PARAMS).
const VX: &str = TOUCHDOWN_PARAMS[1].name;
const VY: &str = TOUCHDOWN_PARAMS[2].name;
const LEG: &str = TOUCHDOWN_PARAMS[3].name;
const ALPHA: &str = TOUCHDOWN_PARAMS[4].name;

/// True when [`touchdown_state`] refits (α0 or vy is still fixed in `result`).
pub(super) fn refits(result: &FitResult) -> bool {
    [ALPHA, VY]
        .iter()
        .any(|n| !result.free.iter().any(|f| f == n))
}

/// The touch-down check of the fit `result` and, unless α0 and vy are both
/// already free, the `touchdown-state` candidate refitted (nested never
/// worse: from the fit's optimum, [`crate::nested::fit_extending`]) and
/// judged; its refit is candidate `index` of the diagnosis's `of` refits.
#[allow(clippy::too_many_arguments)]
pub(super) fn touchdown_state(
    problem: &FitProblem,
    result: &FitResult,
    baseline: &Baseline,
    noise: f64,
    opts: &DiagnoseOptions,
    (index, of): (usize, usize),
    progress: &(dyn Fn(FitProgress) + Sync),
) -> (Option<Candidate>, TouchdownCheck) {
    // The values the fit was given (its start), also where it frees them.
    let value = |n: &str| {
        problem
            .model()
            .index_of(n)
            .map_or(f64::NAN, |i| problem.base()[i])
    };
    let given = Given {
        vx_m_s: value(VX),
        vy_m_s: value(VY),
        leg_length_m: value(LEG),
        angle_of_attack_deg: value(ALPHA),
    };
    let mut td = check(problem.measurement(), &given, &opts.touchdown);
    let is_free = |n: &str| result.free.iter().any(|f| f == n);
    let freed: Vec<&str> = [ALPHA, VY].into_iter().filter(|n| !is_free(n)).collect();
    if freed.is_empty() {
        return (None, td);
    }
    progress(FitProgress::Candidate {
        name: TOUCHDOWN_STATE,
        index,
        of,
    });
    let mut best: Option<Candidate> = None;
    let with_leg: Vec<&str> = freed
        .iter()
        .copied()
        .chain((!is_free(LEG)).then_some(LEG))
        .collect();
    let variants: Vec<Vec<&str>> = if with_leg.len() > freed.len() {
        vec![freed, with_leg]
    } else {
        vec![freed]
    };
    for (v, names) in variants.iter().enumerate() {
        let mut all_free: Vec<&str> = result.free.iter().map(String::as_str).collect();
        all_free.extend(names.iter().copied());
        let start = result.values();
        let Ok(full) = problem.with_model(problem.model().clone(), start.clone(), &all_free) else {
            continue;
        };
        let seed = opts.seed.wrapping_add(2000 + v as u64);
        let parent = Parent {
            model: problem.model(),
            values: &start,
            cost: baseline.r0.norm_squared(),
        };
        let r1 = refit(&full, &parent, &[], seed, opts, progress);
        let mut cand = Candidate::unscreened(TOUCHDOWN_STATE);
        judge(&mut cand, &full, names, r1, result, baseline, noise, opts);
        // "When it lowers the criterion": the leg length is kept free only if
        // the refit with it has the lower ΔBIC at the noise floor, and only
        // within LEG_SHARE of the given length: a video gets the leg length
        // wrong by centimetres, and a refit that moves it further stands in
        // for something else (on a Fukuchi heel strike, 0.95 → 1.47 m).
        let leg_plausible = cand.refit.as_ref().is_none_or(|r| {
            let l = r.result.parameters.value(LEG).unwrap_or(given.leg_length_m);
            !names.contains(&LEG) || leg_within_share(l, given.leg_length_m)
        });
        if !leg_plausible {
            continue;
        }
        if lower_criterion(
            best.as_ref().map(|b| b.delta_bic_noise),
            cand.delta_bic_noise,
        ) {
            best = Some(cand);
        }
    }
    let Some(mut cand) = best else {
        return (None, td);
    };
    let refitted = |n: &str| {
        cand.refit
            .as_ref()
            .and_then(|r| r.result.parameters.value(n))
    };
    if let (Some(a), Some(vy), Some(rmse)) = (refitted(ALPHA), refitted(VY), cand.rmse_after_n) {
        td.add_refit(a, vy, &result.model, rmse, noise);
    }
    // No screen runs for the touch-down state: its refit's squared-error
    // gain in residual variances stands in for the screen gain, and as
    // `score` the likelihood-ratio statistic, χ²(q) under "the given state
    // is right", with q the freed parameters.
    let ssr1 = cand.refit.as_ref().map_or(f64::NAN, |r| r.artefacts.cost());
    cand.screen_gain = (baseline.r0.norm_squared() - ssr1) / baseline.sigma2;
    cand.score = cand.screen_gain.max(0.0);
    cand.score_p = crate::stats::chi2_sf(cand.score, cand.fitted.len() as f64);
    let miss = contact_miss(
        result.measured_contact_time_s,
        result.model_summary.contact_time_s,
        problem.measurement().dt(),
    );
    cand.signature_present = !td.consistent || miss.is_some();
    // A freed value on its bound is not identified: the touch-down state
    // then stands in for something else (on `fixtures/hidden/cop-shift` vy
    // runs to its +5 m/s bound), and the candidate is not significant.
    let on_bound: Vec<String> = cand
        .refit
        .as_ref()
        .map(|r| {
            cand.fitted
                .iter()
                .filter(|(n, v)| {
                    // On a bound, or outside the declared typical range (vy
                    // −1.5 to +0.5 m/s, α0 50–80°): not a state a video misses.
                    r.result.parameters.get(n).is_some_and(|p| p.at_bound) || outside_typical(n, *v)
                })
                .map(|(n, _)| n.clone())
                .collect()
        })
        .unwrap_or_default();
    cand.significant = cand.significant && cand.signature_present && on_bound.is_empty();
    cand.explanation = explain(&cand, &td, miss, result);
    if !on_bound.is_empty() {
        cand.explanation += &format!(
            "; {} on its bound or outside its typical range: not identified, so the touch-down state is not the cause",
            on_bound.join(" and ")
        );
    }
    (Some(cand), td)
}

/// The fitted contact time's miss (model − measured, s), when it exceeds the
/// rule of the module docs: `tc` measured, `model` the fitted model's (none
/// when it did not take off), sampled every `dt` s.
fn contact_miss(tc: f64, model: Option<f64>, dt: f64) -> Option<f64> {
    let d = model? - tc;
    let limit = (CONTACT_MISS_SHARE * tc).max(CONTACT_MISS_SAMPLES * dt);
    (d.abs() > limit).then_some(d)
}

/// Whether a variant's ΔBIC at the noise floor `d` replaces the best so
/// far, `best` (`None` before the first; `Some(None)` when it has none): the
/// first variant always, a later one only with a lower criterion.
fn lower_criterion(best: Option<Option<f64>>, d: Option<f64>) -> bool {
    match (best, d) {
        (None, _) => true,
        (Some(b), Some(d)) => d < b.unwrap_or(f64::INFINITY),
        _ => false,
    }
}

/// Whether a refitted leg length `fitted` lies within [`LEG_SHARE`] of the
/// `given` one (m).
fn leg_within_share(fitted: f64, given: f64) -> bool {
    (fitted - given).abs() <= LEG_SHARE * given
}

/// Whether the touch-down value `v` of parameter `name` lies outside the
/// typical range the model declares for it (false for other parameters).
fn outside_typical(name: &str, v: f64) -> bool {
    TOUCHDOWN_PARAMS
        .iter()
        .find(|s| s.name == name)
        .is_some_and(|s| v < s.typical.0 || v > s.typical.1)
}

/// The candidate's explanation, from the numbers.
fn explain(cand: &Candidate, td: &TouchdownCheck, miss: Option<f64>, result: &FitResult) -> String {
    let mut parts = Vec::new();
    let given_a = td.sidecar.angle_of_attack_deg.unwrap_or(f64::NAN);
    let given_vy = td.sidecar.vy_m_s.unwrap_or(f64::NAN);
    if let Some(e) = td
        .estimates
        .iter()
        .find(|e| e.method == crate::touchdown_check::CONTACT_TIME)
    {
        parts.push(format!(
            "the record's contact time implies {:.1} deg, the sidecar says {:.1} deg",
            e.value, given_a
        ));
    }
    if let Some(d) = miss {
        parts.push(format!(
            "the fitted model's contact time is {:.1} ms, the measured {:.1} ms ({:+.1} ms)",
            (result.measured_contact_time_s + d) * 1e3,
            result.measured_contact_time_s * 1e3,
            d * 1e3
        ));
    }
    let fitted: Vec<String> = cand
        .fitted
        .iter()
        .map(|(n, v)| {
            let given = problem_given(td, n);
            format!(
                "{n} {} (given {})",
                short(*v),
                given.map_or("-".into(), short)
            )
        })
        .collect();
    if let (Some(before), Some(after)) = (Some(result.rmse_n), cand.rmse_after_n) {
        parts.push(format!(
            "freeing the touch-down state lowers the RMSE from {:.1} N to {:.1} N with {}",
            before,
            after,
            fitted.join(", ")
        ));
    }
    if let Some(e) = td.estimates.iter().find(|e| {
        e.method == crate::touchdown_check::REFIT && e.quantity == VY && e.used && !e.agrees
    }) {
        parts.push(format!(
            "the refit's vy ({:+.2} m/s) differs from the sidecar's ({:+.2} m/s) by more than {} m/s although the residual hardly changes: vy trades off against the leg lengthening, check the video",
            e.value, given_vy, td.tolerance.vy_m_s
        ));
    }
    if !cand.signature_present {
        parts.push(
            "the touch-down check is consistent and the fitted contact time matches the measured one: no sign of a wrong touch-down state".into(),
        );
    }
    parts.join("; ")
}

/// The given value of `n` the check holds (α0, vy), else the leg length's.
fn problem_given(td: &TouchdownCheck, n: &str) -> Option<f64> {
    match n {
        ALPHA => td.sidecar.angle_of_attack_deg,
        VY => td.sidecar.vy_m_s,
        LEG => Some(td.inputs.leg_length_m),
        _ => None,
    }
}

/// A value with four significant digits.
fn short(v: f64) -> String {
    if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contact_time_misses_by_more_than_one_and_a_half_percent_and_two_samples() {
        // Source: by hand. A 120 ms contact at 1 kHz: 1.5% is 1.8 ms, two
        // samples 2 ms, so the limit is 2 ms.
        assert_eq!(contact_miss(0.120, Some(0.1219), 0.001), None);
        let m = contact_miss(0.120, Some(0.1221), 0.001).expect("2.1 ms is a miss");
        assert!((m - 0.0021).abs() < 1e-12, "{m}");
        let m = contact_miss(0.120, Some(0.1179), 0.001).expect("−2.1 ms too");
        assert!((m + 0.0021).abs() < 1e-12, "{m}");
        // At 300 Hz two samples are 6.67 ms.
        assert_eq!(contact_miss(0.120, Some(0.1265), 1.0 / 300.0), None);
        assert!(contact_miss(0.120, Some(0.1268), 1.0 / 300.0).is_some());
        // A 300 ms stance at 1 kHz: 1.5% is 4.5 ms, more than two samples.
        assert_eq!(contact_miss(0.300, Some(0.3044), 0.001), None);
        assert!(contact_miss(0.300, Some(0.3046), 0.001).is_some());
        // A model that did not take off has no contact time to miss.
        assert_eq!(contact_miss(0.120, None, 0.001), None);
    }

    #[test]
    fn a_later_variant_replaces_the_first_only_with_a_lower_criterion() {
        assert!(lower_criterion(None, None));
        assert!(lower_criterion(None, Some(5.0)));
        assert!(lower_criterion(Some(Some(-10.0)), Some(-10.5)));
        assert!(!lower_criterion(Some(Some(-10.0)), Some(-9.5)));
        assert!(!lower_criterion(Some(Some(-10.0)), Some(-10.0)));
        assert!(lower_criterion(Some(None), Some(1e9)));
        assert!(!lower_criterion(Some(Some(-10.0)), None));
    }

    #[test]
    fn a_freed_leg_length_is_kept_within_ten_percent_of_the_given_one() {
        // Source: LEG_SHARE = 10%; a 0.95 m leg: 0.855–1.045 m.
        assert!(leg_within_share(1.04, 0.95));
        assert!(leg_within_share(0.86, 0.95));
        assert!(!leg_within_share(1.05, 0.95));
        assert!(!leg_within_share(0.85, 0.95));
        // (A Fukuchi heel strike's 0.95 → 1.47 m, module docs.)
        assert!(!leg_within_share(1.47, 0.95));
    }

    #[test]
    fn a_freed_state_outside_its_typical_range_is_flagged() {
        // Source: the model's declared typical ranges (takeoff_model
        // TOUCHDOWN_PARAMS): α0 50–80°, vy −1.5 to +0.5 m/s.
        assert!(outside_typical(ALPHA, 49.9));
        assert!(!outside_typical(ALPHA, 50.1));
        assert!(!outside_typical(ALPHA, 79.9));
        assert!(outside_typical(ALPHA, 80.1));
        assert!(outside_typical(VY, -1.6));
        assert!(!outside_typical(VY, -1.4));
        assert!(!outside_typical(VY, 0.4));
        assert!(outside_typical(VY, 0.6));
        // The range is closed: its ends are typical.
        assert!(!outside_typical(ALPHA, 50.0) && !outside_typical(ALPHA, 80.0));
        assert!(!outside_typical(VY, -1.5) && !outside_typical(VY, 0.5));
        // Not a touch-down parameter: nothing to be outside of.
        assert!(!outside_typical("k_N_per_m", 1e9));
    }

    #[test]
    fn the_given_values_are_the_sidecar_s_and_the_leg_length_the_inputs() {
        // The values a freed parameter is quoted against in the explanation.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(3, |_| {});
        let given = Given {
            vx_m_s: 9.5,
            vy_m_s: -0.3,
            leg_length_m: 1.04,
            angle_of_attack_deg: 61.0,
        };
        let td = check(problem.measurement(), &given, &Default::default());
        assert_eq!(problem_given(&td, ALPHA), Some(61.0));
        assert_eq!(problem_given(&td, VY), Some(-0.3));
        assert_eq!(problem_given(&td, LEG), Some(1.04));
        assert_eq!(problem_given(&td, "k_N_per_m"), None);
        assert_eq!(short(123.456), "123.5");
        assert_eq!(short(-0.30012), "-0.300");
    }
}
