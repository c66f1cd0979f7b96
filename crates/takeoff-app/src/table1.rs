//! A squad's fits beside the paper's Table 1 (`takeoff table1`).

use anyhow::Context as _;
use std::path::{Path, PathBuf};
use takeoff_fit::table1::Table1;
use takeoff_fit::FitResult;
use takeoff_report::document::Document;

/// Fit results of a folder, each with its file stem.
pub type NamedResults = Vec<(String, FitResult)>;

/// Reads the fit results of a folder; also returns the files skipped because they are
/// not fit results.
pub fn read_results(dir: &Path) -> anyhow::Result<(NamedResults, Vec<String>)> {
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

/// A squad beside Table 1.
pub struct Table1Outcome {
    /// The model of the fits.
    pub model: String,
    /// The comparison.
    pub table: Table1,
    /// The files of the folder that are not fit results.
    pub skipped: Vec<String>,
    /// The fits, by file stem.
    pub fits: Vec<String>,
}

/// Sets the fit results in `dir` (a batch folder) beside the paper's Table 1. The fits
/// must be of one model.
pub fn table1(dir: &Path) -> anyhow::Result<Table1Outcome> {
    let (fits, skipped) = read_results(dir)?;
    if fits.is_empty() {
        anyhow::bail!(
            "{} holds no fit results; run `takeoff batch MANIFEST --out {}` first",
            dir.display(),
            dir.display()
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
            dir.display(),
            models.len(),
            list.join("; "),
            dir.display()
        );
    }
    let names = fits.iter().map(|(n, _)| n.clone()).collect();
    let model = models[0].0.clone();
    let results: Vec<FitResult> = fits.into_iter().map(|(_, r)| r).collect();
    Ok(Table1Outcome {
        model,
        table: takeoff_fit::table1::compare(&results),
        skipped,
        fits: names,
    })
}

impl Table1Outcome {
    /// The document `takeoff table1 --json` prints: the keys every document starts with
    /// (`kind` `table1`, `schema_version`, `tool`, `tool_version`, `trial` null,
    /// `model`), then the table.
    pub fn document(&self) -> serde_json::Value {
        use takeoff_report::document::{SCHEMA_VERSION, TOOL, TOOL_VERSION};
        let mut doc = serde_json::Map::new();
        doc.insert("kind".into(), "table1".into());
        doc.insert("schema_version".into(), SCHEMA_VERSION.into());
        doc.insert("tool".into(), TOOL.into());
        doc.insert("tool_version".into(), TOOL_VERSION.into());
        doc.insert("trial".into(), serde_json::Value::Null);
        doc.insert("model".into(), self.model.clone().into());
        if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&self.table) {
            doc.extend(m);
        }
        serde_json::Value::Object(doc)
    }
}
