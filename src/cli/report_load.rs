//! Reading what a report shows from result files: a fit result (`takeoff fit
//! --out`), a diagnosis (`takeoff diagnose --out`), a ladder (`takeoff ladder
//! --out`), a batch folder (`summary.csv` and one result per jump), a sweep
//! folder (`grid.json`), or a demo folder (`fit.json`, and `diagnosis.json`,
//! `ladder.json` when present). The kind is told from the JSON's keys or
//! the folder's files. Measured forces are read again from the trial file the
//! result names, and the model is simulated again from the recorded parameters.

use anyhow::Context as _;
use serde_json::Value;
use std::path::{Path, PathBuf};
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::{FitResult, Measurement};
use takeoff_model::TouchDown;
use takeoff_report::*;

/// What a path holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One fit result.
    Fit,
    /// A diagnosis with its fit.
    Diagnosis,
    /// A ladder.
    Ladder,
    /// A batch folder.
    Batch,
    /// A sweep folder.
    Sweep,
    /// A demo folder (fit.json, diagnosis.json, ladder.json).
    Demo,
}

impl Kind {
    /// In words.
    pub fn describe(self) -> &'static str {
        match self {
            Kind::Fit => "a fit result",
            Kind::Diagnosis => "a diagnosis",
            Kind::Ladder => "a ladder",
            Kind::Batch => "a batch folder",
            Kind::Sweep => "a sweep folder",
            Kind::Demo => "a demo folder",
        }
    }
}

/// Tells the kind of a JSON document by its keys.
pub fn kind_of_json(v: &Value) -> Option<Kind> {
    let has = |k: &str| v.get(k).is_some();
    if has("rungs") {
        Some(Kind::Ladder)
    } else if has("candidates") && has("fit") {
        Some(Kind::Diagnosis)
    } else if has("parameters") && has("effects") {
        Some(Kind::Fit)
    } else {
        None
    }
}

/// Tells the kind of a path.
pub fn detect(path: &Path) -> anyhow::Result<Kind> {
    if path.is_dir() {
        return if path.join("grid.json").is_file() {
            Ok(Kind::Sweep)
        } else if path.join("summary.csv").is_file() {
            Ok(Kind::Batch)
        } else if path.join("fit.json").is_file() {
            Ok(Kind::Demo)
        } else {
            anyhow::bail!(
                "{} is not a result folder: a batch folder holds summary.csv (from `takeoff batch --out DIR`), a sweep folder grid.json (from `takeoff sweep --out DIR`), a demo folder fit.json",
                path.display()
            )
        };
    }
    let v = read_json(path)?;
    kind_of_json(&v).ok_or_else(|| {
        anyhow::anyhow!(
            "{} is not a takeoff result: expected a fit result (keys `parameters`, `effects`), a diagnosis (`candidates`, `fit`) or a ladder (`rungs`)",
            path.display()
        )
    })
}

fn read_json(path: &Path) -> anyhow::Result<Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not valid JSON", path.display()))
}

/// The trial file a result names: as recorded (relative to the current
/// folder), else relative to the result's folder, else its file name there.
pub fn resolve_trial(recorded: &str, result_path: &Path) -> anyhow::Result<PathBuf> {
    let rec = PathBuf::from(recorded);
    let dir = result_path.parent().unwrap_or(Path::new("."));
    let mut candidates = vec![rec.clone(), dir.join(&rec)];
    if let Some(name) = rec.file_name() {
        candidates.push(dir.join(name));
    }
    candidates.iter().find(|p| p.is_file()).cloned().ok_or_else(|| {
        anyhow::anyhow!(
            "the trial {recorded} named in {} was not found (looked in the current folder and beside the result); run `takeoff report` from the folder the fit ran in, or pass --trial FILE",
            result_path.display()
        )
    })
}

/// The measurement of a result, read again from its trial file. The
/// touch-down time is the one recorded with the result (`contact`), else
/// detected again with the default options.
fn measured_for(
    result: &FitResult,
    trial: &Path,
    contact: Option<&Value>,
    notes: &mut Vec<String>,
) -> anyhow::Result<Measured> {
    let t = takeoff_io::read_trial(trial)?;
    if !result.input_checksum.is_empty() && t.checksum != result.input_checksum {
        notes.push(format!(
            "{} has changed since it was fitted (its checksum differs from the result's): the measured curves may not be the ones the fit saw",
            trial.display()
        ));
    }
    let recorded = contact
        .and_then(|c| c.get("touchdown_s"))
        .and_then(Value::as_f64);
    let touchdown_s = match recorded {
        Some(td) => td,
        None => {
            t.detect_contact(&takeoff_io::ContactOptions::default())?
                .touchdown_s
        }
    };
    let noise = contact
        .and_then(|c| c.get("noise_sd_N"))
        .and_then(Value::as_f64);
    let values = result.model_values();
    if values.len() < takeoff_model::TOUCHDOWN_LEN {
        anyhow::bail!("the result holds no touch-down state");
    }
    let td = TouchDown::from_slice(&values);
    let m = Measurement {
        time_s: t.time_s.iter().map(|s| s - touchdown_s).collect(),
        fx_n: t.fx_n.clone(),
        fy_n: t.fy_n.clone(),
        contact_time_s: result.measured_contact_time_s,
        mass_kg: td.mass_kg,
        checksum: t.checksum.clone(),
    };
    Ok(Measured::new(&m, &td, noise, result.settings.margin_s))
}

/// A fit from its JSON (a fit result with `trial` and `contact`).
pub fn fit_from_json(
    v: &Value,
    path: &Path,
    trial: Option<&Path>,
    notes: &mut Vec<String>,
) -> anyhow::Result<FitData> {
    let result: FitResult = serde_json::from_value(v.clone())
        .with_context(|| format!("{} is not a complete fit result", path.display()))?;
    let recorded = v
        .get("trial")
        .and_then(Value::as_str)
        .unwrap_or_default()
        .to_string();
    let trial_path = match trial {
        Some(t) => t.to_path_buf(),
        None if recorded.is_empty() => {
            anyhow::bail!("{} names no trial; pass --trial FILE", path.display())
        }
        None => resolve_trial(&recorded, path)?,
    };
    let measured = measured_for(&result, &trial_path, v.get("contact"), notes)
        .with_context(|| format!("reading the trial of {}", path.display()))?;
    Ok(FitData::new(
        result,
        trial_path.display().to_string(),
        measured,
        None,
    ))
}

/// A ladder from its JSON.
pub fn ladder_from_json(
    v: &Value,
    path: &Path,
    trial: Option<&Path>,
    notes: &mut Vec<String>,
) -> anyhow::Result<LadderData> {
    let docs: Vec<RungDoc> = serde_json::from_value(v.get("rungs").cloned().unwrap_or(Value::Null))
        .with_context(|| format!("{}: the rungs are not a takeoff ladder", path.display()))?;
    let recorded = v
        .get("trial")
        .and_then(Value::as_str)
        .unwrap_or_default()
        .to_string();
    // The per-rung panels need a rung's fit (with its touch-down state) to
    // place the measurement; without one the ladder is drawn without panels.
    let first_fit: Option<FitResult> = v.get("rungs").and_then(Value::as_array).and_then(|r| {
        r.iter().find_map(|r| {
            r.get("fit")
                .and_then(|f| serde_json::from_value(f.clone()).ok())
        })
    });
    let measured = match &first_fit {
        Some(f) => {
            let tp = match trial {
                Some(t) => Some(t.to_path_buf()),
                None => resolve_trial(&recorded, path).ok(),
            };
            tp.and_then(|tp| measured_for(f, &tp, None, notes).ok())
        }
        None => None,
    };
    Ok(LadderData {
        kind: v
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or("automatic")
            .to_string(),
        trial: recorded,
        rungs: docs.into_iter().map(RungDoc::into_rung).collect(),
        measured,
    })
}

/// A squad from a batch folder.
pub fn squad_from_dir(dir: &Path, notes: &mut Vec<String>) -> anyhow::Result<SquadData> {
    let summary = dir.join("summary.csv");
    let mut rd = csv::Reader::from_path(&summary)
        .with_context(|| format!("cannot read {}", summary.display()))?;
    let headers = rd
        .headers()
        .with_context(|| format!("{}: no header", summary.display()))?
        .clone();
    let col = |n: &str| headers.iter().position(|h| h == n);
    let (Some(ct), Some(cs)) = (col("trial"), col("status")) else {
        anyhow::bail!(
            "{} is not a batch summary (no trial and status columns)",
            summary.display()
        );
    };
    let cm = col("message");
    let mut jumps = Vec::new();
    for rec in rd.records() {
        let rec = rec.with_context(|| format!("{}: a row cannot be read", summary.display()))?;
        let name = rec.get(ct).unwrap_or_default().to_string();
        let mut j = JumpData {
            status: rec.get(cs).unwrap_or_default().to_string(),
            message: cm.and_then(|c| rec.get(c)).unwrap_or_default().to_string(),
            fit: None,
            result: None,
            name,
        };
        let json = dir.join(format!("{}.json", j.name));
        if json.is_file() {
            let v = read_json(&json)?;
            match fit_from_json(&v, &json, None, notes) {
                Ok(f) => j.fit = Some(f),
                Err(e) => {
                    notes.push(format!("{}: drawn without its measurement: {e:#}", j.name));
                    j.result = serde_json::from_value(v).ok();
                }
            }
        }
        jumps.push(j);
    }
    let results: Vec<FitResult> = jumps
        .iter()
        .filter_map(|j| {
            j.fit
                .as_ref()
                .map(|f| f.result.clone())
                .or_else(|| j.result.clone())
        })
        .collect();
    if results.is_empty() {
        anyhow::bail!("{} holds no fit results", dir.display());
    }
    Ok(SquadData {
        dir: dir.display().to_string(),
        table: takeoff_fit::table1::compare(&results),
        jumps,
    })
}

/// A sweep from a folder with `grid.json`.
pub fn sweep_from_dir(dir: &Path) -> anyhow::Result<SweepData> {
    let path = dir.join("grid.json");
    let grid: GridDoc = serde_json::from_value(read_json(&path)?)
        .with_context(|| format!("{} is not a sweep grid", path.display()))?;
    grid.validate()
        .with_context(|| path.display().to_string())?;
    let about = format!("from {}", path.display());
    Ok(SweepData::from_grid(grid, about))
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "result".into())
}

/// Everything a report of `path` shows. `trial` replaces the trial file the
/// result names (for a fit, a diagnosis or a ladder).
pub fn load(path: &Path, trial: Option<&Path>) -> anyhow::Result<Input> {
    let kind = detect(path)?;
    let mut input = Input {
        source: format!("{} {}", kind.describe(), path.display()),
        ..Input::default()
    };
    let mut notes = Vec::new();
    match kind {
        Kind::Fit => {
            let f = fit_from_json(&read_json(path)?, path, trial, &mut notes)?;
            input.title = format!("Fit of {} to {}", f.result.model, stem(Path::new(&f.trial)));
            input.fit = Some(f);
            input.add_maps_around_fit();
        }
        Kind::Diagnosis => {
            let v = read_json(path)?;
            let d: Diagnosis = serde_json::from_value(v.clone())
                .with_context(|| format!("{} is not a complete diagnosis", path.display()))?;
            let f = fit_from_json(&v["fit"], path, trial, &mut notes)?;
            input.title = format!("Diagnosis of {} on {}", d.model, stem(Path::new(&f.trial)));
            input.fit = Some(f);
            input.diagnosis = Some(d);
            input.add_maps_around_fit();
        }
        Kind::Ladder => {
            let l = ladder_from_json(&read_json(path)?, path, trial, &mut notes)?;
            input.title = format!("Model ladder on {}", stem(Path::new(&l.trial)));
            input.ladder = Some(l);
        }
        Kind::Batch => {
            let s = squad_from_dir(path, &mut notes)?;
            input.title = format!("Squad {}: {} jumps", stem(path), s.jumps.len());
            input.squad = Some(s);
        }
        Kind::Sweep => {
            let s = sweep_from_dir(path)?;
            input.title = format!("Fig. 5 maps of {}", s.grid.model);
            input.sweep = Some(s);
        }
        Kind::Demo => {
            let fp = path.join("fit.json");
            let f = fit_from_json(&read_json(&fp)?, &fp, trial, &mut notes)?;
            input.title = format!("Fit of {} to {}", f.result.model, stem(Path::new(&f.trial)));
            let dp = path.join("diagnosis.json");
            if dp.is_file() {
                let d: Diagnosis = serde_json::from_value(read_json(&dp)?)
                    .with_context(|| format!("{} is not a complete diagnosis", dp.display()))?;
                input.diagnosis = Some(d);
            }
            let lp = path.join("ladder.json");
            if lp.is_file() {
                input.ladder = Some(ladder_from_json(&read_json(&lp)?, &lp, trial, &mut notes)?);
            }
            input.fit = Some(f);
            input.add_maps_around_fit();
        }
    }
    input.notes.extend(notes);
    Ok(input)
}

/// The default report folder of `path`: `<stem>-report` beside it.
pub fn default_out(path: &Path) -> PathBuf {
    let trimmed = path.components().as_path();
    let name = format!("{}-report", stem(trimmed));
    match trimmed.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.join(name),
        _ => PathBuf::from(name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_told_by_their_keys() {
        let fit = serde_json::json!({"parameters": {}, "effects": []});
        let diag = serde_json::json!({"candidates": [], "fit": {}});
        let ladder = serde_json::json!({"rungs": []});
        assert_eq!(kind_of_json(&fit), Some(Kind::Fit));
        assert_eq!(kind_of_json(&diag), Some(Kind::Diagnosis));
        assert_eq!(kind_of_json(&ladder), Some(Kind::Ladder));
        assert_eq!(kind_of_json(&serde_json::json!({"x": 1})), None);
    }

    #[test]
    fn the_default_folder_sits_beside_the_result() {
        assert_eq!(
            default_out(Path::new("fits/jump01.json")),
            PathBuf::from("fits/jump01-report")
        );
        assert_eq!(
            default_out(Path::new("fit.json")),
            PathBuf::from("fit-report")
        );
        assert_eq!(
            default_out(Path::new("squad-fits/")),
            PathBuf::from("squad-fits-report")
        );
    }
}
