//! `takeoff diagnose`: fit, show where the model fails, rank the missing effects.

use super::fit_args::FitArgs;
use super::fitted::{note_warnings, watch};
use super::model_args::ModelArgs;
use super::output::ResultOutput;
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_app::{Fitted, Progress};
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::FitProgress;

pub const EXAMPLES: &str = "\
Examples:
  takeoff diagnose fixtures/hidden/cop-shift.csv --model two-mass
  takeoff diagnose jump07.csv --model spring-mass --json
  takeoff diagnose jump07.csv --effects leg-spring,leg-lengthening --refit 5
  takeoff diagnose fixtures/hidden/cop-shift.csv --out diagnosis.json --report diagnosis-report/

Fits the model, then reports the residual by phase (passive impact: the first 40 ms;
active; the last 30 ms before take-off) and component, peak and impulse errors, the force
direction error, whether the residual is noise or structure (against the noise floor of the
recording itself: flight and in-contact high-frequency content, never 0), and every effect
the model lacks, ranked: a candidate is significant when its refit lowers BIC by more than
10 counting the effective samples of its autocorrelated residual, lowers the RMSE by at
least 5% (3% of the noise floor when it reaches the floor), and the effect's physical
signature is in the record (docs/diagnosis.md).";

/// Options of `diagnose`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The trial (CSV with sidecar, or C3D).
    pub trial: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub fit: FitArgs,
    /// How many of the best-screened candidates to refit.
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub refit: usize,
    /// Write the proposed effect (a force the library lacks, found in the
    /// residual; `missing_force.proposed_effect`) to this file, to add it to
    /// any model with `--effects ...,discovered:FILE.json`.
    #[arg(long, value_name = "FILE.json")]
    pub save_effect: Option<PathBuf>,
    #[command(flatten)]
    pub output: ResultOutput,
}

/// The progress bar's message for a diagnosis refit: "refit 2/3: leg-damping".
pub fn refit_message(p: FitProgress) -> Option<String> {
    match p {
        FitProgress::Candidate { name, index, of } => Some(format!("refit {index}/{of}: {name}")),
        _ => None,
    }
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    a.output.check_report_target()?;
    let opts = takeoff_app::DiagnoseOptions {
        fit: a.fit.options(a.model.spec())?,
        refit: a.refit,
    };
    opts.check_limits()?;
    let settings = a.fit.read_settings(a.model.sets()?);
    let trial = takeoff_app::Trial::read(&a.trial, &settings)?;
    note_warnings(ctx, &trial);
    let bar = ctx.progress(a.fit.generations as u64 + 1, "fit");
    let d = takeoff_app::diagnose(
        trial,
        &opts,
        &watch(|p| match p {
            Progress::Fit(FitProgress::Generation { index, .. }) => {
                bar.set_position(index as u64 + 1)
            }
            Progress::Stage(s) => bar.set_message(s),
            Progress::Fit(p) => {
                if let Some(m) = refit_message(p) {
                    bar.set_message(m);
                }
            }
            _ => {}
        }),
    )?;
    bar.finish_and_clear();
    let f = &d.fitted;
    if let Some(n) = &f.nested_note {
        ctx.note(format!("note: {n}"));
    }
    let doc = d.document();
    a.output.write_json(ctx, &doc)?;
    a.output.write_curves(ctx, || Ok(f.curves()))?;
    if let Some(dir) = &a.output.report {
        let input = super::report::diagnosis_input(f, &doc);
        super::report::write_noted(ctx, &input, dir, a.output.force)?;
    }
    a.output.print(&doc, || describe(f, &d.diagnosis))?;
    if let Some(path) = &a.save_effect {
        save_effect(ctx, &d.diagnosis, path, a.output.force)?;
    }
    Ok(super::fitted::status_explained(&f.result))
}

/// Writes the diagnosis's proposed effect to `path` (refusing to replace a
/// file without `force`), or says why there is none.
pub fn save_effect(
    ctx: &Context,
    d: &Diagnosis,
    path: &std::path::Path,
    force: bool,
) -> anyhow::Result<()> {
    let Some(p) = d
        .missing_force
        .as_ref()
        .and_then(|m| m.proposed_effect.as_ref())
    else {
        ctx.note(format!(
            "note: --save-effect {}: nothing written, the diagnosis proposes no effect (no missing force along the leg stands out, or no shape of the library explains it)",
            path.display()
        ));
        return Ok(());
    };
    super::output::write_file(
        path,
        serde_json::to_string_pretty(&p.spec)?.as_bytes(),
        force,
    )?;
    ctx.note(format!(
        "wrote {} ({}); add it with --effects ...,discovered:{}",
        path.display(),
        p.name,
        path.display()
    ));
    Ok(())
}

/// The diagnosis for people.
pub fn describe(f: &Fitted, d: &Diagnosis) -> String {
    let bw = f.problem.body_weight();
    let mut o = String::new();
    let _ = writeln!(
        o,
        "diagnosis of {} on {}",
        d.model,
        f.loaded().trial.path.display()
    );
    let _ = writeln!(
        o,
        "  RMSE {:.1} N ({:.3} BW); noise floor {:.1} N; residual {}",
        d.rmse_n,
        d.rmse_n / bw,
        d.noise_floor_n,
        if d.residual_white {
            "white (noise)"
        } else {
            "structured (not noise)"
        }
    );
    let _ = writeln!(o, "  noise floor from {}", d.noise_source);
    let _ = writeln!(o, "  where it fails (model - measured):");
    let _ = writeln!(
        o,
        "    {:<8} {:<3} {:>12} {:>9} {:>9} {:>8} {:>12}",
        "phase", "", "time ms", "bias N", "RMS N", "share", "impulse Ns"
    );
    for p in &d.phases {
        let _ = writeln!(
            o,
            "    {:<8} {:<3} {:>5.0}-{:<6.0} {:>9.1} {:>9.1} {:>7.0}% {:>12.2}{}",
            p.phase,
            p.component,
            p.from_s.max(0.0) * 1e3,
            p.to_s * 1e3,
            p.bias_n,
            p.rms_n,
            100.0 * p.share,
            p.impulse_error_ns,
            p.direction_error_deg
                .map(|a| format!("   direction {a:+.1} deg"))
                .unwrap_or_default()
        );
    }
    let pk = &d.peaks;
    if let Some(m) = pk.measured_passive {
        let model = pk
            .model_passive
            .map(|p| format!("model {:.2} BW at {:.1} ms", p[0] / bw, p[1] * 1e3))
            .unwrap_or_else(|| "model has none".into());
        let _ = writeln!(
            o,
            "  passive peak: measured {:.2} BW at {:.1} ms, {model}",
            m[0] / bw,
            m[1] * 1e3
        );
    }
    let _ = writeln!(
        o,
        "  active peak: measured {:.2} BW at {:.1} ms, model {:.2} BW at {:.1} ms; contact time error {}",
        pk.measured_active[0] / bw,
        pk.measured_active[1] * 1e3,
        pk.model_active[0] / bw,
        pk.model_active[1] * 1e3,
        pk.contact_time_error_s.map(|e| format!("{:+.1} ms", e * 1e3)).unwrap_or_else(|| "-".into())
    );
    o += &super::fitted::describe_touchdown(f, d.touchdown_check.as_ref());
    let _ = writeln!(o, "  candidates (best first):");
    for c in &d.candidates {
        let _ = writeln!(
            o,
            "    {} {:<18} {}",
            if c.significant { "*" } else { " " },
            c.effect,
            c.explanation
        );
    }
    if let Some(m) = &d.missing_force {
        o += &describe_missing(m);
    }
    let _ = writeln!(o, "  verdict: {}", d.verdict);
    o
}

/// The missing force for people: the finding, then the dependences.
pub fn describe_missing(m: &takeoff_fit::discover::MissingForce) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "  missing force: {}", m.summary);
    if !m.present {
        return o;
    }
    let _ = writeln!(
        o,
        "    {:<38} {:<44} {:>8} {:>12}",
        "follows (best first)", "shape", "explains", "refit RMSE N"
    );
    for d in m.depends_on.iter().take(5) {
        let _ = writeln!(
            o,
            "    {:<38} {:<44} {:>7.0}% {:>12}",
            d.variable,
            d.term,
            d.explained_share * 100.0,
            d.refit_rmse_n
                .map(|r| format!("{r:.1}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    if let Some(p) = &m.proposed_effect {
        let _ = writeln!(
            o,
            "    proposed effect: {} = {} ({}); save it with --save-effect FILE.json and add it with --effects ...,discovered:FILE.json",
            p.name,
            p.formula,
            spec_values(&p.spec)
        );
    }
    o
}

/// A discovered spec's values in words: `A = 459 N, c = 79.8 ms, w = 20.1 ms`.
fn spec_values(s: &takeoff_model::DiscoveredSpec) -> String {
    use takeoff_model::effects::discovered::Shape;
    let a = format!("A = {:.4} {}", s.amplitude, s.amplitude_unit());
    let unit = s.variable.unit();
    let (scale, shown) = if unit == "s" {
        (1e3, "ms")
    } else {
        (1.0, unit)
    };
    match s.shape {
        Shape::Bump { centre, width } => format!(
            "{a}, c = {:.4} {shown}, w = {:.4} {shown}",
            centre * scale,
            width * scale
        ),
        Shape::Hinge { threshold } => format!("{a}, z0 = {:.4} {shown}", threshold * scale),
        Shape::Linear | Shape::Square => a,
    }
}
