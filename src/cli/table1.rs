//! `takeoff table1`: a squad's fits beside the paper's Table 1.

use super::output::write_file;
use super::{Context, Status};
use anyhow::Context as _;
use std::path::PathBuf;
use takeoff_fit::FitResult;
use takeoff_report::document::Document;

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

/// Fit results of a folder, each with its file stem.
pub type NamedResults = Vec<(String, FitResult)>;

/// Reads the fit results of a folder; also returns the files skipped
/// because they are not fit results.
pub fn read_results(dir: &std::path::Path) -> anyhow::Result<(NamedResults, Vec<String>)> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    entries.sort();
    let mut fits = Vec::new();
    let mut skipped = Vec::new();
    for p in entries {
        let text =
            std::fs::read_to_string(&p).with_context(|| format!("cannot read {}", p.display()))?;
        match Document::from_json(&text) {
            Ok(Document::Fit(doc)) => fits.push((
                p.file_stem()
                    .map(|s| s.to_string_lossy().to_string())
                    .unwrap_or_default(),
                doc.result,
            )),
            // A batch folder's summary.json is a document, not a fit.
            Ok(Document::Batch(_)) => {}
            Ok(_) => skipped.push(p.display().to_string()),
            Err(_) => skipped.push(p.display().to_string()),
        }
    }
    Ok((fits, skipped))
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    let (fits, skipped) = read_results(&a.dir)?;
    for s in &skipped {
        ctx.note(format!("skipped {s}: not a fit result"));
    }
    if fits.is_empty() {
        anyhow::bail!(
            "{} holds no fit results; run `takeoff batch MANIFEST --out {}` first",
            a.dir.display(),
            a.dir.display()
        );
    }
    let mut models: Vec<(String, Vec<String>)> = Vec::new();
    for (name, r) in &fits {
        match models.iter_mut().find(|(m, _)| *m == r.model) {
            Some((_, names)) => names.push(name.clone()),
            None => models.push((r.model.clone(), vec![name.clone()])),
        }
    }
    if models.len() > 1 {
        let list: Vec<String> = models
            .iter()
            .map(|(m, names)| {
                format!(
                    "{m}: {} ({}{})",
                    names.len(),
                    names.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
                    if names.len() > 3 { ", ..." } else { "" }
                )
            })
            .collect();
        anyhow::bail!(
            "{} holds fits of {} models ({}); a table averages the parameters of one model: \
             move the others to another folder, or refit the squad with one --model \
             (takeoff batch MANIFEST --model NAME --out {} --force)",
            a.dir.display(),
            models.len(),
            list.join("; "),
            a.dir.display()
        );
    }
    let results: Vec<FitResult> = fits.into_iter().map(|(_, r)| r).collect();
    let table = takeoff_fit::table1::compare(&results);
    if let Some(path) = &a.csv {
        write_file(path, table.to_csv().as_bytes(), a.force)?;
        ctx.note(format!("wrote {}", path.display()));
    }
    if a.json {
        super::output::print_out(&format!("{}\n", serde_json::to_string_pretty(&table)?))?;
    } else {
        super::output::print_out(&table.to_text())?;
    }
    Ok(Status::Ok)
}
