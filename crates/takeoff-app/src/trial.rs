//! A trial read once: from a file ([`Trial::read`]) or from arrays ([`Trial::from_arrays`]),
//! with its measurement on the touch-down time base, the one place a trial becomes the
//! fit crate's input ([`measurement`]).

use crate::options::ReadSettings;
use std::cell::Cell;
use std::path::{Path, PathBuf};
use takeoff_fit::{Measurement, ParamSource};
use takeoff_io::{
    LoadedTrial, MetaOverrides, TouchdownState, TrialArrays, TrialMeta, ValueSource, ZeroThreshold,
};

thread_local! {
    /// Trials read by [`Trial::read`] and [`Trial::from_arrays`] on this thread.
    static READS: Cell<usize> = const { Cell::new(0) };
}

/// How many trials have been read on this thread (the commands read on the thread that
/// runs them; a batch reads one per jump on its pool): a test holds a command to one.
pub fn reads_on_this_thread() -> usize {
    READS.with(Cell::get)
}

/// A trial read once, with what it was read with.
#[derive(Debug, Clone)]
pub struct Trial {
    /// The trial file as given (or the name given to arrays).
    pub path: PathBuf,
    /// The trial, its contact, its touch-down state and the options it was read with.
    pub loaded: LoadedTrial,
    /// Its measurement on the touch-down time base ([`measurement`]).
    pub measurement: Measurement,
    /// The `set` values it was read with (touch-down values and model parameters).
    pub sets: Vec<(String, f64)>,
}

impl Trial {
    /// Reads `path` once: the file (CSV with its sidecar, text, OpenSim or C3D), its
    /// metadata with `settings.meta` and the touch-down values of `settings.set` over
    /// them, the checks, its contact.
    pub fn read(path: &Path, settings: &ReadSettings) -> anyhow::Result<Trial> {
        settings.check_limits()?;
        check_looks_like_a_table(path)?;
        if let Some(plate) = settings.plate {
            let ext = path
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .unwrap_or_default();
            if matches!(ext.as_str(), "csv" | "tsv" | "txt") {
                anyhow::bail!(
                    "--plate {plate}: {} is a text trial, which holds the forces of one plate; \
                     drop --plate (it chooses a plate of a C3D or OpenSim .mot/.sto file)",
                    path.display()
                );
            }
        }
        let options = settings.read_options()?;
        READS.with(|r| r.set(r.get() + 1));
        let loaded = takeoff_io::read_trial(path, &options)?;
        Ok(Trial::of_loaded(
            path.to_path_buf(),
            loaded,
            settings.set.clone(),
        ))
    }

    /// A trial from arrays in memory (time in s, forces in N on the athlete, the
    /// touch-down values in `arrays.meta` as a sidecar holds them), checked as a trial
    /// file is ([`takeoff_io::load_arrays`]); `settings` as for [`Trial::read`] (its file
    /// layout options do not apply). Arrays written from a trial CSV in takeoff's own
    /// form (`fixtures/trials/demo.csv`) give the same trial, checksum included, so the
    /// same documents when `arrays.name` is the file's path.
    pub fn from_arrays(arrays: &TrialArrays, settings: &ReadSettings) -> anyhow::Result<Trial> {
        settings.check_limits()?;
        let options = settings.read_options()?;
        READS.with(|r| r.set(r.get() + 1));
        let loaded = takeoff_io::load_arrays(arrays, &options)?;
        Ok(Trial::of_loaded(
            arrays.name.clone(),
            loaded,
            settings.set.clone(),
        ))
    }

    /// A trial already loaded by the io crate.
    pub fn of_loaded(path: PathBuf, loaded: LoadedTrial, sets: Vec<(String, f64)>) -> Trial {
        let measurement = measurement(&loaded);
        Trial {
            path,
            loaded,
            measurement,
            sets,
        }
    }

    /// The trial's warnings (clipping, a reversed horizontal axis) and what the
    /// recording shows of its plate (zero-thresholding), as sentences.
    pub fn warnings(&self) -> Vec<String> {
        let mut w: Vec<String> = self
            .loaded
            .trial
            .warnings
            .iter()
            .map(|w| format!("warning: {w}"))
            .collect();
        if let Some(z) = &self.loaded.zero_threshold {
            w.push(zero_threshold_note(z));
        }
        w
    }

    /// The options the trial was read with, as a document records them
    /// (`read_options`), so that `takeoff report` reads the same forces again.
    pub fn read_options_json(&self) -> serde_json::Value {
        serde_json::to_value(&self.loaded.options).expect("read options serialise")
    }

    /// The touch-down state as the model's parameters ([`touchdown_params`]).
    pub fn touchdown_params(&self) -> Vec<(String, f64)> {
        touchdown_params(&self.loaded.touchdown)
    }

    /// Where the fixed value of parameter `name` came from: the touch-down values as
    /// read (sidecar, C3D, `set` or a manifest row), an effect parameter given in `set`;
    /// `None` (the default) otherwise.
    pub fn source_of(&self, name: &str) -> Option<ParamSource> {
        if let Some(s) = self.loaded.sources.of(name) {
            return Some(match s {
                ValueSource::Sidecar => ParamSource::Sidecar,
                ValueSource::C3d => ParamSource::C3d,
                ValueSource::Set => ParamSource::Set,
            });
        }
        self.sets
            .iter()
            .any(|(n, _)| n == name)
            .then_some(ParamSource::Set)
    }

    /// The contact as a document records it.
    pub fn contact_record(&self) -> takeoff_report::document::ContactRecord {
        contact_record(&self.loaded.contact)
    }
}

/// The contact of a trial as a document records it.
pub fn contact_record(c: &takeoff_io::Contact) -> takeoff_report::document::ContactRecord {
    takeoff_report::document::ContactRecord {
        touchdown_s: c.touchdown_s,
        takeoff_s: c.takeoff_s,
        contact_time_s: c.contact_time_s(),
        threshold_on_n: c.threshold_on_n,
        threshold_off_n: c.threshold_off_n,
        baseline_n: c.baseline_n,
        noise_sd_n: c.noise_sd_n,
    }
}

/// The metadata overrides of a run: `base` (a manifest row's values, or
/// nothing) with the touch-down values among the `--set` pairs over it. The
/// other pairs are model parameters and are left to the model.
pub fn meta_overrides(sets: &[(String, f64)], base: &TrialMeta) -> MetaOverrides {
    let mut o = MetaOverrides {
        meta: base.clone(),
        ..MetaOverrides::default()
    };
    for (name, value) in sets {
        match name.as_str() {
            "mass_kg" => o.meta.mass_kg = Some(*value),
            "leg_length_m" => o.meta.leg_length_m = Some(*value),
            "angle_of_attack_deg" => o.meta.angle_of_attack_deg = Some(*value),
            "vx_m_s" => o.vx_m_s = Some(*value),
            "vy_m_s" => o.vy_m_s = Some(*value),
            _ => {}
        }
    }
    o
}

/// The measurement to fit: the trial's forces on the time base of its
/// detected touch-down, with the contact time, the body mass and the file's
/// checksum. The one place a trial becomes the fit crate's input. Only the
/// contact's neighbourhood ([`LoadedTrial::window`]) is kept: in a record of
/// several stances the others are not the fit's flight.
pub fn measurement(loaded: &LoadedTrial) -> Measurement {
    measurement_at(loaded, loaded.contact.touchdown_s)
}

/// [`measurement`] on the time base of a touch-down at `touchdown_s` on the
/// file's clock: a report places the forces where the fit it draws saw them.
pub fn measurement_at(loaded: &LoadedTrial, touchdown_s: f64) -> Measurement {
    let w = loaded.window.clone();
    Measurement {
        time_s: loaded.trial.time_s[w.clone()]
            .iter()
            .map(|t| t - touchdown_s)
            .collect(),
        fx_n: loaded.trial.fx_n[w.clone()].to_vec(),
        fy_n: loaded.trial.fy_n[w].to_vec(),
        contact_time_s: loaded.contact.contact_time_s(),
        mass_kg: loaded.touchdown.mass_kg,
        checksum: loaded.trial.checksum.clone(),
    }
}

/// The clip levels of the trial's clipped (saturated) channels, as found by the reader
/// ([`takeoff_io::TrialWarning::Clipped`]): the fit censors the samples at them.
pub fn censoring(loaded: &LoadedTrial) -> takeoff_fit::Censoring {
    let mut c = takeoff_fit::Censoring::default();
    let fx_max = loaded
        .trial
        .fx_n
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    for w in &loaded.trial.warnings {
        if let takeoff_io::TrialWarning::Clipped {
            column, value_n, ..
        } = w
        {
            match column.as_str() {
                takeoff_io::trial::FY_COLUMN => c.fy_max_n = Some(*value_n),
                takeoff_io::trial::FX_COLUMN if *value_n == fx_max => c.fx_max_n = Some(*value_n),
                takeoff_io::trial::FX_COLUMN => c.fx_min_n = Some(*value_n),
                _ => {}
            }
        }
    }
    c
}

/// What a command says of a zero-thresholded plate.
pub fn zero_threshold_note(z: &ZeroThreshold) -> String {
    match z.threshold_n {
        Some(t) => format!(
            "zero-thresholded plate (exact zeros below {t:.1} N in {:.0}% of the {} flight samples)",
            z.zero_share * 100.0,
            z.flight_samples
        ),
        None => format!(
            "zero-thresholded plate ({:.0}% of the {} flight samples exactly 0: the threshold cannot be measured in flight)",
            z.zero_share * 100.0,
            z.flight_samples
        ),
    }
}

/// The touch-down state as the model's parameters, (name, value) pairs; the
/// names are also the `--set` keys of [`meta_overrides`].
pub fn touchdown_params(td: &TouchdownState) -> Vec<(String, f64)> {
    [
        ("mass_kg", td.mass_kg),
        ("vx_m_s", td.velocity_m_s[0]),
        ("vy_m_s", td.velocity_m_s[1]),
        ("leg_length_m", td.leg_length_m),
        ("angle_of_attack_deg", td.angle_of_attack_deg),
    ]
    .into_iter()
    .map(|(name, value)| (name.to_string(), value))
    .collect()
}

/// Refuses, without quoting it, a text trial that does not look like a
/// table: a regular file none of whose first five lines holds a comma, a tab
/// or a semicolon (a file named by mistake, such as /etc/passwd, whose first
/// line would otherwise be echoed in the message and in summary.csv). Binary
/// content, FIFOs and the rest are left to the reader.
pub fn check_looks_like_a_table(path: &Path) -> anyhow::Result<()> {
    use std::io::Read as _;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if !matches!(ext.as_str(), "csv" | "tsv" | "txt") {
        return Ok(());
    }
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return Ok(());
    }
    let mut head = Vec::new();
    if std::fs::File::open(path)
        .and_then(|f| f.take(4096).read_to_end(&mut head))
        .is_err()
        || head.is_empty()
        || head.contains(&0)
    {
        return Ok(());
    }
    let text = String::from_utf8_lossy(&head);
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .take(5)
        .peekable();
    if lines.peek().is_none() {
        return Ok(());
    }
    if !lines.any(|l| l.contains([',', '\t', ';'])) {
        anyhow::bail!(
            "{} does not look like a trial table: none of its first lines holds cells separated \
             by commas, tabs or semicolons; give a trial CSV with the header time_s,fx_N,fy_N \
             (docs/formats.md)",
            path.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
        pairs.iter().map(|(n, v)| (n.to_string(), *v)).collect()
    }

    #[test]
    fn set_gives_touchdown_overrides_over_the_manifest_row() {
        let row = TrialMeta {
            mass_kg: Some(70.0),
            touchdown_velocity_m_s: Some([9.0, -0.3]),
            athlete: Some("A".into()),
            ..TrialMeta::default()
        };
        let o = meta_overrides(
            &sets(&[("mass_kg", 72.5), ("vy_m_s", 0.1), ("k", 15000.0)]),
            &row,
        );
        assert_eq!(o.meta.mass_kg, Some(72.5));
        assert_eq!(o.meta.athlete.as_deref(), Some("A"));
        assert_eq!((o.vx_m_s, o.vy_m_s), (None, Some(0.1)));
        // The component given alone keeps the row's other component.
        let merged = o.apply(&TrialMeta::default());
        assert_eq!(merged.touchdown_velocity_m_s, Some([9.0, 0.1]));
    }

    #[test]
    fn touchdown_params_are_in_the_model_order() {
        let td = TouchdownState {
            mass_kg: 72.5,
            velocity_m_s: [9.6, -0.3],
            leg_length_m: 1.02,
            angle_of_attack_deg: 61.0,
        };
        let names: Vec<String> = touchdown_params(&td).into_iter().map(|p| p.0).collect();
        let model = takeoff_model::Model::preset("two-mass").unwrap();
        let expected: Vec<&str> = model.params()[..takeoff_model::TOUCHDOWN_LEN]
            .iter()
            .map(|s| s.name)
            .collect();
        assert_eq!(names, expected);
        assert_eq!(touchdown_params(&td)[2].1, -0.3);
    }

    #[test]
    fn a_file_that_is_no_table_is_refused_unquoted() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("passwd.csv");
        std::fs::write(&p, "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1\n").unwrap();
        let e = check_looks_like_a_table(&p).unwrap_err().to_string();
        assert!(
            e.contains("does not look like a trial table") && !e.contains("root:x"),
            "{e}"
        );
        std::fs::write(&p, "time_s,fx_N,fy_N\n0,0,0\n").unwrap();
        assert!(check_looks_like_a_table(&p).is_ok());
    }
}
