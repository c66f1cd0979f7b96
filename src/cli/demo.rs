//! `takeoff demo`: the main job on a shipped trial, no arguments needed.

use super::fit::{describe, fit_trial, result_json};
use super::model_args::ModelArgs;
use super::output::write_file;
use super::{Context, Status};
use clap::Parser as _;
use std::path::PathBuf;

pub const EXAMPLES: &str = "\
Examples:
  takeoff demo
  takeoff demo --out my-demo/

Fits the two-mass model to fixtures/trials/demo.csv (a synthetic take-off near the
paper's means, its truth in fixtures/trials/demo.truth.csv) and writes the result.";

/// Options of `demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "takeoff-demo")]
    out: PathBuf,
    /// The trial to use (default: the shipped demo trial).
    #[arg(long, value_name = "TRIAL")]
    trial: Option<PathBuf>,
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
    let trial = match a.trial {
        Some(t) => t,
        None => demo_trial()?,
    };
    let model = ModelArgs {
        model: Some("two-mass".into()),
        effects: None,
        set: Vec::new(),
    };
    // The defaults of `takeoff fit`, as if typed on the command line.
    let fit_args = crate::cli::DefaultFitArgs::try_parse_from(["fit"])?.fit;
    ctx.note(format!("fitting the two-mass model to {} ...", trial.display()));
    let bar = ctx.progress(fit_args.generations as u64 + 1, "GA");
    let f = fit_trial(&trial, &model, &fit_args, &takeoff_io::TrialMeta::default(), &|p| {
        if let takeoff_fit::FitProgress::Generation { index, .. } = p {
            bar.set_position(index as u64 + 1);
        }
    })?;
    bar.finish_and_clear();
    print!("{}", describe(&f));
    let out = a.out.join("fit.json");
    write_file(&out, serde_json::to_string_pretty(&result_json(&f)?)?.as_bytes(), true)?;
    println!("result written to {}", out.display());
    Ok(super::fit::status_of(&f.result))
}
