//! `takeoff batch`: fit every jump of a squad manifest in parallel.

use super::fit_args::FitArgs;
use super::fitted::watch;
use super::model_args::ModelArgs;
use super::{Context, Status};
use std::path::{Path, PathBuf};
use takeoff_app::{BatchOptions, Fitted, JumpOutcome, Progress};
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
    /// Print the batch's summary document (summary.json) instead of the text line.
    #[arg(long)]
    pub json: bool,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    if let Some(dir) = &a.report {
        super::report::check_target(dir, a.force || a.resume)?;
    }
    a.fit.check_limits()?;
    let o = BatchOptions {
        manifest: a.manifest.clone(),
        out: a.out.clone(),
        fit: a.fit.options(a.model.spec())?,
        read: a.fit.read_settings(a.model.sets()?),
        jobs: a.jobs,
        resume: a.resume,
        force: a.force,
        keep_fits: a.report.is_some(),
    };
    // Everything checked before anything is written; the folder then created (stale
    // temporaries of a killed run removed).
    let rows = takeoff_app::batch::check(&o)?.rows.len();
    super::output::create_folder(&a.out)?;
    let bar = ctx.progress(rows as u64, "jumps");
    let outcome = takeoff_app::batch(
        &o,
        // The flag that answers the error, as the final message would give it.
        &|e| {
            super::output::tidy_message(&match super::hint(e) {
                Some(hint) => format!("{e:#}; {hint}"),
                None => format!("{e:#}"),
            })
        },
        &watch(|p| {
            if let Progress::Jump {
                trial,
                status,
                message,
                refit,
            } = p
            {
                if let Some(why) = refit {
                    bar.suspend(|| ctx.note(format!("{trial}: {why}")));
                }
                if status == "failed" {
                    bar.suspend(|| ctx.note(format!("{trial}: failed: {message}")));
                }
                bar.inc(1);
            }
        }),
    )?;
    bar.finish_and_clear();
    let failed = outcome.count("failed");
    let unconverged = outcome.count("not-converged");
    let kept = outcome.jumps.iter().filter(|o| o.kept).count();
    let n = outcome.jumps.len();
    let text = format!(
        "{} jumps: {} fitted, {} not converged, {} failed{}; results in {}\n",
        n,
        n - failed - unconverged,
        unconverged,
        failed,
        if kept > 0 {
            format!(" ({kept} kept from an earlier run)")
        } else {
            String::new()
        },
        a.out.display()
    );
    if a.json {
        super::output::print_out(&format!(
            "{}\n",
            serde_json::to_string_pretty(outcome.document())?
        ))?;
    } else {
        super::output::print_out(&text)?;
    }
    if let Some(dir) = &a.report {
        let mut input = takeoff_report::Input::default();
        let squad = squad_of(&a.out, outcome.jumps, &mut input.notes)?;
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
            "error: {failed} of {n} jumps failed (each with its reason above and in {})",
            a.out.join("summary.csv").display()
        ));
        Status::Failed
    } else if unconverged > 0 {
        super::explain(format!(
            "warning: {unconverged} of {n} fits did not converge (their best points are kept; see {})",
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
            fit: o.fitted.as_deref().map(drawn),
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
