//! Where a fit fails, and which physical effect is missing.
//!
//! 1. **Where it fails**: residuals by phase (passive impact, active phase,
//!    the last 30 ms) and component; peak, timing and impulse errors; the
//!    force-direction error in the Fx–Fy plane (paper Fig. 8B); and whether
//!    the residual is noise or structure, against a noise floor estimated
//!    from the recording itself (flight samples, else high-frequency content).
//! 2. **Which effect is missing**: every candidate effect not in the model is
//!    screened by a score (Lagrange-multiplier) statistic — the residual
//!    projected on the effect's sensitivity, orthogonally to what the fitted
//!    parameters can already do, and a small GA over the new effect's own
//!    parameters. The best few are refitted, nested never worse
//!    ([`crate::nested`]: one fit of the whole model, also started from the
//!    fit's optimum with the new parameters at their neutral values and from
//!    the screen's optimum, never kept above the fit's cost), and judged
//!    against the residual they have to explain (docs/diagnosis.md).
//!
//! A candidate is significant only when (issue 12) its refit lowers BIC by
//! more than 10 counting the effective samples of its autocorrelated
//! residual (n_eff = Σ n(1 − ρ)/(1 + ρ), correlation counted up to 5 ms),
//! lowers the RMSE by at least 5% of the RMSE (3% of the noise floor when it
//! brings the RMSE within 15% of the floor), and the effect's physical
//! signature is in the record (`signature`: for the swing mass, an impact
//! peak the refit reproduces); added parameters on a bound or unidentified
//! are reported, and bar significance for effects without a signature. The
//! ΔBIC at the noise floor counting every sample, the criterion before, is
//! reported too: on residuals 10–20× the noise with lag-1 0.96–1.00 it
//! calls almost any refit significant.
//!
//! One file per step: `phases` (where it fails, the noise floor, the peaks
//! and the whiteness), `screen` (score and nonlinear screen), `refit`
//! (refits, judgement and ranking), `signature` (what each effect must leave
//! in the record), `explanation` (the words). The diagnosis starts
//! from the fit's [`FitArtefacts`]: the optimum is not simulated again nor
//! its Jacobian rebuilt, and each refit's own artefacts judge the refit.

mod explanation;
mod phases;
mod refit;
mod screen;
mod signature;
mod touchdown;

pub use touchdown::{CONTACT_MISS_SAMPLES, CONTACT_MISS_SHARE, TOUCHDOWN_STATE};

pub use phases::{noise_floor, whiteness, NoiseFloor, PeakErrors, PhaseStats, Whiteness};

use crate::fit::{FitArtefacts, FitOptions, FitOutcome, FitProgress};
use crate::problem::FitProblem;
use crate::result::FitResult;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use takeoff_model::{Effect, Model, Registry};

/// Settings of a diagnosis.
#[derive(Debug, Clone)]
pub struct DiagnoseOptions {
    /// Seed of the refits' searches.
    pub seed: u64,
    /// How many of the best-screened candidates are refitted.
    pub refit_top: usize,
    /// Length of the passive (impact) phase from touch-down (s).
    pub passive_s: f64,
    /// Length of the late phase before take-off (s).
    pub late_s: f64,
    /// ΔBIC a refit must beat to be significant (negative).
    pub bic_threshold: f64,
    /// Largest F-test p-value of a significant candidate.
    pub alpha: f64,
    /// Smallest RMSE reduction of a significant candidate that brings the
    /// RMSE within 15% of the noise floor, as a share of the floor.
    pub min_gain: f64,
    /// Smallest RMSE reduction of any other significant candidate, as a
    /// share of the RMSE before it.
    pub min_gain_share: f64,
    /// Significance level of the whiteness test (Ljung–Box, 10 lags).
    pub white_alpha: f64,
    /// Fit options of the refits (the bootstrap is skipped).
    pub fit: FitOptions,
    /// Refit each candidate by a full fit (the GA's starts, plus the warm
    /// starts from the fit's optimum and the screen's); when false, only the
    /// warm starts are refined by Levenberg–Marquardt. Either way the refit
    /// never ends above the fit it extends (`crate::nested`).
    pub global_refit: bool,
    /// The most Levenberg–Marquardt starts from the GA's basins a refit
    /// makes (the fit's own `fit.lm_starts` when smaller); the warm starts
    /// (the fit's optimum extended, the screen's optimum) come on top. A
    /// refit extends a fit whose basins were already counted, so its warm
    /// start carries the known optimum; the GA's starts are the insurance
    /// against the new effect moving it into another basin, and two of them
    /// measured as good as six on every fixture's ladder (docs/performance.md).
    pub refit_starts: usize,
    /// Tolerances of the touch-down check and the kind of stance.
    pub touchdown: crate::touchdown_check::CheckOptions,
}

impl DiagnoseOptions {
    /// Defaults for `seed`: refit the best 3, phases of 40 and 30 ms.
    pub fn new(seed: u64) -> DiagnoseOptions {
        let mut fit = FitOptions::new(seed);
        fit.bootstrap = 0;
        DiagnoseOptions {
            seed,
            refit_top: 3,
            passive_s: 0.040,
            late_s: 0.030,
            bic_threshold: -10.0,
            alpha: 1e-3,
            min_gain: 0.03,
            min_gain_share: 0.05,
            white_alpha: 0.01,
            fit,
            global_refit: true,
            refit_starts: 2,
            touchdown: crate::touchdown_check::CheckOptions::default(),
        }
    }
}

/// One candidate effect.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Candidate {
    /// Effect name.
    pub effect: String,
    /// Score (Lagrange-multiplier) statistic of the screen, χ²(1) under "not missing".
    pub score: f64,
    /// Its p-value.
    pub score_p: f64,
    /// Squared error the effect removes with only its own parameters fitted
    /// (the others held), in noise variances: the nonlinear screen that
    /// chooses the refits.
    pub screen_gain: f64,
    /// RMSE change after the refit (N; negative is better), if refitted.
    #[serde(rename = "delta_rmse_N")]
    pub delta_rmse_n: Option<f64>,
    /// BIC change after the refit (negative is better), if refitted, the
    /// significance criterion: the residual variance estimated from the fit
    /// and the sample count the residual's autocorrelation leaves,
    /// n_eff ln(SSR₁/SSR₀) + q ln n_eff (`effective_samples`).
    pub delta_bic: Option<f64>,
    /// BIC change with the variance fixed at the noise floor and every
    /// sample counted: (SSR₁ − SSR₀)/σ²_noise + q ln m. Shown for
    /// comparison; not the criterion (structured residuals make it large).
    pub delta_bic_noise: Option<f64>,
    /// Effective sample size of the refit's residual, Σ n(1 − ρ)/(1 + ρ)
    /// over Fx and Fy (ρ its lag-1 autocorrelation), if refitted.
    pub effective_samples: Option<f64>,
    /// Smallest RMSE reduction that counts (N), if refitted: 5% of the RMSE,
    /// or 3% of the noise floor when the refit reaches within 15% of it.
    #[serde(rename = "min_gain_N")]
    pub min_gain_n: Option<f64>,
    /// Whether every added parameter is identified and interior (not on a
    /// bound, a finite interval narrower than half its bounds), if refitted.
    pub identified: Option<bool>,
    /// Nested F-test p-value counting every sample, if refitted (shown; not
    /// the criterion).
    pub f_test_p: Option<f64>,
    /// Whether the residual is white after the refit.
    pub residual_white_after: Option<bool>,
    /// RMSE after the refit (N).
    #[serde(rename = "rmse_after_N")]
    pub rmse_after_n: Option<f64>,
    /// The refitted values of the effect's own parameters (written as an object
    /// keyed by name).
    #[serde(with = "crate::serde_forms::pairs")]
    pub fitted: Vec<(String, f64)>,
    /// Significant by all criteria.
    pub significant: bool,
    /// Whether the effect's physical signature is in the record (see docs/diagnosis.md).
    pub signature_present: bool,
    /// What the refit shows: where its gain lies, the signature, and what
    /// the rule found wanting (empty if not refitted).
    pub judgement: String,
    /// Why it ranks where it does, in words.
    pub explanation: String,
    /// The refit with its artefacts (not serialised).
    #[serde(skip)]
    pub refit: Option<Box<FitOutcome>>,
    /// Set when the refit ended above the fit it extends and the refinement
    /// from that fit's optimum was kept instead (`crate::nested`); also in
    /// the judgement (not serialised).
    #[serde(skip)]
    pub nested_note: Option<String>,
}

impl Candidate {
    /// Effect `effect` before any screen: not scored, no refit.
    fn unscreened(effect: &str) -> Candidate {
        Candidate {
            effect: effect.to_string(),
            score: f64::NAN,
            score_p: 1.0,
            screen_gain: 0.0,
            delta_rmse_n: None,
            delta_bic: None,
            delta_bic_noise: None,
            effective_samples: None,
            min_gain_n: None,
            identified: None,
            f_test_p: None,
            residual_white_after: None,
            rmse_after_n: None,
            fitted: Vec::new(),
            significant: false,
            signature_present: false,
            judgement: String::new(),
            explanation: String::new(),
            refit: None,
            nested_note: None,
        }
    }
}

/// A diagnosis.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Diagnosis {
    /// Model name.
    pub model: String,
    /// Its effects.
    pub effects: Vec<String>,
    /// RMSE of the fit (N, both components).
    #[serde(rename = "rmse_N")]
    pub rmse_n: f64,
    /// Noise floor of the recording (N, both components).
    #[serde(rename = "noise_floor_N")]
    pub noise_floor_n: f64,
    /// How the noise floor was estimated.
    pub noise_source: String,
    /// The residual passes the whiteness test.
    pub residual_white: bool,
    /// The whiteness test.
    pub whiteness: Whiteness,
    /// "The model fits to the noise": white residual with RMSE within 15% of the floor.
    pub fits_to_noise: bool,
    /// Residuals by phase and component.
    pub phases: Vec<PhaseStats>,
    /// Peak errors.
    pub peaks: PeakErrors,
    /// Candidates, best first.
    pub candidates: Vec<Candidate>,
    /// The touch-down state checked against the record (`null` in documents
    /// written before it existed).
    #[serde(default)]
    pub touchdown_check: Option<crate::touchdown_check::TouchdownCheck>,
    /// The force the fitted model lacks, what it follows and the effect it
    /// proposes (`crate::discover`; `null` when the fit has no stance to
    /// look at, and in documents written before it existed).
    #[serde(default)]
    pub missing_force: Option<crate::discover::MissingForce>,
    /// One sentence: what the diagnosis concludes.
    pub verdict: String,
}

/// Diagnoses the fit `result` of `problem`, whose optimum's artefacts are
/// `artefacts` ([`crate::fit()`] returns both): where it fails and which of
/// `candidates` (effects not yet in the model) is missing.
///
/// # Panics
/// When `artefacts` do not have the shape of `problem` (they come from the
/// fit of another problem).
pub fn diagnose(
    problem: &FitProblem,
    result: &FitResult,
    artefacts: &FitArtefacts,
    candidates: &[Arc<dyn Effect>],
    opts: &DiagnoseOptions,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> Diagnosis {
    artefacts.assert_fits(problem);
    let misfit = phases::Misfit::of(problem, result, artefacts, opts);
    let missing_force = crate::discover::discover(
        problem,
        result,
        artefacts,
        misfit.noise,
        &opts.fit,
        progress,
    );
    let baseline = screen::Baseline::of(problem, artefacts, &misfit, opts);
    let mut screened = screen::screen(problem, artefacts, candidates, &misfit, &baseline, opts);
    let planned = refit::plan(&screened, &baseline, opts);
    let of = planned.len() + usize::from(touchdown::refits(result));
    refit::refit_best(
        problem,
        result,
        artefacts,
        &mut screened,
        &planned,
        of,
        &baseline,
        misfit.noise,
        opts,
        progress,
    );
    let mut cands: Vec<Candidate> = screened.into_iter().map(|s| s.candidate).collect();
    let (td_cand, touchdown_check) = touchdown::touchdown_state(
        problem,
        result,
        &baseline,
        misfit.noise,
        opts,
        (planned.len() + 1, of),
        progress,
    );
    cands.extend(td_cand);
    refit::rank(&mut cands);
    for c in cands.iter_mut() {
        c.explanation = explanation::finish_explanation(c, misfit.noise);
    }
    let mut verdict = explanation::verdict(
        &cands,
        result.rmse_n,
        misfit.noise,
        misfit.fits_to_noise,
        misfit.white.white,
    );
    // Beyond the library: when no library effect is significant, the
    // discovered force (if one was proposed) is the finding.
    if !cands.iter().any(|c| c.significant) {
        if let Some(p) = missing_force
            .as_ref()
            .and_then(|m| m.proposed_effect.as_ref())
        {
            verdict.push_str(&format!(
                "; beyond the library, a discovered force `{}` ({}) lowers it to {:.1} N (see missing force)",
                p.name, p.formula, p.rmse_after_n
            ));
        }
    }
    Diagnosis {
        model: result.model.clone(),
        effects: result.effects.clone(),
        rmse_n: result.rmse_n,
        noise_floor_n: misfit.noise,
        noise_source: misfit.noise_source,
        residual_white: misfit.white.white,
        whiteness: misfit.white,
        fits_to_noise: misfit.fits_to_noise,
        phases: misfit.phases,
        peaks: misfit.peaks,
        candidates: cands,
        touchdown_check: Some(touchdown_check),
        missing_force,
        verdict,
    }
}

/// The parameters of `larger` that `smaller` lacks (an added effect's own,
/// wherever the canonical order puts them), in `larger`'s order.
pub(crate) fn added_params(smaller: &Model, larger: &Model) -> Vec<&'static str> {
    larger
        .params()
        .iter()
        .filter(|s| smaller.index_of(s.name).is_err())
        .map(|s| s.name)
        .collect()
}

/// Every registered effect that is not in `model`: the default candidates.
pub fn candidates_for(model: &Model, registry: &Registry) -> Vec<Arc<dyn Effect>> {
    registry
        .effects()
        .iter()
        .filter(|e| !model.has_effect(e.name()))
        .cloned()
        .collect()
}
