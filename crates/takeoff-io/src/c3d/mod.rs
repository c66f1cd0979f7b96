//! C3D import: ground-reaction forces of one force plate as a [`Trial`].
//!
//! The file is parsed with c3dio 0.8, which returns the analog channels already scaled
//! (`(value − ANALOG:OFFSET) · ANALOG:SCALE · ANALOG:GEN_SCALE`), and the plate parameters
//! (`TYPE`, `CORNERS`, `ORIGIN`, `CHANNEL`). The header and parameters are first walked by
//! a bounds-checked reader of this crate, which rejects damaged or truncated files, supplies
//! what c3dio 0.8 loses (`CAL_MATRIX`, `POINT:UNITS` without markers) and works around its
//! panics (see `raw`).
//!
//! From a plate's six channels to the model's axes:
//!
//! 1. Force F and moment M in plate axes: type 2 as recorded, type 4 as `CAL_MATRIX ·
//!    channels`. Forces in N; moments in the channel's unit (`Nmm` → × 0.001, `Nm` → × 1;
//!    other units, e.g. volts before a type-4 calibration, are taken as N·(POINT:UNITS)).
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

mod plate;
mod raw;
#[cfg(test)]
pub(crate) mod testfile;
#[cfg(test)]
mod tests_roundtrip;
#[cfg(test)]
mod tests_twin;

use std::path::Path;
use std::str::FromStr;

use c3dio::{C3d, ForcePlatformType};
use serde::{Deserialize, Serialize};

use crate::atomic::sha256_hex;
use crate::checks::find_clipping;
use crate::error::IoError;
use crate::meta::TrialMeta;
use crate::trial::{Channel, Trial, MIN_ROWS};
use plate::{calibrate, cop_plate, cross, dot, plate_axes, surface_offset, to_lab, V3};
use raw::Raw;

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
}

/// Parses C3D bytes (`path` for messages; no sidecar is read): one force plate's forces and
/// centre of pressure in the model's axes, as the [module docs](self) describe.
///
/// The steps: open the file (`open`: the raw checks, then c3dio), check its layout
/// (`Layout::of`), choose the plate (`choose_plate`) and the sign of its force
/// (`ChosenPlate::face_the_athlete`), the direction of travel (`choose_travel`), project on
/// the model's axes (`ModelAxes::project`) and note what the file says (`c3d_meta`).
pub fn parse_trial_c3d(path: &Path, bytes: &[u8], options: &C3dOptions) -> Result<Trial, IoError> {
    let (raw, c3d) = open(path, bytes)?;
    let layout = Layout::of(path, &c3d)?;
    let length_scale = length_scale(&raw);
    let mut plate = choose_plate(path, &c3d, &raw, &layout, options.plate, length_scale)?;
    plate.face_the_athlete(layout.rate_hz);
    let (travel, travel_how) = choose_travel(path, &c3d, &plate.lab, options.travel, length_scale)?;
    let axes = ModelAxes::project(path, &plate, travel)?;
    check_plate_values(path, &raw, &layout, &plate, &axes)?;
    let meta = c3d_meta(path, &raw, &layout, &plate, travel, travel_how);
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
    trial.warnings = find_clipping(&trial);
    Ok(trial)
}

/// Step 1: the file checked by this crate's raw reader, then parsed by c3dio.
fn open(path: &Path, bytes: &[u8]) -> Result<(Raw, C3d), IoError> {
    let raw = raw::parse(path, bytes)?;
    let patched = raw::without_events(&raw, bytes);
    // The raw reader rejects what is known to make c3dio 0.8 panic; this is the last line of
    // defence against what is not known, so that a bad file is an error, never a crash.
    let parsed = std::panic::catch_unwind(|| C3d::from_bytes(&patched));
    match parsed {
        Ok(Ok(c3d)) => Ok((raw, c3d)),
        Ok(Err(e)) => Err(invalid(path, c3dio_words(&e))),
        Err(_) => Err(invalid(path, "c3dio failed on this file")),
    }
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
    /// Step 2: at least one plate, a usable rate, enough samples.
    fn of(path: &Path, c3d: &C3d) -> Result<Layout, IoError> {
        let plates = c3d.forces.len();
        if plates == 0 {
            return Err(IoError::C3dNoForcePlate {
                path: path.to_path_buf(),
            });
        }
        let rate_hz = f64::from(c3d.analog.rate);
        if !(rate_hz > 0.0 && rate_hz.is_finite()) {
            return Err(invalid(path, format!("ANALOG:RATE is {rate_hz}")));
        }
        if !(ANALOG_RATE_HZ.0..=ANALOG_RATE_HZ.1).contains(&rate_hz) {
            return Err(IoError::C3dImplausible {
                path: path.to_path_buf(),
                parameter: "ANALOG:RATE".to_string(),
                problem: format!(
                    "is {:e} Hz, not a force plate's sampling rate ({} Hz to {} kHz)",
                    c3d.analog.rate,
                    ANALOG_RATE_HZ.0,
                    ANALOG_RATE_HZ.1 / 1000.0
                ),
                fix: "correct ANALOG:RATE to the rate the plate was sampled at, or export the trial again".to_string(),
            });
        }
        let rows = c3d.analog.rows();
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
            (_, n) => format!(
                "none of the {n} plates carries a load: check that the force-plate channels were recorded and exported"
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

/// c3dio's error in plain words (not its internal data).
fn c3dio_words(e: &c3dio::C3dParseError) -> String {
    use c3dio::C3dParseError as E;
    let param = |s: &str| {
        [
            "FORCE_PLATFORM",
            "ANALOG",
            "POINT",
            "TRIAL",
            "EVENT",
            "PROCESSING",
            "SUBJECTS",
        ]
        .iter()
        .find_map(|g| {
            s.strip_prefix(g)
                .and_then(|r| r.strip_prefix('_'))
                .map(|r| format!("{g}:{r}"))
        })
        .unwrap_or_else(|| s.to_string())
    };
    match e {
        E::ReadError(err) => format!("reading it failed: {err}"),
        E::InsufficientBlocks(what) => format!("the {} section is cut short", what.to_lowercase()),
        E::MissingGroup(g) | E::GroupNotFound(g) => format!("the parameter group {g} is missing"),
        E::MissingParameter(p) | E::RequiredParameterNotFound(p) => {
            format!("the parameter {} is missing", param(p))
        }
        E::ParameterNotFound(g, p) => format!("the parameter {g}:{p} is missing"),
        E::InvalidData(_, name) => format!(
            "the parameter {} has values or dimensions the C3D format does not allow",
            param(name)
        ),
        E::InvalidParameterFormat(p)
        | E::InvalidParameterDimensions(p)
        | E::InvalidParameterType(p) => {
            format!("the parameter {} is malformed", param(p))
        }
        E::InvalidEventLabel(..)
        | E::MissingEventTime(_)
        | E::MissingEventLabel(_)
        | E::TooManyEvents(_)
        | E::NoParameterTimeEvents => "its events are damaged".to_string(),
        E::NumFramesMismatch(a, b) => {
            format!("the header and the parameters disagree on the number of frames ({a} and {b})")
        }
        E::FrameRateMismatch(a, b) => {
            format!("the header and the parameters disagree on the frame rate ({a} and {b} Hz)")
        }
        E::ScaleFactorMismatch(a, b) => {
            format!("the header and the parameters disagree on the scale factor ({a} and {b})")
        }
        E::AnalogOffsetScaleMismatch | E::InsufficientAnalogOffsets => {
            "ANALOG:OFFSET and ANALOG:SCALE do not have one value per analog channel".to_string()
        }
        E::AnalogBytesPerFrameMismatch => {
            "the analog data do not fit the header's samples per frame".to_string()
        }
        E::NotEnoughData => "the data section is shorter than its parameters say".to_string(),
        E::MissingPointScale => "POINT:SCALE is missing".to_string(),
        _ => "its header or parameter section is damaged".to_string(),
    }
}

/// The C3D type number of plate `k`.
fn plate_type(c3d: &C3d, k: usize) -> u8 {
    match c3d.forces[k].plate_type {
        ForcePlatformType::Type1 => 1,
        ForcePlatformType::Type2 => 2,
        ForcePlatformType::Type3 => 3,
        ForcePlatformType::Type4 => 4,
    }
}

/// The error for plate `k`, whose type this crate does not read.
fn unsupported(path: &Path, c3d: &C3d, k: usize) -> IoError {
    let count = c3d.forces.len();
    IoError::C3dUnsupportedPlate {
        path: path.to_path_buf(),
        plate: k + 1,
        plate_type: plate_type(c3d, k),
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

/// Step 3: every supported plate in the lab (so that a damaged plate is an error whichever
/// is asked for), then the one asked for, else the one with the largest vertical impulse.
fn choose_plate(
    path: &Path,
    c3d: &C3d,
    raw: &Raw,
    layout: &Layout,
    asked: Option<usize>,
    length_scale: f64,
) -> Result<ChosenPlate, IoError> {
    let count = layout.plates;
    let mut plates: Vec<Option<PlateLab>> = Vec::with_capacity(count);
    for k in 0..count {
        plates.push(if matches!(plate_type(c3d, k), 2 | 4) {
            Some(plate_lab(path, c3d, raw, k, length_scale)?)
        } else {
            None
        });
    }
    let (k, how) = match asked {
        Some(p) if p == 0 || p > count => {
            return Err(IoError::C3dPlateOutOfRange {
                path: path.to_path_buf(),
                plate: p,
                count,
            })
        }
        Some(p) => {
            if plates[p - 1].is_none() {
                return Err(unsupported(path, c3d, p - 1));
            }
            (p - 1, "as requested")
        }
        None => {
            let best = plates
                .iter()
                .enumerate()
                .filter_map(|(k, p)| {
                    p.as_ref()
                        .map(|p| (k, vertical_impulse(p, layout.rate_hz).abs()))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((k, _)) => (k, "the largest vertical impulse"),
                None => return Err(unsupported(path, c3d, 0)),
            }
        }
    };
    let Some(lab) = plates.swap_remove(k) else {
        return Err(unsupported(path, c3d, k));
    };
    Ok(ChosenPlate {
        k,
        plate_type: plate_type(c3d, k),
        how,
        lab,
    })
}

/// Step 5: the direction of travel as given, else from the markers, else from the braking
/// force; with how it was found, for `meta.source`.
fn choose_travel(
    path: &Path,
    c3d: &C3d,
    lab: &PlateLab,
    given: Option<TravelDirection>,
    length_scale: f64,
) -> Result<(TravelDirection, &'static str), IoError> {
    match given {
        Some(t) if t.axis() == lab.up => Err(invalid(
            path,
            format!("the direction of travel {t} is the lab's vertical axis"),
        )),
        Some(t) => Ok((t, "as given")),
        None => Ok(match travel_from_markers(c3d, lab.up, length_scale) {
            Some(t) => (t, "from the marker trajectories"),
            None => (
                travel_from_forces(lab),
                "from the braking force, no markers moved",
            ),
        }),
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

/// Forces and COP of plate `k` in the lab.
fn plate_lab(
    path: &Path,
    c3d: &C3d,
    raw: &Raw,
    k: usize,
    length_scale: f64,
) -> Result<PlateLab, IoError> {
    let fp = &c3d.forces[k];
    let n = c3d.analog.rows();
    let mut cols = [0usize; 6];
    for (j, col) in cols.iter_mut().enumerate() {
        let ch = usize::from(fp.channels[j]);
        if ch == 0 || ch > c3d.analog.cols() {
            return Err(invalid(
                path,
                format!(
                    "FORCE_PLATFORM:CHANNEL of plate {} names analog channel {ch}, but the file has {}",
                    k + 1,
                    c3d.analog.cols()
                ),
            ));
        }
        *col = ch - 1;
    }
    let cal: Option<Vec<f64>> = if fp.plate_type == ForcePlatformType::Type4 {
        let all = raw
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
    let units = &c3d.analog.units;
    let m_scale: Vec<f64> = (3..6)
        .map(|j| moment_scale(units.get(cols[j]).map_or("", String::as_str), length_scale))
        .collect();
    let m_scale = if cal.is_some() {
        vec![length_scale; 3]
    } else {
        m_scale
    };

    let corners: [V3; 4] = std::array::from_fn(|c| {
        let v = fp.corners[c];
        [
            f64::from(v[0]) * length_scale,
            f64::from(v[1]) * length_scale,
            f64::from(v[2]) * length_scale,
        ]
    });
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
    let o = *fp.origin;
    let offset = surface_offset([
        f64::from(o[0]) * length_scale,
        f64::from(o[1]) * length_scale,
        f64::from(o[2]) * length_scale,
    ]);
    let up = (0..3)
        .max_by(|&a, &b| axes[2][a].abs().total_cmp(&axes[2][b].abs()))
        .unwrap_or(2);

    let mut force = Vec::with_capacity(n);
    let mut cop = Vec::with_capacity(n);
    for i in 0..n {
        let mut ch = [0.0; 6];
        for (j, &c) in cols.iter().enumerate() {
            ch[j] = c3d.analog.get(i, c).copied().unwrap_or(f64::NAN);
        }
        if let Some(cal) = &cal {
            ch = calibrate(cal, ch);
        }
        let f = [ch[0], ch[1], ch[2]];
        let m = [ch[3] * m_scale[0], ch[4] * m_scale[1], ch[5] * m_scale[2]];
        force.push(to_lab(&axes, f));
        cop.push(cop_plate(f, m, offset, COP_MIN_FZ_N).map(|c| {
            let l = to_lab(&axes, c);
            [l[0] + centre[0], l[1] + centre[1], l[2] + centre[2]]
        }));
    }
    Ok(PlateLab {
        force,
        cop,
        centre,
        up,
    })
}

/// The horizontal lab direction in which the markers move, if they move far enough.
fn travel_from_markers(c3d: &C3d, up: usize, length_scale: f64) -> Option<TravelDirection> {
    let points = &c3d.points;
    let (frames, markers) = (points.rows(), points.cols());
    let valid = |p: &c3dio::MarkerPoint| {
        p.residual >= 0.0 && p.point.iter().all(|v| v.is_finite()) && p.point != [0.0, 0.0, 0.0]
    };
    let mut moves: [Vec<f64>; 3] = Default::default();
    for j in 0..markers {
        let first = (0..frames)
            .filter_map(|i| points.get(i, j))
            .find(|p| valid(p));
        let last = (0..frames)
            .rev()
            .filter_map(|i| points.get(i, j))
            .find(|p| valid(p));
        if let (Some(a), Some(b)) = (first, last) {
            for (axis, m) in moves.iter_mut().enumerate() {
                m.push(f64::from(b.point[axis] - a.point[axis]) * length_scale);
            }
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
}
