//! A squad fitted in parallel (`takeoff batch`): one fit document per jump, `summary.csv`
//! and `summary.json` in the output folder, resumable.

use crate::options::{FitOptions, ReadSettings};
use crate::{fitting, report, stop_if_cancelled, watched, Fitted, Monitor, Progress};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use takeoff_fit::FitResult;
use takeoff_report::document::{BatchDocument, BatchJump, Document, Provenance};

/// How to fit a squad.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOptions {
    /// The squad manifest: trial, file, mass_kg, vx_m_s, vy_m_s, leg_length_m,
    /// angle_of_attack_deg.
    pub manifest: PathBuf,
    /// The output folder.
    pub out: PathBuf,
    /// How each jump is fitted (default model two-mass).
    pub fit: FitOptions,
    /// How each trial is read (`meta` is each row's; `set` applies to every jump).
    pub read: ReadSettings,
    /// Jumps fitted at the same time (default: one per core).
    pub jobs: Option<usize>,
    /// Keep the results already in the folder (from an interrupted run) and fit the rest.
    pub resume: bool,
    /// Refit and replace results already in the folder.
    pub force: bool,
    /// Keep every fit in memory ([`JumpOutcome::fitted`]), for a report.
    pub keep_fits: bool,
}

impl BatchOptions {
    /// A batch of `manifest` into `out` with the default settings.
    pub fn new(manifest: impl Into<PathBuf>, out: impl Into<PathBuf>) -> BatchOptions {
        BatchOptions {
            manifest: manifest.into(),
            out: out.into(),
            fit: FitOptions::default(),
            read: ReadSettings::default(),
            jobs: None,
            resume: false,
            force: false,
            keep_fits: false,
        }
    }
}

/// How one jump ended.
pub struct JumpOutcome {
    /// The jump's name in the manifest.
    pub trial: String,
    /// `fitted`, `not-converged` or `failed`.
    pub status: &'static str,
    /// Why it ended so.
    pub message: String,
    /// Its result (none when it failed).
    pub result: Option<FitResult>,
    /// Kept from an earlier run (`resume`).
    pub kept: bool,
    /// Why an earlier result was not kept (`resume`: made with other inputs or settings).
    pub refit_note: Option<String>,
    /// The fit with its trial, when `keep_fits` was asked and the jump was fitted now.
    pub fitted: Option<Box<Fitted>>,
}

/// A batch done.
pub struct BatchOutcome {
    /// Every jump, in the manifest's order.
    pub jumps: Vec<JumpOutcome>,
    /// `summary.json` as written.
    pub summary: BatchDocument,
}

impl BatchOutcome {
    /// The summary document (`summary.json`, `takeoff batch --json`).
    pub fn document(&self) -> &BatchDocument {
        &self.summary
    }

    /// Jumps with this status.
    pub fn count(&self, status: &str) -> usize {
        self.jumps.iter().filter(|j| j.status == status).count()
    }
}

/// Refuses a trial name that is not a plain file name: the name becomes
/// `out/<trial>.json`, so a separator, `..`, an absolute path or an empty name would write
/// outside the folder (or over summary.json).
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
            tidy(trial)
        ),
        None => Ok(()),
    }
}

/// A name made safe to print: control characters replaced by `?`.
fn tidy(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect()
}

/// What decided a jump's result: the trial's and its sidecar's contents, the manifest
/// row, the model, the free list, the seed and every fitting and reading option, and the
/// tool's version ([`Provenance`]).
fn provenance(o: &BatchOptions, row: &takeoff_io::ManifestRow) -> Provenance {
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
        sha(format!("{:?}|{:?}", o.fit.model, o.read.set).as_bytes()),
    );
    // A discovered effect (`--effects ...,discovered:FILE.json`) is named by
    // its file; what decides the fit is the file's contents, so a changed
    // effect file refits on --resume.
    let effect_files: Vec<String> = o
        .fit
        .model
        .effects
        .iter()
        .flatten()
        .chain(o.fit.model.model.iter())
        .flat_map(|spec| spec.split(','))
        .filter_map(|item| item.trim().strip_prefix("discovered:"))
        .map(|f| format!("{f}:{}", file(Path::new(f))))
        .collect();
    if !effect_files.is_empty() {
        parts.insert(
            "effect_file".to_string(),
            sha(effect_files.join("|").as_bytes()),
        );
    }
    parts.insert(
        "free".to_string(),
        sha(format!("{:?}", o.fit.free).as_bytes()),
    );
    parts.insert(
        "settings".to_string(),
        sha(format!("{:?}|{:?}", o.fit, o.read).as_bytes()),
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

/// Writes `bytes` to `path` atomically, replacing it.
fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    Ok(takeoff_io::write_atomic(path, bytes, true)?)
}

/// Checks a batch before any work, writing nothing: the sizes, the manifest and its
/// trial names, and the results already in the folder (refused without `resume` or
/// `force`). Returns the manifest.
pub fn check(o: &BatchOptions) -> anyhow::Result<takeoff_io::Manifest> {
    o.fit.check_limits()?;
    o.read.check_limits()?;
    if let Some(jobs) = o.jobs {
        crate::limits::count(
            "jobs",
            jobs,
            1,
            256,
            "each job is a thread fitting one jump; more than the cores only waits",
        )?;
        crate::limits::memory("jobs", jobs, jobs as f64, 64.0 * 1048576.0, "jobs", |n| {
            format!("give --jobs {} or fewer", n.floor().max(1.0))
        })?;
    }
    let manifest = takeoff_io::read_manifest(&o.manifest)?;
    for row in &manifest.rows {
        check_trial_name(&o.manifest, row.line, &row.trial)?;
    }
    let result_path = |trial: &str| o.out.join(format!("{trial}.json"));
    if !o.resume && !o.force {
        let existing: Vec<String> = manifest
            .rows
            .iter()
            .filter(|r| result_path(&r.trial).exists())
            .map(|r| r.trial.clone())
            .collect();
        if !existing.is_empty() {
            anyhow::bail!(
                "{} already holds results for {} of the jumps ({}{}); use --resume to keep them and fit the rest, or --force to refit them all",
                o.out.display(),
                existing.len(),
                existing.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
                if existing.len() > 3 { ", ..." } else { "" }
            );
        }
    }
    Ok(manifest)
}

/// Fits every jump of `o.manifest` in parallel into `o.out`: `<trial>.json` per jump,
/// `summary.csv` and `summary.json`. A jump that fails is reported with its reason and
/// the others go on; `error_text` turns a jump's error into its message (the binary adds
/// the option that fixes it).
pub fn batch(
    o: &BatchOptions,
    error_text: &(dyn Fn(&anyhow::Error) -> String + Sync),
    monitor: &dyn Monitor,
) -> anyhow::Result<BatchOutcome> {
    let manifest = check(o)?;
    if let Err(e) = std::fs::create_dir_all(&o.out) {
        anyhow::bail!(
            "cannot create the folder {}: {e}; check the path and that the disk is not full, or choose another output folder",
            o.out.display()
        );
    }
    let result_path = |trial: &str| o.out.join(format!("{trial}.json"));
    let jobs = o
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    let jumps: Vec<JumpOutcome> = watched(monitor, || {
        Ok(pool.install(|| {
            manifest
                .rows
                .par_iter()
                .map(|row| {
                    stop_if_cancelled(monitor);
                    let j = jump(o, row, &result_path(&row.trial), error_text, monitor);
                    report(
                        monitor,
                        Progress::Jump {
                            trial: &j.trial,
                            status: if j.kept { "kept" } else { j.status },
                            message: &j.message,
                            refit: j.refit_note.as_deref(),
                        },
                    );
                    j
                })
                .collect()
        }))
    })?;
    write(&o.out.join("summary.csv"), summary_csv(&jumps).as_bytes())?;
    let summary = summary_document(&o.manifest, &jumps);
    write(
        &o.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    Ok(BatchOutcome { jumps, summary })
}

/// One jump: kept from an earlier run, or fitted and written.
fn jump(
    o: &BatchOptions,
    row: &takeoff_io::ManifestRow,
    out_path: &Path,
    error_text: &(dyn Fn(&anyhow::Error) -> String + Sync),
    monitor: &dyn Monitor,
) -> JumpOutcome {
    let prov = provenance(o, row);
    let mut refit_note = None;
    if o.resume {
        match earlier(out_path, &prov) {
            Earlier::Same(r) => {
                return JumpOutcome {
                    trial: row.trial.clone(),
                    // As a fit's status: a best reached once is fitted (a warning).
                    status: if r.termination.converged() {
                        "fitted"
                    } else {
                        "not-converged"
                    },
                    message: KEPT.into(),
                    result: Some(*r),
                    kept: true,
                    refit_note: None,
                    fitted: None,
                };
            }
            Earlier::Stale(why) => refit_note = Some(why),
            Earlier::None => {}
        }
    }
    let failed = |message: String| JumpOutcome {
        trial: row.trial.clone(),
        status: "failed",
        message,
        result: None,
        kept: false,
        refit_note: refit_note.clone(),
        fitted: None,
    };
    let read = ReadSettings {
        meta: row.overrides.clone(),
        ..o.read.clone()
    };
    let f = match crate::Trial::read(&row.file, &read)
        .and_then(|t| fitting::fit(t, &o.fit, &Quiet(monitor)))
    {
        Ok(f) => f,
        Err(e) if e.is::<crate::Cancelled>() => {
            std::panic::resume_unwind(Box::new(crate::Cancelled))
        }
        Err(e) => return failed(error_text(&e)),
    };
    let mut doc = f.document();
    doc.provenance = Some(prov);
    let written = serde_json::to_string_pretty(&doc)
        .map_err(anyhow::Error::from)
        .and_then(|s| write(out_path, s.as_bytes()));
    if let Err(e) = written {
        return failed(format!("could not write {}: {e:#}", out_path.display()));
    }
    JumpOutcome {
        trial: row.trial.clone(),
        status: if !f.result.rmse_n.is_finite() {
            "failed"
        } else if f.result.termination.converged() {
            "fitted"
        } else {
            "not-converged"
        },
        message: match &refit_note {
            Some(why) => format!("{}; {why}", f.result.termination),
            None => f.result.termination.to_string(),
        },
        result: Some(f.result.clone()),
        kept: false,
        refit_note,
        fitted: o.keep_fits.then(|| Box::new(f)),
    }
}

/// The message of a jump kept from an earlier run.
pub const KEPT: &str = "kept from an earlier run";

/// A monitor that passes on the cancel request of another but none of its progress
/// (the jumps' fits run in parallel: their generations would interleave).
struct Quiet<'a>(&'a dyn Monitor);

impl Monitor for Quiet<'_> {
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

/// summary.json: every jump, its status and its fit document.
fn summary_document(manifest: &Path, jumps: &[JumpOutcome]) -> BatchDocument {
    let model = jumps
        .iter()
        .find_map(|j| j.result.as_ref().map(|r| r.model.clone()));
    let jumps = jumps
        .iter()
        .map(|o| BatchJump {
            trial: o.trial.clone(),
            status: o.status.to_string(),
            message: o.message.clone(),
            result: o.result.as_ref().map(|_| format!("{}.json", o.trial)),
        })
        .collect();
    BatchDocument::new(manifest.display().to_string(), model, jumps)
}

/// summary.csv: trial, status, each fitted parameter, rmse_N, message.
fn summary_csv(jumps: &[JumpOutcome]) -> String {
    let mut names: Vec<String> = Vec::new();
    for o in jumps {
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
    for o in jumps {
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
