//! `takeoff sweep`: the Fig. 5 maps over angle of attack × leg stiffness.

use super::model_args::ModelArgs;
use super::output::write_file;
use super::{Context, Status};
use anyhow::Context as _;
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_model::{sweep, Axis, SimSettings};
use takeoff_report::document::SweepDocument;

pub const EXAMPLES: &str = "\
Examples:
  takeoff sweep --model two-mass --alpha 40:85:46 --stiffness 5000:50000:46 --out fig5/
  takeoff sweep --model spring-mass --alpha 50:80:31 --stiffness 10000:30000:21 --set vx_m_s=9.5 --out fast/ --json
  takeoff sweep --model two-mass --out fig5/ --report fig5-report/

Writes into the folder: sweep.csv (one row per cell), x_jump_m.csv, dr_max_m.csv and
f_max_N.csv (matrices: one row per angle of attack, one column per stiffness), grid.json.
Stiffness is in N/m, angles in degrees; cells where the jumper does not take off are empty.";

/// Options of `sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    model: ModelArgs,
    /// Angle of attack grid, FROM:TO:N (degrees, N values inclusive).
    #[arg(long, value_name = "FROM:TO:N", default_value = "40:85:46")]
    alpha: String,
    /// Leg stiffness grid, FROM:TO:N (N/m, N values inclusive).
    #[arg(long, value_name = "FROM:TO:N", default_value = "5000:50000:46")]
    stiffness: String,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Also print the grid as JSON on stdout.
    #[arg(long)]
    json: bool,
    /// Replace existing output files.
    #[arg(long)]
    force: bool,
    /// Also write the maps as SVG figures with an index.html into this folder.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

/// Parses `FROM:TO:N`.
fn parse_axis(name: &str, flag: &str, s: &str) -> anyhow::Result<Axis> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || format!("--{flag} {s}: expected FROM:TO:N, for example --{flag} 40:85:46");
    if parts.len() != 3 {
        anyhow::bail!(bad());
    }
    let from: f64 = parts[0].trim().parse().with_context(bad)?;
    let to: f64 = parts[1].trim().parse().with_context(bad)?;
    let n: usize = parts[2].trim().parse().with_context(bad)?;
    if n == 0 || n > 1000 {
        anyhow::bail!("--{flag} {s}: N must be between 1 and 1000");
    }
    if !(from.is_finite() && to.is_finite()) {
        anyhow::bail!(
            "--{flag} {s}: FROM and TO must be finite numbers, for example --{flag} 40:85:46"
        );
    }
    Ok(Axis::new(name, from, to, n))
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    if let Some(dir) = &a.report {
        super::report::check_target(dir, a.force)?;
    }
    let r = a.model.spec().resolve(
        takeoff_app::simulate::DEFAULT_SIMULATE_MODEL,
        &[],
        &a.model.sets()?,
    )?;
    let x = parse_axis("angle_of_attack_deg", "alpha", &a.alpha)?;
    let y = parse_axis("k", "stiffness", &a.stiffness)?;
    let cells = (x.n * y.n) as u64;
    // Each cell: its values and outcome in memory, a row of text in each file.
    super::limits::memory(
        "alpha and --stiffness",
        format!("{} × {}", x.n, y.n),
        cells as f64,
        1024.0,
        "cells",
        |n| format!("give fewer grid points (at most {n:.0} cells)"),
    )?;
    let bar = ctx.progress(cells, "sweep");
    let grid = sweep(&r.model, &r.params, &x, &y, &SimSettings::DEFAULT, &|| {
        bar.inc(1)
    })?;
    bar.finish_and_clear();
    let doc = SweepDocument::new(grid);
    let grid = &doc.grid;
    write_grid(&a.out, &doc, a.force)?;
    ctx.note(format!(
        "{} cells of {} written to {} (sweep.csv, x_jump_m.csv, dr_max_m.csv, f_max_N.csv, grid.json)",
        cells,
        r.model.name(),
        a.out.display()
    ));
    if let Some(dir) = &a.report {
        let about = format!("every other parameter as given ({})", a.out.display());
        let source = format!("sweep written to {}", a.out.display());
        let mut input = takeoff_report::Input::of_sweep(&doc, about, source);
        let unit = |name: &str| {
            r.model
                .params()
                .iter()
                .find(|s| s.name == name)
                .map(|s| s.unit.to_string())
        };
        if let (Some(ux), Some(uy), Some(data)) =
            (unit(&x.name), unit(&y.name), input.sweep.as_mut())
        {
            data.units = (ux, uy);
        }
        input.title = format!("Fig. 5 maps of {}", r.model.name());
        let index = super::report::write(ctx, &input, dir, a.force)?;
        ctx.note(format!("report written to {}", index.display()));
    }
    if a.json {
        super::output::print_out(&format!("{}\n", serde_json::to_string_pretty(&doc)?))?;
    } else {
        let mut text = format!(
            "optimum angle of attack per stiffness ({}):\n",
            r.model.name()
        );
        let step = (y.n / 10).max(1);
        for (j, best) in grid.best_along_x().iter().enumerate().step_by(step) {
            match best {
                Some((alpha, d)) => writeln!(
                    text,
                    "  k = {:6.1} kN/m: alpha0 = {alpha:5.1} deg, x_jump = {d:.2} m",
                    grid.y_values[j] / 1e3
                ),
                None => writeln!(
                    text,
                    "  k = {:6.1} kN/m: no take-off",
                    grid.y_values[j] / 1e3
                ),
            }?;
        }
        super::output::print_out(&text)?;
    }
    let failed = grid.outcome.iter().filter(|o| *o != "took-off").count();
    if failed > 0 {
        ctx.note(format!(
            "{failed} of {cells} cells did not take off (empty in the CSV files)"
        ));
    }
    Ok(Status::Ok)
}

/// Writes the grid files into `dir`.
fn write_grid(dir: &std::path::Path, doc: &SweepDocument, force: bool) -> anyhow::Result<()> {
    let g = &doc.grid;
    let cell = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
    let mut long = String::from(
        "angle_of_attack_deg,k_N_per_m,x_jump_m,dr_max_m,f_max_N,contact_time_s,outcome\n",
    );
    for i in 0..g.x.n {
        for j in 0..g.y.n {
            let c = i * g.y.n + j;
            let _ = writeln!(
                long,
                "{},{},{},{},{},{},{}",
                g.x_values[i],
                g.y_values[j],
                cell(g.x_jump_m[c]),
                cell(g.dr_max_m[c]),
                cell(g.f_max_n[c]),
                cell(g.contact_time_s[c]),
                g.outcome[c]
            );
        }
    }
    write_file(&dir.join("sweep.csv"), long.as_bytes(), force)?;
    for (name, field) in [
        ("x_jump_m", &g.x_jump_m),
        ("dr_max_m", &g.dr_max_m),
        ("f_max_N", &g.f_max_n),
    ] {
        let mut m = String::from("angle_of_attack_deg\\k_N_per_m");
        for k in &g.y_values {
            let _ = write!(m, ",{k}");
        }
        m.push('\n');
        for i in 0..g.x.n {
            let _ = write!(m, "{}", g.x_values[i]);
            for j in 0..g.y.n {
                let _ = write!(m, ",{}", cell(field[i * g.y.n + j]));
            }
            m.push('\n');
        }
        write_file(&dir.join(format!("{name}.csv")), m.as_bytes(), force)?;
    }
    write_file(
        &dir.join("grid.json"),
        serde_json::to_string_pretty(doc)?.as_bytes(),
        force,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_bad_ones_explain_the_form() {
        let a = parse_axis("k", "stiffness", "5000:50000:10").unwrap();
        assert_eq!((a.from, a.to, a.n), (5000.0, 50000.0, 10));
        assert!(parse_axis("k", "stiffness", "5000-50000")
            .unwrap_err()
            .to_string()
            .contains("FROM:TO:N"));
        assert!(parse_axis("k", "stiffness", "1:2:0").is_err());
    }
}
