//! Fitting a trial, diagnosing the fit, walking a ladder, and the documents of each.

use crate::model::ModelSpec;
use crate::options::{
    DiagnoseOptions, FitOptions, LadderOptions, ReadSettings, DEFAULT_LADDER_FROM, DEFAULT_MODEL,
};
use crate::trial::{censoring, Trial};
use crate::{fit_progress, report, watched, Monitor, Progress};
use std::path::Path;
use takeoff_fit::diagnose::{candidates_for, Diagnosis};
use takeoff_fit::ladder::Rung;
use takeoff_fit::touchdown_check::{CheckOptions, Given, TouchdownCheck};
use takeoff_fit::{FitArtefacts, FitError, FitOutcome, FitProblem, FitResult, ProblemSettings};
use takeoff_model::{Registry, SimSettings};
use takeoff_report::document::{
    DiagnosisDocument, FitDocument, LadderDocument, PhaseRule, Sequence,
};

/// The fitting problem of `spec`'s model (`default` when it names none) on `trial`, with
/// the trial's touch-down state and `set` values.
pub fn problem_for(
    trial: &Trial,
    spec: &ModelSpec,
    default: &str,
    opts: &FitOptions,
) -> anyhow::Result<FitProblem> {
    let r = spec.resolve(default, &trial.touchdown_params(), &trial.sets)?;
    let free = opts.free_names(&r.model)?;
    let free_refs: Vec<&str> = free.iter().map(String::as_str).collect();
    FitProblem::new(
        r.model,
        r.params,
        &free_refs,
        trial.measurement.clone(),
        ProblemSettings {
            weights: opts.weights()?,
            margin_s: opts.margin_s,
            simulation: SimSettings {
                takeoff: opts.takeoff,
                ..SimSettings::DEFAULT
            },
        },
    )
    .map(|p| p.with_censoring(censoring(&trial.loaded)))
    .map_err(with_flag_hint)
}

/// The fit crate's error, with the option that fixes it where there is one.
fn with_flag_hint(e: FitError) -> anyhow::Error {
    match e {
        FitError::NothingFree => {
            anyhow::anyhow!("{e}: name at least one with --free (for example --free k,eps)")
        }
        e => e.into(),
    }
}

/// A fitted trial: the trial as read, its problem and the result.
pub struct Fitted {
    /// The trial.
    pub trial: Trial,
    /// The problem.
    pub problem: FitProblem,
    /// The result.
    pub result: FitResult,
    /// What the fit computed at its optimum (for the diagnosis and the curves).
    pub artefacts: FitArtefacts,
    /// How its touch-down state is checked against the record.
    pub touchdown_opts: CheckOptions,
    /// Set when the nested fit kept the refinement from a smaller model's optimum
    /// because the fit ended above it (`takeoff_fit::nested`).
    pub nested_note: Option<String>,
}

impl Fitted {
    /// The trial as loaded.
    pub fn loaded(&self) -> &takeoff_io::LoadedTrial {
        &self.trial.loaded
    }

    /// The fit document (`takeoff fit --out`).
    pub fn document(&self) -> FitDocument {
        FitDocument::new(
            self.result.clone(),
            self.trial.path.display().to_string(),
            self.trial.read_options_json(),
            self.trial.contact_record(),
        )
    }

    /// The touch-down check of the fit (the model-free estimates of
    /// `takeoff_fit::touchdown_check`), with the values as read (sidecar, C3D, `set`),
    /// also where the fit frees them.
    pub fn touchdown_check(&self) -> TouchdownCheck {
        let td = &self.loaded().touchdown;
        let given = Given {
            vx_m_s: td.velocity_m_s[0],
            vy_m_s: td.velocity_m_s[1],
            leg_length_m: td.leg_length_m,
            angle_of_attack_deg: td.angle_of_attack_deg,
        };
        takeoff_fit::touchdown_check::check(
            self.problem.measurement(),
            &given,
            &self.touchdown_opts,
        )
    }

    /// The measured and model forces of the fit over the compared samples
    /// ([`crate::curves`]).
    pub fn curves(&self) -> crate::Curves {
        crate::Curves::of_fit(&self.problem, &self.result, &self.artefacts)
            .at_touchdown(self.loaded().contact.touchdown_s)
    }
}

/// Fits `opts.model` (default two-mass) to a trial read once; profiles the parameters
/// of `opts.profile`.
pub fn fit(trial: Trial, opts: &FitOptions, monitor: &dyn Monitor) -> anyhow::Result<Fitted> {
    watched(monitor, || {
        let mut f = fit_unwatched(trial, &opts.model, opts, monitor)?;
        profile(&mut f, opts, monitor)?;
        Ok(f)
    })
}

/// Reads `path` with `settings` and fits it ([`fit`]).
pub fn fit_trial(
    path: &Path,
    settings: &ReadSettings,
    opts: &FitOptions,
    monitor: &dyn Monitor,
) -> anyhow::Result<Fitted> {
    opts.check_limits()?;
    let trial = Trial::read(path, settings)?;
    fit(trial, opts, monitor)
}

/// [`fit`] of `spec`'s model without its profiles, inside a [`watched`] call.
fn fit_unwatched(
    trial: Trial,
    spec: &ModelSpec,
    opts: &FitOptions,
    monitor: &dyn Monitor,
) -> anyhow::Result<Fitted> {
    let options = opts.fit_options()?;
    let touchdown_opts = opts.touchdown_check()?;
    let problem = problem_for(&trial, spec, DEFAULT_MODEL, opts)?;
    // Nested never worse: a model that contains smaller presets is fitted through them,
    // each optimum a warm start of the next (takeoff_fit::nested).
    let nested = takeoff_fit::nested::fit_nested(&problem, &options, &fit_progress(monitor));
    let nested_note = nested.note;
    let FitOutcome {
        mut result,
        artefacts,
    } = nested.outcome;
    result.label_sources(|name| trial.source_of(name));
    never_converged_without_a_cost(&mut result);
    Ok(Fitted {
        trial,
        problem,
        result,
        artefacts,
        touchdown_opts,
        nested_note,
    })
}

/// The profile likelihoods of `opts.profile` into `f.result`.
fn profile(f: &mut Fitted, opts: &FitOptions, monitor: &dyn Monitor) -> anyhow::Result<()> {
    if opts.profile.is_empty() {
        return Ok(());
    }
    if opts.profile_points == 0 {
        anyhow::bail!(
            "--profile-points 0: give at least 1 (the default is {})",
            takeoff_fit::profile::ProfileOptions::DEFAULT.points
        );
    }
    let names: Vec<&str> = opts
        .profile
        .iter()
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .collect();
    let popts = takeoff_fit::profile::ProfileOptions {
        points: opts.profile_points,
        ..takeoff_fit::profile::ProfileOptions::DEFAULT
    };
    takeoff_fit::profile::profile_into(
        &f.problem,
        &mut f.result,
        &f.artefacts,
        &names,
        &popts,
        &|name, done, of| report(monitor, Progress::Profile { name, done, of }),
    )?;
    Ok(())
}

/// A result whose cost is not finite (a force the model cannot follow, such as a cell
/// of 1e308) is never "converged": its termination says why.
pub fn never_converged_without_a_cost(r: &mut FitResult) {
    if !r.rmse_n.is_finite() {
        r.converged = false;
        if r.termination.converged() {
            r.termination = takeoff_fit::Termination::Numerical(NO_COST.into());
        }
    }
}

/// Why a fit without a finite cost failed, as its termination and the messages say it.
pub const NO_COST: &str = "the cost is not finite: the measured or the model's forces hold \
     values no force plate measures (check the trial for huge or missing values)";

/// A diagnosed fit.
pub struct Diagnosed {
    /// The fit diagnosed.
    pub fitted: Fitted,
    /// The diagnosis.
    pub diagnosis: Diagnosis,
    /// The options it was diagnosed with.
    pub options: takeoff_fit::diagnose::DiagnoseOptions,
}

impl Diagnosed {
    /// The diagnosis document (`takeoff diagnose --out`).
    pub fn document(&self) -> DiagnosisDocument {
        DiagnosisDocument::new(
            self.diagnosis.clone(),
            PhaseRule::of(&self.options),
            self.fitted.document(),
        )
    }
}

/// Fits `opts.fit.model` (default two-mass) to `trial`, then diagnoses the fit against
/// every built-in effect it lacks.
pub fn diagnose(
    trial: Trial,
    opts: &DiagnoseOptions,
    monitor: &dyn Monitor,
) -> anyhow::Result<Diagnosed> {
    opts.check_limits()?;
    watched(monitor, || {
        let fitted = fit_unwatched(trial, &opts.fit.model, &opts.fit, monitor)?;
        diagnose_fitted(fitted, opts, monitor)
    })
}

/// Diagnoses a fit already made (`demo` diagnoses its fit).
pub fn diagnose_fitted(
    fitted: Fitted,
    opts: &DiagnoseOptions,
    monitor: &dyn Monitor,
) -> anyhow::Result<Diagnosed> {
    watched(monitor, || {
        report(monitor, Progress::Stage("diagnosis"));
        let options = opts.fit.diagnose_options(opts.refit)?;
        let cands = candidates_for(fitted.problem.model(), &Registry::builtin());
        let diagnosis = takeoff_fit::diagnose::diagnose(
            &fitted.problem,
            &fitted.result,
            &fitted.artefacts,
            &cands,
            &options,
            &fit_progress(monitor),
        );
        Ok(Diagnosed {
            fitted,
            diagnosis,
            options,
        })
    })
}

/// A ladder walked on a trial.
pub struct Laddered {
    /// The trial.
    pub trial: Trial,
    /// The problem of the first rung (its measurement is every rung's).
    pub problem: FitProblem,
    /// Which ladder.
    pub sequence: Sequence,
    /// The rungs, first to last.
    pub rungs: Vec<Rung>,
}

impl Laddered {
    /// The ladder document (`takeoff ladder --out`).
    pub fn document(&self) -> LadderDocument {
        LadderDocument::new(
            self.trial.path.display().to_string(),
            self.sequence,
            self.trial.read_options_json(),
            self.trial.contact_record(),
            self.rungs.clone(),
        )
    }

    /// The measured and model forces of every rung ([`crate::curves`]), each rung's
    /// model simulated again from its fitted parameters.
    pub fn curves(&self) -> anyhow::Result<crate::Curves> {
        Ok(crate::Curves::of_ladder(&self.problem, &self.rungs)?
            .at_touchdown(self.trial.loaded.contact.touchdown_s))
    }
}

/// Walks a ladder on `trial` from `opts.from` (default spring-mass; any model spec): each
/// rung adds the best significant candidate of the diagnosis and refits, until nothing
/// significant is left; the paper's fixed ladder with `opts.paper`.
pub fn ladder(
    trial: Trial,
    opts: &LadderOptions,
    monitor: &dyn Monitor,
) -> anyhow::Result<Laddered> {
    opts.check_limits()?;
    watched(monitor, || {
        report(monitor, Progress::Stage("ladder"));
        let problem = problem_for(&trial, &opts.from, DEFAULT_LADDER_FROM, &opts.fit)?;
        let mut fo = opts.fit.fit_options()?;
        fo.bootstrap = 0;
        let mut dopts = takeoff_fit::diagnose::DiagnoseOptions::new(opts.fit.seed);
        dopts.fit = fo.clone();
        dopts.touchdown = opts.fit.touchdown_check()?;
        let progress = fit_progress(monitor);
        let mut rungs = if opts.paper {
            let td = &problem.base()[..takeoff_model::TOUCHDOWN_LEN];
            takeoff_fit::ladder::paper_ladder(&problem, td, &fo, &dopts, &progress)?
        } else {
            let cands = candidates_for(problem.model(), &Registry::builtin());
            takeoff_fit::ladder::ladder(&problem, &cands, &fo, &dopts, opts.max_added, &progress)?
        };
        for r in rungs.iter_mut() {
            r.fit.label_sources(|name| trial.source_of(name));
        }
        Ok(Laddered {
            trial,
            problem,
            sequence: if opts.paper {
                Sequence::Paper
            } else {
                Sequence::Automatic
            },
            rungs,
        })
    })
}
