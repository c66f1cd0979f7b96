//! Reading what `takeoff report` draws: a result document (`takeoff fit
//! --out`, `diagnose --out`, `ladder --out`), a batch folder (`summary.json`
//! and one fit document per jump), a sweep folder (`grid.json`), or a demo
//! folder (`fit.json`, and `diagnosis.json`, `ladder.json` when present).
//! Documents are read through their types (`takeoff_report::document`),
//! told apart by their `kind`. The measured forces are read again from the
//! trial a document names, with the options it records (`read_options`),
//! and placed at the contact it records; the model is simulated again from
//! the recorded parameters.

use anyhow::Context as _;
use std::path::{Path, PathBuf};
use takeoff_fit::{FitResult, Measurement};
use takeoff_model::TouchDown;
use takeoff_report::document::{
    BatchDocument, ContactRecord, Document, FitDocument, LadderDocument, SweepDocument,
};
use takeoff_report::{FitData, Input, JumpData, LadderData, Measured, SquadData};

/// Reads the result document at `path`.
pub fn read_document(path: &Path) -> anyhow::Result<Document> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    Document::from_json(&text)
        .with_context(|| format!("{} is not a takeoff result", path.display()))
}

/// Reads the document at `path`, which must be of the kind `want` picks.
fn read_as<T>(
    path: &Path,
    want: &str,
    pick: impl FnOnce(Document) -> Option<T>,
) -> anyhow::Result<T> {
    let doc = read_document(path)?;
    let kind = doc.kind();
    pick(doc).ok_or_else(|| {
        anyhow::anyhow!(
            "{} holds a {kind} document, expected a {want}",
            path.display()
        )
    })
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

/// The trial file to read: `given` (`--trial`), else the one recorded.
fn trial_path(recorded: &str, result_path: &Path, given: Option<&Path>) -> anyhow::Result<PathBuf> {
    match given {
        Some(t) => Ok(t.to_path_buf()),
        None if recorded.is_empty() => {
            anyhow::bail!(
                "{} names no trial; pass --trial FILE",
                result_path.display()
            )
        }
        None => resolve_trial(recorded, result_path),
    }
}

/// The measurement a result was fitted to, read again from `trial` with the
/// recorded options and put on the time base of the recorded touch-down.
fn measurement_of(
    result: &FitResult,
    trial: &Path,
    read_options: &serde_json::Value,
    contact: &ContactRecord,
    notes: &mut Vec<String>,
) -> anyhow::Result<Measurement> {
    let options: takeoff_io::ReadOptions = serde_json::from_value(read_options.clone())
        .map_err(|e| anyhow::anyhow!("the result's read_options cannot be read: {e}"))?;
    let loaded = takeoff_io::read_trial(trial, &options)?;
    if !result.input_checksum.is_empty() && loaded.trial.checksum != result.input_checksum {
        notes.push(format!(
            "{} has changed since it was fitted (its checksum differs from the result's): the measured curves may not be the ones the fit saw",
            trial.display()
        ));
    }
    // Read with the recorded options, the trial gives the recorded contact
    // again; the measured curves are placed at the recorded touch-down all the
    // same, so that an edited file is drawn where the fit saw it.
    let m = takeoff_app::trial::measurement_at(&loaded, contact.touchdown_s);
    for_result(result, m)
}

/// A measurement `m` with the contact time and body mass of `result`.
fn for_result(result: &FitResult, m: Measurement) -> anyhow::Result<Measurement> {
    let values = result.model_values();
    if values.len() < takeoff_model::TOUCHDOWN_LEN {
        anyhow::bail!("the result holds no touch-down state");
    }
    let td = TouchDown::from_slice(&values);
    Ok(Measurement {
        contact_time_s: result.measured_contact_time_s,
        mass_kg: td.mass_kg,
        ..m
    })
}

/// The measurement of a fit document (read from `path`) and the trial file read.
fn fit_measurement(
    doc: &FitDocument,
    path: &Path,
    trial: Option<&Path>,
    notes: &mut Vec<String>,
) -> anyhow::Result<(Measurement, PathBuf)> {
    let tp = trial_path(&doc.trial, path, trial)?;
    let m = measurement_of(&doc.result, &tp, &doc.read_options, &doc.contact, notes)
        .with_context(|| format!("reading the trial of {}", path.display()))?;
    Ok((m, tp))
}

/// The report of a fit document, and the measurement read for it; the
/// trial shown is the file read.
fn fit_report(
    doc: &FitDocument,
    path: &Path,
    trial: Option<&Path>,
    source: String,
    notes: &mut Vec<String>,
) -> anyhow::Result<(Input, Measurement)> {
    let (m, tp) = fit_measurement(doc, path, trial, notes)?;
    let mut input = Input::of_fit(doc, &m, None, source);
    if let Some(f) = &mut input.fit {
        f.trial = tp.display().to_string();
    }
    Ok((input, m))
}

/// The measurement of a ladder document, for its panels and final fit
/// (none, with a note, when the trial cannot be read).
fn ladder_measurement(
    doc: &LadderDocument,
    path: &Path,
    trial: Option<&Path>,
    notes: &mut Vec<String>,
) -> Option<Measurement> {
    let first = doc.rungs.first()?;
    let read = trial_path(&doc.trial, path, trial)
        .and_then(|tp| measurement_of(&first.fit, &tp, &doc.read_options, &doc.contact, notes));
    match read {
        Ok(m) => Some(m),
        Err(e) => {
            notes.push(format!(
                "the ladder is drawn without its measurement: {e:#}"
            ));
            None
        }
    }
}

/// A squad from a batch folder: its `summary.json` and each jump's fit document.
pub fn squad_from_dir(dir: &Path, notes: &mut Vec<String>) -> anyhow::Result<SquadData> {
    let summary_path = dir.join("summary.json");
    let summary: BatchDocument = read_as(&summary_path, "batch summary", |d| match d {
        Document::Batch(b) => Some(b),
        _ => None,
    })?;
    let mut jumps = Vec::new();
    for row in &summary.jumps {
        let mut j = JumpData {
            name: row.trial.clone(),
            status: row.status.clone(),
            message: row.message.clone(),
            fit: None,
            result: None,
        };
        if let Some(file) = &row.result {
            let path = dir.join(file);
            let doc = read_as(&path, "fit", |d| match d {
                Document::Fit(f) => Some(*f),
                _ => None,
            })?;
            match jump_fit(&doc, &path, notes) {
                Ok(f) => j.fit = Some(f),
                Err(e) => {
                    notes.push(format!("{}: drawn without its measurement: {e:#}", j.name));
                    j.result = Some(doc.result);
                }
            }
        }
        jumps.push(j);
    }
    squad_of(dir, jumps)
}

/// A jump's fit read from its document at `path`, with its measurement read again.
pub fn jump_fit_of(path: &Path, notes: &mut Vec<String>) -> anyhow::Result<FitData> {
    let doc = read_as(path, "fit", |d| match d {
        Document::Fit(f) => Some(*f),
        _ => None,
    })?;
    jump_fit(&doc, path, notes)
}

/// A jump's fit with its measurement read again.
fn jump_fit(doc: &FitDocument, path: &Path, notes: &mut Vec<String>) -> anyhow::Result<FitData> {
    let (m, tp) = fit_measurement(doc, path, None, notes)?;
    let measured = Measured::of_fit(&doc.result, &m, doc.contact.noise_sd_n);
    Ok(FitData::new(
        doc.result.clone(),
        tp.display().to_string(),
        measured,
        None,
    ))
}

/// A squad of jumps with Table 1 beside it.
pub fn squad_of(dir: &Path, jumps: Vec<JumpData>) -> anyhow::Result<SquadData> {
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

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "result".into())
}

/// Everything a report of `path` shows. `trial` replaces the trial file the
/// result names (for a fit, a diagnosis or a ladder).
pub fn load(path: &Path, trial: Option<&Path>) -> anyhow::Result<Input> {
    let mut notes = Vec::new();
    let mut input = if path.is_dir() {
        load_dir(path, trial, &mut notes)?
    } else {
        match read_document(path)? {
            Document::Fit(doc) => {
                let source = format!("a fit result {}", path.display());
                fit_report(&doc, path, trial, source, &mut notes)?.0
            }
            Document::Diagnosis(doc) => {
                let source = format!("a diagnosis {}", path.display());
                let (m, tp) = fit_measurement(&doc.fit, path, trial, &mut notes)?;
                let mut input = Input::of_diagnosis(&doc, &m, None, source);
                if let Some(f) = &mut input.fit {
                    f.trial = tp.display().to_string();
                }
                input
            }
            Document::Ladder(doc) => {
                let source = format!("a ladder {}", path.display());
                let m = ladder_measurement(&doc, path, trial, &mut notes);
                Input::of_ladder(&doc, m.as_ref(), source)
            }
            Document::Sweep(doc) => {
                takeoff_report::validate_grid(&doc.grid)
                    .with_context(|| path.display().to_string())?;
                let about = format!("from {}", path.display());
                Input::of_sweep(&doc, about, format!("a sweep grid {}", path.display()))
            }
            // A batch summary names its jumps' documents beside it.
            Document::Batch(_) => {
                load_dir(path.parent().unwrap_or(Path::new(".")), trial, &mut notes)?
            }
        }
    };
    input.notes.extend(notes);
    Ok(input)
}

/// A batch, sweep or demo folder.
fn load_dir(path: &Path, trial: Option<&Path>, notes: &mut Vec<String>) -> anyhow::Result<Input> {
    if path.join("grid.json").is_file() {
        let gp = path.join("grid.json");
        let doc: SweepDocument = read_as(&gp, "sweep", |d| match d {
            Document::Sweep(s) => Some(*s),
            _ => None,
        })?;
        takeoff_report::validate_grid(&doc.grid).with_context(|| gp.display().to_string())?;
        let about = format!("from {}", gp.display());
        Ok(Input::of_sweep(
            &doc,
            about,
            format!("a sweep folder {}", path.display()),
        ))
    } else if path.join("summary.json").is_file() {
        let s = squad_from_dir(path, notes)?;
        Ok(Input {
            title: format!("Squad {}: {} jumps", stem(path), s.jumps.len()),
            source: format!("a batch folder {}", path.display()),
            squad: Some(s),
            ..Input::default()
        })
    } else if path.join("fit.json").is_file() {
        let fp = path.join("fit.json");
        let fit: FitDocument = read_as(&fp, "fit", |d| match d {
            Document::Fit(f) => Some(*f),
            _ => None,
        })?;
        let input = fit_report(
            &fit,
            &fp,
            trial,
            format!("a demo folder {}", path.display()),
            notes,
        )?;
        let (mut input, fit_m) = input;
        let dp = path.join("diagnosis.json");
        if dp.is_file() {
            let d = read_as(&dp, "diagnosis", |d| match d {
                Document::Diagnosis(d) => Some(*d),
                _ => None,
            })?;
            input.diagnosis = Some(d.diagnosis);
        }
        let lp = path.join("ladder.json");
        if lp.is_file() {
            let l = read_as(&lp, "ladder", |d| match d {
                Document::Ladder(l) => Some(*l),
                _ => None,
            })?;
            // The demo's ladder was fitted to the same reading of the same
            // trial as its fit: that trial is read once.
            let same = l.trial == fit.trial
                && l.read_options == fit.read_options
                && l.contact == fit.contact;
            let m = match l.rungs.first() {
                Some(r) if same => for_result(&r.fit, fit_m).ok(),
                _ => ladder_measurement(&l, &lp, trial, notes),
            };
            let measured = m.as_ref().and_then(|m| {
                l.rungs
                    .first()
                    .map(|r| Measured::of_fit(&r.fit, m, l.contact.noise_sd_n))
            });
            input.ladder = Some(LadderData::new(&l, measured));
        }
        Ok(input)
    } else {
        anyhow::bail!(
            "{} is not a result folder: a batch folder holds summary.json (from `takeoff batch --out DIR`), a sweep folder grid.json (from `takeoff sweep --out DIR`), a demo folder fit.json",
            path.display()
        )
    }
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
