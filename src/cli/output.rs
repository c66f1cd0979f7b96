//! Writing results: atomic files, parameter tables, JSON.

use super::Context;
use anyhow::Context as _;
use std::path::{Path, PathBuf};
use takeoff_model::Model;

/// Where a command that produces one result JSON (`fit`, `diagnose`,
/// `ladder`) puts it: the same four options, with the same meaning, on each.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ResultOutput {
    /// Print the result as JSON (instead of the text for people).
    #[arg(long)]
    pub json: bool,
    /// Write the result JSON to this file.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Also write a report (SVG figures and index.html) into this folder.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

impl ResultOutput {
    /// Refuses, before any work, a report folder that would be overwritten
    /// without `--force`.
    pub fn check_report_target(&self) -> anyhow::Result<()> {
        match &self.report {
            Some(dir) => super::report::check_target(dir, self.force),
            None => Ok(()),
        }
    }

    /// Writes the document `json` to `--out` (atomically), if given.
    pub fn write_json(&self, ctx: &Context, json: &impl serde::Serialize) -> anyhow::Result<()> {
        if let Some(out) = &self.out {
            write_file(
                out,
                serde_json::to_string_pretty(json)?.as_bytes(),
                self.force,
            )?;
            ctx.note(format!("wrote {}", out.display()));
        }
        Ok(())
    }

    /// Prints `json` with `--json`, else the text for people.
    pub fn print(
        &self,
        json: &impl serde::Serialize,
        text: impl FnOnce() -> String,
    ) -> anyhow::Result<()> {
        if self.json {
            println!("{}", serde_json::to_string_pretty(json)?);
        } else {
            print!("{}", text());
        }
        Ok(())
    }
}

/// Writes `bytes` to `path` atomically (a temporary file in the same folder,
/// then a rename), refusing to replace an existing file unless `force`.
pub fn write_file(path: &Path, bytes: &[u8], force: bool) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    takeoff_io::write_atomic(path, bytes, force)?;
    Ok(())
}

/// The parameters as a JSON object: name → {value, unit, defaulted}.
pub fn params_json(model: &Model, params: &[f64], defaulted: &[&str]) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for (s, v) in model.params().iter().zip(params) {
        map.insert(
            s.name.to_string(),
            serde_json::json!({
                "value": v,
                "unit": s.unit,
                "defaulted": defaulted.contains(&s.name),
            }),
        );
    }
    serde_json::Value::Object(map)
}

/// A value with a sensible number of significant digits for people.
pub fn fmt_sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (4 - a.log10().floor() as i32 - 1).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// The parameter list for people: `name = value unit`, with defaulted ones marked.
pub fn params_text(model: &Model, params: &[f64], defaulted: &[&str]) -> String {
    let mut out = String::new();
    for (s, v) in model.params().iter().zip(params) {
        let mark = if defaulted.contains(&s.name) {
            format!("  (default: {})", s.default_source)
        } else {
            String::new()
        };
        out += &format!(
            "  {:<22} {:>12} {:<14}{}\n",
            s.name,
            fmt_sig(*v),
            s.unit,
            mark
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_suit_the_magnitude() {
        assert_eq!(fmt_sig(14600.0), "14600");
        assert_eq!(fmt_sig(0.00336), "0.003360");
        assert_eq!(fmt_sig(5.31), "5.310");
        assert_eq!(fmt_sig(28183829.3), "2.818e7");
    }
}
