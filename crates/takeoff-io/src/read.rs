//! The one path from a trial file to a trial ready to fit: [`read_trial`].
//!
//! 1. **The file**, by its extension (the only place it is looked at, any case): a `.csv`,
//!    `.tsv` or `.txt` table ([`crate::text`]: the separator, the columns and the rate from
//!    [`ReadOptions::text`]), an OpenSim `.mot`/`.sto` file ([`crate::mot`], the plate from
//!    [`ReadOptions::c3d`]) or one force plate of a `.c3d` file ([`crate::c3d`], the
//!    plate and the direction of travel from [`ReadOptions::c3d`]); then the sidecar
//!    `NAME.json` beside it, whose values override what a C3D file says. If the body mass
//!    is known by then and plausible, the force units are checked. This step alone is
//!    [`read_trial_file`].
//! 2. **The overrides** ([`ReadOptions::overrides`]: a squad manifest's row, values given
//!    with the trial) replace the sidecar's values key by key; a velocity component given
//!    alone keeps the other component ([`MetaOverrides::apply`]).
//! 3. **The touch-down state** must be complete (body mass, velocity, leg length, angle of
//!    attack: [`TouchdownState`]) and every value plausible ([`validate_meta`]).
//! 4. If the overrides changed the mass, the force units are checked again with the mass
//!    that will be used.
//! 5. **The contact** is detected with [`ReadOptions::contact`] and the body weight of the
//!    final mass (a stretch below [`ContactOptions::min_peak_bw`] body weights is not a
//!    contact). Then the checks that need it: short flight or a contact at the record's
//!    edge ([`check_flight`]), a horizontal axis that does not brake first
//!    ([`check_braking`]), and, for a C3D file whose stored mass is used, the body weight
//!    the plate measured while the athlete stood on it ([`check_c3d_mass`]).
//!
//! What the recording shows of its plate is kept beside the contact: a zero-thresholded
//! plate ([`LoadedTrial::zero_threshold`]) and the samples of the chosen contact's
//! neighbourhood ([`LoadedTrial::window`]: without the other stances of a multi-contact
//! record, the part to fit).
//!
//! The result, [`LoadedTrial`], keeps the options it was read with: read again with them,
//! the same file gives the same [`LoadedTrial`]. [`ReadOptions`] is serialisable so that a
//! result document can record them.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::c3d::{parse_trial_c3d, C3dOptions};
use crate::checks::{
    check_braking, check_c3d_mass, check_flight, check_force_ceiling, check_force_units_with_mass,
    check_reversed_fx, check_with_mass,
};
use crate::contact::{detect_contact_with_weight, Contact, ContactOptions, ZeroThreshold};
use crate::error::IoError;
use crate::file::{read_input, FileRole};
use crate::meta::{
    read_sidecar, sidecar_path, validate_meta, TouchdownSources, TrialMeta, ValueSource,
};
use crate::mot::parse_trial_mot;
use crate::text::{parse_trial_text, TextOptions};
use crate::trial::{Trial, TrialWarning};

/// How to read a trial: everything [`read_trial`] needs besides the file.
///
/// `Default` reads the file as it is: the C3D plate and direction of travel inferred, the
/// only contact in the recording with the documented detection settings, no overrides.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ReadOptions {
    /// For a C3D file: the force plate and the direction of travel (ignored for a CSV);
    /// for an OpenSim file, the plate.
    pub c3d: C3dOptions,
    /// For a text or OpenSim file: the separator, the column mapping, the sampling rate
    /// (left out of the JSON when they are the defaults).
    #[serde(skip_serializing_if = "TextOptions::is_default")]
    pub text: TextOptions,
    /// Contact detection, including which contact to use when there are several.
    pub contact: ContactOptions,
    /// Metadata that replace the sidecar's.
    pub overrides: MetaOverrides,
}

/// Metadata that replace a trial's sidecar values ([`MetaOverrides::apply`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MetaOverrides {
    /// Values that replace the sidecar's, key by key (a squad manifest's row, or values
    /// given with the trial); absent keys keep the sidecar's.
    pub meta: TrialMeta,
    /// The horizontal touch-down velocity vx alone, m/s: replaces the first component of
    /// the velocity and keeps the second. Applied after `meta`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vx_m_s: Option<f64>,
    /// The vertical touch-down velocity vy alone, m/s (+ up): replaces the second
    /// component and keeps the first. Applied after `meta`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vy_m_s: Option<f64>,
}

impl MetaOverrides {
    /// `base` (a trial's sidecar metadata) with these overrides applied: first `meta` key by
    /// key ([`TrialMeta::merge`]), then a velocity component given alone, which keeps the
    /// other component. A component given alone when no velocity is known leaves the
    /// velocity unknown, unless both are given.
    ///
    /// ```
    /// use takeoff_io::{MetaOverrides, TrialMeta};
    /// let sidecar = TrialMeta { mass_kg: Some(72.0), touchdown_velocity_m_s: Some([9.6, -0.3]), ..Default::default() };
    /// let o = MetaOverrides { vy_m_s: Some(0.1), ..Default::default() };
    /// let merged = o.apply(&sidecar);
    /// assert_eq!(merged.touchdown_velocity_m_s, Some([9.6, 0.1]));
    /// assert_eq!(merged.mass_kg, Some(72.0));
    /// ```
    pub fn apply(&self, base: &TrialMeta) -> TrialMeta {
        let mut meta = base.merged(&self.meta);
        meta.touchdown_velocity_m_s = match (meta.touchdown_velocity_m_s, self.vx_m_s, self.vy_m_s)
        {
            (_, Some(vx), Some(vy)) => Some([vx, vy]),
            (Some([_, vy]), Some(vx), None) => Some([vx, vy]),
            (Some([vx, _]), None, Some(vy)) => Some([vx, vy]),
            (v, _, _) => v,
        };
        meta
    }
}

/// The state of the athlete at touch-down, complete: what the model starts from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TouchdownState {
    /// Body mass m, kg.
    pub mass_kg: f64,
    /// Velocity of the centre of gravity `[vx, vy]`, m/s (x forward, y up).
    pub velocity_m_s: [f64; 2],
    /// Leg length r0, m.
    pub leg_length_m: f64,
    /// Angle of attack α0, degrees from the horizontal.
    pub angle_of_attack_deg: f64,
}

impl TouchdownState {
    /// The touch-down state in `meta`, or the metadata keys that are missing (in the order
    /// mass, velocity, leg length, angle of attack).
    pub fn from_meta(meta: &TrialMeta) -> Result<TouchdownState, Vec<&'static str>> {
        match (
            meta.mass_kg,
            meta.touchdown_velocity_m_s,
            meta.leg_length_m,
            meta.angle_of_attack_deg,
        ) {
            (Some(mass_kg), Some(velocity_m_s), Some(leg_length_m), Some(angle_of_attack_deg)) => {
                Ok(TouchdownState {
                    mass_kg,
                    velocity_m_s,
                    leg_length_m,
                    angle_of_attack_deg,
                })
            }
            (m, v, r, a) => Err([
                ("mass_kg", m.is_none()),
                ("touchdown_velocity_m_s", v.is_none()),
                ("leg_length_m", r.is_none()),
                ("angle_of_attack_deg", a.is_none()),
            ]
            .into_iter()
            .filter(|(_, missing)| *missing)
            .map(|(key, _)| key)
            .collect()),
        }
    }
}

/// A trial ready to fit: read, its metadata merged and validated, its contact found.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedTrial {
    /// The trial as read: the file's samples, and its sidecar's (and C3D's) metadata.
    pub trial: Trial,
    /// The metadata after the overrides, validated.
    pub meta: TrialMeta,
    /// The contact detected with `options.contact`.
    pub contact: Contact,
    /// The touch-down state from `meta`.
    pub touchdown: TouchdownState,
    /// Where each of its values came from: the sidecar, the C3D file or an override.
    pub sources: TouchdownSources,
    /// The options it was read with.
    pub options: ReadOptions,
    /// A zero-thresholded plate (exact zeros in the flight wherever |Fy| is below the
    /// threshold), as the contact detection found it; `None` for a plate with continuous
    /// noise in flight.
    pub zero_threshold: Option<ZeroThreshold>,
    /// The samples of the contact's neighbourhood ([`Contact::window`]): from the previous
    /// contact's take-off to the next one's touch-down, less 10 ms margins; the whole
    /// record when it holds one contact. The part of the record to fit.
    pub window: std::ops::Range<usize>,
}

impl LoadedTrial {
    /// Steps 2 to 5 of [`read_trial`] on a trial already read (by [`read_trial_file`], or
    /// made in memory). The trial's own metadata count as the sidecar's in
    /// [`LoadedTrial::sources`] ([`read_trial`] tells a C3D file's apart).
    pub fn from_trial(trial: Trial, options: &ReadOptions) -> Result<LoadedTrial, IoError> {
        LoadedTrial::from_trial_noting(trial, options, &TrialMeta::default())
    }

    /// [`LoadedTrial::from_trial`] where `from_c3d` holds the values the C3D file gave
    /// and the sidecar did not replace.
    fn from_trial_noting(
        mut trial: Trial,
        options: &ReadOptions,
        from_c3d: &TrialMeta,
    ) -> Result<LoadedTrial, IoError> {
        let meta = options.overrides.apply(&trial.meta);
        let touchdown =
            TouchdownState::from_meta(&meta).map_err(|missing| IoError::IncompleteTouchdown {
                path: trial.path.clone(),
                missing: missing.into_iter().map(str::to_string).collect(),
                sidecar: sidecar_path(&trial.path),
            })?;
        validate_meta(&meta, &trial.path)?;
        if trial.meta.mass_kg != Some(touchdown.mass_kg) {
            // The units check while reading ran with the sidecar's mass, if any; run it
            // again with the mass that will be used.
            check_force_units_with_mass(&trial, touchdown.mass_kg)?;
        }
        check_force_ceiling(&trial, touchdown.mass_kg)?;
        let weight = touchdown.mass_kg * crate::trial::G;
        let contact =
            detect_contact_with_weight(&trial.time_s, &trial.fy_n, &options.contact, Some(weight))
                .map_err(|source| IoError::Contact {
                    path: trial.path.clone(),
                    source,
                })?;
        check_contact_time(&trial, &contact)?;
        trial.warnings.extend(check_flight(&trial, &contact));
        check_reversed_fx(
            &trial,
            contact.i_touchdown,
            contact.i_takeoff,
            touchdown.mass_kg,
        )?;
        trial.warnings.extend(check_braking(
            &trial,
            contact.i_touchdown,
            contact.i_takeoff,
            touchdown.mass_kg,
        ));
        if meta.mass_kg != trial.meta.mass_kg {
            // The C3D's stored mass is not used: its check (read_trial_file) is moot.
            trial
                .warnings
                .retain(|w| !matches!(w, TrialWarning::C3dMass { .. }));
        }
        Ok(LoadedTrial {
            zero_threshold: contact.zero_threshold,
            window: contact.window.clone(),
            trial,
            meta,
            contact,
            touchdown,
            sources: sources(&options.overrides, from_c3d),
            options: options.clone(),
        })
    }

    /// The trial file.
    pub fn path(&self) -> &Path {
        &self.trial.path
    }
}

/// Reads a trial ready to fit: the file, its sidecar, the overrides, the checks and the
/// contact (the steps in the [module docs](self)).
///
/// Errors: anything wrong with the file or its sidecar ([`read_trial_file`]); an
/// incomplete touch-down state ([`IoError::IncompleteTouchdown`], with the missing keys);
/// an implausible value ([`IoError::Implausible`]); forces not in newtons for the final
/// mass; no usable contact ([`IoError::Contact`]).
///
/// ```
/// use takeoff_io::{read_trial, write_atomic, ReadOptions};
/// # let dir = tempfile::tempdir().unwrap();
/// # let path = dir.path().join("jump07.csv");
/// // A 1 kHz record: 50 ms flight, a 150 ms contact, 50 ms flight.
/// let mut csv = String::from("time_s,fx_N,fy_N\n");
/// for i in 0..250 {
///     let t = i as f64 / 1000.0;
///     let s = if (0.05..=0.2).contains(&t) { (std::f64::consts::PI * (t - 0.05) / 0.15).sin() } else { 0.0 };
///     csv += &format!("{t},{},{}\n", -300.0 * s, 2500.0 * s);
/// }
/// write_atomic(&path, csv.as_bytes(), false).unwrap();
/// write_atomic(
///     &path.with_extension("json"),
///     br#"{"mass_kg": 72.0, "leg_length_m": 1.02, "touchdown_velocity_m_s": [9.6, -0.3]}"#,
///     false,
/// ).unwrap();
///
/// // The angle of attack is not in the sidecar: without it the state is incomplete.
/// let err = read_trial(&path, &ReadOptions::default()).unwrap_err();
/// assert!(err.to_string().contains("angle_of_attack_deg missing"));
///
/// let mut options = ReadOptions::default();
/// options.overrides.meta.set("angle_of_attack_deg", "61").unwrap();
/// let trial = read_trial(&path, &options).unwrap();
/// assert_eq!(trial.touchdown.angle_of_attack_deg, 61.0);
/// assert!((trial.contact.contact_time_s() - 0.150).abs() < 0.001);
/// ```
pub fn read_trial(path: &Path, options: &ReadOptions) -> Result<LoadedTrial, IoError> {
    let (trial, from_c3d) = read_trial_file_noting(path, &options.c3d, &options.text)?;
    LoadedTrial::from_trial_noting(trial, options, &from_c3d)
}

/// The longest contact takeoff accepts, s: a take-off lasts 0.1–0.2 s, a running stance
/// up to about 0.4 s, a drop jump about 0.5 s. A contact of minutes is a record whose time
/// base is wrong (milliseconds read as seconds, or a wrong C3D `ANALOG:RATE`).
pub const MAX_CONTACT_S: f64 = 5.0;

/// A contact longer than [`MAX_CONTACT_S`] is a wrong time base: the error says which unit
/// the times look like and how to fix it.
fn check_contact_time(trial: &Trial, contact: &Contact) -> Result<(), IoError> {
    let t = contact.contact_time_s();
    if t <= MAX_CONTACT_S {
        return Ok(());
    }
    let c3d = matches!(Format::of(&trial.path), Ok(Format::C3d));
    let looks_ms = (0.02..=MAX_CONTACT_S).contains(&(t / 1000.0));
    let problem = format!(
        "the contact lasts {t:.1} s ({:.0} samples at {} Hz), far longer than a take-off (0.1–0.5 s){}",
        t * trial.sample_rate_hz,
        trial.sample_rate_hz,
        if looks_ms && !c3d {
            ": the times look like milliseconds"
        } else {
            ""
        }
    );
    let fix = if c3d {
        "the file's ANALOG:RATE (the analog sampling rate) looks wrong; export the trial again with the rate the plate was sampled at"
            .to_string()
    } else if looks_ms {
        format!(
            "divide the times by 1000 (a contact of {:.0} ms), or name the column {} to have them read in milliseconds",
            t,
            crate::trial_csv::TIME_MS_COLUMN
        )
    } else {
        "check the time column's unit and the sampling rate".to_string()
    };
    Err(IoError::TimeUnits {
        at: crate::error::Location {
            path: trial.path.clone(),
            line: None,
            column: (!c3d).then(|| crate::trial::TIME_COLUMN.to_string()),
        },
        problem,
        fix,
    })
}

/// Where each touch-down value came from: an override (`overrides`) over the C3D file
/// (`from_c3d`: what it gave and the sidecar did not replace) over the sidecar.
fn sources(overrides: &MetaOverrides, from_c3d: &TrialMeta) -> TouchdownSources {
    let pick = |set: bool, c3d: bool| match (set, c3d) {
        (true, _) => ValueSource::Set,
        (false, true) => ValueSource::C3d,
        (false, false) => ValueSource::Sidecar,
    };
    let o = &overrides.meta;
    let v_set = o.touchdown_velocity_m_s.is_some();
    let v_c3d = from_c3d.touchdown_velocity_m_s.is_some();
    TouchdownSources {
        mass_kg: pick(o.mass_kg.is_some(), from_c3d.mass_kg.is_some()),
        vx_m_s: pick(v_set || overrides.vx_m_s.is_some(), v_c3d),
        vy_m_s: pick(v_set || overrides.vy_m_s.is_some(), v_c3d),
        leg_length_m: pick(o.leg_length_m.is_some(), from_c3d.leg_length_m.is_some()),
        angle_of_attack_deg: pick(
            o.angle_of_attack_deg.is_some(),
            from_c3d.angle_of_attack_deg.is_some(),
        ),
    }
}

/// The formats a trial file can have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Text,
    Mot,
    C3d,
}

impl Format {
    /// The format of `path`, by its extension (any case).
    fn of(path: &Path) -> Result<Format, IoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "csv" | "tsv" | "txt" => Ok(Format::Text),
            "mot" | "sto" => Ok(Format::Mot),
            "c3d" => Ok(Format::C3d),
            _ => Err(IoError::UnsupportedExtension {
                path: path.to_path_buf(),
                extension: ext,
            }),
        }
    }
}

/// Reads a trial file alone (step 1 of [`read_trial`]): the samples, by the extension
/// (`.csv` or `.c3d`, any case; for a C3D file the plate and direction `c3d` gives), and the
/// sidecar `NAME.json` if there is one, whose values override what a C3D file says. When
/// the body mass is then known and plausible, the force units are checked
/// ([`crate::check_force_units`]). No overrides, no validation, no contact: use it where only
/// the recorded data are needed.
///
/// ```
/// # let dir = tempfile::tempdir().unwrap();
/// # let path = dir.path().join("jump07.csv");
/// let mut csv = String::from("time_s,fx_N,fy_N\n");
/// for i in 0..20 {
///     csv += &format!("{},{},{}\n", i as f64 / 1000.0, -10.0, 700.0);
/// }
/// std::fs::write(&path, csv).unwrap();
/// std::fs::write(path.with_extension("json"), r#"{"mass_kg": 71.5}"#).unwrap();
/// let trial = takeoff_io::read_trial_file(&path, &Default::default()).unwrap();
/// assert_eq!(trial.len(), 20);
/// assert!((trial.sample_rate_hz - 1000.0).abs() < 1e-9);
/// assert_eq!(trial.meta.mass_kg, Some(71.5));
/// ```
pub fn read_trial_file(path: &Path, c3d: &C3dOptions) -> Result<Trial, IoError> {
    read_trial_file_as(path, c3d, &TextOptions::default())
}

/// [`read_trial_file`] with the options of a text or OpenSim file: the separator, the
/// column mapping and the sampling rate ([`TextOptions`]).
pub fn read_trial_file_as(
    path: &Path,
    c3d: &C3dOptions,
    text: &TextOptions,
) -> Result<Trial, IoError> {
    Ok(read_trial_file_noting(path, c3d, text)?.0)
}

/// [`read_trial_file_as`], and the touch-down values the C3D file gave that the sidecar did
/// not replace (for [`LoadedTrial::sources`]).
fn read_trial_file_noting(
    path: &Path,
    c3d: &C3dOptions,
    text: &TextOptions,
) -> Result<(Trial, TrialMeta), IoError> {
    let format = Format::of(path)?;
    let role = if format == Format::C3d {
        FileRole::C3dTrial
    } else {
        FileRole::TextTrial
    };
    let bytes = read_input(path, role)?;
    let mut trial = match format {
        Format::Text => parse_trial_text(path, &bytes, text)?,
        Format::Mot => parse_trial_mot(path, &bytes, c3d.plate, text)?,
        Format::C3d => parse_trial_c3d(path, &bytes, c3d)?,
    };
    let stored_mass = trial.meta.mass_kg.filter(|_| format == Format::C3d);
    let own = trial.meta.clone();
    let sidecar = attach_sidecar(path, &mut trial.meta)?;
    check_with_mass(&trial)?;
    if let Some(m) = stored_mass.filter(|m| trial.meta.mass_kg == Some(*m)) {
        // The C3D's mass is used (no sidecar replaced it): hold it to the plate's weighing.
        trial
            .warnings
            .extend(check_c3d_mass(&trial.time_s, &trial.fy_n, m));
    }
    // What the C3D gave and the sidecar left (a sidecar that repeats the C3D's value
    // counts as the sidecar's).
    let kept = |c3d: Option<f64>, sc: Option<f64>| c3d.filter(|_| sc.is_none());
    let from_c3d = TrialMeta {
        mass_kg: kept(own.mass_kg, sidecar.mass_kg),
        leg_length_m: kept(own.leg_length_m, sidecar.leg_length_m),
        angle_of_attack_deg: kept(own.angle_of_attack_deg, sidecar.angle_of_attack_deg),
        touchdown_velocity_m_s: own
            .touchdown_velocity_m_s
            .filter(|_| sidecar.touchdown_velocity_m_s.is_none()),
        ..TrialMeta::default()
    };
    Ok((trial, from_c3d))
}

/// Reads the sidecar beside `path` if it exists and merges it over `meta`; returns the
/// sidecar's values (none without a sidecar). Something of the sidecar's name that is not a
/// regular file (a folder, a FIFO) is an error, not "no sidecar".
fn attach_sidecar(path: &Path, meta: &mut TrialMeta) -> Result<TrialMeta, IoError> {
    let side: PathBuf = sidecar_path(path);
    let Some(found) = crate::file::exists(&side) else {
        return Ok(TrialMeta::default());
    };
    if let Some(kind) = crate::file::not_a_file_kind(&found) {
        return Err(crate::file::not_a_file(&side, FileRole::Sidecar, kind));
    }
    let sidecar = read_sidecar(&side)?;
    meta.merge(&sidecar);
    Ok(sidecar)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactError;

    const FULL: &str = r#"{"mass_kg": 75, "touchdown_velocity_m_s": [8.2, -0.1], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#;

    /// Where each touch-down value came from, one override at a time: vx or vy alone is
    /// set for its own component only, the whole velocity for both; a C3D value beats the
    /// sidecar; an override beats the C3D.
    #[test]
    fn each_value_source_one_override_at_a_time() {
        use ValueSource::{C3d, Set, Sidecar};
        let none = MetaOverrides::default();
        let c3d = TrialMeta {
            mass_kg: Some(70.0),
            ..TrialMeta::default()
        };
        let s = sources(&none, &TrialMeta::default());
        assert_eq!((s.mass_kg, s.vx_m_s, s.vy_m_s), (Sidecar, Sidecar, Sidecar));
        assert_eq!(sources(&none, &c3d).mass_kg, C3d);
        let vy_only = MetaOverrides {
            vy_m_s: Some(-0.2),
            ..MetaOverrides::default()
        };
        let s = sources(&vy_only, &TrialMeta::default());
        assert_eq!((s.vx_m_s, s.vy_m_s), (Sidecar, Set));
        let vx_only = MetaOverrides {
            vx_m_s: Some(9.0),
            ..MetaOverrides::default()
        };
        let s = sources(&vx_only, &TrialMeta::default());
        assert_eq!((s.vx_m_s, s.vy_m_s), (Set, Sidecar));
        let mut both = MetaOverrides::default();
        both.meta.touchdown_velocity_m_s = Some([9.0, -0.2]);
        both.meta.mass_kg = Some(71.0);
        let s = sources(&both, &c3d);
        assert_eq!((s.mass_kg, s.vx_m_s, s.vy_m_s), (Set, Set, Set));
        assert_eq!((s.leg_length_m, s.angle_of_attack_deg), (Sidecar, Sidecar));
    }

    /// A C3D trial may be larger than a text trial's limit (256 MiB; C3D's is 1 GiB): a
    /// 257 MiB `.c3d` (sparse, all zeros) is read as a C3D file and refused for its
    /// header, not for its size; a `.csv` of the same size is refused as too large.
    #[test]
    fn a_c3d_trial_has_its_own_size_limit() {
        let dir = tempfile::tempdir().unwrap();
        let size = 257u64 << 20;
        for (name, too_large) in [("big.c3d", false), ("big.csv", true)] {
            let path = dir.path().join(name);
            std::fs::File::create(&path).unwrap().set_len(size).unwrap();
            let e = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
            assert_eq!(
                matches!(e, IoError::TooLarge { .. }),
                too_large,
                "{name}: {e}"
            );
            std::fs::remove_file(&path).unwrap();
        }
    }

    /// A 1 kHz record with half-sine contacts of `peak` N over (start, end) s.
    fn contacts_csv(peak: f64, contacts: &[(f64, f64)], total_s: f64) -> String {
        let mut s = String::from("time_s,fx_N,fy_N\n");
        for i in 0..(total_s * 1000.0) as usize {
            let t = i as f64 / 1000.0;
            let f = contacts
                .iter()
                .find(|(a, b)| t > *a && t < *b)
                .map_or(0.0, |(a, b)| {
                    peak * (std::f64::consts::PI * (t - a) / (b - a)).sin()
                });
            s += &format!("{t},{},{f}\n", -0.1 * f);
        }
        s
    }

    /// Writes `name.csv` (and its sidecar) into `dir`.
    fn write(dir: &Path, name: &str, csv: &str, sidecar: Option<&str>) -> PathBuf {
        let path = dir.join(format!("{name}.csv"));
        std::fs::write(&path, csv).unwrap();
        if let Some(s) = sidecar {
            std::fs::write(dir.join(format!("{name}.json")), s).unwrap();
        }
        path
    }

    #[test]
    fn unsupported_extension() {
        let err = read_trial_file(Path::new("jump07.xlsx"), &C3dOptions::default()).unwrap_err();
        assert!(matches!(err, IoError::UnsupportedExtension { .. }));
        assert!(err.to_string().contains("give a .csv trial"));
        let err = read_trial(Path::new("jump07.xlsx"), &ReadOptions::default()).unwrap_err();
        assert!(matches!(err, IoError::UnsupportedExtension { .. }));
    }

    #[test]
    fn text_and_opensim_files_are_read_by_their_extension() {
        let dir = tempfile::tempdir().unwrap();
        let mut tabs = String::from("time_s\tfx_N\tfy_N\n");
        let mut mot = String::from("grf\nendheader\ntime\tground_force_vx\tground_force_vy\n");
        for i in 0..20 {
            let row = format!("{}\t-10,5\t700\n", i as f64 / 1000.0);
            tabs += &row;
            mot += &row;
        }
        for (name, text) in [
            ("a.tsv", &tabs),
            ("b.TXT", &tabs),
            ("c.Csv", &tabs),
            ("d.mot", &mot),
            ("e.STO", &mot),
        ] {
            let path = dir.path().join(name);
            std::fs::write(&path, text).unwrap();
            let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
            assert_eq!(trial.fx_n[3], -10.5, "{name}");
            assert!((trial.sample_rate_hz - 1000.0).abs() < 1e-6, "{name}");
        }
    }

    #[test]
    fn missing_file_is_a_read_error() {
        let err =
            read_trial(Path::new("/no/such/jump07.csv"), &ReadOptions::default()).unwrap_err();
        assert!(matches!(err, IoError::Read { .. }));
        assert!(
            err.to_string()
                .starts_with("cannot read /no/such/jump07.csv:"),
            "{err}"
        );
    }

    #[test]
    fn sidecar_is_read_and_units_checked() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j.csv");
        let mut text = String::from("time_s,fx_N,fy_N\n");
        for i in 0..20 {
            text += &format!(
                "{},0,{}\n",
                i as f64 / 1000.0,
                if (5..15).contains(&i) { 2.1 } else { 0.0 }
            );
        }
        std::fs::write(&path, &text).unwrap();
        let read = |p: &Path| read_trial_file(p, &C3dOptions::default());
        // Without a sidecar there is no mass, so no unit check.
        read(&path).unwrap();
        std::fs::write(dir.path().join("j.json"), r#"{"mass_kg": 70}"#).unwrap();
        let err = read(&path).unwrap_err();
        assert!(matches!(err, IoError::ForceUnits { .. }), "{err}");
        std::fs::write(dir.path().join("j.json"), r#"{"mass": 70}"#).unwrap();
        let err = read(&path).unwrap_err();
        assert!(matches!(err, IoError::SidecarUnknownKey { .. }), "{err}");
        assert!(err.to_string().contains("j.json"), "{err}");
    }

    #[test]
    fn a_complete_trial_is_read_with_its_contact_and_options() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "one",
            &contacts_csv(1800.0, &[(0.05, 0.17)], 0.25),
            Some(FULL),
        );
        let loaded = read_trial(&path, &ReadOptions::default()).unwrap();
        assert_eq!(
            loaded.touchdown,
            TouchdownState {
                mass_kg: 75.0,
                velocity_m_s: [8.2, -0.1],
                leg_length_m: 1.19,
                angle_of_attack_deg: 65.0
            }
        );
        // Without noise the limits are at the off-threshold, half the 20 N floor: the
        // half-sine crosses 10 N at 0.05 + 0.12·asin(10/1800)/π = 0.0502 s and symmetrically
        // before its end, so the contact lasts 0.1196 s.
        assert!(
            (loaded.contact.touchdown_s - 0.0502).abs() < 1e-4,
            "{}",
            loaded.contact
        );
        assert!((loaded.contact.contact_time_s() - 0.1196).abs() < 2e-4);
        assert_eq!(loaded.options, ReadOptions::default());
        assert_eq!(loaded.path(), path.as_path());
        assert_eq!(loaded.meta, loaded.trial.meta);
        // Read again with the options it records: the same trial.
        assert_eq!(read_trial(&path, &loaded.options).unwrap(), loaded);
    }

    #[test]
    fn overrides_replace_the_sidecar_and_a_velocity_component_keeps_the_other() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "one",
            &contacts_csv(1800.0, &[(0.05, 0.17)], 0.25),
            Some(FULL),
        );
        let mut options = ReadOptions::default();
        options.overrides.meta.mass_kg = Some(80.0);
        options.overrides.vx_m_s = Some(9.0);
        let loaded = read_trial(&path, &options).unwrap();
        assert_eq!(loaded.touchdown.mass_kg, 80.0);
        assert_eq!(loaded.touchdown.velocity_m_s, [9.0, -0.1]);
        assert_eq!(loaded.trial.meta.mass_kg, Some(75.0), "the trial as read");
        // Whole-key overrides apply first, then the component.
        let o = MetaOverrides {
            meta: TrialMeta {
                touchdown_velocity_m_s: Some([7.0, 0.5]),
                ..Default::default()
            },
            vx_m_s: None,
            vy_m_s: Some(-0.2),
        };
        assert_eq!(
            o.apply(&TrialMeta::default()).touchdown_velocity_m_s,
            Some([7.0, -0.2])
        );
        // One component with no velocity known leaves it unknown; both make one.
        let half = MetaOverrides {
            vx_m_s: Some(9.0),
            ..Default::default()
        };
        assert_eq!(
            half.apply(&TrialMeta::default()).touchdown_velocity_m_s,
            None
        );
        let both = MetaOverrides {
            vx_m_s: Some(9.0),
            vy_m_s: Some(-0.4),
            ..Default::default()
        };
        assert_eq!(
            both.apply(&TrialMeta::default()).touchdown_velocity_m_s,
            Some([9.0, -0.4])
        );
    }

    #[test]
    fn an_incomplete_touchdown_state_names_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let csv = contacts_csv(1800.0, &[(0.05, 0.17)], 0.25);
        let path = write(dir.path(), "nometa", &csv, None);
        let err = read_trial(&path, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(err, IoError::IncompleteTouchdown { ref missing, .. } if missing.len() == 4),
            "{err}"
        );
        let side = dir.path().join("nometa.json");
        assert_eq!(
            err.to_string(),
            format!(
                "{}: the touch-down state is incomplete: mass_kg, touchdown_velocity_m_s, leg_length_m, angle_of_attack_deg missing; put the values in the sidecar {} or give them with the trial",
                path.display(),
                side.display()
            )
        );
        // A velocity component alone does not complete the velocity.
        let mut options = ReadOptions::default();
        options.overrides.meta.mass_kg = Some(75.0);
        options.overrides.meta.leg_length_m = Some(1.19);
        options.overrides.meta.angle_of_attack_deg = Some(65.0);
        options.overrides.vx_m_s = Some(8.2);
        let err = read_trial(&path, &options).unwrap_err();
        assert!(
            matches!(err, IoError::IncompleteTouchdown { ref missing, .. } if missing == &["touchdown_velocity_m_s"]),
            "{err}"
        );
        options.overrides.vy_m_s = Some(0.0);
        read_trial(&path, &options).unwrap();
    }

    #[test]
    fn overrides_are_validated_and_the_units_checked_with_the_final_mass() {
        let dir = tempfile::tempdir().unwrap();
        // A 1.8 kN contact, read as newtons.
        let path = write(
            dir.path(),
            "one",
            &contacts_csv(1800.0, &[(0.05, 0.17)], 0.25),
            Some(FULL),
        );
        let mut options = ReadOptions::default();
        options.overrides.meta.angle_of_attack_deg = Some(110.0);
        let err = read_trial(&path, &options).unwrap_err();
        assert!(
            matches!(err, IoError::Implausible { ref key, .. } if key == "angle_of_attack_deg"),
            "{err}"
        );
        // Peak 1.8: newtons for no plausible mass. The sidecar has no mass, so reading the
        // file passes; the mass given with the trial makes the check fail.
        let path = write(
            dir.path(),
            "kn",
            &contacts_csv(1.8, &[(0.05, 0.17)], 0.25),
            Some(
                r#"{"touchdown_velocity_m_s": [8.2, -0.1], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            ),
        );
        read_trial_file(&path, &C3dOptions::default()).unwrap();
        let mut options = ReadOptions::default();
        options.overrides.meta.mass_kg = Some(75.0);
        let err = read_trial(&path, &options).unwrap_err();
        assert!(
            matches!(err, IoError::ForceUnits { mass_kg, .. } if mass_kg == 75.0),
            "{err}"
        );
    }

    #[test]
    fn the_contact_is_chosen_by_the_options() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "two",
            &contacts_csv(1800.0, &[(0.05, 0.17), (0.3, 0.42)], 0.5),
            Some(FULL),
        );
        let err = read_trial(&path, &ReadOptions::default()).unwrap_err();
        assert!(
            matches!(
                err,
                IoError::Contact {
                    source: ContactError::MultipleContacts { ref contacts },
                    ..
                } if contacts.len() == 2
            ),
            "{err}"
        );
        let mut options = ReadOptions::default();
        options.contact.which = Some(2);
        let loaded = read_trial(&path, &options).unwrap();
        // The second half-sine crosses 10 N at 0.3 + 0.12·asin(10/1800)/π = 0.3002 s.
        assert!(
            (loaded.contact.touchdown_s - 0.3002).abs() < 1e-4,
            "{}",
            loaded.contact
        );
        assert_eq!(loaded.options.contact.which, Some(2));
    }

    #[test]
    fn options_round_trip_through_json() {
        let mut options = ReadOptions::default();
        options.c3d.plate = Some(2);
        options.c3d.travel = Some(crate::TravelDirection::MinusY);
        options.contact.which = Some(3);
        options.overrides.meta.mass_kg = Some(72.5);
        options.overrides.vy_m_s = Some(-0.25);
        let json = serde_json::to_string(&options).unwrap();
        assert!(json.contains(r#""travel":"-Y""#), "{json}");
        let back: ReadOptions = serde_json::from_str(&json).unwrap();
        assert_eq!(back, options);
        // Every field has a default: an empty object is the default options.
        let empty: ReadOptions = serde_json::from_str("{}").unwrap();
        assert_eq!(empty, ReadOptions::default());
    }

    #[test]
    fn the_body_weight_drops_a_stretch_that_carries_no_load() {
        // A 1 kHz record: a 60 ms bump of 100 N (0.14 BW for 75 kg) and a 1.8 kN stance.
        let dir = tempfile::tempdir().unwrap();
        let mut csv = contacts_csv(1800.0, &[(0.3, 0.42)], 0.55);
        let bumped: Vec<String> = csv
            .lines()
            .enumerate()
            .map(|(i, line)| {
                let t = (i as f64 - 1.0) / 1000.0;
                if (0.05..0.11).contains(&t) {
                    let f = 100.0 * (std::f64::consts::PI * (t - 0.05) / 0.06).sin();
                    format!("{t},0,{f}")
                } else {
                    line.to_string()
                }
            })
            .collect();
        csv = bumped.join("\n") + "\n";
        let path = write(dir.path(), "bump", &csv, Some(FULL));
        let loaded = read_trial(&path, &ReadOptions::default()).unwrap();
        assert!(
            (loaded.contact.touchdown_s - 0.3002).abs() < 1e-4,
            "{}",
            loaded.contact
        );
        assert_eq!(loaded.contact.contacts_in_record, 1);
        // Detected without the weight (the io crate's bare function), it is a contact.
        let err = loaded
            .trial
            .detect_contact(&ContactOptions::default())
            .unwrap_err();
        assert!(
            matches!(
                err,
                IoError::Contact {
                    source: ContactError::MultipleContacts { .. },
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn the_window_leaves_out_the_other_stances_and_zeros_are_recognised() {
        let dir = tempfile::tempdir().unwrap();
        // Three stances, each 120 ms; flights of exact zeros (noise-free).
        let path = write(
            dir.path(),
            "three",
            &contacts_csv(1800.0, &[(0.05, 0.17), (0.3, 0.42), (0.55, 0.67)], 0.75),
            Some(FULL),
        );
        let mut options = ReadOptions::default();
        options.contact.which = Some(2);
        let loaded = read_trial(&path, &options).unwrap();
        let (first, third) = {
            options.contact.which = Some(1);
            let a = read_trial(&path, &options).unwrap().contact;
            options.contact.which = Some(3);
            (a, read_trial(&path, &options).unwrap().contact)
        };
        // From 10 ms (10 samples) after the first stance to 10 ms before the third.
        assert_eq!(loaded.window, first.i_takeoff + 11..third.i_touchdown - 10);
        assert_eq!(loaded.window, loaded.contact.window);
        // Every flight sample is an exact zero: a zero-thresholded record whose threshold
        // cannot be measured.
        let z = loaded.zero_threshold.unwrap();
        assert_eq!((z.zero_share, z.threshold_n), (1.0, None));
    }

    #[test]
    fn a_given_baseline_is_recorded_in_the_options() {
        let mut options = ReadOptions::default();
        options.contact.baseline_n = Some(0.0);
        let json = serde_json::to_string(&options).unwrap();
        assert!(json.contains(r#""baseline_n":0.0"#), "{json}");
        // The default rule of 0.2 BW is not written (documents from before it read the same).
        assert!(!json.contains("min_peak_bw"), "{json}");
        let back: ReadOptions = serde_json::from_str(&json).unwrap();
        assert_eq!(back, options);
        options.contact.min_peak_bw = 0.3;
        let json = serde_json::to_string(&options).unwrap();
        assert!(json.contains(r#""min_peak_bw":0.3"#), "{json}");
        assert_eq!(serde_json::from_str::<ReadOptions>(&json).unwrap(), options);
    }

    /// One plate with a take-off-like contact (1 kHz, 50 ms flight, 150 ms contact, 50 ms
    /// flight), written as a C3D file with `body_mass` in PROCESSING:BODYMASS.
    fn c3d_trial(dir: &Path, body_mass: Option<f32>) -> PathBuf {
        use crate::c3d::testfile::{contact, dorn_corners, write, PlateSpec};
        let (grf, cop) = contact(
            1000.0,
            0.05,
            0.15,
            0.05,
            [0.0, 1.0, 0.0],
            [0.33, -3.257, 0.0],
        );
        let plate = PlateSpec {
            plate_type: 2,
            corners: dorn_corners(0.0),
            origin: [4.0, -6.0, 69.0],
            grf_lab: grf,
            cop_lab: cop,
            tz: 0.0,
            sign: 1.0,
        };
        let path = dir.join("jump.c3d");
        write(&path, 1000.0, &[plate], 1.0, body_mass);
        path
    }

    #[test]
    fn every_touchdown_value_says_where_it_came_from() {
        let dir = tempfile::tempdir().unwrap();
        let csv = contacts_csv(2000.0, &[(0.05, 0.2)], 0.25);
        let path = write(dir.path(), "t", &csv, Some(FULL));
        let l = read_trial(&path, &ReadOptions::default()).unwrap();
        assert_eq!(l.sources.mass_kg, ValueSource::Sidecar);
        assert_eq!(l.sources.angle_of_attack_deg, ValueSource::Sidecar);
        // An override (--set, a manifest row) of the angle and of vy alone.
        let mut o = ReadOptions::default();
        o.overrides.meta.angle_of_attack_deg = Some(61.0);
        o.overrides.vy_m_s = Some(-0.5);
        let l = read_trial(&path, &o).unwrap();
        assert_eq!(l.sources.angle_of_attack_deg, ValueSource::Set);
        assert_eq!(l.sources.vy_m_s, ValueSource::Set);
        assert_eq!(l.sources.vx_m_s, ValueSource::Sidecar);
        assert_eq!(l.sources.leg_length_m, ValueSource::Sidecar);
        assert_eq!(
            serde_json::to_value(l.sources).unwrap()["vy_m_s"],
            serde_json::json!("set")
        );
    }

    #[test]
    fn a_c3d_mass_is_the_c3d_s_unless_the_sidecar_gives_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = c3d_trial(dir.path(), Some(72.5));
        std::fs::write(
            path.with_extension("json"),
            r#"{"touchdown_velocity_m_s": [8.2, -0.1], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
        )
        .unwrap();
        let l = read_trial(&path, &ReadOptions::default()).unwrap();
        assert_eq!(l.touchdown.mass_kg, 72.5);
        assert_eq!(l.sources.mass_kg, ValueSource::C3d);
        assert_eq!(l.sources.angle_of_attack_deg, ValueSource::Sidecar);
        // The sidecar's mass replaces the C3D's, and says so.
        std::fs::write(path.with_extension("json"), FULL).unwrap();
        let l = read_trial(&path, &ReadOptions::default()).unwrap();
        assert_eq!(l.touchdown.mass_kg, 75.0);
        assert_eq!(l.sources.mass_kg, ValueSource::Sidecar);
        // A trial made in memory: its metadata count as the sidecar's.
        let l = LoadedTrial::from_trial(l.trial.clone(), &ReadOptions::default()).unwrap();
        assert_eq!(l.sources.mass_kg, ValueSource::Sidecar);
    }

    #[test]
    fn a_contact_of_minutes_says_the_times_look_like_milliseconds() {
        let dir = tempfile::tempdir().unwrap();
        // 1 kHz with the times × 1000 read with a rate that passes the rate check: times in
        // ms at 20 kHz (0.05 "s" steps), so the 120 ms contact lasts 120 "s".
        let mut csv = String::from("time_s,fx_N,fy_N\n");
        for i in 0..6000 {
            let t = i as f64 * 0.05;
            let f = if (50.0..170.0).contains(&t) {
                1800.0 * (std::f64::consts::PI * (t - 50.0) / 120.0).sin()
            } else {
                0.0
            };
            csv += &format!("{t},{},{f}\n", -0.1 * f);
        }
        let path = write(dir.path(), "slow", &csv, Some(FULL));
        let err = read_trial(&path, &ReadOptions::default()).unwrap_err();
        assert!(matches!(err, IoError::TimeUnits { .. }), "{err}");
        let msg = err.to_string();
        assert!(
            msg.contains("column time_s: the contact lasts 119.6 s"),
            "{msg}"
        );
        assert!(
            msg.contains("the times look like milliseconds; divide the times by 1000"),
            "{msg}"
        );
    }

    #[test]
    fn a_force_above_100_body_weights_is_refused_once_the_mass_is_known() {
        let dir = tempfile::tempdir().unwrap();
        let csv = contacts_csv(1800.0, &[(0.05, 0.17)], 0.25);
        let lines: Vec<String> = csv
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i == 101 {
                    "0.1,0,45000".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect();
        let path = write(dir.path(), "heavy", &(lines.join("\n") + "\n"), Some(FULL));
        // 45 kN is below the 50 kN ceiling, but 61 BW for 75 kg is fine too ...
        read_trial(&path, &ReadOptions::default()).unwrap();
        // ... and 115 BW for 40 kg is not.
        let mut options = ReadOptions::default();
        options.overrides.meta.mass_kg = Some(40.0);
        let err = read_trial(&path, &options).unwrap_err();
        assert!(
            err.to_string().contains(
                "column fy_N, sample 101: 45000.0 N at 0.1 s is 114.7 body weights, more than 100"
            ),
            "{err}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_sidecar_fifo_is_an_error_not_no_sidecar() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "j",
            &contacts_csv(1800.0, &[(0.05, 0.17)], 0.25),
            None,
        );
        let side = dir.path().join("j.json");
        if std::process::Command::new("mkfifo")
            .arg(&side)
            .status()
            .is_ok_and(|s| s.success())
        {
            let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
            assert!(matches!(err, IoError::NotAFile { .. }), "{err}");
            assert!(
                err.to_string()
                    .contains("j.json is a FIFO (named pipe), not a sidecar"),
                "{err}"
            );
        }
        std::fs::remove_file(&side).ok();
        std::fs::create_dir(&side).unwrap();
        let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
        assert!(
            err.to_string()
                .contains("j.json is a folder, not a sidecar"),
            "{err}"
        );
    }
}
