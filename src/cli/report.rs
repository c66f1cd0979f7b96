//! `takeoff report`: SVG figures and an `index.html` for a result file or
//! folder; and the `--report DIR` of the other commands.

use super::fit::Fitted;
use super::report_load;
use super::{Context, Status};
use anyhow::Context as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::ladder::Rung;
use takeoff_model::TouchDown;
use takeoff_report::{self as report, FitData, Input, LadderData, Measured, ModelRun, RungData};

pub const EXAMPLES: &str = "\
Examples:
  takeoff fit fixtures/trials/demo.csv --out fit.json && takeoff report fit.json
  takeoff report diagnosis.json --out diagnosis-report/ --force
  takeoff report ladder.json
  takeoff report squad-fits/           # a batch folder (summary.csv and one JSON per jump)
  takeoff report fig5/                 # a sweep folder (grid.json)
  takeoff report fit.json --trial elsewhere/jump07.csv

Writes SVG figures and an index.html that opens from disk in any browser (no server, no
network): the GRF over time with its residual, the Fx-Fy plane, the mass paths and force
over leg length (the paper's Fig. 8), the Fig. 5 maps around the fitted angle of attack and
stiffness, the diagnosis, the ladder, the squad beside Table 1. The kind of input is told
from the JSON's keys or the folder's files; the measured forces are read again from the
trial the result names and the model is simulated again from its parameters. Default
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
    println!("report: {}", index.display());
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

/// The measurement and fit of a fitted trial, for a report.
pub fn fit_data(f: &Fitted) -> FitData {
    let r = &f.result;
    let values = r.model_values();
    let td = TouchDown::from_slice(&values);
    let measured = Measured::new(
        &f.loaded.measurement,
        &td,
        Some(f.loaded.contact.noise_sd_n),
        f.problem.margin_s(),
    );
    FitData::new(
        r.clone(),
        f.loaded.trial.path.display().to_string(),
        measured,
        Some(f.problem.model().clone()),
    )
}

/// The report of a fit (with its diagnosis, if any).
pub fn fit_input(f: &Fitted, diagnosis: Option<&Diagnosis>) -> Input {
    let fit = fit_data(f);
    let title = match diagnosis {
        Some(d) => format!("Diagnosis of {} on {}", d.model, trial_name(f)),
        None => format!("Fit of {} to {}", f.result.model, trial_name(f)),
    };
    let mut input = Input {
        title,
        source: format!("trial {}", f.loaded.trial.path.display()),
        fit: Some(fit),
        diagnosis: diagnosis.cloned(),
        ..Input::default()
    };
    input.add_maps_around_fit();
    input
}

fn trial_name(f: &Fitted) -> String {
    f.loaded
        .trial
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default()
}

/// A ladder's rungs with their models simulated again, for a report.
pub fn ladder_data(
    rungs: &[Rung],
    kind: &str,
    trial: &Path,
    measured: Option<Measured>,
) -> LadderData {
    LadderData {
        kind: kind.to_string(),
        trial: trial.display().to_string(),
        rungs: rungs
            .iter()
            .map(|r| RungData {
                model: r.model.clone(),
                added: r.added.clone(),
                rmse_n: r.rmse_n,
                rmse_bw: r.rmse_bw,
                rmse_fx_n: r.rmse_fx_n,
                rmse_fy_n: r.rmse_fy_n,
                bic: r.bic,
                residual_white: r.residual_white,
                noise_floor_n: r.noise_floor_n,
                significant: r.significant.clone(),
                verdict: r.verdict.clone(),
                run: ModelRun::from_result(&r.fit, None).ok(),
            })
            .collect(),
        measured,
    }
}

/// The report of a ladder run by `takeoff ladder`: the rungs with their
/// panels, and the final rung's fit with its figures.
pub fn ladder_input(a: &super::ladder::Args, rungs: &[Rung]) -> anyhow::Result<Input> {
    let model_args = super::model_args::ModelArgs {
        model: Some(a.from.clone()),
        effects: None,
        set: a.set.clone(),
    };
    let (loaded, problem) = super::fit::prepare(
        &a.trial,
        &model_args,
        &a.fit,
        &takeoff_io::TrialMeta::default(),
    )?;
    let measured = rungs.first().map(|r| {
        let td = TouchDown::from_slice(&r.fit.model_values());
        Measured::new(
            &loaded.measurement,
            &td,
            Some(loaded.contact.noise_sd_n),
            problem.margin_s(),
        )
    });
    let kind = if a.paper { "paper" } else { "automatic" };
    let mut input = Input {
        title: format!(
            "Model ladder on {}",
            a.trial
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default()
        ),
        source: format!("trial {}", loaded.trial.path.display()),
        ladder: Some(ladder_data(rungs, kind, &a.trial, measured.clone())),
        ..Input::default()
    };
    if let (Some(last), Some(m)) = (rungs.last(), measured) {
        input.fit = Some(FitData::new(
            last.fit.clone(),
            loaded.trial.path.display().to_string(),
            m,
            None,
        ));
        input.add_maps_around_fit();
    }
    Ok(input)
}

/// Writes the report of a fit (and its diagnosis) into `dir`.
pub fn write_fit(
    ctx: &Context,
    dir: &Path,
    f: &Fitted,
    diagnosis: Option<&Diagnosis>,
    force: bool,
) -> anyhow::Result<()> {
    let index = write(ctx, &fit_input(f, diagnosis), dir, force)?;
    ctx.note(format!("report written to {}", index.display()));
    Ok(())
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
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the folder {}", dir.display()))?;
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
        takeoff_io::write_atomic(&dir.join(name), bytes, true)?;
    }
    Ok(dir.join("index.html"))
}
