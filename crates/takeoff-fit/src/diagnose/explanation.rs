//! Why a candidate ranks where it does, and the diagnosis's verdict, in words.

use super::phases::{phase_bounds, PeakErrors, PhaseStats};
use super::{Candidate, DiagnoseOptions};
use crate::problem::FitProblem;
use nalgebra::DVector;
use takeoff_model::Effect;

/// The phase × component that gains most, and its share of what the phases
/// that gain gain together (some phases may lose); ("", "", 0) when none
/// gains.
fn best_share<'a>(gains: &[(&'a str, &'a str, f64)]) -> (&'a str, &'a str, f64) {
    let positive: f64 = gains.iter().map(|g| g.2.max(0.0)).sum::<f64>().max(1e-300);
    let mut best = ("", "", 0.0);
    for &(name, comp, gain) in gains {
        if gain / positive > best.2 {
            best = (name, comp, gain / positive);
        }
    }
    best
}

/// Where a candidate's sensitivity meets the residual, in words.
pub(super) fn explain(
    problem: &FitProblem,
    effect: &dyn Effect,
    g: &DVector<f64>,
    r: &DVector<f64>,
    phases: &[PhaseStats],
    peaks: &PeakErrors,
    opts: &DiagnoseOptions,
) -> String {
    let n = problem.n_samples();
    let t = problem.times();
    let tc = problem.measurement().contact_time_s;
    let bounds = phase_bounds(tc, opts.passive_s, opts.late_s, *t.last().unwrap_or(&0.0));
    // With the best step δ = −gᵀr/gᵀg along the effect's sensitivity, each
    // phase × component loses −2δ Σ g r − δ² Σ g² of squared error: its share
    // of what the phases that gain lose says where the effect helps.
    let gg = g.norm_squared().max(1e-300);
    let delta = -g.dot(r) / gg;
    let mut gains = Vec::new();
    for (name, a, b) in bounds {
        for (comp, off) in [("fx", 0usize), ("fy", n)] {
            let (mut gr, mut g2) = (0.0, 0.0);
            for i in (0..n).filter(|&i| t[i] >= a && t[i] < b) {
                gr += g[off + i] * r[off + i];
                g2 += g[off + i] * g[off + i];
            }
            gains.push((name, comp, -2.0 * delta * gr - delta * delta * g2));
        }
    }
    let best = best_share(&gains);
    let bw = problem.body_weight();
    let stat = phases
        .iter()
        .find(|p| p.phase == best.0 && p.component == best.1);
    let peak =
        match (best.0, best.1, peaks.measured_passive, peaks.model_passive) {
            ("passive", "fy", Some(m), Some(p)) => {
                format!(
            "; the measured passive peak ({:.1} BW at {:.0} ms) is {} by {:.1} BW in the model",
            m[0] / bw,
            m[1] * 1e3,
            if p[0] < m[0] { "under-predicted" } else { "over-predicted" },
            (m[0] - p[0]).abs() / bw
        )
            }
            ("passive", "fy", Some(m), None) => format!(
                "; the measured passive peak ({:.1} BW at {:.0} ms) is missing from the model",
                m[0] / bw,
                m[1] * 1e3
            ),
            _ => String::new(),
        };
    let where_ = match stat {
        Some(p) => format!(
            "{} in the {} phase ({:.0}-{:.0} ms) holds {:.0}% of what it can explain: there the model is {} by {:.2} BW on average (RMS {:.2} BW)",
            if p.component == "fx" { "Fx" } else { "Fy" },
            p.phase,
            p.from_s.max(0.0) * 1e3,
            p.to_s * 1e3,
            100.0 * best.2,
            if p.bias_n < 0.0 { "too low" } else { "too high" },
            p.bias_n.abs() / bw,
            p.rms_n / bw
        ) + &peak,
        None => "its sensitivity does not meet the residual".to_string(),
    };
    let sig = effect.signature();
    if sig.is_empty() {
        where_
    } else {
        format!("{where_}; {sig}")
    }
}

/// Prefixes the verdict of the refit to the explanation.
pub(super) fn finish_explanation(c: &Candidate, noise: f64) -> String {
    let n_eff = c.effective_samples.unwrap_or(f64::NAN);
    let head = match (c.significant, c.delta_rmse_n, c.delta_bic) {
        (true, Some(dr), Some(db)) => format!(
            "significant: RMSE {:+.1} N (to {:.1} N, noise floor {:.1} N), ΔBIC {:+.1} ({:.0} effective samples); {}",
            dr,
            c.rmse_after_n.unwrap_or(f64::NAN),
            noise,
            db,
            n_eff,
            c.judgement
        ),
        (false, Some(dr), Some(db)) => format!(
            "not significant: RMSE {:+.1} N (to {:.1} N), ΔBIC {:+.1} ({:.0} effective samples); {}",
            dr,
            c.rmse_after_n.unwrap_or(f64::NAN),
            db,
            n_eff,
            c.judgement
        ),
        _ if c.score.is_nan() => "not screened (no neutral value to test from)".to_string(),
        _ if c.screen_gain > 0.5 => format!(
            "not refitted (with only its own parameters fitted it removes {:.0} noise variances of squared error)",
            c.screen_gain
        ),
        _ => "not refitted (with only its own parameters fitted it removes no squared error)".to_string(),
    };
    // Those the refit's judgement has not already set aside.
    let unidentified: Vec<String> = not_identified(c)
        .into_iter()
        .filter(|n| {
            !c.judgement.contains(&format!("{n} not identified"))
                && !c.judgement.contains(&format!("{n} on its bound"))
        })
        .collect();
    let head = if unidentified.is_empty() {
        head
    } else {
        format!(
            "{head}; the record does not determine {} (not identified in the refit): {}",
            unidentified.join(", "),
            if unidentified.len() == 1 {
                "its value is not a finding"
            } else {
                "their values are not findings"
            }
        )
    };
    if c.explanation.is_empty() {
        head
    } else {
        format!("{head}. {}", c.explanation)
    }
}

/// The candidate's refitted parameters whose refit says "not identified"
/// (`identifiability`): their values are never quoted as findings.
fn not_identified(c: &Candidate) -> Vec<String> {
    let Some(refit) = &c.refit else {
        return Vec::new();
    };
    c.fitted
        .iter()
        .filter(|(n, _)| {
            refit
                .result
                .identifiability
                .get(n)
                .is_some_and(|v| v.verdict == crate::identifiability::Verdict::NotIdentified)
        })
        .map(|(n, _)| n.clone())
        .collect()
}

/// One sentence: the significant candidate that is missing, or that none is
/// (the model fits to the noise, or the misfit is not one of the library's effects).
pub(super) fn verdict(
    candidates: &[Candidate],
    rmse_n: f64,
    noise: f64,
    fits_to_noise: bool,
    white: bool,
) -> String {
    match candidates.iter().find(|c| c.significant) {
        Some(c) if c.effect == super::TOUCHDOWN_STATE => format!(
            "the touch-down state is wrong, not the model: freeing it lowers the RMSE from {:.1} N to {:.1} N (noise floor {:.1} N); {}",
            rmse_n,
            c.rmse_after_n.unwrap_or(f64::NAN),
            noise,
            {
                let unidentified = not_identified(c);
                c.fitted
                    .iter()
                    .map(|(n, v)| {
                        if unidentified.contains(n) {
                            format!("{n} not identified")
                        } else {
                            format!("{n} {v:.3}")
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        ),
        Some(c) => format!(
            "{} is missing: adding it lowers the RMSE from {:.1} N to {:.1} N (noise floor {:.1} N)",
            c.effect,
            rmse_n,
            c.rmse_after_n.unwrap_or(f64::NAN),
            noise
        ),
        None if fits_to_noise => format!(
            "no effect is missing: the residual is white and its RMSE ({:.1} N) is within 15% of the noise floor ({:.1} N)",
            rmse_n, noise
        ),
        None => format!(
            "no candidate effect explains what is left (RMSE {:.1} N, noise floor {:.1} N{}): the remaining misfit is not one of the library's effects",
            rmse_n,
            noise,
            if white { "" } else { ", residual not white" }
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::super::phases::{PeakErrors, PhaseStats};
    use super::*;

    /// A phase row with the given bias and RMS (N).
    fn row(phase: &str, component: &str, from_s: f64, to_s: f64, bias_n: f64) -> PhaseStats {
        PhaseStats {
            phase: phase.into(),
            component: component.into(),
            from_s,
            to_s,
            n: 10,
            bias_n,
            rms_n: 2.0 * bias_n.abs(),
            share: 0.5,
            impulse_error_ns: 0.0,
            direction_error_deg: None,
        }
    }

    #[test]
    fn the_best_phase_is_the_largest_gain_as_a_share_of_the_gains() {
        // By hand: gains 5, 3 and −1 (a phase that loses): the first holds
        // 5 / (5 + 3) = 62.5% and is chosen wherever it stands in the list;
        // nothing gains, nothing is chosen.
        let g = [
            ("active", "fx", 5.0),
            ("late", "fy", 3.0),
            ("passive", "fy", -1.0),
        ];
        assert_eq!(best_share(&g), ("active", "fx", 0.625));
        let r = [g[2], g[1], g[0]];
        assert_eq!(best_share(&r), ("active", "fx", 0.625));
        assert_eq!(best_share(&[("late", "fx", -2.0)]), ("", "", 0.0));
    }

    #[test]
    fn the_share_of_a_phase_is_what_the_best_step_removes_there() {
        // Source: by hand. The sensitivity g is 2 on Fy and 1 on Fx in the
        // active phase and 0 elsewhere, the residual −6 and −2.5 N there:
        // per sample pair gᵀr = −14.5 and gᵀg = 5, the best step δ = 2.9;
        // Fy loses −2δ(−12) − δ²·4 = 35.96, Fx −2δ(−2.5) − δ² = 6.09, so Fy
        // active holds 35.96/42.05 = 86%.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(2, |_| {});
        let opts = DiagnoseOptions::new(1);
        let n = problem.n_samples();
        let t = problem.times();
        let tc = problem.measurement().contact_time_s;
        let [_, (_, a, b), _] = phase_bounds(tc, opts.passive_s, opts.late_s, t[n - 1]);
        let mut g = DVector::zeros(2 * n);
        for i in (0..n).filter(|&i| t[i] >= a && t[i] < b) {
            g[n + i] = 2.0;
            g[i] = 1.0;
        }
        let mut r: DVector<f64> = -3.0 * &g;
        for i in 0..n {
            r[i] *= 2.5 / 3.0;
        }
        let bw = problem.body_weight();
        let phases = [
            row("passive", "fy", -0.05, a, 10.0),
            row("active", "fy", a, b, -0.1 * bw),
            row("active", "fx", a, b, 5.0),
        ];
        let peaks = PeakErrors {
            measured_passive: None,
            model_passive: None,
            measured_active: [2.0 * bw, 0.1],
            model_active: [2.0 * bw, 0.1],
            contact_time_error_s: None,
        };
        let effect = problem.model().effects()[0].clone();
        let words = explain(&problem, effect.as_ref(), &g, &r, &phases, &peaks, &opts);
        let head = format!(
            "Fy in the active phase ({:.0}-{:.0} ms) holds 86% of what it can explain: there the model is too low by 0.10 BW on average (RMS 0.20 BW)",
            a * 1e3,
            b * 1e3
        );
        assert!(words.starts_with(&head), "{words}");
        // A sensitivity that nowhere meets the residual explains nothing.
        let words = explain(
            &problem,
            effect.as_ref(),
            &g,
            &(0.0 * &r),
            &phases,
            &peaks,
            &opts,
        );
        assert!(
            words.starts_with("its sensitivity does not meet the residual"),
            "{words}"
        );
    }

    #[test]
    fn a_value_the_judgement_set_aside_is_not_named_again_as_not_identified() {
        // A refit of k whose verdict is "not identified": named once.
        let (problem, _, _) = crate::synth::spring_mass_at_truth(2, |_| {});
        let mut out = crate::fit(&problem, &crate::FitOptions::new(2), &|_| {});
        let k = problem.model().params()[0].name;
        out.result.identifiability.set(
            k,
            crate::identifiability::ParamVerdict {
                verdict: crate::identifiability::Verdict::NotIdentified,
                reason: String::new(),
            },
        );
        let mut c = Candidate::unscreened("an-effect");
        c.fitted = vec![(k.to_string(), 1.0)];
        c.refit = Some(Box::new(out));
        let named =
            |c: &Candidate| finish_explanation(c, 5.0).contains("the record does not determine");
        assert!(named(&c));
        // An identified parameter is not named.
        let mut identified = c.clone();
        if let Some(r) = identified.refit.as_mut() {
            r.result.identifiability.set(
                k,
                crate::identifiability::ParamVerdict {
                    verdict: crate::identifiability::Verdict::Identified,
                    reason: String::new(),
                },
            );
        }
        assert!(
            !named(&identified),
            "{}",
            finish_explanation(&identified, 5.0)
        );
        // Already said by the judgement, either way: not repeated.
        c.judgement = format!("{k} on its bound: these values are not findings");
        assert!(!named(&c), "{}", finish_explanation(&c, 5.0));
        c.judgement = format!("{k} not identified (Jacobian interval wider than half its bounds)");
        assert!(!named(&c), "{}", finish_explanation(&c, 5.0));
    }
}
