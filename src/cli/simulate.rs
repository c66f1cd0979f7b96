//! `takeoff simulate`: one take-off from touch-down to take-off.

use super::model_args::ModelArgs;
use super::output::{fmt_sig, params_text, write_file};
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_model::Summary;

pub const EXAMPLES: &str = "\
Examples:
  takeoff simulate --model two-mass
  takeoff simulate --model spring-mass --set k=20000 --set angle_of_attack_deg=60 --json
  takeoff simulate --effects leg-spring,leg-lengthening,cop-shift --out stance.csv --dt 0.0005
  takeoff simulate --from fit.json --out fitted-stance.csv
  takeoff simulate --from ladder.json --rung 1 --set k=16000 --json

Unset parameters take the paper's mean values (m = 75 kg, r0 = 1.19 m, vx = 8.2 m/s,
vy = 0, alpha0 = 65 deg, Table 1 model means, nu = 3, c = 0); the output lists them.";

/// Options of `simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    /// Simulate the fitted model of a result again (a fit, diagnosis or ladder
    /// document, `--out` of those commands), at its fitted values; `--set` overrides
    /// them.
    #[arg(long, value_name = "RESULT.json", conflicts_with_all = ["model", "effects"])]
    from: Option<PathBuf>,
    /// With --from a ladder: the rung to simulate, from 0 (default: the last).
    #[arg(long, value_name = "N", requires = "from")]
    rung: Option<usize>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Write the time series (CSV) to this file.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Sampling interval of the time series (s).
    #[arg(long, value_name = "SECONDS", default_value_t = 0.001)]
    dt: f64,
    /// Replace an existing output file.
    #[arg(long)]
    force: bool,
    /// When the foot leaves the ground: when the vertical GRF returns to zero, or
    /// the paper's criterion, when the leg force does (the two differ only with a
    /// swing mass; docs/physics.md §2.6). With --from: the result's own criterion
    /// unless this is given.
    #[arg(long, value_name = "CRITERION", value_enum)]
    take_off: Option<super::take_off::TakeOffArg>,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    if !(a.dt > 0.0 && a.dt <= 0.1) {
        anyhow::bail!(
            "--dt {} s: choose a sampling interval between 0 and 0.1 s (default 0.001)",
            a.dt
        );
    }
    if a.out.is_some() {
        // The stance lasts at most 1 s (the integrator's limit): at most
        // 1 / dt samples, each a row in memory and a line of text.
        super::limits::memory(
            "dt",
            super::output::fmt_num(a.dt),
            1.0 / a.dt + 1.0,
            400.0,
            "samples",
            |n| {
                // 1 / n rounded up to two significant digits.
                let x = 1.0 / n;
                let e = 10f64.powf(x.log10().floor() - 1.0);
                format!("give --dt {:.1e} s or more", (x / e).ceil() * e)
            },
        )?;
    }
    let sim = match &a.from {
        Some(path) => {
            let doc = super::report_load::read_document(path)?;
            let mut result = takeoff_app::simulate::fit_in(doc, a.rung)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            if let Some(t) = a.take_off {
                result.settings.simulation.takeoff = t.into();
            }
            takeoff_app::simulate_result(&result, &a.model.sets()?, &path.display().to_string())?
        }
        None => takeoff_app::simulate(&takeoff_app::SimulateOptions {
            model: a.model.spec(),
            set: a.model.sets()?,
            takeoff: a.take_off.map(Into::into).unwrap_or_default(),
        })?,
    };
    if let Some(path) = &a.out {
        write_file(path, sim.time_series_csv(a.dt).as_bytes(), a.force)?;
        ctx.note(format!("wrote the time series to {}", path.display()));
    }
    if a.json {
        super::output::print_out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&sim.document())?
        ))?;
    } else {
        super::output::print_out(&super::output::tidy_message(&describe(
            &sim.model,
            &sim.params,
            &sim.defaulted,
            &sim.summary,
        )))?;
    }
    Ok(if sim.took_off() {
        Status::Ok
    } else {
        super::explain(format!(
            "error: the jumper did not take off: {}",
            sim.summary.outcome.describe()
        ));
        Status::Failed
    })
}

/// The summary for people.
fn describe(
    model: &takeoff_model::Model,
    params: &[f64],
    defaulted: &[&str],
    s: &Summary,
) -> String {
    let mut o = String::new();
    let m = params[takeoff_model::TOUCHDOWN_PARAMS
        .iter()
        .position(|p| p.name == "mass_kg")
        .unwrap_or(0)];
    let r0 = params[3];
    let bw = m * takeoff_model::GRAVITY;
    let _ = writeln!(
        o,
        "{} ({}): {}",
        model.name(),
        model.effect_names().join(", "),
        s.outcome.describe()
    );
    if let (Some(tc), Some(v), Some(x)) = (s.contact_time_s, s.takeoff_velocity_m_s, s.x_jump_m) {
        let _ = writeln!(o, "  contact time          {:.1} ms", tc * 1e3);
        let _ = writeln!(o, "  jump distance x_JUMP  {x:.2} m");
        let _ = writeln!(
            o,
            "  take-off velocity     {:.2} m/s forward, {:.2} m/s up ({:.1} deg)",
            v[0],
            v[1],
            s.takeoff_angle_deg.unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(
        o,
        "  max leg shortening    {:.3} m ({:.1}% of r0) at {:.1} ms",
        s.dr_max_m,
        100.0 * s.dr_max_m / r0,
        s.dr_max_time_s * 1e3
    );
    let _ = writeln!(
        o,
        "  active peak F_MAX     {:.0} N ({:.2} BW) at {:.1} ms",
        s.f_max_n,
        s.f_max_n / bw,
        s.f_max_time_s * 1e3
    );
    match (
        s.passive_peak_n,
        s.passive_peak_time_s,
        s.passive_impulse_share,
    ) {
        (Some(f), Some(t), Some(share)) => {
            let _ = writeln!(
                o,
                "  passive peak          {:.0} N ({:.2} BW) at {:.1} ms; {:.0}% of the vertical impulse",
                f,
                f / bw,
                t * 1e3,
                share * 100.0
            );
        }
        _ => {
            let _ = writeln!(o, "  passive peak          none");
        }
    }
    let _ = writeln!(
        o,
        "  stiffness (Eq. 3)     {} kN/m",
        fmt_sig(s.stiffness_eq3_n_per_m / 1e3)
    );
    let _ = writeln!(o, "parameters:");
    o += &params_text(model, params, defaulted);
    o
}
