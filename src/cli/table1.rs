//! `takeoff table1`: a squad's fits beside the paper's Table 1.

use super::output::write_file;
use super::{Context, Status};
use std::path::PathBuf;

pub const EXAMPLES: &str = "\
Examples:
  takeoff batch fixtures/squad/manifest.csv --out squad-fits/ && takeoff table1 squad-fits/
  takeoff table1 squad-fits/ --json
  takeoff table1 squad-fits/ --csv table1.csv

Reads every fit result (*.json) in the folder. Units as in the paper: k in kN/m,
eps in 10^-3 m/deg, log d = log10 of d in SI units, v2 in m/s, its direction in deg.";

/// Options of `table1`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A folder of fit results (from `takeoff batch`).
    pub dir: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write the table as CSV to this file.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Replace an existing CSV file.
    #[arg(long)]
    pub force: bool,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    let t = takeoff_app::table1(&a.dir)?;
    for s in &t.skipped {
        ctx.note(format!("skipped {s}: not a fit result"));
    }
    if let Some(path) = &a.csv {
        write_file(path, t.table.to_csv().as_bytes(), a.force)?;
        ctx.note(format!("wrote {}", path.display()));
    }
    if a.json {
        super::output::print_out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&t.document())?
        ))?;
    } else {
        super::output::print_out(&t.table.to_text())?;
    }
    Ok(Status::Ok)
}
