//! Writing results: atomic files, parameter tables, JSON.

use anyhow::Context as _;
use std::path::Path;
use takeoff_model::Model;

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
