//! A trial read once and fitted: what `fit`, `batch`, `diagnose`, `ladder`
//! and `demo` share, and the result documents they write from it.
//!
//! Each command reads its trial once ([`read_input`]) and sets up every
//! problem it fits from that one reading ([`problem_for`]); `--set` is
//! parsed once, there. [`reads_on_this_thread`] counts the readings, so a
//! test can hold a command to one.

use super::fit_args::FitArgs;
use super::model_args::{parse_sets, ModelArgs};
use super::output::fmt_sig;
use super::trial_input;
use super::Status;
use std::cell::Cell;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use takeoff_fit::diagnose::{DiagnoseOptions, Diagnosis};
use takeoff_fit::ladder::Rung;
use takeoff_fit::touchdown_check::{CheckOptions, Given, TouchdownCheck};
use takeoff_fit::{
    FitArtefacts, FitError, FitOutcome, FitProblem, FitProgress, FitResult, Measurement,
    ParamSource, ProblemSettings,
};
use takeoff_io::{LoadedTrial, ValueSource};
use takeoff_model::SimSettings;
use takeoff_report::document::{
    ContactRecord, DiagnosisDocument, FitDocument, LadderDocument, PhaseRule, Sequence,
};

thread_local! {
    /// Trials read by [`read_input`] on this thread.
    static READS: Cell<usize> = const { Cell::new(0) };
}

/// How many trials [`read_input`] has read on this thread (the commands read
/// on the thread that runs them; `batch` reads one per jump on its pool).
#[cfg(test)]
pub fn reads_on_this_thread() -> usize {
    READS.with(Cell::get)
}

/// A trial read once, with what it was read with.
pub struct TrialInput {
    /// The trial file as given.
    pub path: PathBuf,
    /// The trial, its contact, its touch-down state and the options it was
    /// read with.
    pub loaded: LoadedTrial,
    /// Its measurement on the touch-down time base ([`trial_input::measurement`]).
    pub measurement: Measurement,
    /// The `--set` values, parsed once.
    pub sets: Vec<(String, f64)>,
}

impl TrialInput {
    /// Prints the trial's warnings (clipping, a reversed horizontal axis) as
    /// notes, and what the recording shows of its plate (zero-thresholding).
    pub fn note_warnings(&self, ctx: &super::Context) {
        for w in &self.loaded.trial.warnings {
            ctx.note(format!("warning: {w}"));
        }
        if let Some(z) = &self.loaded.zero_threshold {
            ctx.note(trial_input::zero_threshold_note(z));
        }
    }

    /// The options the trial was read with, as a document records them
    /// (`read_options`), so that `takeoff report` reads the same forces again.
    pub fn read_options_json(&self) -> serde_json::Value {
        serde_json::to_value(&self.loaded.options).expect("read options serialise")
    }
}

/// Reads `path` once: the file, its metadata merged with `extra_meta` (a
/// manifest's row) and the touch-down values of `--set`, its contact.
pub fn read_input(
    path: &Path,
    set: &[String],
    fit_args: &FitArgs,
    extra_meta: &takeoff_io::TrialMeta,
) -> anyhow::Result<TrialInput> {
    let sets = parse_sets(set)?;
    super::output::check_looks_like_a_table(path)?;
    if let Some(plate) = fit_args.plate {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if matches!(ext.as_str(), "csv" | "tsv" | "txt") {
            anyhow::bail!(
                "--plate {plate}: {} is a text trial, which holds the forces of one plate; \
                 drop --plate (it chooses a plate of a C3D or OpenSim .mot/.sto file)",
                path.display()
            );
        }
    }
    let options = trial_input::read_options(fit_args, &sets, extra_meta)?;
    READS.with(|r| r.set(r.get() + 1));
    let loaded = takeoff_io::read_trial(path, &options)?;
    let measurement = trial_input::measurement(&loaded);
    Ok(TrialInput {
        path: path.to_path_buf(),
        loaded,
        measurement,
        sets,
    })
}

/// The fitting problem of `model_args`'s model (`default` when it names
/// none) on a trial read by [`read_input`], with the trial's `--set` values.
pub fn problem_for(
    trial: &TrialInput,
    model_args: &ModelArgs,
    default: &str,
    fit_args: &FitArgs,
) -> anyhow::Result<FitProblem> {
    let touchdown = trial_input::touchdown_params(&trial.loaded.touchdown);
    let r = model_args.resolve_parsed(default, &touchdown, &trial.sets)?;
    let free = fit_args.free_names(&r.model)?;
    let free_refs: Vec<&str> = free.iter().map(String::as_str).collect();
    FitProblem::new(
        r.model,
        r.params,
        &free_refs,
        trial.measurement.clone(),
        ProblemSettings {
            weights: fit_args.weights()?,
            margin_s: fit_args.margin,
            simulation: SimSettings::DEFAULT,
        },
    )
    .map(|p| p.with_censoring(trial_input::censoring(&trial.loaded)))
    .map_err(with_flag_hint)
}

/// The fit crate's error, with the flag that fixes it where there is one.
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
    pub trial: TrialInput,
    /// The problem.
    pub problem: FitProblem,
    /// The result.
    pub result: FitResult,
    /// What the fit computed at its optimum (for the diagnosis).
    pub artefacts: FitArtefacts,
    /// How its touch-down state is checked against the record.
    pub touchdown_opts: CheckOptions,
    /// Set when the nested fit kept the refinement from a smaller model's
    /// optimum because the fit ended above it (`takeoff_fit::nested`).
    pub nested_note: Option<String>,
}

impl Fitted {
    /// The trial as loaded.
    pub fn loaded(&self) -> &LoadedTrial {
        &self.trial.loaded
    }
}

/// Fits `model_args`'s model (default two-mass) to a trial read once.
pub fn fit_input(
    trial: TrialInput,
    model_args: &ModelArgs,
    fit_args: &FitArgs,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> anyhow::Result<Fitted> {
    let options = fit_args.options()?;
    let touchdown_opts = fit_args.touchdown_check()?;
    let problem = problem_for(&trial, model_args, "two-mass", fit_args)?;
    // Nested never worse: a model that contains smaller presets is fitted
    // through them, each optimum a warm start of the next (takeoff_fit::nested).
    let nested = takeoff_fit::nested::fit_nested(&problem, &options, progress);
    let nested_note = nested.note;
    let FitOutcome {
        mut result,
        artefacts,
    } = nested.outcome;
    result.label_sources(|name| source_of(&trial, name));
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

/// Where the fixed value of parameter `name` came from on `trial`: the
/// touch-down values as read (sidecar, C3D, `--set` or a manifest row), an
/// effect parameter given with `--set`; `None` (the default) otherwise.
pub fn source_of(trial: &TrialInput, name: &str) -> Option<ParamSource> {
    if let Some(s) = trial.loaded.sources.of(name) {
        return Some(match s {
            ValueSource::Sidecar => ParamSource::Sidecar,
            ValueSource::C3d => ParamSource::C3d,
            ValueSource::Set => ParamSource::Set,
        });
    }
    trial
        .sets
        .iter()
        .any(|(n, _)| n == name)
        .then_some(ParamSource::Set)
}

/// The touch-down check of a fit without a diagnosis (the model-free
/// estimates of `takeoff_fit::touchdown_check`).
pub fn touchdown_check(f: &Fitted, opts: &CheckOptions) -> TouchdownCheck {
    // The values as read (sidecar, C3D, --set), also where the fit frees them.
    let td = &f.loaded().touchdown;
    let given = Given {
        vx_m_s: td.velocity_m_s[0],
        vy_m_s: td.velocity_m_s[1],
        leg_length_m: td.leg_length_m,
        angle_of_attack_deg: td.angle_of_attack_deg,
    };
    takeoff_fit::touchdown_check::check(f.problem.measurement(), &given, opts)
}

/// The touch-down state for people: each value with its source, the
/// estimates from the record beside the given angle and vy, the warnings,
/// what the plate cannot tell, and the free parameters.
pub fn describe_touchdown(f: &Fitted, check: Option<&TouchdownCheck>) -> String {
    let mut o = String::new();
    let p = &f.result.parameters;
    let src = |n: &str| {
        p.get(n)
            .and_then(|r| r.source)
            .map_or("-", ParamSource::as_str)
    };
    let val = |n: &str| p.value(n).unwrap_or(f64::NAN);
    let _ = writeln!(
        o,
        "  touch-down state: mass {} kg ({}), vx {:.2} m/s ({}), vy {:+.2} m/s ({}), leg length {:.3} m ({}), angle of attack {:.1} deg ({})",
        fmt_sig(val("mass_kg")),
        src("mass_kg"),
        val("vx_m_s"),
        src("vx_m_s"),
        val("vy_m_s"),
        src("vy_m_s"),
        val("leg_length_m"),
        src("leg_length_m"),
        val("angle_of_attack_deg"),
        src("angle_of_attack_deg"),
    );
    if let Some(c) = check {
        for (q, label, unit, digits) in [
            ("angle_of_attack_deg", "angle of attack", "deg", 1usize),
            ("vy_m_s", "vy", "m/s", 2),
        ] {
            let given = if q == "vy_m_s" {
                c.sidecar.vy_m_s
            } else {
                c.sidecar.angle_of_attack_deg
            };
            let mut line = format!(
                "    {label}: given {:.*} {unit} ({})",
                digits,
                given.unwrap_or(f64::NAN),
                f.loaded().sources.of(q).map_or("-", ValueSource::as_str)
            );
            for e in c.estimates.iter().filter(|e| e.quantity == q) {
                line += &format!(
                    "; {} {:.*} {unit}{}",
                    e.method,
                    digits,
                    e.value,
                    if e.used {
                        if e.agrees {
                            ""
                        } else {
                            " (disagrees)"
                        }
                    } else {
                        " (assumption not met: not used)"
                    }
                );
            }
            let _ = writeln!(o, "{line}");
        }
        let _ = writeln!(
            o,
            "    touch-down check: {} (tolerance {} deg, {} m/s)",
            if c.consistent {
                "consistent"
            } else {
                "INCONSISTENT"
            },
            c.tolerance.angle_of_attack_deg,
            c.tolerance.vy_m_s
        );
        for w in &c.warnings {
            let _ = writeln!(o, "    warning: {w}");
        }
        if !c.cannot_tell.is_empty() {
            let _ = writeln!(
                o,
                "    a force plate alone cannot tell {}",
                c.cannot_tell.join("; nor ")
            );
        }
    }
    let _ = writeln!(o, "  free: {}", f.result.free.join(", "));
    o
}

/// Reads, sets up and fits one trial (fit, batch, diagnose).
pub fn fit_trial(
    path: &Path,
    model_args: &ModelArgs,
    fit_args: &FitArgs,
    extra_meta: &takeoff_io::TrialMeta,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> anyhow::Result<Fitted> {
    let trial = read_input(path, &model_args.set, fit_args, extra_meta)?;
    fit_input(trial, model_args, fit_args, progress)
}

/// A result whose cost is not finite (a force the model cannot follow, such
/// as a cell of 1e308) is never "converged": its termination says why.
pub fn never_converged_without_a_cost(r: &mut FitResult) {
    if !r.rmse_n.is_finite() {
        r.converged = false;
        if r.termination.converged() {
            r.termination = takeoff_fit::Termination::Numerical(NO_COST.into());
        }
    }
}

/// Why a fit without a finite cost failed, as its termination and the
/// messages say it.
pub const NO_COST: &str = "the cost is not finite: the measured or the model's forces hold \
     values no force plate measures (check the trial for huge or missing values)";

/// [`status_of`], and the reason on stderr when it is not 0.
pub fn status_explained(r: &FitResult) -> Status {
    let s = status_of(r);
    match s {
        Status::Failed => super::explain(format!(
            "error: the fit produced no result: {NO_COST}; RMSE {}",
            r.rmse_n
        )),
        Status::NotConverged => super::explain(format!(
            "warning: the fit did not converge ({}): its best point is reported; \
             try more --generations, a larger --population or --patience",
            r.termination
        )),
        _ => {}
    }
    s
}

/// The exit status a fit result deserves: not converged (exit 3) when the
/// best refinement did not converge; a best minimum reached by one start
/// only (`converged` false, `status` says so) is a warning, not exit 3.
pub fn status_of(r: &FitResult) -> Status {
    if !r.rmse_n.is_finite() {
        Status::Failed
    } else if r.termination.converged() {
        Status::Ok
    } else {
        Status::NotConverged
    }
}

/// The contact of a trial as a document records it.
pub fn contact_record(c: &takeoff_io::Contact) -> ContactRecord {
    ContactRecord {
        touchdown_s: c.touchdown_s,
        takeoff_s: c.takeoff_s,
        contact_time_s: c.contact_time_s(),
        threshold_on_n: c.threshold_on_n,
        threshold_off_n: c.threshold_off_n,
        baseline_n: c.baseline_n,
        noise_sd_n: c.noise_sd_n,
    }
}

/// The fit document of a fitted trial.
pub fn fit_document(f: &Fitted) -> FitDocument {
    FitDocument::new(
        f.result.clone(),
        f.loaded().trial.path.display().to_string(),
        f.trial.read_options_json(),
        contact_record(&f.loaded().contact),
    )
}

/// The diagnosis document of a fitted trial, diagnosed with `opts`.
pub fn diagnosis_document(f: &Fitted, d: &Diagnosis, opts: &DiagnoseOptions) -> DiagnosisDocument {
    DiagnosisDocument::new(d.clone(), PhaseRule::of(opts), fit_document(f))
}

/// The ladder document of rungs fitted to a trial.
pub fn ladder_document(trial: &TrialInput, sequence: Sequence, rungs: Vec<Rung>) -> LadderDocument {
    LadderDocument::new(
        trial.path.display().to_string(),
        sequence,
        trial.read_options_json(),
        contact_record(&trial.loaded.contact),
        rungs,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{run, Cli};
    use clap::Parser as _;

    /// Runs `takeoff -q ARGS…` in this thread; returns the trials it read.
    fn reads_of(args: &[&str]) -> usize {
        let before = reads_on_this_thread();
        let cli = Cli::try_parse_from(["takeoff", "-q"].iter().chain(args)).unwrap();
        let status = run(cli).unwrap();
        assert_eq!(status, Status::Ok, "{args:?}");
        reads_on_this_thread() - before
    }

    fn fixture(name: &str) -> String {
        format!("{}/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
    }

    // Before issue 11 the demo read its trial three times (fit, ladder,
    // report) and `ladder --report` twice (ladder, report).
    #[test]
    fn the_demo_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("demo");
        assert_eq!(reads_of(&["demo", "--out", out.to_str().unwrap()]), 1);
    }

    #[test]
    fn ladder_with_a_report_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let report = dir.path().join("R");
        let trial = fixture("hidden/paper-ladder.csv");
        let args = [
            "ladder",
            &trial,
            "--paper",
            "--report",
            report.to_str().unwrap(),
        ];
        assert_eq!(reads_of(&args), 1);
        assert!(report.join("grf.svg").is_file());
    }

    #[test]
    fn diagnose_with_a_report_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let report = dir.path().join("R");
        let trial = fixture("hidden/leg-damping.csv");
        let args = [
            "diagnose",
            &trial,
            "--model",
            "spring-mass",
            "--report",
            report.to_str().unwrap(),
        ];
        assert_eq!(reads_of(&args), 1);
    }
}
