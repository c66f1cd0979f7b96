//! `takeoff demo`: the main job on a shipped trial, no arguments needed.

use super::fit::describe;
use super::fitted::{note_warnings, watch};
use super::output::{print_out, write_file};
use super::{Context, Status};
use clap::Parser as _;
use std::path::PathBuf;
use takeoff_app::{ModelSpec, Progress};
use takeoff_report::LadderData;

pub const EXAMPLES: &str = "\
Examples:
  takeoff demo
  takeoff demo --out my-demo/
  takeoff demo --force              # replace the results of an earlier demo

Fits the two-mass model to fixtures/trials/demo.csv (a synthetic take-off near the
paper's means, its truth in fixtures/trials/demo.truth.csv), diagnoses the fit, walks the
paper's ladder (spring-mass -> spring-mass-lengthening -> two-mass) on the same trial, and
writes into the folder fit.json, diagnosis.json, ladder.json and a report: index.html with
its SVG figures (open it in a browser; `takeoff report DIR` draws it again).";

/// Options of `demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "takeoff-demo")]
    out: PathBuf,
    /// The trial to use (default: the shipped demo trial).
    #[arg(long, value_name = "TRIAL")]
    trial: Option<PathBuf>,
    /// Replace the results and the report of an earlier demo in the folder.
    #[arg(long)]
    force: bool,
}

/// The documents the demo writes beside its report.
const DOCUMENTS: [&str; 3] = ["fit.json", "diagnosis.json", "ladder.json"];

/// Refuses, before any work, a folder that holds an earlier demo's files
/// when `--force` is not given.
fn check_out(dir: &std::path::Path, force: bool) -> anyhow::Result<()> {
    if force {
        return Ok(());
    }
    let existing: Vec<&str> = DOCUMENTS
        .iter()
        .copied()
        .chain(["index.html"])
        .filter(|n| dir.join(n).exists())
        .collect();
    if !existing.is_empty() {
        anyhow::bail!(
            "{} already holds the results of an earlier demo ({}), left untouched; use --force \
             to replace them, or --out ANOTHER_FOLDER",
            dir.display(),
            existing.join(", ")
        );
    }
    Ok(())
}

/// The shipped demo trial, found next to the executable's source tree or the
/// current folder.
fn demo_trial() -> anyhow::Result<PathBuf> {
    let candidates = [
        PathBuf::from("fixtures/trials/demo.csv"),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/trials/demo.csv"),
    ];
    candidates
        .into_iter()
        .find(|p| p.exists())
        .ok_or_else(|| anyhow::anyhow!("the demo trial fixtures/trials/demo.csv is missing: run the demo from the repository folder, or pass --trial FILE"))
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    check_out(&a.out, a.force)?;
    let trial = match a.trial {
        Some(t) => t,
        None => demo_trial()?,
    };
    // The defaults of `takeoff fit`, as if typed on the command line.
    let fit_args = crate::cli::DefaultFitArgs::try_parse_from(["fit"])?.fit;
    let fit_opts = fit_args.options(ModelSpec::preset("two-mass"))?;
    ctx.note(format!(
        "fitting the two-mass model to {} ...",
        trial.display()
    ));
    // The trial is read once; the fit, the diagnosis and the ladder share it.
    let input = takeoff_app::Trial::read(&trial, &fit_args.read_settings(Vec::new()))?;
    note_warnings(ctx, &input);
    let bar = ctx.progress(fit_args.generations as u64 + 1, "GA");
    let f = takeoff_app::fit(
        input,
        &fit_opts,
        &watch(|p| {
            if let Progress::Fit(takeoff_fit::FitProgress::Generation { index, .. }) = p {
                bar.set_position(index as u64 + 1);
            }
        }),
    )?;
    bar.finish_and_clear();
    print_out(&super::output::tidy_message(&describe(&f)))?;
    let out = a.out.join("fit.json");
    write_file(&out, &pretty(&f.document())?, a.force)?;
    print_out(&format!("result written to {}\n", out.display()))?;

    // The diagnosis and the paper's ladder on the same trial, then the report.
    ctx.note("diagnosing the fit ...");
    let dopts = takeoff_app::DiagnoseOptions {
        fit: fit_opts.clone(),
        refit: 3,
    };
    let d = takeoff_app::fitting::diagnose_fitted(f, &dopts, &takeoff_app::Silent)?;
    let diagnosis = d.document();
    write_file(&a.out.join("diagnosis.json"), &pretty(&diagnosis)?, a.force)?;
    print_out(&format!("diagnosis: {}\n", d.diagnosis.verdict))?;
    ctx.note("walking the paper's ladder ...");
    let lopts = takeoff_app::LadderOptions {
        from: ModelSpec::preset("spring-mass"),
        paper: true,
        max_added: 4,
        fit: fit_opts,
    };
    let f = &d.fitted;
    let l = super::ladder::walk(ctx, f.trial.clone(), &lopts)?;
    let ladder = l.document();
    write_file(&a.out.join("ladder.json"), &pretty(&ladder)?, a.force)?;
    print_out(&super::ladder::describe(&ladder.rungs))?;
    ctx.note("drawing the report ...");
    let mut input = super::report::diagnosis_input(f, &diagnosis);
    input.title = format!("takeoff demo: the two-mass model on {}", trial.display());
    let measured = input.fit.as_ref().map(|x| x.measured.clone());
    input.ladder = Some(LadderData::new(&ladder, measured));
    let index = super::report::write(ctx, &input, &a.out, a.force)?;
    print_out(&format!(
        "report written to {} (open it in a browser)\n",
        index.display()
    ))?;
    Ok(super::fitted::status_explained(&f.result))
}

/// A document as the files hold it.
fn pretty(doc: &impl serde::Serialize) -> anyhow::Result<Vec<u8>> {
    Ok(serde_json::to_string_pretty(doc)?.into_bytes())
}
