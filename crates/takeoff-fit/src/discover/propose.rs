//! The best dependences turned into effects and refitted with the whole
//! model: the linear score of [`super::library`] ranks them, the refit
//! decides. Each refit is nested on the fit it extends
//! ([`crate::nested::fit_extending`], warm starts only: the fit's optimum
//! with the new force at zero, and with it at its linear estimate), so it
//! never ends above it.

use super::library::Term;
use super::Dependence;
use crate::fit::{FitArtefacts, FitOptions, FitOutcome, FitProgress};
use crate::nested::{fit_extending, Parent};
use crate::problem::FitProblem;
use crate::result::FitResult;
use std::sync::Arc;
use takeoff_model::effects::discovered::{Discovered, DiscoveredSpec, Shape};

/// How many dependences are refitted, best linear score first: four, the
/// best term of each variable a leg force can follow (time, compression,
/// its rate, leg angle). The linear score alone misleads where the fit has
/// taken part of the missing force up in another effect: on
/// `fixtures/discovery/quadratic-damping` the true variable, the rate, is
/// fifth by its linear score (8.7% explained, the two-mass fit absorbing the
/// damper's push at touch-down in a heavy swing mass) and first by its
/// refit. Each refit costs 0.3–0.8 s on one core.
pub const REFIT_TOP: usize = 4;

/// The evaluation budget of each refinement of a refit, per (free + 1)
/// (a fit's is 30). Half a fit's: the refits rank the dependences and
/// measure what the best removes, from the fit's own optimum; on the
/// discovery fixtures and two Fukuchi stances every RMSE after the proposed
/// effect came out the same to 0.1 N as with 30 (on the guide's raw Fukuchi
/// excerpt the runner-up's refit ends at 72.8 instead of 70.8 N), and the
/// slowest refit used 2 861 evaluations instead of 4 163
/// (docs/performance.md, *Issue 14*).
pub const REFIT_PATIENCE: usize = 15;

/// The amplitude limit of a proposed effect, as a multiple of the linear
/// estimate: wide enough for the refit to move it, narrow enough that the
/// bound says something.
pub const LIMIT_FACTOR: f64 = 10.0;

/// One refitted proposal.
#[derive(Debug)]
pub struct Proposal {
    /// Which dependence of [`MissingForce::depends_on`].
    pub dependence: usize,
    /// The effect's spec with the refit's values.
    pub spec: DiscoveredSpec,
    /// The refit.
    pub outcome: FitOutcome,
    /// The refit's problem (the model with the effect).
    pub problem: FitProblem,
    /// ΔBIC against the fit at the effective sample size of the fit's
    /// residual (the effect's parameters counted).
    pub delta_bic: f64,
    /// RMSE of the refit (N), or of the fit when the refit ended above it:
    /// the model with the force at zero is the fit.
    pub rmse_n: f64,
}

/// The effect of dependence `d` (its term `term`), with the amplitude
/// estimate as its start; `None` for a term no leg force follows.
pub fn spec_of(d: &Dependence, term: &Term) -> Option<DiscoveredSpec> {
    let (variable, shape) = term.effect?;
    let a = d.amplitude;
    if !a.is_finite() || a == 0.0 {
        return None;
    }
    Some(DiscoveredSpec {
        variable,
        shape,
        amplitude: a,
        amplitude_limit: LIMIT_FACTOR * a.abs(),
        note: format!("{}: {}", d.term, d.shape),
    })
}

/// Refits `problem`'s model with each spec of `specs` (paired with its
/// dependence index) added, from the fit (`result`, `artefacts`);
/// `n_eff` is the fit residual's effective sample size. Specs whose model
/// cannot be built are skipped.
pub fn refit_all(
    problem: &FitProblem,
    result: &FitResult,
    artefacts: &FitArtefacts,
    specs: &[(usize, DiscoveredSpec)],
    n_eff: f64,
    opts: &FitOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Vec<Proposal> {
    let mut out = Vec::new();
    for (k, (dep, spec)) in specs.iter().enumerate() {
        progress(FitProgress::Candidate {
            name: spec.variable.effect_name(),
            index: k + 1,
            of: specs.len(),
        });
        let Ok(effect) = Discovered::new(spec.clone()) else {
            continue;
        };
        let own: Vec<&'static str> = takeoff_model::Effect::params(&effect)
            .iter()
            .map(|p| p.name)
            .collect();
        let Ok(model) = problem.model().with_effect(Arc::new(effect)) else {
            continue;
        };
        let parent_vals = artefacts.params();
        let n_parent = problem.model().len();
        let mut start: Vec<f64> = model
            .params()
            .iter()
            .map(|p| match problem.model().index_of(p.name) {
                Ok(i) => parent_vals[i],
                Err(_) => p.default,
            })
            .collect();
        start.push(parent_vals.get(n_parent).copied().unwrap_or(0.0));
        let mut free: Vec<&str> = result.free.iter().map(String::as_str).collect();
        free.extend(own.iter().copied());
        let Ok(full) = problem.with_model(model, start.clone(), &free) else {
            continue;
        };
        // Two refinements, from the fit's optimum with the force at zero
        // (the nested guarantee's start) and at its linear estimate: the
        // second alone measured worse on a hidden stiffening (22.0 against
        // 8.5 N), where the other parameters must move first.
        let parent = Parent {
            model: problem.model(),
            values: parent_vals,
            cost: artefacts.cost(),
        };
        let mut fo = opts.clone();
        fo.bootstrap = 0;
        fo.lm_patience = fo.lm_patience.min(REFIT_PATIENCE);
        let e = fit_extending(&full, &[parent], &[start], &fo, false, progress);
        let ssr0 = artefacts.cost().max(1e-300);
        let ssr1 = e.outcome.artefacts.cost().max(1e-300).min(ssr0);
        let rmse_n = if e.outcome.artefacts.cost() <= artefacts.cost() {
            e.outcome.result.rmse_n
        } else {
            result.rmse_n
        };
        let delta_bic = n_eff * (ssr1 / ssr0).ln() + own.len() as f64 * n_eff.ln();
        // The spec with the refit's values.
        let vals = e.outcome.artefacts.params();
        let at = |name: &str| full.model().index_of(name).ok().map(|i| vals[i]);
        let mut fitted = spec.clone();
        if let Some(a) = at(own[0]) {
            fitted.amplitude = a;
        }
        fitted.shape = match spec.shape {
            Shape::Bump { centre, width } => Shape::Bump {
                centre: at(own[1]).unwrap_or(centre),
                width: at(own[2]).unwrap_or(width),
            },
            Shape::Hinge { threshold } => Shape::Hinge {
                threshold: at(own[1]).unwrap_or(threshold),
            },
            s => s,
        };
        fitted.amplitude_limit = fitted.amplitude_limit.max(fitted.amplitude.abs());
        out.push(Proposal {
            dependence: *dep,
            spec: fitted,
            outcome: e.outcome,
            problem: full,
            delta_bic,
            rmse_n,
        });
    }
    out
}
