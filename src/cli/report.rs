//! `takeoff report`: SVG figures and an `index.html` for a result file or
//! folder; and the `--report DIR` of the other commands.

use super::report_load;
use super::{Context, Status};
use std::path::{Path, PathBuf};
use std::time::Instant;
use takeoff_app::{Fitted, Trial as TrialInput};
use takeoff_report::document::{DiagnosisDocument, FitDocument, LadderDocument};
use takeoff_report::{self as report, Input};

pub const EXAMPLES: &str = "\
Examples:
  takeoff fit fixtures/trials/demo.csv --out fit.json && takeoff report fit.json
  takeoff report diagnosis.json --out diagnosis-report/ --force
  takeoff report ladder.json
  takeoff report squad-fits/           # a batch folder (summary.json and one fit document per jump)
  takeoff report fig5/                 # a sweep folder (grid.json)
  takeoff report fit.json --trial elsewhere/jump07.csv

Writes SVG figures and an index.html that opens from disk in any browser (no server, no
network): the GRF over time with its residual, the Fx-Fy plane, the mass paths and force
over leg length (the paper's Fig. 8), the Fig. 5 maps around the fitted angle of attack and
stiffness, the diagnosis, the ladder, the squad beside Table 1. The kind of input is told
by the document's `kind` (a folder by its summary.json, grid.json or fit.json); the measured
forces are read again from the trial the result names, with the options and at the contact
the result records, and the model is simulated again from its parameters. Default
folder: <result>-report/ beside the result. Commands that take --report DIR write the
same report after their work.";

/// Options of `report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A result: fit, diagnosis or ladder JSON, or a batch, sweep or demo folder.
    pub result: PathBuf,
    /// Report folder (default: `<result stem>-report` beside the result).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The trial file, when the one the result names has moved.
    #[arg(long, value_name = "FILE")]
    pub trial: Option<PathBuf>,
    /// Replace an existing report.
    #[arg(long)]
    pub force: bool,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| report_load::default_out(&a.result));
    check_target(&out, a.force)?;
    let start = Instant::now();
    let input = report_load::load(&a.result, a.trial.as_deref())?;
    let index = write(ctx, &input, &out, a.force)?;
    ctx.note(format!(
        "report written in {:.1} s",
        start.elapsed().as_secs_f64()
    ));
    super::output::print_out(&format!("report: {}\n", index.display()))?;
    Ok(Status::Ok)
}

/// Renders and writes `input` into `dir`, printing its notes; returns the page.
pub fn write(ctx: &Context, input: &Input, dir: &Path, force: bool) -> anyhow::Result<PathBuf> {
    for n in &input.notes {
        ctx.note(format!("note: {n}"));
    }
    let rendered = report::render(input)?;
    write_rendered(dir, &rendered, force)
}

/// Renders and writes `input` into `dir` and says where.
pub fn write_noted(ctx: &Context, input: &Input, dir: &Path, force: bool) -> anyhow::Result<()> {
    let index = write(ctx, input, dir, force)?;
    ctx.note(format!("report written to {}", index.display()));
    Ok(())
}

fn source_of(trial: &TrialInput) -> String {
    format!("trial {}", trial.loaded.trial.path.display())
}

/// The report of a fit just made, from its document and the trial still
/// in memory (the fitted model as it was built, so a user effect draws too).
pub fn fit_input(f: &Fitted, doc: &FitDocument) -> Input {
    let model = Some(f.problem.model().clone());
    Input::of_fit(doc, &f.trial.measurement, model, source_of(&f.trial))
}

/// The report of a diagnosis just made.
pub fn diagnosis_input(f: &Fitted, doc: &DiagnosisDocument) -> Input {
    let model = Some(f.problem.model().clone());
    Input::of_diagnosis(doc, &f.trial.measurement, model, source_of(&f.trial))
}

/// The report of a ladder just walked on `trial`.
pub fn ladder_input(trial: &TrialInput, doc: &LadderDocument) -> Input {
    Input::of_ladder(doc, Some(&trial.measurement), source_of(trial))
}

/// Refuses early (before the work) to replace a report without `force`.
pub fn check_target(dir: &Path, force: bool) -> anyhow::Result<()> {
    let index = dir.join("index.html");
    if !force && index.exists() {
        anyhow::bail!(
            "{} already holds a report ({}); use --force to replace it",
            dir.display(),
            index.display()
        );
    }
    Ok(())
}

/// Writes the rendered files into `dir`, each atomically, `index.html` last;
/// nothing is written when any file exists and `force` is not given.
/// Returns the path of `index.html`.
pub fn write_rendered(dir: &Path, r: &report::Rendered, force: bool) -> anyhow::Result<PathBuf> {
    super::output::create_folder(dir)?;
    if !force {
        let existing: Vec<&str> = r
            .files
            .iter()
            .filter(|(n, _)| dir.join(n).exists())
            .map(|(n, _)| n.as_str())
            .collect();
        if !existing.is_empty() {
            anyhow::bail!(
                "{} already holds report files ({}); use --force to replace them",
                dir.display(),
                existing.join(", ")
            );
        }
    }
    for (name, bytes) in &r.files {
        super::output::write_file(&dir.join(name), bytes, true)?;
    }
    Ok(dir.join("index.html"))
}
