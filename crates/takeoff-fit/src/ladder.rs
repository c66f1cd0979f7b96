//! Add the missing effect, refit, diagnose again: the path the paper walks
//! (spring–mass → leg lengthening → swing mass), as a tool.
//!
//! [`ladder`] starts from any model and adds, rung by rung, the best
//! significant candidate of the diagnosis until none is left; a significant
//! `touchdown-state` is a rung too: it adds no effect but frees the touch-down
//! parameters its refit freed for every rung after it;
//! [`paper_ladder`] fits the paper's fixed sequence of presets.
//!
//! Nested never worse ([`crate::nested`]): every rung is fitted also from
//! the previous rung's optimum with the added parameters at their neutral
//! values, and its cost (the sum of squared weighted residuals, on the same
//! samples) is never above the previous rung's; a starting model that
//! contains smaller presets is fitted through them ([`fit_nested`]).

use crate::diagnose::{diagnose, DiagnoseOptions, Diagnosis, PhaseStats};
use crate::error::FitError;
use crate::fit::{FitOptions, FitOutcome, FitProgress};
use crate::nested::{fit_extending, fit_nested, Parent};
use crate::problem::FitProblem;
use crate::result::FitResult;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use takeoff_model::{Effect, Model, Registry};

/// One rung of a ladder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rung {
    /// Model name.
    pub model: String,
    /// Its effects.
    pub effects: Vec<String>,
    /// Free parameters.
    pub free: Vec<String>,
    /// The effect added on this rung (none on the first).
    pub added: Option<String>,
    /// RMSE over both components (N).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// RMSE in body weights.
    pub rmse_bw: f64,
    /// RMSE of Fx (N).
    #[serde(rename = "rmse_fx_N")]
    pub rmse_fx_n: f64,
    /// RMSE of Fy (N).
    #[serde(rename = "rmse_fy_N")]
    pub rmse_fy_n: f64,
    /// BIC.
    pub bic: f64,
    /// Whether the residual is white.
    pub residual_white: bool,
    /// Noise floor (N).
    #[serde(rename = "noise_floor_N")]
    pub noise_floor_n: f64,
    /// Residuals by phase.
    pub phases: Vec<PhaseStats>,
    /// Significant candidates of this rung's diagnosis, best first.
    pub significant: Vec<String>,
    /// The diagnosis's verdict.
    pub verdict: String,
    /// The touch-down check of this rung's diagnosis (`null` in documents
    /// written before it existed).
    #[serde(default)]
    pub touchdown_check: Option<crate::touchdown_check::TouchdownCheck>,
    /// The rung's fit (its parameters re-simulate the rung in a report).
    pub fit: FitResult,
    /// `null` unless the rung's fit ended above the previous rung's cost and
    /// the refinement from the previous optimum was kept instead: then what
    /// happened, with the costs (absent in documents written before it).
    #[serde(default)]
    pub note: Option<String>,
}

fn rung(outcome: FitOutcome, d: Diagnosis, added: Option<String>, note: Option<String>) -> Rung {
    // The artefacts served the rung's diagnosis; a rung keeps what is written.
    let FitOutcome { result: fit, .. } = outcome;
    Rung {
        model: fit.model.clone(),
        effects: fit.effects.clone(),
        free: fit.free.clone(),
        added,
        rmse_n: fit.rmse_n,
        rmse_bw: fit.rmse_bw,
        rmse_fx_n: fit.rmse_fx_n,
        rmse_fy_n: fit.rmse_fy_n,
        bic: fit.bic,
        residual_white: d.residual_white,
        noise_floor_n: d.noise_floor_n,
        phases: d.phases.clone(),
        significant: d
            .candidates
            .iter()
            .filter(|c| c.significant)
            .map(|c| c.effect.clone())
            .collect(),
        verdict: d.verdict.clone(),
        touchdown_check: d.touchdown_check.clone(),
        fit,
        note,
    }
}

/// A library effect is added only when its refit removes at least this
/// share of the squared error the diagnosis's discovered force removes
/// (docs/discovery.md): on a hidden stop (bottoming) the library's
/// stiffening spring took 65% of it (85.0 → 50.5 N against 85.0 → 7.7 N)
/// and would have been the first of several partial explanations; where a
/// library effect is the truth its refit removes as much as the discovered
/// force (100% on both library controls of fixtures/discovery).
pub const LIBRARY_SHARE: f64 = 0.8;

/// The discovered force's spec and refit when the ladder should add it
/// instead of `library` (the diagnosis's best significant library
/// candidate, if any): a proposed effect exists, and [`discovered_wins`].
fn discovered_instead(
    d: &Diagnosis,
    library: Option<&crate::diagnose::Candidate>,
) -> Option<(takeoff_model::DiscoveredSpec, Box<FitOutcome>)> {
    let m = d.missing_force.as_ref()?;
    let p = m.proposed_effect.as_ref()?;
    let refit = m.refit.clone()?;
    let library = library.map(|c| (c.effect.as_str(), c.rmse_after_n));
    discovered_wins(d.rmse_n, p.rmse_after_n, library).then(|| (p.spec.clone(), refit))
}

/// Whether a discovered force whose refit takes the fit's RMSE `rmse_n`
/// to `after_n` (N) is added rather than `library` (the best significant
/// library candidate's effect and its refit's RMSE, if any): the discovered
/// force removes some squared error, `library` is not the touch-down state,
/// and `library` is absent or removes less than [`LIBRARY_SHARE`] of the
/// squared error the discovered force removes.
fn discovered_wins(rmse_n: f64, after_n: f64, library: Option<(&str, Option<f64>)>) -> bool {
    let r0 = rmse_n * rmse_n;
    let gain_disc = r0 - after_n * after_n;
    if gain_disc <= 0.0 {
        return false;
    }
    // A wrong touch-down state is corrected first: it is the input, not a
    // missing effect, and a force fitted around a guessed angle of attack
    // would be blamed for the guess (the raw Fukuchi stance: freeing the
    // state takes 160.2 → 109.5 N, a time bump alone 75.5 N).
    if library.is_some_and(|(effect, _)| effect == crate::diagnose::TOUCHDOWN_STATE) {
        return false;
    }
    match library.and_then(|(_, after)| after) {
        None => true,
        Some(after) => r0 - after * after < LIBRARY_SHARE * gain_disc,
    }
}

/// From `problem`'s model, add the best significant effect of each
/// diagnosis until none is left (or `max_added` were added): a library
/// effect, or the diagnosis's discovered force when it explains clearly
/// more ([`LIBRARY_SHARE`]). `candidates`
/// are the effects it may add. The first rung is fitted through the presets
/// its model contains ([`fit_nested`]); each next rung is the diagnosis's
/// refit of the added effect, fitted also from the previous rung's optimum
/// and never above its cost ([`crate::nested::fit_extending`]).
pub fn ladder(
    problem: &FitProblem,
    candidates: &[Arc<dyn Effect>],
    fit_opts: &FitOptions,
    opts: &DiagnoseOptions,
    max_added: usize,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Result<Vec<Rung>, FitError> {
    progress(FitProgress::Rung {
        index: 0,
        added: None,
    });
    let nested = fit_nested(problem, fit_opts, progress);
    let first_note = nested.note;
    let first = nested.outcome;
    let mut d = diagnose(
        problem,
        &first.result,
        &first.artefacts,
        candidates,
        opts,
        progress,
    );
    let mut rungs = vec![rung(first, d.clone(), None, first_note)];
    let mut model = problem.model().clone();
    for _ in 0..max_added {
        let library = d.candidates.iter().find(|c| c.significant).cloned();
        // One discovered force per ladder: it describes what the library
        // leaves; a second would be fitted to the first one's misfit (on
        // the raw Fukuchi stance a time bump, then a compression term).
        let discovered_already = model
            .effect_names()
            .iter()
            .any(|n| n.starts_with("discovered"));
        let instead = if discovered_already {
            None
        } else {
            discovered_instead(&d, library.as_ref())
        };
        if let Some((spec, refit)) = instead {
            // Beyond the library: the discovered force explains what the
            // best library effect explains only in part (or nothing in the
            // library does).
            let Ok(effect) = takeoff_model::Discovered::new(spec) else {
                break;
            };
            let name = takeoff_model::Effect::name(&effect);
            let Ok(m) = model.with_effect(Arc::new(effect)) else {
                break;
            };
            model = m;
            let free: Vec<&str> = refit.result.free.iter().map(String::as_str).collect();
            let p = problem.with_model(model.clone(), refit.result.values(), &free)?;
            progress(FitProgress::Rung {
                index: rungs.len(),
                added: Some(name),
            });
            d = diagnose(
                &p,
                &refit.result,
                &refit.artefacts,
                candidates,
                opts,
                progress,
            );
            rungs.push(rung(*refit, d.clone(), Some(name.to_string()), None));
            continue;
        }
        let Some(best) = library else {
            break;
        };
        let Some(refit) = best.refit.clone() else {
            break;
        };
        // The touch-down state adds no effect: the model stays, and the
        // parameters its refit freed stay free (the refit's free list below).
        if best.effect != crate::diagnose::TOUCHDOWN_STATE {
            let effect = candidates.iter().find(|e| e.name() == best.effect).cloned();
            let Some(effect) = effect else { break };
            model = model.with_effect(effect)?;
        }
        // The refit's problem again (the same measurement, model and free
        // list as the refit's), and the refit's artefacts: nothing is
        // simulated again before the new rung's screen.
        let free: Vec<&str> = refit.result.free.iter().map(String::as_str).collect();
        let p = problem.with_model(model.clone(), refit.result.values(), &free)?;
        let added = candidates
            .iter()
            .map(|e| e.name())
            .find(|n| *n == best.effect)
            .unwrap_or(crate::diagnose::TOUCHDOWN_STATE);
        progress(FitProgress::Rung {
            index: rungs.len(),
            added: Some(added),
        });
        d = diagnose(
            &p,
            &refit.result,
            &refit.artefacts,
            candidates,
            opts,
            progress,
        );
        rungs.push(rung(
            *refit,
            d.clone(),
            Some(best.effect.clone()),
            best.nested_note.clone(),
        ));
    }
    Ok(rungs)
}

/// The paper's ladder: spring-mass → spring-mass-lengthening → two-mass,
/// each with every effect parameter (and the touch-down shift) free, each
/// diagnosed against the built-in effects it lacks. Each preset is fitted
/// from scratch and also from the previous rung's optimum with the added
/// parameters at their neutral values, never above the previous rung's
/// cost ([`crate::nested::fit_extending`]).
pub fn paper_ladder(
    like: &FitProblem,
    touchdown: &[f64],
    fit_opts: &FitOptions,
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Result<Vec<Rung>, FitError> {
    let registry = Registry::builtin();
    let mut rungs: Vec<Rung> = Vec::new();
    // The previous rung: its model, optimum and cost.
    let mut previous: Option<(Model, Vec<f64>, f64)> = None;
    for name in ["spring-mass", "spring-mass-lengthening", "two-mass"] {
        let model = Model::preset(name)?;
        let mut start = model.defaults();
        start[..touchdown.len()].copy_from_slice(touchdown);
        let mut free: Vec<&str> = model.params()[takeoff_model::TOUCHDOWN_LEN..]
            .iter()
            .map(|s| s.name)
            .collect();
        free.push(crate::problem::TOUCHDOWN_SHIFT.name);
        let p = like.with_model(model.clone(), start, &free)?;
        let added = previous.as_ref().and_then(|(prev, _, _)| {
            model
                .effect_names()
                .into_iter()
                .find(|e| !prev.has_effect(e))
        });
        progress(FitProgress::Rung {
            index: rungs.len(),
            added,
        });
        let parents: Vec<Parent> = previous
            .iter()
            .map(|(m, values, cost)| Parent {
                model: m,
                values,
                cost: *cost,
            })
            .collect();
        let e = fit_extending(&p, &parents, &[], fit_opts, true, progress);
        let r = e.outcome;
        let cands = crate::diagnose::candidates_for(&model, &registry);
        let d = diagnose(&p, &r.result, &r.artefacts, &cands, opts, progress);
        let kept = (r.artefacts.params().to_vec(), r.artefacts.cost());
        rungs.push(rung(r, d, added.map(String::from), e.note));
        previous = Some((model, kept.0, kept.1));
    }
    Ok(rungs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::TOUCHDOWN_STATE;

    #[test]
    fn the_discovered_force_is_added_unless_the_touch_down_state_or_a_library_effect_does_as_well()
    {
        // Source: by hand: 100 N → 50 N removes 10 000 − 2 500 = 7 500 N²;
        // 80% of it is 6 000 N². A library refit to 70 N removes 5 100 N²
        // (less: the discovered force is added), one to 60 N removes
        // 6 400 N² (not less: the library effect is). The touch-down state
        // is corrected first whatever it removes; a discovered force that
        // removes nothing is never added.
        assert!(discovered_wins(100.0, 50.0, None));
        assert!(discovered_wins(100.0, 50.0, Some(("leg-damping", None))));
        assert!(discovered_wins(
            100.0,
            50.0,
            Some(("leg-damping", Some(70.0)))
        ));
        assert!(!discovered_wins(
            100.0,
            50.0,
            Some(("leg-damping", Some(60.0)))
        ));
        assert!(discovered_wins(
            100.0,
            50.0,
            Some(("leg-damping", Some(95.0)))
        ));
        assert!(!discovered_wins(
            100.0,
            50.0,
            Some((TOUCHDOWN_STATE, Some(95.0)))
        ));
        assert!(!discovered_wins(100.0, 50.0, Some((TOUCHDOWN_STATE, None))));
        assert!(!discovered_wins(100.0, 100.0, None));
        assert!(!discovered_wins(100.0, 101.0, None));
    }
}
