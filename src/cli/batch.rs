//! `takeoff batch`: fit every jump of a squad manifest in parallel.

use super::fit_args::FitArgs;
use super::fitted::{fit_document, fit_trial, status_of, Fitted};
use super::model_args::ModelArgs;
use super::output::write_file;
use super::{Context, Status};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use takeoff_fit::FitResult;
use takeoff_report::document::{BatchDocument, BatchJump, Document, Provenance};
use takeoff_report::{FitData, JumpData, Measured, SquadData};

pub const EXAMPLES: &str = "\
Examples:
  takeoff batch fixtures/squad/manifest.csv --model two-mass --out squad-fits/
  takeoff batch manifest.csv --out fits/ --jobs 2 --seed 7
  takeoff batch manifest.csv --out fits/ --resume      # finish an interrupted batch
  takeoff table1 squad-fits/
  takeoff batch fixtures/squad/manifest.csv --out squad-fits/ --report squad-report/

Writes DIR/<trial>.json per jump, DIR/summary.csv and DIR/summary.json. A jump that fails is reported
with its reason and the others go on. Exit status: 0 all fitted, 3 some fits did not
converge, 1 some jumps failed, 2 bad input.";

/// Options of `batch`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The squad manifest: trial, file, mass_kg, vx_m_s, vy_m_s, leg_length_m, angle_of_attack_deg.
    pub manifest: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub fit: FitArgs,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Jumps fitted at the same time (default: one per core).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Keep the results already in DIR (from an interrupted run) and fit the rest.
    #[arg(long)]
    pub resume: bool,
    /// Refit and replace results already in DIR.
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Also write a report (Table 1 beside the squad, every jump's Fy) into
    /// this folder; an earlier report there is replaced with --force or --resume.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

/// How one jump ended.
struct JumpOutcome {
    trial: String,
    status: &'static str,
    message: String,
    result: Option<FitResult>,
    /// The fit with its measurement still in memory, for `--report` (a
    /// jump kept from an earlier run has none: its trial was not read).
    drawn: Option<FitData>,
}

/// Refuses a trial name that is not a plain file name: the name becomes
/// `--out/<trial>.json`, so a separator, `..`, an absolute path or an empty
/// name would write outside `--out` (or over summary.json).
fn check_trial_name(manifest: &Path, line: u64, trial: &str) -> anyhow::Result<()> {
    let why = if trial.trim().is_empty() {
        Some("it is empty")
    } else if trial == "." || trial.contains("..") {
        Some("it holds `..` or is `.`")
    } else if trial.contains(['/', '\\']) {
        Some("it holds a path separator")
    } else if trial.chars().any(char::is_control) {
        Some("it holds control characters")
    } else if trial.eq_ignore_ascii_case("summary") {
        Some("summary.json is the batch's own summary")
    } else {
        None
    };
    match why {
        Some(why) => anyhow::bail!(
            "{} line {line}: the trial name `{}` cannot name a result file ({why}); the result \
             is written to --out/<trial>.json, so give a plain file name such as jump01 \
             (letters, digits, `-`, `_`, no `/` and no `..`)",
            manifest.display(),
            super::output::tidy_message(trial)
        ),
        None => Ok(()),
    }
}

/// What decided a jump's result: the trial's and its sidecar's contents,
/// the manifest row, the model, the free list, the seed and every fitting
/// and reading option, and the tool's version ([`Provenance`]).
fn provenance(a: &Args, row: &takeoff_io::ManifestRow) -> Provenance {
    let sha = |b: &[u8]| takeoff_io::sha256_hex(b);
    let file = |p: &Path| match std::fs::read(p) {
        Ok(b) => sha(&b),
        Err(_) => "none".to_string(),
    };
    let sidecar = row.file.with_extension("json");
    let mut parts = std::collections::BTreeMap::new();
    parts.insert("trial".to_string(), file(&row.file));
    parts.insert(
        "sidecar".to_string(),
        if sidecar.is_file() {
            file(&sidecar)
        } else {
            "none".into()
        },
    );
    parts.insert(
        "manifest_row".to_string(),
        sha(format!("{}|{}|{:?}", row.trial, row.file.display(), row.overrides).as_bytes()),
    );
    parts.insert(
        "model".to_string(),
        sha(format!("{:?}", a.model).as_bytes()),
    );
    parts.insert(
        "free".to_string(),
        sha(format!("{:?}", a.fit.free).as_bytes()),
    );
    parts.insert(
        "settings".to_string(),
        sha(format!("{:?}", a.fit).as_bytes()),
    );
    parts.insert(
        "tool_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    let text: String = parts.iter().map(|(k, v)| format!("{k}={v}\n")).collect();
    Provenance {
        key: sha(text.as_bytes()),
        parts,
    }
}

/// An earlier result of a jump, checked against what would decide it now.
enum Earlier {
    /// Complete, and decided by the same inputs and settings: kept.
    Same(Box<FitResult>),
    /// There is none (or it is not a complete fit document): fitted.
    None,
    /// Made from other inputs or settings: refitted, saying why.
    Stale(String),
}

/// The earlier result at `path`, compared with `now`.
fn earlier(path: &Path, now: &Provenance) -> Earlier {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Earlier::None;
    };
    let Ok(Document::Fit(doc)) = Document::from_json(&text) else {
        return Earlier::None;
    };
    match &doc.provenance {
        Some(p) if p.key == now.key => Earlier::Same(Box::new(doc.result)),
        Some(p) => Earlier::Stale(format!(
            "refitted: the earlier result was made with another {}",
            now.changed(p)
                .iter()
                .map(|n| n.replace('_', " "))
                .collect::<Vec<_>>()
                .join(", ")
        )),
        None => Earlier::Stale(
            "refitted: the earlier result records no provenance (an older takeoff wrote it)".into(),
        ),
    }
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    if let Some(dir) = &a.report {
        super::report::check_target(dir, a.force || a.resume)?;
    }
    a.fit.check_limits()?;
    if let Some(jobs) = a.jobs {
        super::limits::count(
            "jobs",
            jobs,
            1,
            256,
            "each job is a thread fitting one jump; more than the cores only waits",
        )?;
        super::limits::memory("jobs", jobs, jobs as f64, 64.0 * 1048576.0, "jobs", |n| {
            format!("give --jobs {} or fewer", n.floor().max(1.0))
        })?;
    }
    let manifest = takeoff_io::read_manifest(&a.manifest)?;
    for row in &manifest.rows {
        check_trial_name(&a.manifest, row.line, &row.trial)?;
    }
    super::output::create_folder(&a.out)?;
    let result_path = |trial: &str| a.out.join(format!("{trial}.json"));
    if !a.resume && !a.force {
        let existing: Vec<String> = manifest
            .rows
            .iter()
            .filter(|r| result_path(&r.trial).exists())
            .map(|r| r.trial.clone())
            .collect();
        if !existing.is_empty() {
            anyhow::bail!(
                "{} already holds results for {} of the jumps ({}{}); use --resume to keep them and fit the rest, or --force to refit them all",
                a.out.display(),
                existing.len(),
                existing.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
                if existing.len() > 3 { ", ..." } else { "" }
            );
        }
    }
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        anyhow::bail!("--jobs 0: give at least 1");
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    let bar = ctx.progress(manifest.rows.len() as u64, "jumps");
    let outcomes: Vec<JumpOutcome> = pool.install(|| {
        manifest
            .rows
            .par_iter()
            .map(|row| {
                let out_path = result_path(&row.trial);
                let prov = provenance(&a, row);
                let mut refit_note = None;
                if a.resume {
                    let r = match earlier(&out_path, &prov) {
                        Earlier::Same(r) => Some(*r),
                        Earlier::Stale(why) => {
                            bar.suspend(|| ctx.note(format!("{}: {why}", row.trial)));
                            refit_note = Some(why);
                            None
                        }
                        Earlier::None => None,
                    };
                    if let Some(r) = r {
                        bar.inc(1);
                        return JumpOutcome {
                            trial: row.trial.clone(),
                            // As status_of: a best reached once is fitted (a warning).
                            status: if r.termination.converged() {
                                "fitted"
                            } else {
                                "not-converged"
                            },
                            message: "kept from an earlier run".into(),
                            result: Some(r),
                            drawn: None,
                        };
                    }
                }
                let outcome = match fit_trial(&row.file, &a.model, &a.fit, &row.overrides, &|_| {})
                {
                    Ok(f) => {
                        let mut doc = fit_document(&f);
                        doc.provenance = Some(prov);
                        let written = serde_json::to_string_pretty(&doc)
                            .map_err(anyhow::Error::from)
                            .and_then(|s| write_file(&out_path, s.as_bytes(), true));
                        match written {
                            Ok(()) => JumpOutcome {
                                trial: row.trial.clone(),
                                status: match status_of(&f.result) {
                                    Status::Ok => "fitted",
                                    Status::NotConverged => "not-converged",
                                    _ => "failed",
                                },
                                message: match &refit_note {
                                    Some(why) => format!("{}; {why}", f.result.termination),
                                    None => f.result.termination.to_string(),
                                },
                                drawn: a.report.as_ref().map(|_| drawn(&f)),
                                result: Some(f.result),
                            },
                            Err(e) => JumpOutcome {
                                trial: row.trial.clone(),
                                status: "failed",
                                message: format!("could not write {}: {e:#}", out_path.display()),
                                result: None,
                                drawn: None,
                            },
                        }
                    }
                    Err(e) => JumpOutcome {
                        trial: row.trial.clone(),
                        status: "failed",
                        // The flag that answers the error, as the final message would give it.
                        message: super::output::tidy_message(&match super::hint(&e) {
                            Some(hint) => format!("{e:#}; {hint}"),
                            None => format!("{e:#}"),
                        }),
                        result: None,
                        drawn: None,
                    },
                };
                bar.inc(1);
                if outcome.status == "failed" {
                    bar.suspend(|| {
                        ctx.note(format!("{}: failed: {}", outcome.trial, outcome.message))
                    });
                }
                outcome
            })
            .collect()
    });
    bar.finish_and_clear();
    write_file(
        &a.out.join("summary.csv"),
        summary_csv(&outcomes).as_bytes(),
        true,
    )?;
    let summary = summary_document(&a.manifest, &outcomes);
    write_file(
        &a.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
        true,
    )?;
    let failed = outcomes.iter().filter(|o| o.status == "failed").count();
    let unconverged = outcomes
        .iter()
        .filter(|o| o.status == "not-converged")
        .count();
    let kept = outcomes
        .iter()
        .filter(|o| o.message == "kept from an earlier run")
        .count();
    super::output::print_out(&format!(
        "{} jumps: {} fitted, {} not converged, {} failed{}; results in {}\n",
        outcomes.len(),
        outcomes.len() - failed - unconverged,
        unconverged,
        failed,
        if kept > 0 {
            format!(" ({kept} kept from an earlier run)")
        } else {
            String::new()
        },
        a.out.display()
    ))?;
    if let Some(dir) = &a.report {
        let mut input = takeoff_report::Input::default();
        let squad = squad_of(&a.out, outcomes, &mut input.notes)?;
        input.title = format!(
            "Squad {}: {} jumps",
            a.manifest.display(),
            squad.jumps.len()
        );
        input.source = format!("batch folder {}", a.out.display());
        input.squad = Some(squad);
        let index = super::report::write(ctx, &input, dir, a.force || a.resume)?;
        ctx.note(format!("report written to {}", index.display()));
    }
    Ok(if failed > 0 {
        super::explain(format!(
            "error: {failed} of {} jumps failed (each with its reason above and in {})",
            summary.jumps.len(),
            a.out.join("summary.csv").display()
        ));
        Status::Failed
    } else if unconverged > 0 {
        super::explain(format!(
            "warning: {unconverged} of {} fits did not converge (their best points are kept; see {})",
            summary.jumps.len(),
            a.out.join("summary.csv").display()
        ));
        Status::NotConverged
    } else {
        Status::Ok
    })
}

/// A jump's fit for the report, from the trial as it was read for the fit.
fn drawn(f: &Fitted) -> FitData {
    let noise = f.loaded().contact.noise_sd_n;
    let measured = Measured::of_fit(&f.result, &f.trial.measurement, noise);
    let trial = f.loaded().trial.path.display().to_string();
    FitData::new(
        f.result.clone(),
        trial,
        measured,
        Some(f.problem.model().clone()),
    )
}

/// The squad of a batch for its report: the jumps fitted now as they are in
/// memory, the jumps kept from an earlier run read from their documents.
fn squad_of(
    dir: &Path,
    outcomes: Vec<JumpOutcome>,
    notes: &mut Vec<String>,
) -> anyhow::Result<SquadData> {
    let mut jumps = Vec::new();
    for o in outcomes {
        let mut j = JumpData {
            name: o.trial,
            status: o.status.to_string(),
            message: o.message,
            fit: o.drawn,
            result: None,
        };
        if j.fit.is_none() {
            if let Some(r) = o.result {
                let path = dir.join(format!("{}.json", j.name));
                match super::report_load::jump_fit_of(&path, notes) {
                    Ok(f) => j.fit = Some(f),
                    Err(e) => {
                        notes.push(format!("{}: drawn without its measurement: {e:#}", j.name));
                        j.result = Some(r);
                    }
                }
            }
        }
        jumps.push(j);
    }
    super::report_load::squad_of(dir, jumps)
}

/// summary.json: every jump, its status and its fit document.
fn summary_document(manifest: &Path, outcomes: &[JumpOutcome]) -> BatchDocument {
    let jumps = outcomes
        .iter()
        .map(|o| BatchJump {
            trial: o.trial.clone(),
            status: o.status.to_string(),
            message: o.message.clone(),
            result: o.result.as_ref().map(|_| format!("{}.json", o.trial)),
        })
        .collect();
    BatchDocument::new(manifest.display().to_string(), jumps)
}

/// summary.csv: trial, status, each fitted parameter, rmse_N, message.
fn summary_csv(outcomes: &[JumpOutcome]) -> String {
    let mut names: Vec<String> = Vec::new();
    for o in outcomes {
        if let Some(r) = &o.result {
            for n in &r.free {
                if !names.contains(n) {
                    names.push(n.clone());
                }
            }
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["trial".to_string(), "status".into()];
    header.extend(names.iter().cloned());
    header.extend([
        "not_identified".to_string(),
        "rmse_N".into(),
        "rmse_bw".into(),
        "message".into(),
    ]);
    let _ = w.write_record(&header);
    for o in outcomes {
        let mut row = vec![o.trial.clone(), o.status.to_string()];
        for n in &names {
            row.push(
                o.result
                    .as_ref()
                    .and_then(|r| r.parameters.value(n))
                    .map(|v| format!("{v}"))
                    .unwrap_or_default(),
            );
        }
        // The parameters whose values are not findings (identifiability).
        row.push(
            o.result
                .as_ref()
                .map(|r| {
                    r.identifiability
                        .0
                        .iter()
                        .filter(|(_, v)| {
                            v.verdict == takeoff_fit::identifiability::Verdict::NotIdentified
                        })
                        .map(|(n, _)| n.as_str())
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .unwrap_or_default(),
        );
        row.push(
            o.result
                .as_ref()
                .map(|r| format!("{}", r.rmse_n))
                .unwrap_or_default(),
        );
        row.push(
            o.result
                .as_ref()
                .map(|r| format!("{}", r.rmse_bw))
                .unwrap_or_default(),
        );
        row.push(o.message.clone());
        let _ = w.write_record(&row);
    }
    let bytes = w.into_inner().unwrap_or_default();
    let mut s = String::from_utf8(bytes).unwrap_or_default();
    if !s.ends_with('\n') {
        let _ = writeln!(s);
    }
    s
}
