//! C3D import: ground-reaction forces of one force plate as a [`Trial`], and what a file
//! holds ([`c3d_contents`]), for every file layout and force-plate type of the C3D format.
//!
//! The file is read by this crate's own reader (`raw`; why not c3dio: see there and
//! `docs/formats.md`): Intel, DEC and SGI/MIPS, integer and floating point, the parameter
//! section wherever the header points, parameters of any stored type, analog-only files,
//! and a file whose last block is cut short, read as far as it goes (with a
//! [`TrialWarning::C3dTruncated`]). Analog channels are scaled as
//! `(value − ANALOG:OFFSET) · ANALOG:SCALE · ANALOG:GEN_SCALE` (`OFFSET` unsigned when
//! `ANALOG:FORMAT` is `UNSIGNED`, as the samples are).
//!
//! From a plate's channels to the model's axes:
//!
//! 1. Force F and moment M at the transducer origin, in plate axes, by
//!    `FORCE_PLATFORM:TYPE` (see `plate`): type 1 Fx, Fy, Fz, COPx, COPy, Tz (the COP
//!    itself); type 2 Fx, Fy, Fz, Mx, My, Mz as recorded; type 3 the eight Kistler
//!    channels with the sensor offsets a, b, az0 of `FORCE_PLATFORM:ORIGIN`; type 4
//!    `CAL_MATRIX · channels`. Forces in N; moments in the channel's unit (`Nmm` → × 0.001,
//!    `Nm` → × 1; other units, e.g. volts before a type-4 calibration, are taken as
//!    N·(POINT:UNITS)). Types 5 to 7 are refused, naming the type.
//! 2. To the lab: `F_lab = s · R · F`, R from the plate's `CORNERS` (see `plate`), and
//!    s = ±1 chosen so that the vertical impulse is positive: the force on the athlete,
//!    whichever sign convention the software used for the force on the plate.
//! 3. Lab vertical: the lab axis closest to the plate's z axis, positive up. Direction of
//!    travel: [`C3dOptions::travel`] if given; else the direction in which the markers
//!    move (median displacement over the trial, if above 0.5 m); else the horizontal lab
//!    axis with the larger horizontal force, signed so that the first half of the contact
//!    brakes (a negative impulse), as in running and jumping take-offs.
//! 4. Model axes: `fx_N` = F·travel (x forward), `fy_N` = F·up, `fz_N` = F·(travel × up)
//!    (mediolateral, + to the athlete's right); `cop_x_m` and `cop_z_m` the centre of
//!    pressure along the same directions, in lab coordinates. Where the vertical force is
//!    below 10 N the COP is undefined and the plate centre is written instead.
//!
//! The time base is `sample index / ANALOG:RATE`, 0 at the first stored sample. The body
//! mass comes from `PROCESSING:BODYMASS` when present (noted in `meta.source`; a sidecar
//! overrides it).

mod contents;
mod plate;
mod raw;
#[cfg(test)]
pub(crate) mod testfile;
#[cfg(test)]
mod tests_layouts;
#[cfg(test)]
mod tests_pinned;
#[cfg(test)]
mod tests_roundtrip;
#[cfg(test)]
mod tests_rules;
#[cfg(test)]
mod tests_twin;

use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::atomic::sha256_hex;
use crate::checks::find_clipping;
use crate::error::IoError;
use crate::meta::TrialMeta;
use crate::trial::{Channel, Trial, TrialWarning, MIN_ROWS};
pub use contents::{
    c3d_contents, convert_c3d_plate, C3dContents, C3dConversion, PlateLoad, PlateSummary,
};
use plate::{calibrate, cop_plate, cross, dot, kistler, plate_axes, surface_offset, to_lab, V3};
use raw::{Frames, Raw};

/// A horizontal lab axis, the direction of travel. Written `+X`, `-Y`, ... (as displayed)
/// in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TravelDirection {
    /// Along +X of the lab.
    #[serde(rename = "+X")]
    PlusX,
    /// Along −X of the lab.
    #[serde(rename = "-X")]
    MinusX,
    /// Along +Y of the lab.
    #[serde(rename = "+Y")]
    PlusY,
    /// Along −Y of the lab.
    #[serde(rename = "-Y")]
    MinusY,
    /// Along +Z of the lab (for a lab whose vertical is Y).
    #[serde(rename = "+Z")]
    PlusZ,
    /// Along −Z of the lab.
    #[serde(rename = "-Z")]
    MinusZ,
}

impl TravelDirection {
    fn vector(self) -> V3 {
        match self {
            TravelDirection::PlusX => [1.0, 0.0, 0.0],
            TravelDirection::MinusX => [-1.0, 0.0, 0.0],
            TravelDirection::PlusY => [0.0, 1.0, 0.0],
            TravelDirection::MinusY => [0.0, -1.0, 0.0],
            TravelDirection::PlusZ => [0.0, 0.0, 1.0],
            TravelDirection::MinusZ => [0.0, 0.0, -1.0],
        }
    }

    fn from_axis(axis: usize, positive: bool) -> Self {
        match (axis, positive) {
            (0, true) => TravelDirection::PlusX,
            (0, false) => TravelDirection::MinusX,
            (1, true) => TravelDirection::PlusY,
            (1, false) => TravelDirection::MinusY,
            (_, true) => TravelDirection::PlusZ,
            (_, false) => TravelDirection::MinusZ,
        }
    }

    fn axis(self) -> usize {
        match self {
            TravelDirection::PlusX | TravelDirection::MinusX => 0,
            TravelDirection::PlusY | TravelDirection::MinusY => 1,
            TravelDirection::PlusZ | TravelDirection::MinusZ => 2,
        }
    }
}

impl std::fmt::Display for TravelDirection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self {
            TravelDirection::PlusX => "+X",
            TravelDirection::MinusX => "-X",
            TravelDirection::PlusY => "+Y",
            TravelDirection::MinusY => "-Y",
            TravelDirection::PlusZ => "+Z",
            TravelDirection::MinusZ => "-Z",
        };
        f.write_str(s)
    }
}

impl FromStr for TravelDirection {
    type Err = String;

    /// Parses `+x`, `x`, `-y`, `+Y`, ...
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        let (positive, axis) = match t.strip_prefix('-') {
            Some(a) => (false, a),
            None => (true, t.strip_prefix('+').unwrap_or(&t)),
        };
        let axis = match axis {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => {
                return Err(format!(
                    "{s:?} is not a lab direction; use +x, -x, +y, -y, +z or -z"
                ))
            }
        };
        Ok(TravelDirection::from_axis(axis, positive))
    }
}

/// Options of the C3D import.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct C3dOptions {
    /// The force plate to read, counted from 1 as in `FORCE_PLATFORM`. `None`: the plate
    /// with the largest vertical impulse.
    pub plate: Option<usize>,
    /// The direction of travel in the lab. `None`: inferred (see the module docs).
    pub travel: Option<TravelDirection>,
}

/// Vertical force below which the centre of pressure is undefined, N.
const COP_MIN_FZ_N: f64 = 10.0;
/// Smallest median marker displacement that tells the direction of travel, m.
const MIN_MARKER_TRAVEL_M: f64 = 0.5;

fn invalid(path: &Path, problem: impl Into<String>) -> IoError {
    IoError::C3dInvalid {
        path: path.to_path_buf(),
        problem: problem.into(),
        fix: "export the trial again from the motion-capture software".to_string(),
    }
}

/// One plate's forces and COP in the lab, before choosing axes.
struct PlateLab {
    /// Ground-reaction force on the athlete, lab axes, N (sign not yet fixed).
    force: Vec<V3>,
    /// Centre of pressure, lab coordinates, m (None where undefined).
    cop: Vec<Option<V3>>,
    /// Plate centre, lab, m.
    centre: V3,
    /// Index of the vertical lab axis.
    up: usize,
    /// Why `FORCE_PLATFORM:ZERO` was not applied, where it was not.
    zero_note: Option<String>,
}

/// A force plate as `FORCE_PLATFORM` describes it.
#[derive(Debug, Clone)]
struct PlateDesc {
    /// `FORCE_PLATFORM:TYPE` (0 when it is not a whole number from 1 to 255).
    plate_type: u8,
    /// `FORCE_PLATFORM:CORNERS`, lab coordinates, m.
    corners: [V3; 4],
    /// `FORCE_PLATFORM:ORIGIN` as stored, m.
    origin: V3,
    /// `FORCE_PLATFORM:CHANNEL`: analog channels from 1 (0: none), as many as its rows.
    channels: Vec<usize>,
}

/// The analog channels a plate of `plate_type` uses, None for a type takeoff does not read.
fn channels_of_type(plate_type: u8) -> Option<usize> {
    match plate_type {
        1 | 2 | 4 => Some(6),
        3 => Some(8),
        _ => None,
    }
}

/// A C3D file read: header, parameters, data and plates.
struct Opened {
    raw: Raw,
    frames: Frames,
    plates: Vec<PlateDesc>,
    /// Metres per unit of `POINT:UNITS`.
    length_scale: f64,
    /// Per analog channel, `ANALOG:UNITS` (empty where absent).
    units: Vec<String>,
    /// What the reader had to assume or could not read.
    warnings: Vec<TrialWarning>,
}

/// Step 1: the file read (`raw`), its plates described.
fn open(path: &Path, bytes: &[u8]) -> Result<Opened, IoError> {
    let raw = raw::parse(path, bytes)?;
    let frames = raw::read_frames(path, &raw, bytes)?;
    let length_scale = length_scale(&raw);
    let (plates, channel_note) = describe_plates(path, &raw, length_scale)?;
    let mut warnings: Vec<TrialWarning> = raw
        .notes
        .iter()
        .chain(&frames.notes)
        .chain(&channel_note)
        .map(|n| TrialWarning::C3dNote { note: n.clone() })
        .collect();
    if frames.frames_read < frames.frames_expected {
        let rate = raw.frame_rate();
        warnings.push(TrialWarning::C3dTruncated {
            frames_read: frames.frames_read,
            frames_expected: frames.frames_expected,
            missing_s: (rate > 0.0)
                .then(|| (frames.frames_expected - frames.frames_read) as f64 / rate),
        });
    }
    let units = raw
        .get("ANALOG", "UNITS")
        .and_then(raw::Param::strings)
        .unwrap_or_default();
    Ok(Opened {
        raw,
        frames,
        plates,
        length_scale,
        units,
        warnings,
    })
}

/// The plates of `FORCE_PLATFORM`, each parameter read whatever its stored type.
///
/// One repair, with a note: a `FORCE_PLATFORM:CHANNEL` with fewer rows than its plates'
/// types need (6 rows for TYPE-3 plates of 8 channels, sample_11's evart.c3d) whose values
/// are just 1, 2, 3, … is read as the plates' channels in order, 8 for a TYPE 3 plate and 6
/// for the others, when `ANALOG:USED` holds them all.
fn describe_plates(
    path: &Path,
    raw: &Raw,
    length_scale: f64,
) -> Result<(Vec<PlateDesc>, Option<String>), IoError> {
    let used = raw
        .get("FORCE_PLATFORM", "USED")
        .and_then(raw::Param::count)
        .unwrap_or(0.0);
    if used.is_nan() || used < 1.0 {
        return Ok((Vec::new(), None));
    }
    let n = used as usize;
    let values = |name: &str, per_plate: usize, required: bool| -> Result<Vec<f64>, IoError> {
        let v = match raw.get("FORCE_PLATFORM", name) {
            Some(p) => {
                if name == "CHANNEL" || name == "TYPE" {
                    p.counts()
                } else {
                    p.numbers()
                }
            }
            None => None,
        };
        match v {
            Some(v) if v.len() >= per_plate * n => Ok(v),
            Some(v) if required => Err(invalid(
                path,
                format!(
                    "FORCE_PLATFORM:{name} has {} values for the {n} plates of FORCE_PLATFORM:USED ({} needed)",
                    v.len(),
                    per_plate * n
                ),
            )),
            None if required => Err(invalid(
                path,
                format!("FORCE_PLATFORM:USED declares {n} plates but FORCE_PLATFORM:{name} is missing"),
            )),
            _ => Ok(vec![0.0; per_plate * n]),
        }
    };
    let types = values("TYPE", 1, true)?;
    let corners = values("CORNERS", 12, true)?;
    let origin = values("ORIGIN", 3, false)?;
    let channel = raw.get("FORCE_PLATFORM", "CHANNEL");
    let rows = match channel {
        Some(p) if p.dims.len() >= 2 => usize::from(p.dims[0]),
        Some(p) => p.counts().map_or(0, |v| v.len() / n),
        None => 0,
    };
    let channels = values("CHANNEL", rows.max(1), true)?;
    let mut plates: Vec<PlateDesc> = (0..n)
        .map(|k| {
            let t = types[k];
            let corner = |c: usize| -> V3 {
                std::array::from_fn(|i| corners[12 * k + 3 * c + i] * length_scale)
            };
            PlateDesc {
                plate_type: if t.fract() == 0.0 && (1.0..=255.0).contains(&t) {
                    t as u8
                } else {
                    0
                },
                corners: std::array::from_fn(corner),
                origin: std::array::from_fn(|i| origin[3 * k + i] * length_scale),
                channels: (0..rows)
                    .map(|r| {
                        let c = channels[rows * k + r];
                        if c.fract() == 0.0 && c >= 0.0 {
                            c as usize
                        } else {
                            0
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    let needs: Vec<usize> = plates
        .iter()
        .map(|p| channels_of_type(p.plate_type).unwrap_or(6))
        .collect();
    let in_order = channels
        .iter()
        .take(rows * n)
        .enumerate()
        .all(|(i, &c)| c == (i + 1) as f64);
    let total: usize = needs.iter().sum();
    if needs.iter().any(|&w| w > rows) && in_order && total <= raw.analog_channels() {
        let mut next = 1;
        for (p, &w) in plates.iter_mut().zip(&needs) {
            p.channels = (next..next + w).collect();
            next += w;
        }
        let note = format!(
            "FORCE_PLATFORM:CHANNEL has {rows} rows, fewer than the plates' types need, and numbers the channels 1 to {}: read as the plates' channels in order ({}), {total} of the {} of ANALOG:USED",
            rows * n,
            plates
                .iter()
                .enumerate()
                .map(|(k, p)| format!(
                    "plate {}: {}–{}",
                    k + 1,
                    p.channels.first().copied().unwrap_or(0),
                    p.channels.last().copied().unwrap_or(0)
                ))
                .collect::<Vec<_>>()
                .join(", "),
            raw.analog_channels()
        );
        return Ok((plates, Some(note)));
    }
    Ok((plates, None))
}

/// Parses C3D bytes (`path` for messages; no sidecar is read): one force plate's forces and
/// centre of pressure in the model's axes, as the [module docs](self) describe.
///
/// The steps: read the file (`open`), check its layout (`Layout::of`), choose the plate
/// (`choose_plate`) and the sign of its force (`ChosenPlate::face_the_athlete`), the
/// direction of travel (`choose_travel`), project on the model's axes
/// (`ModelAxes::project`) and note what the file says (`c3d_meta`). A file cut short in
/// its data is read as far as it goes, with a [`TrialWarning::C3dTruncated`].
pub fn parse_trial_c3d(path: &Path, bytes: &[u8], options: &C3dOptions) -> Result<Trial, IoError> {
    parse_plate(path, bytes, options).map(|(trial, _)| trial)
}

/// [`parse_trial_c3d`], with the plate chosen.
fn parse_plate(
    path: &Path,
    bytes: &[u8],
    options: &C3dOptions,
) -> Result<(Trial, ChosenPlate), IoError> {
    let opened = open(path, bytes)?;
    let layout = Layout::of(path, &opened)?;
    let mut plate = choose_plate(path, &opened, &layout, options.plate)?;
    plate.face_the_athlete(layout.rate_hz);
    let (travel, travel_how) = choose_travel(path, &opened, &plate.lab, options.travel)?;
    let axes = ModelAxes::project(path, &plate, travel)?;
    check_plate_values(path, &opened.raw, &layout, &plate, &axes)?;
    let meta = c3d_meta(path, &opened.raw, &layout, &plate, travel, travel_how);
    let mut trial = Trial {
        path: path.to_path_buf(),
        time_s: (0..layout.rows)
            .map(|i| i as f64 / layout.rate_hz)
            .collect(),
        fx_n: axes.fx,
        fy_n: axes.fy,
        extra: vec![
            Channel {
                name: "fz_N".to_string(),
                values: axes.fz,
            },
            Channel {
                name: "cop_x_m".to_string(),
                values: axes.cop_x,
            },
            Channel {
                name: "cop_z_m".to_string(),
                values: axes.cop_z,
            },
        ],
        sample_rate_hz: layout.rate_hz,
        meta,
        checksum: sha256_hex(bytes),
        warnings: Vec::new(),
    };
    trial.warnings = opened.warnings;
    if let Some(note) = plate.lab.zero_note.take() {
        trial.warnings.push(TrialWarning::C3dNote { note });
    }
    trial.warnings.extend(find_clipping(&trial));
    // The plate's samples are in the trial now.
    plate.lab.force = Vec::new();
    plate.lab.cop = Vec::new();
    Ok((trial, plate))
}

/// What the analog data hold: plates, rate and samples.
struct Layout {
    /// Force plates described.
    plates: usize,
    /// ANALOG:RATE, Hz.
    rate_hz: f64,
    /// Analog samples.
    rows: usize,
}

impl Layout {
    /// Step 2: at least one plate, analog data, a usable rate, enough samples.
    fn of(path: &Path, opened: &Opened) -> Result<Layout, IoError> {
        let plates = opened.plates.len();
        if plates == 0 {
            return Err(IoError::C3dNoForcePlate {
                path: path.to_path_buf(),
            });
        }
        let rows = opened.frames.analog.first().map_or(0, Vec::len);
        if opened.frames.analog.is_empty() || opened.raw.header.analog_per_frame == 0 {
            return Err(invalid(
                path,
                format!(
                    "FORCE_PLATFORM describes {plates} force plate{} but the file holds no analog samples (ANALOG:USED {}, {} analog samples per frame in the header), so there are no forces to read",
                    if plates == 1 { "" } else { "s" },
                    opened.raw.analog_channels(),
                    opened.raw.header.analog_per_frame
                ),
            ));
        }
        let rate_hz = opened.frames.analog_rate_hz;
        if !(rate_hz > 0.0 && rate_hz.is_finite()) {
            return Err(IoError::C3dImplausible {
                path: path.to_path_buf(),
                parameter: "ANALOG:RATE".to_string(),
                problem: if opened.raw.get("ANALOG", "RATE").is_some() {
                    format!("is {rate_hz} Hz")
                } else {
                    "is missing and the header gives no frame rate to derive it from".to_string()
                },
                fix:
                    "give ANALOG:RATE, the rate the plate was sampled at, or export the trial again"
                        .to_string(),
            });
        }
        if !(ANALOG_RATE_HZ.0..=ANALOG_RATE_HZ.1).contains(&rate_hz) {
            return Err(IoError::C3dImplausible {
                path: path.to_path_buf(),
                parameter: "ANALOG:RATE".to_string(),
                problem: format!(
                    "is {:e} Hz, not a force plate's sampling rate ({} Hz to {} kHz)",
                    rate_hz as f32,
                    ANALOG_RATE_HZ.0,
                    ANALOG_RATE_HZ.1 / 1000.0
                ),
                fix: "correct ANALOG:RATE to the rate the plate was sampled at, or export the trial again".to_string(),
            });
        }
        if rows < MIN_ROWS {
            return Err(IoError::TooFewRows {
                path: path.to_path_buf(),
                rows,
                min: MIN_ROWS,
            });
        }
        Ok(Layout {
            plates,
            rate_hz,
            rows,
        })
    }
}

/// The analog sampling rates a force plate is recorded at, Hz: `ANALOG:RATE` outside is a
/// damaged or mistyped parameter (with 1e-30 Hz a take-off would last 1e29 s).
pub const ANALOG_RATE_HZ: (f64, f64) = (10.0, 200_000.0);

/// Largest |force| (N) of a plate that carries no load: the plate's noise and offset, far
/// below the body weight of anyone standing on it.
pub const UNLOADED_MAX_N: f64 = 100.0;

/// Step 6b: the plate carries a load, and no sample is one a plate does not measure
/// ([`crate::checks::find_impossible_force`]); a sample above the ceiling names the scale
/// parameters that make it.
fn check_plate_values(
    path: &Path,
    raw: &Raw,
    layout: &Layout,
    plate: &ChosenPlate,
    axes: &ModelAxes,
) -> Result<(), IoError> {
    let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let peak = largest(&axes.fy)
        .max(largest(&axes.fx))
        .max(largest(&axes.fz));
    if peak < UNLOADED_MAX_N {
        let fix = match (plate.how, layout.plates) {
            (_, 1) => "the file's only plate carries no load: check that the take-off is on this plate and that its channels were recorded".to_string(),
            ("as requested", n) => format!(
                "choose the plate the athlete stood on (1 to {n}), or leave the choice to takeoff (the plate with the largest vertical impulse)"
            ),
            (_, n) if plate.unreadable.is_empty() => format!(
                "none of the {n} plates carries a load: check that the force-plate channels were recorded and exported"
            ),
            (_, n) => format!(
                "none of the {} plates takeoff can read of the {n} carries a load, and {}; choose a plate with a load, or export the others as forces and moments (TYPE 2)",
                n - plate.unreadable.len(),
                plate
                    .unreadable
                    .iter()
                    .map(|(k, why)| format!("plate {k} cannot be read ({why})"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        return Err(IoError::C3dUnloadedPlate {
            path: path.to_path_buf(),
            plate: plate.k + 1,
            peak_n: peak,
            fix,
        });
    }
    if let Some(bad) = crate::checks::find_impossible_force(&axes.fx, &axes.fy, None) {
        let mut at = crate::error::Location::file(path);
        at.column = Some(format!(
            "{}, plate {}, sample {}",
            bad.column,
            plate.k + 1,
            bad.index + 1
        ));
        let mut err = bad.error(at, bad.index as f64 / layout.rate_hz);
        if bad.value_n.abs() > crate::checks::MAX_FORCE_N {
            let gen = raw
                .get("ANALOG", "GEN_SCALE")
                .and_then(raw::Param::number)
                .map_or_else(|| "missing".to_string(), |g| format!("{:e}", g as f32));
            if let IoError::ImpossibleForce { fix, .. } = &mut err {
                *fix = format!(
                    "check the scale of the analog channels: ANALOG:GEN_SCALE (here {gen}, usually 1) and the plate's ANALOG:SCALE, then export the trial again; a single such sample: remove or interpolate it"
                );
            }
        }
        return Err(err);
    }
    Ok(())
}

/// The error for plate `k`, whose type this crate does not read.
fn unsupported(path: &Path, opened: &Opened, k: usize) -> IoError {
    let count = opened.plates.len();
    IoError::C3dUnsupportedPlate {
        path: path.to_path_buf(),
        plate: k + 1,
        plate_type: opened.plates[k].plate_type,
        fix: if count > 1 {
            format!("choose another plate (1 to {count}) or export forces and moments (TYPE 2)")
        } else {
            "export the plate as forces and moments (TYPE 2) from the acquisition software"
                .to_string()
        },
    }
}

/// The plate chosen, in the lab.
struct ChosenPlate {
    /// Its index, from 0.
    k: usize,
    /// Its C3D type.
    plate_type: u8,
    /// Why it was chosen, for `meta.source`.
    how: &'static str,
    /// Its forces and COP.
    lab: PlateLab,
    /// The plates passed over because takeoff cannot read them (chosen by impulse only):
    /// number and why.
    unreadable: Vec<(usize, String)>,
}

impl ChosenPlate {
    /// Step 4: the sign that makes the vertical impulse positive, i.e. the force on the
    /// athlete, whichever convention the software used.
    fn face_the_athlete(&mut self, rate_hz: f64) {
        if vertical_impulse(&self.lab, rate_hz) < 0.0 {
            for f in &mut self.lab.force {
                *f = [-f[0], -f[1], -f[2]];
            }
        }
    }
}

/// ∫ F_up dt of a plate, N·s.
fn vertical_impulse(lab: &PlateLab, rate_hz: f64) -> f64 {
    let dt = 1.0 / rate_hz;
    lab.force.iter().map(|f| f[lab.up]).sum::<f64>() * dt
}

/// Step 3: every plate of a type takeoff reads, in the lab; then the one asked for, else
/// the readable one with the largest vertical impulse.
fn choose_plate(
    path: &Path,
    opened: &Opened,
    layout: &Layout,
    asked: Option<usize>,
) -> Result<ChosenPlate, IoError> {
    let count = layout.plates;
    if let Some(p) = asked {
        if p == 0 || p > count {
            return Err(IoError::C3dPlateOutOfRange {
                path: path.to_path_buf(),
                plate: p,
                count,
            });
        }
        let k = p - 1;
        let lab = plate_lab(path, opened, k)?;
        return Ok(ChosenPlate {
            k,
            plate_type: opened.plates[k].plate_type,
            how: "as requested",
            lab,
            unreadable: Vec::new(),
        });
    }
    let mut first_err = None;
    let mut unreadable = Vec::new();
    let mut best: Option<(usize, f64, PlateLab)> = None;
    for k in 0..count {
        match plate_lab(path, opened, k) {
            Ok(lab) => {
                let impulse = vertical_impulse(&lab, layout.rate_hz).abs();
                if best.as_ref().is_none_or(|b| impulse > b.1) {
                    best = Some((k, impulse, lab));
                }
            }
            Err(e) => {
                let text = e.to_string();
                let prefix = format!("{}: ", path.display());
                let why = text.strip_prefix(&prefix).unwrap_or(&text);
                // The problem, without its fix (the message gives its own).
                let why = why.split("; ").next().unwrap_or(why);
                unreadable.push((k + 1, why.to_string()));
                first_err.get_or_insert(e);
            }
        }
    }
    match (best, first_err) {
        (Some((k, _, lab)), _) => Ok(ChosenPlate {
            k,
            plate_type: opened.plates[k].plate_type,
            how: "the largest vertical impulse",
            lab,
            unreadable,
        }),
        (None, Some(e)) => Err(e),
        (None, None) => Err(unsupported(path, opened, 0)),
    }
}

/// Step 5: the direction of travel as given, else from the markers, else from the braking
/// force; with how it was found, for `meta.source`.
fn choose_travel(
    path: &Path,
    opened: &Opened,
    lab: &PlateLab,
    given: Option<TravelDirection>,
) -> Result<(TravelDirection, &'static str), IoError> {
    match given {
        Some(t) if t.axis() == lab.up => Err(invalid(
            path,
            format!("the direction of travel {t} is the lab's vertical axis"),
        )),
        Some(t) => Ok((t, "as given")),
        None => Ok(
            match travel_from_markers(&opened.frames, lab.up, opened.length_scale) {
                Some(t) => (t, "from the marker trajectories"),
                None => (
                    travel_from_forces(lab),
                    "from the braking force, no markers moved",
                ),
            },
        ),
    }
}

/// The chosen plate's force and COP in the model's axes.
struct ModelAxes {
    /// Along the direction of travel, N.
    fx: Vec<f64>,
    /// Up, N.
    fy: Vec<f64>,
    /// To the athlete's right (travel × up), N.
    fz: Vec<f64>,
    /// COP along the direction of travel, lab coordinates, m.
    cop_x: Vec<f64>,
    /// COP to the athlete's right, lab coordinates, m.
    cop_z: Vec<f64>,
}

impl ModelAxes {
    /// Step 6: the lab force and COP projected on travel, up and right; the plate centre
    /// where the COP is undefined. A sample that is not finite is an error.
    fn project(
        path: &Path,
        plate: &ChosenPlate,
        travel: TravelDirection,
    ) -> Result<ModelAxes, IoError> {
        let lab = &plate.lab;
        let n = lab.force.len();
        let tv = travel.vector();
        let up = unit_axis(lab.up);
        let right = cross(tv, up);
        let mut axes = ModelAxes {
            fx: Vec::with_capacity(n),
            fy: Vec::with_capacity(n),
            fz: Vec::with_capacity(n),
            cop_x: Vec::with_capacity(n),
            cop_z: Vec::with_capacity(n),
        };
        for (i, f) in lab.force.iter().enumerate() {
            if f.iter().any(|v| !v.is_finite()) {
                return Err(invalid(
                    path,
                    format!(
                        "sample {} of plate {} is not a finite number",
                        i + 1,
                        plate.k + 1
                    ),
                ));
            }
            axes.fx.push(dot(*f, tv));
            axes.fy.push(dot(*f, up));
            axes.fz.push(dot(*f, right));
            let c = lab.cop[i]
                .filter(|c| c.iter().all(|v| v.is_finite()))
                .unwrap_or(lab.centre);
            axes.cop_x.push(dot(c, tv));
            axes.cop_z.push(dot(c, right));
        }
        Ok(axes)
    }
}

/// Step 7: what the C3D says besides the forces: where they came from (`meta.source`) and
/// the body mass from `PROCESSING:BODYMASS`, if present.
fn c3d_meta(
    path: &Path,
    raw: &Raw,
    layout: &Layout,
    plate: &ChosenPlate,
    travel: TravelDirection,
    travel_how: &str,
) -> TrialMeta {
    let mut meta = TrialMeta::default();
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().to_string());
    let mut source = format!(
        "C3D {name}: plate {} of {} (TYPE {}, {}); direction of travel {travel} {travel_how}",
        plate.k + 1,
        layout.plates,
        plate.plate_type,
        plate.how
    );
    if let Some(m) = raw
        .get("PROCESSING", "BODYMASS")
        .and_then(raw::Param::number)
        .filter(|m| *m > 0.0 && m.is_finite())
        // Stored as f32: keep the decimal the software wrote (55.14, not 55.13999938964844).
        .and_then(|m| (m as f32).to_string().parse::<f64>().ok())
    {
        meta.mass_kg = Some(m);
        source += &format!("; body mass {m} kg from the C3D parameter PROCESSING:BODYMASS");
    }
    meta.source = Some(source);
    meta
}

fn unit_axis(axis: usize) -> V3 {
    let mut v = [0.0; 3];
    v[axis] = 1.0;
    v
}

/// Metres per unit of `POINT:UNITS` (mm if absent or unknown, the common default).
fn length_scale(raw: &Raw) -> f64 {
    match raw
        .get("POINT", "UNITS")
        .and_then(raw::Param::text)
        .map(|u| u.to_ascii_lowercase())
        .as_deref()
    {
        Some("m") => 1.0,
        Some("cm") => 0.01,
        _ => 0.001,
    }
}

/// N·m per unit of a moment channel.
fn moment_scale(unit: &str, length_scale: f64) -> f64 {
    let u: String = unit
        .chars()
        .filter(|c| !matches!(c, ' ' | '.' | '*' | '·'))
        .collect::<String>()
        .to_ascii_lowercase();
    match u.as_str() {
        "nmm" => 0.001,
        "nm" => 1.0,
        "ncm" => 0.01,
        _ => length_scale,
    }
}

/// Metres per unit of a length channel (type-1 COP), `POINT:UNITS` when it names none.
fn length_unit_scale(unit: &str, length_scale: f64) -> f64 {
    match unit.trim().to_ascii_lowercase().as_str() {
        "mm" => 0.001,
        "cm" => 0.01,
        "m" => 1.0,
        _ => length_scale,
    }
}

/// The analog samples of `FORCE_PLATFORM:ZERO` (first and last frame, from 1), over
/// which each plate channel's baseline is taken and subtracted, as the format asks; None
/// when it is absent, `[0, 0]`, or ends before it starts (no zeroing).
fn zero_window(opened: &Opened) -> Option<std::ops::Range<usize>> {
    let z = opened
        .raw
        .get("FORCE_PLATFORM", "ZERO")
        .and_then(raw::Param::counts)?;
    let (first, last) = (*z.first()? as usize, *z.get(1)? as usize);
    let per = opened.frames.per_frame;
    let n = opened.frames.analog.first().map_or(0, Vec::len);
    let range = (first.max(1) - 1) * per..(last * per).min(n);
    (first >= 1 && last >= first && range.start < range.end).then_some(range)
}

/// Forces and COP of plate `k` in the lab.
fn plate_lab(path: &Path, opened: &Opened, k: usize) -> Result<PlateLab, IoError> {
    let desc = &opened.plates[k];
    let Some(needed) = channels_of_type(desc.plate_type) else {
        return Err(unsupported(path, opened, k));
    };
    let analog = &opened.frames.analog;
    let n = analog.first().map_or(0, Vec::len);
    if desc.channels.len() < needed {
        return Err(invalid(
            path,
            format!(
                "plate {} is TYPE {} ({needed} channels) but FORCE_PLATFORM:CHANNEL gives it {}",
                k + 1,
                desc.plate_type,
                desc.channels.len()
            ),
        ));
    }
    let mut cols = Vec::with_capacity(needed);
    for &ch in &desc.channels[..needed] {
        if ch == 0 || ch > analog.len() {
            return Err(invalid(
                path,
                format!(
                    "FORCE_PLATFORM:CHANNEL of plate {} names analog channel {ch}, but the file has {}",
                    k + 1,
                    analog.len()
                ),
            ));
        }
        cols.push(ch - 1);
    }
    let length_scale = opened.length_scale;
    let unit = |j: usize| opened.units.get(cols[j]).map_or("", String::as_str);
    let cal: Option<Vec<f64>> = if desc.plate_type == 4 {
        let all = opened
            .raw
            .get("FORCE_PLATFORM", "CAL_MATRIX")
            .and_then(raw::Param::numbers)
            .unwrap_or_default();
        match all.get(36 * k..36 * (k + 1)) {
            Some(m) => Some(m.to_vec()),
            None => {
                return Err(invalid(
                    path,
                    format!(
                        "plate {} is TYPE 4 but FORCE_PLATFORM:CAL_MATRIX has no matrix for it",
                        k + 1
                    ),
                ))
            }
        }
    } else {
        None
    };
    // Per type: moment (or COP) scales of channels 4 to 6.
    let scale456: [f64; 3] = match desc.plate_type {
        4 => [length_scale; 3],
        1 => [
            length_unit_scale(unit(3), length_scale),
            length_unit_scale(unit(4), length_scale),
            moment_scale(unit(5), length_scale),
        ],
        3 => [1.0; 3],
        _ => std::array::from_fn(|j| moment_scale(unit(j + 3), length_scale)),
    };

    let corners = desc.corners;
    let axes = plate_axes(&corners).ok_or_else(|| {
        invalid(
            path,
            format!(
                "FORCE_PLATFORM:CORNERS of plate {} do not span a plane",
                k + 1
            ),
        )
    })?;
    let centre: V3 = std::array::from_fn(|i| corners.iter().map(|c| c[i]).sum::<f64>() / 4.0);
    let o = desc.origin;
    // Type 3: ORIGIN is the sensor offsets (a, b) and az0, the depth of the sensor plane
    // below the surface; the moments are taken about the sensor plane's centre.
    let offset = if desc.plate_type == 3 {
        [0.0, 0.0, -o[2].abs()]
    } else {
        surface_offset(o)
    };
    let up = (0..3)
        .max_by(|&a, &b| axes[2][a].abs().total_cmp(&axes[2][b].abs()))
        .unwrap_or(2);

    // Force and moment in plate axes from the channels (linear in them).
    let plate_fm = |ch: &[f64]| -> (V3, V3) {
        match desc.plate_type {
            3 => kistler(std::array::from_fn(|j| ch[j]), o[0].abs(), o[1].abs()),
            1 => ([ch[0], ch[1], ch[2]], [0.0; 3]),
            _ => {
                let mut six: [f64; 6] = std::array::from_fn(|j| ch[j]);
                if let Some(cal) = &cal {
                    six = calibrate(cal, six);
                }
                (
                    [six[0], six[1], six[2]],
                    [
                        six[3] * scale456[0],
                        six[4] * scale456[1],
                        six[5] * scale456[2],
                    ],
                )
            }
        }
    };
    let row = |i: usize| -> Vec<f64> { cols.iter().map(|&c| analog[c][i]).collect() };
    // FORCE_PLATFORM:ZERO: each channel's mean over the window is subtracted, unless the
    // plate is loaded there (its vertical force over the window above half its peak: a
    // standing trial), where zeroing would remove the athlete's weight.
    let mut zero_note = None;
    let baseline: Vec<f64> = match zero_window(opened) {
        Some(w) if !w.is_empty() => {
            let mean: Vec<f64> = (0..cols.len())
                .map(|j| w.clone().map(|i| analog[cols[j]][i]).sum::<f64>() / w.len() as f64)
                .collect();
            let fz0 = plate_fm(&mean).0[2];
            let peak = (0..n).fold(0.0f64, |m, i| m.max(plate_fm(&row(i)).0[2].abs()));
            if fz0.abs() > 0.5 * peak {
                zero_note = Some(format!(
                    "plate {} carries {:.0} N over the frames FORCE_PLATFORM:ZERO names for its baseline ({}–{}), so that baseline is not subtracted",
                    k + 1,
                    fz0.abs(),
                    w.start / opened.frames.per_frame.max(1) + 1,
                    w.end / opened.frames.per_frame.max(1)
                ));
                vec![0.0; cols.len()]
            } else {
                mean
            }
        }
        _ => vec![0.0; cols.len()],
    };
    let mut force = Vec::with_capacity(n);
    let mut cop = Vec::with_capacity(n);
    let lab_point = |c: V3| {
        let l = to_lab(&axes, c);
        [l[0] + centre[0], l[1] + centre[1], l[2] + centre[2]]
    };
    for i in 0..n {
        let ch: Vec<f64> = row(i).iter().zip(&baseline).map(|(v, b)| v - b).collect();
        let (f, m) = plate_fm(&ch);
        force.push(to_lab(&axes, f));
        if desc.plate_type == 1 {
            cop.push(
                (f[2].abs() >= COP_MIN_FZ_N)
                    .then(|| lab_point([ch[3] * scale456[0], ch[4] * scale456[1], 0.0])),
            );
        } else {
            cop.push(cop_plate(f, m, offset, COP_MIN_FZ_N).map(lab_point));
        }
    }
    Ok(PlateLab {
        force,
        cop,
        centre,
        up,
        zero_note,
    })
}

/// The horizontal lab direction in which the markers move, if they move far enough.
fn travel_from_markers(frames: &Frames, up: usize, length_scale: f64) -> Option<TravelDirection> {
    let mut moves: [Vec<f64>; 3] = Default::default();
    for d in frames.marker_moves.iter().flatten() {
        for (axis, m) in moves.iter_mut().enumerate() {
            m.push(d[axis] * length_scale);
        }
    }
    if moves[0].is_empty() {
        return None;
    }
    let med: Vec<f64> = moves
        .iter_mut()
        .map(|m| {
            m.sort_by(f64::total_cmp);
            m[m.len() / 2]
        })
        .collect();
    let axis = (0..3)
        .filter(|&a| a != up)
        .max_by(|&a, &b| med[a].abs().total_cmp(&med[b].abs()))?;
    (med[axis].abs() >= MIN_MARKER_TRAVEL_M)
        .then(|| TravelDirection::from_axis(axis, med[axis] > 0.0))
}

/// The horizontal lab axis with the larger force during contact, signed so that the first
/// half of the contact brakes.
fn travel_from_forces(lab: &PlateLab) -> TravelDirection {
    let peak = lab.force.iter().map(|f| f[lab.up]).fold(0.0, f64::max);
    let contact: Vec<usize> = (0..lab.force.len())
        .filter(|&i| lab.force[i][lab.up] > 0.2 * peak)
        .collect();
    let horizontal: Vec<usize> = (0..3).filter(|&a| a != lab.up).collect();
    let power = |a: usize| {
        contact
            .iter()
            .map(|&i| lab.force[i][a].powi(2))
            .sum::<f64>()
    };
    let axis = if power(horizontal[0]) >= power(horizontal[1]) {
        horizontal[0]
    } else {
        horizontal[1]
    };
    let first_half = &contact[..contact.len() / 2];
    let braking: f64 = first_half.iter().map(|&i| lab.force[i][axis]).sum();
    TravelDirection::from_axis(axis, braking <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_travel_direction_is_its_unit_axis() {
        // The six directions, each a lab axis with its sign.
        use TravelDirection::*;
        for (d, v) in [
            (PlusX, [1.0, 0.0, 0.0]),
            (MinusX, [-1.0, 0.0, 0.0]),
            (PlusY, [0.0, 1.0, 0.0]),
            (MinusY, [0.0, -1.0, 0.0]),
            (PlusZ, [0.0, 0.0, 1.0]),
            (MinusZ, [0.0, 0.0, -1.0]),
        ] {
            assert_eq!(d.vector(), v, "{d}");
        }
    }

    #[test]
    fn travel_direction_parses() {
        assert_eq!("+y".parse::<TravelDirection>(), Ok(TravelDirection::PlusY));
        assert_eq!("X".parse::<TravelDirection>(), Ok(TravelDirection::PlusX));
        assert_eq!(
            " -x ".parse::<TravelDirection>(),
            Ok(TravelDirection::MinusX)
        );
        assert!("up".parse::<TravelDirection>().is_err());
        assert_eq!(TravelDirection::MinusY.to_string(), "-Y");
    }

    #[test]
    fn moment_units() {
        assert_eq!(moment_scale("Nmm", 0.001), 0.001);
        assert_eq!(moment_scale("N.mm", 1.0), 0.001);
        assert_eq!(moment_scale("Nm", 0.001), 1.0);
        assert_eq!(moment_scale("V", 0.001), 0.001);
    }

    /// Two TYPE-2 plates (Dorn corners, mm) with `FORCE_PLATFORM:CHANNEL` of `dims`
    /// holding `channel` (16-bit integers as stored), and `analog_used` analog channels.
    fn two_plate_raw(dims: &[u8], channel: Vec<i16>, analog_used: i16) -> Raw {
        use raw::Data;
        use testfile::param;
        testfile::plates_raw(
            vec![
                param("ANALOG", "USED", &[], Data::Int(vec![analog_used])),
                param("FORCE_PLATFORM", "CHANNEL", dims, Data::Int(channel)),
            ],
            &[],
        )
    }

    /// Each plate's channels as `describe_plates` reads them, and its repair note.
    fn plate_channels(raw: &Raw) -> (Vec<Vec<usize>>, Option<String>) {
        let (plates, note) = describe_plates(Path::new("p.c3d"), raw, 0.001).unwrap();
        (plates.into_iter().map(|p| p.channels).collect(), note)
    }

    #[test]
    fn a_short_channel_table_is_read_in_order_only_when_numbered_in_order_and_present() {
        // Two 6-channel plates and a CHANNEL table of 4 rows (8 values).
        // Numbered 1 to 8 with 12 analog channels: repaired to 1–6 and 7–12, with a note.
        let (channels, note) = plate_channels(&two_plate_raw(&[4, 2], (1..=8).collect(), 12));
        assert_eq!(
            channels,
            vec![vec![1, 2, 3, 4, 5, 6], vec![7, 8, 9, 10, 11, 12]]
        );
        let note = note.expect("the repair is noted");
        assert!(
            note.contains("read as the plates' channels in order (plate 1: 1–6, plate 2: 7–12), 12 of the 12 of ANALOG:USED"),
            "{note}"
        );
        // Not numbered in order (9 to 12 for plate 2): the table is taken as it is (4 rows
        // each; the plate reader then refuses it by name), no note.
        let (channels, note) =
            plate_channels(&two_plate_raw(&[4, 2], vec![1, 2, 3, 4, 9, 10, 11, 12], 12));
        assert_eq!(
            channels,
            vec![vec![1, 2, 3, 4], vec![9, 10, 11, 12]],
            "a short table not numbered 1, 2, 3, … is not read in order"
        );
        assert_eq!(note, None);
        // Numbered in order, but only 8 analog channels for the 12 the plates need: as it is.
        let (channels, note) = plate_channels(&two_plate_raw(&[4, 2], (1..=8).collect(), 8));
        assert_eq!(
            channels,
            vec![vec![1, 2, 3, 4], vec![5, 6, 7, 8]],
            "12 channels in order do not fit the 8 of ANALOG:USED: no repair"
        );
        assert_eq!(note, None);
    }

    #[test]
    fn force_platform_channel_numbers_are_read_unsigned() {
        // C3D User Guide: counts and channel numbers stored as 16-bit integers are unsigned
        // (up to 65535). Channel 40000 is stored as the bit pattern of −25536; it is read as
        // 40000 (a channel the file lacks, named as such later), not as a negative number.
        let mut channel: Vec<i16> = (1..=11).collect();
        channel.push(40000u16 as i16);
        let (channels, _) = plate_channels(&two_plate_raw(&[6, 2], channel, 12));
        assert_eq!(channels[0], vec![1, 2, 3, 4, 5, 6]);
        assert_eq!(
            channels[1],
            vec![7, 8, 9, 10, 11, 40000],
            "CHANNEL's 16-bit values are unsigned counts"
        );
    }

    #[test]
    fn the_markers_tell_the_travel_from_half_a_metre_on() {
        // The median displacement of the markers along the horizontal axis that moved most,
        // if at least MIN_MARKER_TRAVEL_M = 0.5 m (metres here: length scale 1).
        let travel = |moves: Vec<Option<V3>>, scale: f64| {
            let frames = Frames {
                analog: Vec::new(),
                analog_rate_hz: 0.0,
                per_frame: 0,
                frames_read: 0,
                frames_expected: 0,
                marker_moves: moves,
                notes: Vec::new(),
            };
            travel_from_markers(&frames, 2, scale)
        };
        // By hand: y moves 0.4, 0.5, 0.7 (median 0.5, exactly the least), x 0.1: +Y.
        let moves = vec![
            Some([0.1, 0.4, 0.0]),
            Some([0.1, 0.5, 0.0]),
            None,
            Some([0.1, 0.7, 0.0]),
        ];
        assert_eq!(
            travel(moves, 1.0),
            Some(TravelDirection::PlusY),
            "a median of 0.5 m is enough to tell the travel"
        );
        assert_eq!(
            travel(vec![Some([0.0, 0.499, 0.0]); 3], 1.0),
            None,
            "0.499 m is not enough"
        );
        // In mm: 2 m back along X; 3 m along Z, the vertical, does not count.
        assert_eq!(
            travel(vec![Some([-2000.0, 100.0, 3000.0]); 3], 0.001),
            Some(TravelDirection::MinusX)
        );
    }

    #[test]
    fn the_travel_from_forces_counts_the_contact_samples_only() {
        // Rule: the contact for the travel direction is where F_up > 0.2 × its peak; the
        // flight around it (a plate's small vertical offset, an unzeroed shear channel)
        // does not count.
        // Source: by hand: lab Z up. 100 samples of flight at F_up 5 N with 300 N along X
        // (an offset), 100 of contact at 2000 N with −400 N along Y over its first 50
        // samples (braking) and +400 N over its last 50, X 0 N, then the same flight.
        // Contact: F_up > 0.2 × 2000 = 400 N, the 100 contact samples: Σ Y² = 100 × 400²
        // = 1.6e7 N² > Σ X² = 0, axis Y; the first half sums −400 × 50 = −20 000 N
        // (braking): +Y. Counting the flight too (F_up > 0.2 / 2000 = 1e-4 N) would give
        // Σ X² = 200 × 300² = 1.8e7 > 1.6e7, axis X, first 150 samples summing
        // +300 × 100 = +30 000 N: −X.
        let flight = || (0..100).map(|_| [300.0, 0.0, 5.0]);
        let contact = (0..100).map(|i| [0.0, if i < 50 { -400.0 } else { 400.0 }, 2000.0]);
        let force: Vec<V3> = flight().chain(contact).chain(flight()).collect();
        let n = force.len();
        let lab = PlateLab {
            force,
            cop: vec![None; n],
            centre: [0.0; 3],
            up: 2,
            zero_note: None,
        };
        assert_eq!(
            travel_from_forces(&lab),
            TravelDirection::PlusY,
            "the contact (F_up > 400 N) brakes along −Y first: travel +Y; the flight's 300 N \
             along X must not count"
        );
    }
}
