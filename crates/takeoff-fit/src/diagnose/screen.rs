//! Which effects might be missing, before any refit: for every candidate, a
//! score (Lagrange-multiplier) statistic — the residual projected on the
//! effect's sensitivity, orthogonally to what the fitted parameters can
//! already do — and a nonlinear screen, a small GA over the effect's own
//! parameters with the fitted ones held, whose gain ranks the refits.

use super::explanation::explain;
use super::phases::Misfit;
use super::{Candidate, DiagnoseOptions};
use crate::fit::FitArtefacts;
use crate::ga;
use crate::problem::FitProblem;
use crate::stats;
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;
use takeoff_model::{Effect, Model, ParamSpec, Vec2};

/// The fit's residual and the directions its parameters can move it in.
pub(super) struct Baseline<'a> {
    /// Residuals at the optimum (weighted body weights).
    pub r0: DVector<f64>,
    /// Residual variance, SSR/(m − interior parameters).
    pub sigma2: f64,
    /// Jacobian of the interior parameters.
    jac: &'a DMatrix<f64>,
    /// Its pseudo-inverse, for the projector onto the complement of the
    /// fitted directions (`None` without interior parameters).
    pinv: Option<DMatrix<f64>>,
    /// The fit's forces at the compared samples (N).
    pub forces: Vec<Vec2>,
    /// The phase bounds (s from touch-down).
    pub bounds: [(&'static str, f64, f64); 3],
    /// The measured passive peak (N, s), if the record has one.
    pub measured_passive: Option<[f64; 2]>,
    /// Time of the measured active peak (s): compression before, extension after.
    pub measured_active_s: f64,
    /// The residual is structure, not noise (the fit does not fit to the noise).
    pub structured: bool,
}

impl<'a> Baseline<'a> {
    /// The baseline of the fit `artefacts` of `problem`, whose misfit is `misfit`.
    pub(super) fn of(
        problem: &FitProblem,
        artefacts: &'a FitArtefacts,
        misfit: &Misfit,
        opts: &DiagnoseOptions,
    ) -> Baseline<'a> {
        let r0 = DVector::from_vec(artefacts.residuals().to_vec());
        let m = r0.len();
        let jac = artefacts.jacobian();
        let sigma2 = r0.norm_squared() / (m - artefacts.interior().len()).max(1) as f64;
        let pinv: Option<DMatrix<f64>> = (jac.ncols() > 0)
            .then(|| jac.clone().pseudo_inverse(1e-12 * jac.norm()).ok())
            .flatten();
        let t = problem.times();
        Baseline {
            r0,
            sigma2,
            jac,
            pinv,
            forces: artefacts.forces().to_vec(),
            bounds: super::phases::phase_bounds(
                problem.measurement().contact_time_s,
                opts.passive_s,
                opts.late_s,
                *t.last().unwrap_or(&0.0),
            ),
            measured_passive: misfit.peaks.measured_passive,
            measured_active_s: misfit.peaks.measured_active[1],
            structured: !misfit.fits_to_noise,
        }
    }

    /// Number of residuals.
    pub(super) fn m(&self) -> usize {
        self.r0.len()
    }
}

/// A screened candidate.
pub(super) struct Screened {
    /// Its row of the diagnosis (score, screen gain, explanation so far).
    pub candidate: Candidate,
    /// The fitted model with the effect added (taken by the refit).
    pub model: Option<Model>,
    /// The nonlinear screen's optimum (every parameter of the extended
    /// model) and its cost, the refit's start; `None` if it could not run.
    pub start: Option<(Vec<f64>, f64)>,
}

/// Screens every candidate not yet in the model, in the order given.
pub(super) fn screen(
    problem: &FitProblem,
    artefacts: &FitArtefacts,
    candidates: &[Arc<dyn Effect>],
    misfit: &Misfit,
    baseline: &Baseline,
    opts: &DiagnoseOptions,
) -> Vec<Screened> {
    let params = artefacts.params();
    let model = problem.model();
    let mut out = Vec::new();
    for e in candidates.iter().filter(|e| !model.has_effect(e.name())) {
        let Ok(me) = model.with_effect(e.clone()) else {
            continue;
        };
        // Old optimum + the effect's defaults, then the shift (by name: the
        // effect takes its canonical place among the others).
        let mut base: Vec<f64> = me
            .params()
            .iter()
            .map(|s| model.index_of(s.name).map_or(s.default, |i| params[i]))
            .collect();
        base.push(params[model.len()]);
        let mut cand = Candidate::unscreened(e.name());
        score(
            problem, e, &me, &mut base, misfit, baseline, opts, &mut cand,
        );
        out.push((cand, me, base));
    }
    // The nonlinear screen: each effect's own parameters fitted alone.
    // The score linearises effects that are strongly nonlinear (a swing
    // mass's peak moves with its parameters), so the ranking for the refits
    // comes from a small GA over each candidate's own parameters with the
    // fitted ones held: the squared error it removes, in noise variances.
    let ssr0 = baseline.r0.norm_squared();
    out.into_iter()
        .enumerate()
        .map(|(c, (mut candidate, me, base))| {
            let start = own_parameters(problem, &me, &base, opts.seed.wrapping_add(c as u64), opts);
            candidate.screen_gain = start
                .as_ref()
                .map_or(0.0, |(_, ssr)| (ssr0 - ssr) / baseline.sigma2);
            Screened {
                candidate,
                model: Some(me),
                start,
            }
        })
        .collect()
}

/// The score statistic of effect `e` (extended model `me`) from its neutral
/// value, written into `cand` with the explanation; `base` gets the probe
/// value of the effect's switch parameter. Effects without a neutral value
/// are not scored.
#[allow(clippy::too_many_arguments)]
fn score(
    problem: &FitProblem,
    e: &Arc<dyn Effect>,
    me: &Model,
    base: &mut [f64],
    misfit: &Misfit,
    baseline: &Baseline,
    opts: &DiagnoseOptions,
    cand: &mut Candidate,
) {
    let Some(k) = e.params().iter().position(|s| s.neutral.is_some()) else {
        return;
    };
    let spec = &e.params()[k];
    let (neutral, probe) = probe_values(spec);
    let Ok(ik) = me.index_of(spec.name) else {
        return;
    };
    let mut pn = base.to_vec();
    pn[ik] = neutral;
    let mut pp = base.to_vec();
    pp[ik] = probe;
    base[ik] = probe;
    let Ok(pe) = problem.with_model(me.clone(), pn.clone(), &[spec.name]) else {
        return;
    };
    let rn = DVector::from_vec(pe.evaluate(&pn).residuals);
    let rp = DVector::from_vec(pe.evaluate(&pp).residuals);
    let g = (rp - &rn) / (probe - neutral);
    let gt = match &baseline.pinv {
        Some(pi) => &g - baseline.jac * (pi * &g),
        None => g.clone(),
    };
    let score = score_statistic(&gt, &rn, baseline.sigma2);
    cand.score = score;
    cand.score_p = stats::chi2_sf(score, 1.0);
    cand.explanation = explain(
        problem,
        e.as_ref(),
        &gt,
        &rn,
        &misfit.phases,
        &misfit.peaks,
        opts,
    );
}

/// The score statistic (gᵀr)² / (σ² gᵀg) of a sensitivity `g` (projected
/// off the fitted directions) against the residual `r` with noise variance
/// `sigma2`: χ²(1) when the effect is not missing; 0 for a sensitivity of
/// zero. Two-sided: the secant is a linearisation of an often nonlinear
/// effect, and the other fitted parameters move with it in the refit, so a
/// sensitivity of the "wrong" sign can still mean the effect is missing:
/// the refit decides.
fn score_statistic(g: &DVector<f64>, r: &DVector<f64>, sigma2: f64) -> f64 {
    let gg = g.norm_squared();
    if gg > 0.0 {
        g.dot(r).powi(2) / (sigma2 * gg)
    } else {
        0.0
    }
}

/// The switch parameter's neutral value and the probe the score's secant
/// steps to: a tenth of its typical range from neutral, both within its
/// bounds.
fn probe_values(spec: &ParamSpec) -> (f64, f64) {
    let neutral = spec.neutral.unwrap_or(spec.default);
    let span = spec.typical.1 - spec.typical.0;
    (
        neutral.clamp(spec.lower, spec.upper),
        (neutral + 0.1 * span).clamp(spec.lower, spec.upper),
    )
}

/// The screen's GA: 24 individuals, at most 12 generations, stopped after 6
/// without gain (at most 312 evaluations a candidate, against the fit's
/// 100 × 40), with the fit's other settings.
fn screen_ga(fit: &ga::GaSettings) -> ga::GaSettings {
    ga::GaSettings {
        population: 24,
        generations: 12,
        stall_generations: 6,
        ..*fit
    }
}

/// A small GA over the effect's own parameters of `me`, from `base` with
/// every other parameter held: the best point (all parameters) and its cost
/// at the fit's tolerances.
fn own_parameters(
    problem: &FitProblem,
    me: &Model,
    base: &[f64],
    seed: u64,
    opts: &DiagnoseOptions,
) -> Option<(Vec<f64>, f64)> {
    let e_params = super::added_params(problem.model(), me);
    let sub = problem
        .with_model(me.clone(), base.to_vec(), &e_params)
        .ok()?;
    let settings = screen_ga(&opts.fit.ga);
    let start_genes = sub.genes_from_search(&sub.search_from_params(base));
    let out = ga::run(&sub, &settings, seed, Some(&start_genes), &|_, _| {});
    let best = &out.population[0];
    let start = sub.params_from_search(&sub.search_from_genes(&best.genes));
    // The GA ranks with coarse tolerances: re-evaluate at the fit's.
    let ssr = sub.evaluate(&start).cost();
    Some((start, ssr))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::{record, Recording};

    /// The screen of the leg damper on a spring–mass fit (k free) of a
    /// record made with a damper of `b` N s/m (1 kHz, 1% BW of noise).
    fn damper_screen(b: f64) -> (Candidate, f64) {
        let damper = takeoff_model::Registry::builtin()
            .get("leg-damping")
            .unwrap();
        let spring = Model::preset("spring-mass").unwrap();
        let truth_model = spring.with_effect(damper.clone()).unwrap();
        let mut truth = truth_model.defaults();
        truth[truth_model.index_of("b").unwrap()] = b;
        let trial = record(&truth_model, &truth, &Recording::new(8)).unwrap();
        let m = trial.measurement(truth[0], "damper");
        let start = spring.defaults();
        let problem =
            FitProblem::new(spring, start, &["k"], m, crate::ProblemSettings::DEFAULT).unwrap();
        let opts = DiagnoseOptions::new(8);
        let out = crate::fit(&problem, &opts.fit, &|_| {});
        let misfit = Misfit::of(&problem, &out.result, &out.artefacts, &opts);
        let baseline = Baseline::of(&problem, &out.artefacts, &misfit, &opts);
        let ssr0 = baseline.r0.norm_squared() / baseline.sigma2;
        let mut s = screen(
            &problem,
            &out.artefacts,
            &[damper],
            &misfit,
            &baseline,
            &opts,
        );
        assert_eq!(s.len(), 1);
        (s.remove(0).candidate, ssr0)
    }

    #[test]
    fn a_damper_the_record_holds_removes_most_of_its_structure_and_one_it_lacks_little() {
        // Source: recovery of a known truth. With b = 400 N s/m in the
        // record the screen's damper removes most of the squared error
        // (never more than there is: SSR₀/σ² noise variances); without one
        // it removes a few noise variances at most.
        let (with, ssr0) = damper_screen(400.0);
        assert!(
            with.screen_gain > 0.5 * ssr0 && with.screen_gain < ssr0,
            "gain {} of {ssr0}",
            with.screen_gain
        );
        assert!(with.score > 100.0, "score {}", with.score);
        let (without, ssr0) = damper_screen(0.0);
        assert!(
            without.screen_gain > -1e-9 && without.screen_gain < 20.0,
            "gain {} of {ssr0}",
            without.screen_gain
        );
    }

    #[test]
    fn the_score_is_the_squared_projection_in_noise_variances() {
        // By hand: g = (1, 2), r = (3, 1): gᵀr = 5, gᵀg = 5, so
        // 25 / (0.5 × 5) = 10 with σ² = 0.5; the sign of g does not matter;
        // a zero sensitivity scores 0.
        let g = DVector::from_vec(vec![1.0, 2.0]);
        let r = DVector::from_vec(vec![3.0, 1.0]);
        assert!((score_statistic(&g, &r, 0.5) - 10.0).abs() < 1e-12);
        assert!((score_statistic(&(-&g), &r, 0.5) - 10.0).abs() < 1e-12);
        assert_eq!(score_statistic(&DVector::zeros(2), &r, 0.5), 0.0);
    }

    #[test]
    fn the_probe_is_a_tenth_of_the_typical_range_from_neutral_within_the_bounds() {
        // Source: the rule in `probe_values`, by hand. A switch parameter
        // neutral at 0 with a typical range 2–6 (span 4) is probed at 0.4;
        // neutral at 1 within bounds 0–1.2, at 1.2 (1.4 clamped); a neutral
        // value outside the bounds is clamped too.
        let spec = |neutral: Option<f64>, typical: (f64, f64), lower: f64, upper: f64| ParamSpec {
            name: "s",
            unit: "1",
            description: "a switch",
            default: 3.0,
            default_source: "test",
            lower,
            upper,
            typical,
            scale: takeoff_model::Scale::Linear,
            neutral,
        };
        assert_eq!(
            probe_values(&spec(Some(0.0), (2.0, 6.0), 0.0, 10.0)),
            (0.0, 0.4)
        );
        assert_eq!(
            probe_values(&spec(Some(1.0), (2.0, 6.0), 0.0, 1.2)),
            (1.0, 1.2)
        );
        assert_eq!(
            probe_values(&spec(Some(-1.0), (2.0, 6.0), 0.0, 10.0)),
            (0.0, 0.0)
        );
        // Without a neutral value, from the default (3 + 0.4).
        let (n, p) = probe_values(&spec(None, (2.0, 6.0), 0.0, 10.0));
        assert_eq!(n, 3.0);
        assert!((p - 3.4).abs() < 1e-12, "{p}");
        // Every built-in effect's switch: its probe lies a tenth of its
        // typical span from neutral, unless a bound stops it.
        let reg = takeoff_model::Registry::builtin();
        for name in reg.names() {
            let e = reg.get(name).unwrap();
            let Some(s) = e.params().iter().find(|s| s.neutral.is_some()) else {
                continue;
            };
            let (n, p) = probe_values(s);
            let want = (s.neutral.unwrap() + 0.1 * (s.typical.1 - s.typical.0)).min(s.upper);
            assert!(
                (p - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{name}: {p} vs {want}"
            );
            assert!(p != n, "{name}: the probe must move the switch");
        }
    }

    #[test]
    fn the_screen_s_ga_is_small_and_keeps_the_fit_s_other_settings() {
        // 24 × (12 + 1) = 312 evaluations at most, the cost docs/performance.md
        // counts per candidate.
        let fit = ga::GaSettings {
            crossover_probability: 0.61,
            ..ga::GaSettings::DEFAULT
        };
        let s = screen_ga(&fit);
        assert_eq!(
            (s.population, s.generations, s.stall_generations),
            (24, 12, 6)
        );
        assert_eq!(s.crossover_probability, 0.61);
        assert_eq!(s.rtol, fit.rtol);
    }
}
