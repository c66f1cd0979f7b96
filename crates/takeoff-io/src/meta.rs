//! Trial metadata ([`TrialMeta`]) and its JSON sidecar file.
//!
//! A trial `jump07.csv` (or `jump07.c3d`) may have a sidecar `jump07.json` beside it:
//!
//! ```json
//! {
//!   "mass_kg": 72.0,
//!   "touchdown_velocity_m_s": [9.6, -0.3],
//!   "leg_length_m": 1.02,
//!   "angle_of_attack_deg": 61.0,
//!   "athlete": "A. Jumper",
//!   "trial": "jump07",
//!   "jump_distance_m": 7.45
//! }
//! ```
//!
//! Every key is optional when a sidecar is read: the CLI supplies missing values with
//! `--set key=value` ([`TrialMeta::set`]) and a squad manifest can override them
//! ([`TrialMeta::merge`]). Whatever the source, [`validate_meta`] checks the merged values.
//!
//! Conventions: SI units; x horizontal, positive in the running direction; y vertical,
//! positive up. So a touch-down velocity has `vx > 0` and usually `vy < 0` (falling).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::atomic::write_atomic;
use crate::error::{IoError, Location};
use crate::suggest::closest;

/// Metadata of one trial. All fields are optional; units are in the names.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialMeta {
    /// Body mass m, kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Velocity of the centre of gravity at touch-down, `[vx, vy]` in m/s
    /// (x forward in the running direction, y up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub touchdown_velocity_m_s: Option<[f64; 2]>,
    /// Leg length at touch-down r0 (centre of gravity to the ball of the foot), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leg_length_m: Option<f64>,
    /// Angle of attack α0 at touch-down: the angle between the leg and the horizontal, in
    /// degrees (90° is a vertical leg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_of_attack_deg: Option<f64>,
    /// Athlete name or code.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub athlete: Option<String>,
    /// Trial name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trial: Option<String>,
    /// Official jump distance, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jump_distance_m: Option<f64>,
    /// Where the data came from (free text; say here which values are estimates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// How to cite the data, with its licence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub citation: Option<String>,
}

/// Where one touch-down value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ValueSource {
    /// The trial's sidecar `NAME.json` (or the metadata of a trial made in memory).
    Sidecar,
    /// The C3D file itself (`PROCESSING:BODYMASS` for the mass).
    C3d,
    /// An override: `--set`, or a squad manifest's row.
    Set,
}

impl ValueSource {
    /// Its name as serialised: `sidecar`, `c3d`, `set`.
    pub fn as_str(self) -> &'static str {
        match self {
            ValueSource::Sidecar => "sidecar",
            ValueSource::C3d => "c3d",
            ValueSource::Set => "set",
        }
    }
}

/// Where each value of the touch-down state came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TouchdownSources {
    /// Body mass.
    pub mass_kg: ValueSource,
    /// Horizontal velocity.
    pub vx_m_s: ValueSource,
    /// Vertical velocity.
    pub vy_m_s: ValueSource,
    /// Leg length.
    pub leg_length_m: ValueSource,
    /// Angle of attack.
    pub angle_of_attack_deg: ValueSource,
}

impl TouchdownSources {
    /// The source of the touch-down parameter `name` (`mass_kg`, `vx_m_s`, `vy_m_s`,
    /// `leg_length_m`, `angle_of_attack_deg`), `None` for any other name.
    pub fn of(&self, name: &str) -> Option<ValueSource> {
        match name {
            "mass_kg" => Some(self.mass_kg),
            "vx_m_s" => Some(self.vx_m_s),
            "vy_m_s" => Some(self.vy_m_s),
            "leg_length_m" => Some(self.leg_length_m),
            "angle_of_attack_deg" => Some(self.angle_of_attack_deg),
            _ => None,
        }
    }
}

/// The sidecar keys, in the order they are documented.
pub const META_KEYS: [&str; 9] = [
    "mass_kg",
    "touchdown_velocity_m_s",
    "leg_length_m",
    "angle_of_attack_deg",
    "athlete",
    "trial",
    "jump_distance_m",
    "source",
    "citation",
];

impl TrialMeta {
    /// Overrides `self` with every value that `overrides` has (a manifest row, `--set`).
    ///
    /// ```
    /// use takeoff_io::TrialMeta;
    /// let mut sidecar = TrialMeta { mass_kg: Some(70.0), leg_length_m: Some(1.0), ..Default::default() };
    /// let row = TrialMeta { mass_kg: Some(72.5), ..Default::default() };
    /// sidecar.merge(&row);
    /// assert_eq!(sidecar.mass_kg, Some(72.5));
    /// assert_eq!(sidecar.leg_length_m, Some(1.0));
    /// ```
    pub fn merge(&mut self, overrides: &TrialMeta) {
        fn take<T: Clone>(into: &mut Option<T>, from: &Option<T>) {
            if from.is_some() {
                into.clone_from(from);
            }
        }
        take(&mut self.mass_kg, &overrides.mass_kg);
        take(
            &mut self.touchdown_velocity_m_s,
            &overrides.touchdown_velocity_m_s,
        );
        take(&mut self.leg_length_m, &overrides.leg_length_m);
        take(
            &mut self.angle_of_attack_deg,
            &overrides.angle_of_attack_deg,
        );
        take(&mut self.athlete, &overrides.athlete);
        take(&mut self.trial, &overrides.trial);
        take(&mut self.jump_distance_m, &overrides.jump_distance_m);
        take(&mut self.source, &overrides.source);
        take(&mut self.citation, &overrides.citation);
    }

    /// `self` overridden by `overrides`, as a new value (see [`TrialMeta::merge`]).
    pub fn merged(&self, overrides: &TrialMeta) -> TrialMeta {
        let mut out = self.clone();
        out.merge(overrides);
        out
    }

    /// Sets one key from text, as the CLI's `--set key=value` does.
    ///
    /// Numbers are plain decimals with a dot; `touchdown_velocity_m_s` is two numbers
    /// separated by a comma (`9.6,-0.3`, brackets allowed). An unknown key gets the closest
    /// known key as a suggestion.
    ///
    /// ```
    /// use takeoff_io::TrialMeta;
    /// let mut meta = TrialMeta::default();
    /// meta.set("mass_kg", "72.5").unwrap();
    /// meta.set("touchdown_velocity_m_s", "[9.6, -0.3]").unwrap();
    /// assert_eq!(meta.touchdown_velocity_m_s, Some([9.6, -0.3]));
    /// let err = meta.set("mass", "72").unwrap_err();
    /// assert!(err.to_string().contains("did you mean mass_kg"));
    /// ```
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), IoError> {
        let invalid = |problem: String, fix: String| IoError::InvalidSetting {
            key: key.to_string(),
            value: value.to_string(),
            problem,
            fix,
        };
        let number = |text: &str| -> Result<f64, IoError> {
            let text = text.trim();
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(invalid(
                    format!("{text:?} is not a finite number"),
                    number_fix(text).to_string(),
                )),
            }
        };
        match key {
            "mass_kg" => self.mass_kg = Some(number(value)?),
            "leg_length_m" => self.leg_length_m = Some(number(value)?),
            "angle_of_attack_deg" => self.angle_of_attack_deg = Some(number(value)?),
            "jump_distance_m" => self.jump_distance_m = Some(number(value)?),
            "touchdown_velocity_m_s" => {
                let inner = value.trim().trim_start_matches('[').trim_end_matches(']');
                let parts: Vec<&str> = inner.split(',').collect();
                if parts.len() != 2 {
                    return Err(invalid(
                        format!("expected two numbers vx,vy but found {}", parts.len()),
                        "write it as vx,vy in m/s, for example touchdown_velocity_m_s=9.6,-0.3"
                            .to_string(),
                    ));
                }
                self.touchdown_velocity_m_s = Some([number(parts[0])?, number(parts[1])?]);
            }
            "athlete" => self.athlete = Some(value.to_string()),
            "trial" => self.trial = Some(value.to_string()),
            "source" => self.source = Some(value.to_string()),
            "citation" => self.citation = Some(value.to_string()),
            _ => return Err(invalid("unknown key".to_string(), unknown_key_fix(key))),
        }
        Ok(())
    }
}

/// The fix sentence for an unknown metadata key.
fn unknown_key_fix(key: &str) -> String {
    match closest(key, META_KEYS) {
        Some(k) => format!("did you mean {k}? (known keys: {})", META_KEYS.join(", ")),
        None => format!("use one of the known keys: {}", META_KEYS.join(", ")),
    }
}

/// The fix sentence for text that is not a number.
pub(crate) fn number_fix(text: &str) -> &'static str {
    let t = text.trim();
    if t.is_empty() {
        "fill in the value or remove the row"
    } else if t.contains(',') && t.replace(',', ".").parse::<f64>().is_ok() {
        "use a dot as the decimal separator"
    } else if t.chars().any(|c| c.is_ascii_digit()) {
        "write a plain number without units or other text, for example 812.5"
    } else {
        "write a plain number, for example 812.5"
    }
}

/// The sidecar path of a trial: the same stem with `.json` (`jump07.csv` → `jump07.json`).
pub fn sidecar_path(trial: &Path) -> PathBuf {
    trial.with_extension("json")
}

/// Reads a sidecar file. See [`parse_sidecar`] for what is checked.
pub fn read_sidecar(path: &Path) -> Result<TrialMeta, IoError> {
    let bytes = crate::file::read_input(path, crate::file::FileRole::Sidecar)?;
    parse_sidecar(path, &bytes)
}

/// Parses sidecar JSON (`path` is used in messages only).
///
/// The sidecar must be a JSON object whose keys are among [`META_KEYS`]; `null` counts as
/// absent. A malformed file, a value of the wrong type or an unknown key is an error naming
/// the file and the key, with the closest known key for a misspelling.
pub fn parse_sidecar(path: &Path, bytes: &[u8]) -> Result<TrialMeta, IoError> {
    crate::file::check_not_utf16(path, bytes)?;
    let text = std::str::from_utf8(bytes).map_err(|e| IoError::SidecarSyntax {
        at: Location::file(path),
        message: format!(
            "it is not UTF-8 text (bad byte at offset {})",
            e.valid_up_to()
        ),
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(IoError::Empty {
            path: path.to_path_buf(),
            fix: "write the metadata as a JSON object such as {\"mass_kg\": 72.0}, or delete the file"
                .to_string(),
        });
    }
    let value: Value = serde_json::from_str(text).map_err(|e| syntax_error(path, text, &e))?;
    check_duplicate_keys(path, text)?;
    let Value::Object(map) = value else {
        return Err(IoError::SidecarType {
            path: path.to_path_buf(),
            key: "(top level)".to_string(),
            expected: "a JSON object {...}".to_string(),
            found: describe(&value),
            fix: "write the metadata as {\"mass_kg\": 72.0, ...}".to_string(),
        });
    };
    let mut meta = TrialMeta::default();
    for (key, value) in &map {
        if value.is_null() {
            if !META_KEYS.contains(&key.as_str()) {
                return Err(unknown_key(path, key));
            }
            continue;
        }
        match key.as_str() {
            "mass_kg" => meta.mass_kg = Some(number(path, key, value, "kg")?),
            "leg_length_m" => meta.leg_length_m = Some(number(path, key, value, "m")?),
            "angle_of_attack_deg" => {
                meta.angle_of_attack_deg = Some(number(path, key, value, "degrees")?)
            }
            "jump_distance_m" => meta.jump_distance_m = Some(number(path, key, value, "m")?),
            "touchdown_velocity_m_s" => meta.touchdown_velocity_m_s = Some(pair(path, key, value)?),
            "athlete" => meta.athlete = Some(string(path, key, value)?),
            "trial" => meta.trial = Some(string(path, key, value)?),
            "source" => meta.source = Some(string(path, key, value)?),
            "citation" => meta.citation = Some(string(path, key, value)?),
            _ => return Err(unknown_key(path, key)),
        }
    }
    Ok(meta)
}

/// The error for JSON that does not parse: numbers JSON does not have (`NaN`, `Infinity`,
/// `1e400`) get their own message and fix; anything else is a syntax error at its line.
fn syntax_error(path: &Path, text: &str, e: &serde_json::Error) -> IoError {
    let line = e.line() as u64;
    let at = Location::line(path, line);
    // The text from the error's column on (serde_json counts columns from 1, in bytes; a
    // number out of range is reported at its end, so look back over the token).
    let row = text.lines().nth(e.line().saturating_sub(1)).unwrap_or("");
    let mut col = e.column().min(row.len());
    // A column inside a multi-byte character (serde_json counts bytes) is moved to its start.
    while !row.is_char_boundary(col) {
        col -= 1;
    }
    let is_num = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+');
    let start = row[..col]
        .char_indices()
        .rev()
        .take_while(|(_, c)| is_num(*c))
        .last()
        .map_or(col, |(i, _)| i);
    let token: String = row[start..].chars().take_while(|c| is_num(*c)).collect();
    let fix = "write a finite number in the key's unit (e.g. \"mass_kg\": 72.5), or null or leave the key out if the value is unknown".to_string();
    let lower = token.to_ascii_lowercase();
    let non_finite = [
        "nan",
        "-nan",
        "infinity",
        "-infinity",
        "+infinity",
        "inf",
        "-inf",
    ];
    if e.to_string().starts_with("number out of range") {
        return IoError::SidecarNumber {
            at,
            text: token,
            why: " (it is beyond the largest number a double holds, about 1.8e308)".to_string(),
            fix,
        };
    }
    if non_finite.contains(&lower.as_str()) {
        return IoError::SidecarNumber {
            at,
            text: token,
            why: " (JSON has no NaN or infinity)".to_string(),
            fix,
        };
    }
    IoError::SidecarSyntax {
        at,
        message: format!("{e}"),
    }
}

/// The keys of a top-level JSON object, in file order (duplicates kept).
struct KeysInOrder(Vec<String>);

impl<'de> Deserialize<'de> for KeysInOrder {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = KeysInOrder;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<KeysInOrder, A::Error> {
                let mut keys = Vec::new();
                while let Some(k) = map.next_key::<String>()? {
                    map.next_value::<serde::de::IgnoredAny>()?;
                    keys.push(k);
                }
                Ok(KeysInOrder(keys))
            }
        }
        d.deserialize_map(V)
    }
}

/// A key given twice in a sidecar object is an error naming the key and both lines (a JSON
/// reader keeps the last value silently).
fn check_duplicate_keys(path: &Path, text: &str) -> Result<(), IoError> {
    let Ok(KeysInOrder(keys)) = serde_json::from_str::<KeysInOrder>(text) else {
        return Ok(());
    };
    for (i, key) in keys.iter().enumerate() {
        if keys[..i].contains(key) {
            // The lines of the key's occurrences, `"key"` followed by `:`.
            let quoted = serde_json::to_string(key).unwrap_or_default();
            let mut lines = Vec::new();
            for (start, _) in text.match_indices(&quoted) {
                let rest = text[start + quoted.len()..].trim_start();
                if rest.starts_with(':') {
                    lines.push(text[..start].matches('\n').count() as u64 + 1);
                }
            }
            let first_line = lines.first().copied().unwrap_or(1);
            let second = lines.get(1).copied().unwrap_or(first_line);
            return Err(IoError::SidecarDuplicateKey {
                at: Location::line(path, second),
                key: key.clone(),
                first_line,
            });
        }
    }
    Ok(())
}

fn unknown_key(path: &Path, key: &str) -> IoError {
    IoError::SidecarUnknownKey {
        path: path.to_path_buf(),
        key: key.to_string(),
        fix: unknown_key_fix(key),
    }
}

/// A short description of a JSON value for messages: `"72 kg"`, `true`, `an array of 3`.
fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => format!("the text {s:?}"),
        Value::Array(a) => format!("an array of {} values", a.len()),
        Value::Object(_) => "an object".to_string(),
    }
}

fn number(path: &Path, key: &str, value: &Value, unit: &str) -> Result<f64, IoError> {
    match value.as_f64() {
        Some(v) if v.is_finite() => Ok(v),
        _ => {
            let fix = match value {
                Value::String(s) if s.trim().parse::<f64>().is_ok() => {
                    format!("remove the quotes: \"{key}\": {}", s.trim())
                }
                Value::String(_) => {
                    format!("write the number alone, in {unit}, without quotes or units")
                }
                _ => format!("write a number in {unit}"),
            };
            Err(IoError::SidecarType {
                path: path.to_path_buf(),
                key: key.to_string(),
                expected: format!("a number in {unit}"),
                found: describe(value),
                fix,
            })
        }
    }
}

fn pair(path: &Path, key: &str, value: &Value) -> Result<[f64; 2], IoError> {
    let wrong = || IoError::SidecarType {
        path: path.to_path_buf(),
        key: key.to_string(),
        expected: "an array of two numbers [vx, vy] in m/s".to_string(),
        found: describe(value),
        fix: format!("write it as \"{key}\": [9.6, -0.3] (x forward, y up)"),
    };
    let Value::Array(items) = value else {
        return Err(wrong());
    };
    match items.as_slice() {
        [a, b] => match (a.as_f64(), b.as_f64()) {
            (Some(a), Some(b)) if a.is_finite() && b.is_finite() => Ok([a, b]),
            _ => Err(wrong()),
        },
        _ => Err(wrong()),
    }
}

fn string(path: &Path, key: &str, value: &Value) -> Result<String, IoError> {
    match value {
        Value::String(s) => Ok(s.clone()),
        Value::Number(n) => Ok(n.to_string()),
        _ => Err(IoError::SidecarType {
            path: path.to_path_buf(),
            key: key.to_string(),
            expected: "a text in quotes".to_string(),
            found: describe(value),
            fix: format!("write it as \"{key}\": \"...\""),
        }),
    }
}

/// The sidecar JSON of `meta`: pretty-printed, keys in [`META_KEYS`] order, absent keys left
/// out, numbers written so that they read back exactly.
pub fn sidecar_bytes(meta: &TrialMeta) -> Vec<u8> {
    // serde_json writes f64 with the shortest representation that round-trips; a derived
    // Serialize keeps the field order, which is META_KEYS order.
    let mut bytes = serde_json::to_vec_pretty(meta).unwrap_or_else(|_| b"{}".to_vec());
    bytes.push(b'\n');
    bytes
}

/// Writes a sidecar atomically (see [`write_atomic`]); refuses to replace an existing file.
pub fn write_sidecar(path: &Path, meta: &TrialMeta) -> Result<(), IoError> {
    write_atomic(path, &sidecar_bytes(meta), false)
}

/// Plausible ranges checked by [`validate_meta`], in SI units.
pub mod limits {
    /// Body mass, kg (inclusive).
    pub const MASS_KG: (f64, f64) = (20.0, 200.0);
    /// Largest touch-down speed |v|, m/s: above any sprint (elite long jumpers
    /// approach at about 10–11 m/s; the paper's squad at a mean of 8.2 m/s).
    pub const MAX_SPEED_M_S: f64 = 15.0;
    /// Angle of attack α0, degrees (inclusive).
    pub const ANGLE_OF_ATTACK_DEG: (f64, f64) = (30.0, 90.0);
    /// Leg length r0, m (inclusive).
    pub const LEG_LENGTH_M: (f64, f64) = (0.5, 1.5);
    /// Jump distance, m (the world record is 8.95 m).
    pub const JUMP_DISTANCE_M: (f64, f64) = (0.0, 10.0);
}

/// Checks that every value `meta` has is physically plausible; `path` is the trial the
/// metadata belongs to (for the message). Absent values are not checked: deciding which
/// are required is the caller's business.
///
/// Call it after merging all overrides (sidecar, manifest row, `--set`). The ranges are in
/// [`limits`]: mass 20–200 kg, |touch-down velocity| ≤ 15 m/s with vx > 0, angle of attack
/// 30–90°, leg length 0.5–1.5 m, jump distance 0–10 m.
///
/// ```
/// use std::path::Path;
/// use takeoff_io::{validate_meta, TrialMeta};
/// let meta = TrialMeta { mass_kg: Some(7.2), ..Default::default() };
/// let err = validate_meta(&meta, Path::new("jump07.csv")).unwrap_err();
/// assert!(err.to_string().starts_with("jump07.csv, mass_kg = 7.2: outside 20–200 kg"));
/// ```
pub fn validate_meta(meta: &TrialMeta, path: &Path) -> Result<(), IoError> {
    let implausible = |key: &str, value: String, problem: String, fix: &str| {
        Err(IoError::Implausible {
            path: path.to_path_buf(),
            key: key.to_string(),
            value,
            problem,
            fix: fix.to_string(),
        })
    };
    if let Some(m) = meta.mass_kg {
        let (lo, hi) = limits::MASS_KG;
        if m <= 0.0 {
            return implausible(
                "mass_kg",
                m.to_string(),
                "a mass must be positive".to_string(),
                "give the athlete's body mass in kg, e.g. mass_kg=72.5",
            );
        }
        if !(lo..=hi).contains(&m) {
            let fix = if m > 1000.0 {
                "this looks like grams or newtons: give the body mass in kg"
            } else if m > hi && m < 450.0 {
                "this looks like pounds: divide by 2.2046 to get kg"
            } else {
                "give the athlete's body mass in kg"
            };
            return implausible(
                "mass_kg",
                m.to_string(),
                format!("outside {lo}–{hi} kg"),
                fix,
            );
        }
    }
    if let Some([vx, vy]) = meta.touchdown_velocity_m_s {
        let speed = vx.hypot(vy);
        let value = format!("[{vx}, {vy}]");
        if speed > limits::MAX_SPEED_M_S {
            return implausible(
                "touchdown_velocity_m_s",
                value,
                format!(
                    "the speed {speed:.2} m/s is above {} m/s",
                    limits::MAX_SPEED_M_S
                ),
                "give the velocity in m/s (km/h ÷ 3.6)",
            );
        }
        if vx <= 0.0 {
            return implausible(
                "touchdown_velocity_m_s",
                value,
                "the horizontal velocity vx is not positive".to_string(),
                "x points in the running direction, so vx > 0; check the order [vx, vy] and the sign",
            );
        }
    }
    if let Some(a) = meta.angle_of_attack_deg {
        let (lo, hi) = limits::ANGLE_OF_ATTACK_DEG;
        if !(lo..=hi).contains(&a) {
            let fix = if a > 0.0 && a < 1.6 {
                "this looks like radians: give the angle in degrees (× 57.296)"
            } else if a > hi && a < 180.0 {
                "the angle is measured between the leg and the horizontal ahead of the body; use 180° minus this value"
            } else {
                "give the angle between the leg and the horizontal in degrees"
            };
            return implausible(
                "angle_of_attack_deg",
                a.to_string(),
                format!("outside {lo}–{hi}°"),
                fix,
            );
        }
    }
    if let Some(r) = meta.leg_length_m {
        let (lo, hi) = limits::LEG_LENGTH_M;
        if !(lo..=hi).contains(&r) {
            let fix = if r > 50.0 {
                "this looks like millimetres or centimetres: give the leg length in m"
            } else {
                "give the distance from the centre of gravity to the ball of the foot in m"
            };
            return implausible(
                "leg_length_m",
                r.to_string(),
                format!("outside {lo}–{hi} m"),
                fix,
            );
        }
    }
    if let Some(d) = meta.jump_distance_m {
        let (lo, hi) = limits::JUMP_DISTANCE_M;
        if !(d > lo && d <= hi) {
            return implausible(
                "jump_distance_m",
                d.to_string(),
                format!("outside {lo}–{hi} m"),
                "give the measured distance in m",
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_source_is_set_by_its_key() {
        let mut m = TrialMeta::default();
        m.set("source", "Fukuchi 2017, trial RBDS001").unwrap();
        assert_eq!(m.source.as_deref(), Some("Fukuchi 2017, trial RBDS001"));
        m.set("trial", "t1").unwrap();
        assert_eq!(m.trial.as_deref(), Some("t1"));
        assert_eq!(m.source.as_deref(), Some("Fukuchi 2017, trial RBDS001"));
    }

    fn p() -> &'static Path {
        Path::new("jump07.json")
    }

    fn full() -> TrialMeta {
        TrialMeta {
            mass_kg: Some(72.5),
            touchdown_velocity_m_s: Some([9.6, -0.3]),
            leg_length_m: Some(1.02),
            angle_of_attack_deg: Some(61.0),
            athlete: Some("A".into()),
            trial: Some("jump07".into()),
            jump_distance_m: Some(7.45),
            source: Some("synthetic".into()),
            citation: None,
        }
    }

    #[test]
    fn sidecar_round_trips_exactly() {
        let meta = TrialMeta {
            mass_kg: Some(0.1 + 0.2),
            ..full()
        };
        let bytes = sidecar_bytes(&meta);
        assert_eq!(parse_sidecar(p(), &bytes).unwrap(), meta);
    }

    #[test]
    fn every_key_optional_and_null_is_absent() {
        assert_eq!(parse_sidecar(p(), b"{}").unwrap(), TrialMeta::default());
        let m = parse_sidecar(p(), br#"{"mass_kg": null, "leg_length_m": 1}"#).unwrap();
        assert_eq!(m.mass_kg, None);
        assert_eq!(m.leg_length_m, Some(1.0));
    }

    #[test]
    fn unknown_key_suggests_closest() {
        let err = parse_sidecar(p(), br#"{"mass": 72}"#).unwrap_err();
        assert!(matches!(err, IoError::SidecarUnknownKey { ref key, .. } if key == "mass"));
        let msg = err.to_string();
        assert!(
            msg.starts_with("jump07.json: unknown key \"mass\"; did you mean mass_kg?"),
            "{msg}"
        );
    }

    #[test]
    fn string_for_mass_is_a_type_error() {
        let err = parse_sidecar(p(), br#"{"mass_kg": "72"}"#).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, IoError::SidecarType { ref key, .. } if key == "mass_kg"));
        assert!(
            msg.contains("expected a number in kg, found the text \"72\""),
            "{msg}"
        );
        assert!(msg.contains("remove the quotes"), "{msg}");
        let err = parse_sidecar(p(), br#"{"mass_kg": "72 kg"}"#).unwrap_err();
        assert!(err.to_string().contains("without quotes or units"));
    }

    #[test]
    fn velocity_must_be_a_pair() {
        for bad in [
            r#"{"touchdown_velocity_m_s": 9.6}"#,
            r#"{"touchdown_velocity_m_s": [9.6]}"#,
            r#"{"touchdown_velocity_m_s": [9.6, "x"]}"#,
        ] {
            let err = parse_sidecar(p(), bad.as_bytes()).unwrap_err();
            assert!(
                err.to_string()
                    .contains("expected an array of two numbers [vx, vy] in m/s"),
                "{err}"
            );
        }
    }

    #[test]
    fn malformed_json_names_the_line() {
        let err =
            parse_sidecar(p(), b"{\n  \"mass_kg\": 72,\n  \"leg_length_m\" 1.0\n}").unwrap_err();
        assert!(matches!(err, IoError::SidecarSyntax { .. }));
        assert_eq!(err.line(), Some(3));
        assert!(
            err.to_string()
                .starts_with("jump07.json line 3: the sidecar is not valid JSON"),
            "{err}"
        );
        let err = parse_sidecar(p(), b"[1, 2]").unwrap_err();
        assert!(err.to_string().contains("expected a JSON object"), "{err}");
        let err = parse_sidecar(p(), b"  \n").unwrap_err();
        assert!(matches!(err, IoError::Empty { .. }));
    }

    #[test]
    fn numbers_json_does_not_have_are_named_with_the_fix() {
        for (text, token) in [
            ("{\n  \"mass_kg\": NaN\n}", "NaN"),
            ("{\n  \"mass_kg\": Infinity\n}", "Infinity"),
            ("{\n  \"mass_kg\": -Infinity\n}", "-Infinity"),
            ("{\n  \"mass_kg\": 1e400\n}", "1e400"),
        ] {
            let err = parse_sidecar(p(), text.as_bytes()).unwrap_err();
            assert!(matches!(err, IoError::SidecarNumber { .. }), "{err}");
            let msg = err.to_string();
            assert!(
                msg.starts_with(&format!("jump07.json line 2: {token} is not a JSON number")),
                "{msg}"
            );
            assert!(msg.contains("write a finite number"), "{msg}");
            assert!(!msg.contains("quote the keys"), "{msg}");
        }
    }

    #[test]
    fn a_key_given_twice_is_an_error_naming_both_lines() {
        let text = "{\n  \"mass_kg\": 72,\n  \"leg_length_m\": 1.0,\n  \"mass_kg\": 27\n}";
        let err = parse_sidecar(p(), text.as_bytes()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "jump07.json line 4: key \"mass_kg\" appears twice (first on line 2); remove the duplicate and keep the value you mean (JSON readers silently use the last one)"
        );
        // One of each is fine.
        parse_sidecar(p(), b"{\"mass_kg\": 72, \"trial\": \"mass_kg\"}").unwrap();
    }

    #[test]
    fn merge_overrides_only_present_values() {
        let mut base = full();
        let row = TrialMeta {
            mass_kg: Some(80.0),
            touchdown_velocity_m_s: Some([10.0, -0.5]),
            ..Default::default()
        };
        base.merge(&row);
        assert_eq!(base.mass_kg, Some(80.0));
        assert_eq!(base.touchdown_velocity_m_s, Some([10.0, -0.5]));
        assert_eq!(base.leg_length_m, Some(1.02));
        assert_eq!(base.athlete.as_deref(), Some("A"));
    }

    #[test]
    fn set_parses_and_rejects() {
        let mut m = TrialMeta::default();
        m.set("angle_of_attack_deg", " 62.5 ").unwrap();
        assert_eq!(m.angle_of_attack_deg, Some(62.5));
        m.set("athlete", "B. Jumper").unwrap();
        assert_eq!(m.athlete.as_deref(), Some("B. Jumper"));
        let err = m.set("mass_kg", "72,5").unwrap_err();
        assert_eq!(
            err.to_string(),
            "mass_kg=72,5: \"72,5\" is not a finite number; use a dot as the decimal separator"
        );
        assert!(m.set("mass_kg", "NaN").is_err());
        assert!(m.set("touchdown_velocity_m_s", "9.6").is_err());
    }

    #[test]
    fn validate_accepts_plausible_values() {
        validate_meta(&full(), p()).unwrap();
        validate_meta(&TrialMeta::default(), p()).unwrap();
    }

    #[test]
    fn validate_rejects_each_implausible_value() {
        let cases: Vec<(TrialMeta, &str, &str)> = vec![
            (
                TrialMeta {
                    mass_kg: Some(0.0),
                    ..full()
                },
                "mass_kg",
                "must be positive",
            ),
            (
                TrialMeta {
                    mass_kg: Some(-70.0),
                    ..full()
                },
                "mass_kg",
                "must be positive",
            ),
            (
                TrialMeta {
                    mass_kg: Some(15.0),
                    ..full()
                },
                "mass_kg",
                "outside 20–200 kg",
            ),
            (
                TrialMeta {
                    mass_kg: Some(160.0 * 2.2),
                    ..full()
                },
                "mass_kg",
                "pounds",
            ),
            (
                TrialMeta {
                    mass_kg: Some(72000.0),
                    ..full()
                },
                "mass_kg",
                "grams",
            ),
            (
                TrialMeta {
                    touchdown_velocity_m_s: Some([34.0, -1.0]),
                    ..full()
                },
                "touchdown_velocity_m_s",
                "above 15 m/s",
            ),
            (
                TrialMeta {
                    touchdown_velocity_m_s: Some([-9.6, -0.3]),
                    ..full()
                },
                "touchdown_velocity_m_s",
                "not positive",
            ),
            (
                TrialMeta {
                    angle_of_attack_deg: Some(1.07),
                    ..full()
                },
                "angle_of_attack_deg",
                "radians",
            ),
            (
                TrialMeta {
                    angle_of_attack_deg: Some(119.0),
                    ..full()
                },
                "angle_of_attack_deg",
                "180°",
            ),
            (
                TrialMeta {
                    angle_of_attack_deg: Some(20.0),
                    ..full()
                },
                "angle_of_attack_deg",
                "outside 30–90°",
            ),
            (
                TrialMeta {
                    leg_length_m: Some(0.3),
                    ..full()
                },
                "leg_length_m",
                "outside 0.5–1.5 m",
            ),
            (
                TrialMeta {
                    leg_length_m: Some(1020.0),
                    ..full()
                },
                "leg_length_m",
                "millimetres",
            ),
            (
                TrialMeta {
                    jump_distance_m: Some(0.0),
                    ..full()
                },
                "jump_distance_m",
                "outside",
            ),
        ];
        for (meta, key, text) in cases {
            let err = validate_meta(&meta, Path::new("jump07.csv")).unwrap_err();
            assert!(
                matches!(err, IoError::Implausible { key: ref k, .. } if k == key),
                "{err}"
            );
            assert!(
                err.to_string().contains(text),
                "{err} should contain {text}"
            );
            assert!(err.to_string().starts_with("jump07.csv, "), "{err}");
        }
    }

    #[test]
    fn each_touchdown_value_names_its_own_source() {
        let sources = TouchdownSources {
            mass_kg: ValueSource::C3d,
            vx_m_s: ValueSource::Set,
            vy_m_s: ValueSource::Sidecar,
            leg_length_m: ValueSource::Set,
            angle_of_attack_deg: ValueSource::C3d,
        };
        assert_eq!(sources.of("mass_kg"), Some(ValueSource::C3d));
        assert_eq!(sources.of("vx_m_s"), Some(ValueSource::Set));
        assert_eq!(sources.of("vy_m_s"), Some(ValueSource::Sidecar));
        assert_eq!(sources.of("leg_length_m"), Some(ValueSource::Set));
        assert_eq!(sources.of("angle_of_attack_deg"), Some(ValueSource::C3d));
        assert_eq!(sources.of("k"), None);
    }

    #[test]
    fn an_implausible_mass_gets_the_fix_its_size_suggests() {
        // Above 200 kg: below 450 it looks like pounds (a 200 kg athlete is
        // 441 lb); above 1000 like grams or newtons; in between neither.
        let fix = |m: f64| {
            let meta = TrialMeta {
                mass_kg: Some(m),
                ..TrialMeta::default()
            };
            validate_meta(&meta, p()).unwrap_err().to_string()
        };
        assert!(
            fix(160.0 * 2.2046).contains("this looks like pounds"),
            "{}",
            fix(352.7)
        );
        assert!(fix(449.0).contains("this looks like pounds"));
        // The band is open at 450 kg (a 204 kg athlete in pounds): 450 itself is neither.
        let at_450 = fix(450.0);
        assert!(
            !at_450.contains("pounds") && at_450.contains("give the athlete's body mass in kg"),
            "450 kg is past the pounds band (m < 450): {at_450}"
        );
        let between = fix(600.0);
        assert!(
            !between.contains("pounds") && !between.contains("grams"),
            "{between}"
        );
        assert!(
            between.contains("give the athlete's body mass in kg"),
            "{between}"
        );
        assert!(fix(72_500.0).contains("this looks like grams or newtons"));
        assert!(fix(10.0).contains("outside 20–200 kg"), "{}", fix(10.0));
        assert!(!fix(10.0).contains("pounds"), "{}", fix(10.0));
        let meta = TrialMeta {
            mass_kg: Some(199.0),
            ..TrialMeta::default()
        };
        validate_meta(&meta, p()).unwrap();
    }

    #[test]
    fn an_angle_below_1_6_looks_like_radians_and_1_6_itself_does_not() {
        // Radians of a take-off's angle of attack (30–90°) are 0.52–1.57: the band is
        // 0 < a < 1.6, open at 1.6.
        let fix = |a: f64| {
            let meta = TrialMeta {
                angle_of_attack_deg: Some(a),
                ..TrialMeta::default()
            };
            validate_meta(&meta, p()).unwrap_err().to_string()
        };
        assert!(
            fix(1.59).contains("this looks like radians"),
            "1.59 is inside the radians band: {}",
            fix(1.59)
        );
        let at_end = fix(1.6);
        assert!(
            !at_end.contains("radians")
                && at_end.contains("give the angle between the leg and the horizontal in degrees"),
            "1.6 is past the radians band (a < 1.6): {at_end}"
        );
    }

    #[test]
    fn the_touchdown_velocity_is_set_from_two_numbers() {
        // Rule: `--set touchdown_velocity_m_s=vx,vy` takes two numbers separated by a
        // comma, brackets and spaces allowed; another count is refused, naming the count,
        // and leaves the value as it was.
        // Source: by hand: "9.6,-0.3" is [9.6, -0.3]; " [9.5, -0.25] " is [9.5, -0.25];
        // "9.6" is one number.
        let mut m = TrialMeta::default();
        m.set("touchdown_velocity_m_s", "9.6,-0.3").unwrap();
        assert_eq!(
            m.touchdown_velocity_m_s,
            Some([9.6, -0.3]),
            "vx,vy = 9.6,-0.3 sets [9.6, -0.3]"
        );
        m.set("touchdown_velocity_m_s", " [9.5, -0.25] ").unwrap();
        assert_eq!(
            m.touchdown_velocity_m_s,
            Some([9.5, -0.25]),
            "brackets and spaces are allowed around vx, vy"
        );
        let err = m
            .set("touchdown_velocity_m_s", "9.6")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("touchdown_velocity_m_s=9.6: expected two numbers vx,vy but found 1"),
            "one number is not a velocity: {err}"
        );
        assert_eq!(
            m.touchdown_velocity_m_s,
            Some([9.5, -0.25]),
            "a refused value leaves the velocity as it was"
        );
    }

    #[test]
    fn an_angle_of_0_is_not_radians() {
        // Rule: an angle of attack looks like radians only when 0 < a < 1.6 (a take-off's
        // 30–90° are 0.52–1.57 rad): the band is open at 0, where no take-off angle is.
        // Source: by hand: 0 > 0 is false, so 0° gets the plain fix; 0.9 is inside the band.
        let fix = |a: f64| {
            let meta = TrialMeta {
                angle_of_attack_deg: Some(a),
                ..TrialMeta::default()
            };
            validate_meta(&meta, p()).unwrap_err().to_string()
        };
        let at_0 = fix(0.0);
        assert!(
            !at_0.contains("radians")
                && at_0.contains("give the angle between the leg and the horizontal in degrees"),
            "0 is not inside the radians band (0 < a < 1.6): {at_0}"
        );
        assert!(
            fix(0.9).contains("this looks like radians"),
            "0.9 is inside the radians band: {}",
            fix(0.9)
        );
    }

    /// Each key, arm and boundary of the sidecar, `--set` and the plausibility ranges.
    mod keys_and_ranges {
        use super::*;

        #[test]
        fn each_value_source_has_its_serialised_name() {
            // Rule: as_str is the name serde writes: sidecar, c3d, set.
            for (source, name) in [
                (ValueSource::Sidecar, "sidecar"),
                (ValueSource::C3d, "c3d"),
                (ValueSource::Set, "set"),
            ] {
                assert_eq!(source.as_str(), name);
                assert_eq!(
                    serde_json::to_string(&source).unwrap(),
                    format!("\"{name}\"")
                );
            }
        }

        #[test]
        fn merged_returns_the_overridden_copy_and_leaves_the_original() {
            // Rule: merged is merge on a copy.
            let base = full();
            let row = TrialMeta {
                mass_kg: Some(80.0),
                citation: Some("CC-BY 4.0".into()),
                ..Default::default()
            };
            let out = base.merged(&row);
            assert_eq!(out.mass_kg, Some(80.0));
            assert_eq!(out.citation.as_deref(), Some("CC-BY 4.0"));
            assert_eq!(out.leg_length_m, Some(1.02));
            assert_eq!(out.jump_distance_m, Some(7.45));
            assert_eq!(base, full(), "the original is unchanged");
        }

        #[test]
        fn every_key_can_be_set_from_text() {
            // Rule: --set key=value sets each of the nine keys.
            let mut m = TrialMeta::default();
            for (key, value) in [
                ("mass_kg", "72.5"),
                ("touchdown_velocity_m_s", "9.6,-0.3"),
                ("leg_length_m", "1.02"),
                ("angle_of_attack_deg", "61"),
                ("athlete", "A"),
                ("trial", "jump07"),
                ("jump_distance_m", "7.45"),
                ("source", "synthetic"),
                ("citation", "CC-BY 4.0"),
            ] {
                m.set(key, value).unwrap();
            }
            assert_eq!(
                m,
                TrialMeta {
                    citation: Some("CC-BY 4.0".into()),
                    ..full()
                }
            );
        }

        #[test]
        fn an_unknown_key_far_from_every_known_one_lists_them() {
            // Rule: an unknown key gets the closest known key, or else the whole list.
            let keys = META_KEYS.join(", ");
            let err = TrialMeta::default().set("qqqqqqqqqq", "1").unwrap_err();
            assert_eq!(
                err.to_string(),
                format!("qqqqqqqqqq=1: unknown key; use one of the known keys: {keys}")
            );
            let err = TrialMeta::default().set("mass", "1").unwrap_err();
            assert_eq!(
                err.to_string(),
                format!("mass=1: unknown key; did you mean mass_kg? (known keys: {keys})")
            );
        }

        #[test]
        fn text_that_is_not_a_number_gets_the_fix_for_its_kind() {
            // Rule: empty → fill in; a decimal comma → a dot; digits with other text →
            // a plain number without units; no digits → a plain number.
            // Source: by hand: "abc,def" has a comma but "abc.def" is no number either.
            assert_eq!(number_fix("  "), "fill in the value or remove the row");
            assert_eq!(number_fix("12,5"), "use a dot as the decimal separator");
            assert_eq!(
                number_fix("1,2,5"),
                "write a plain number without units or other text, for example 812.5"
            );
            assert_eq!(
                number_fix("72 kg"),
                "write a plain number without units or other text, for example 812.5"
            );
            assert_eq!(
                number_fix("abc,def"),
                "write a plain number, for example 812.5"
            );
            assert_eq!(number_fix("n/a"), "write a plain number, for example 812.5");
        }

        #[test]
        fn the_sidecar_is_beside_the_trial_with_the_json_extension() {
            assert_eq!(
                sidecar_path(Path::new("data/jump07.csv")),
                PathBuf::from("data/jump07.json")
            );
            assert_eq!(
                sidecar_path(Path::new("jump07.c3d")),
                PathBuf::from("jump07.json")
            );
        }

        #[test]
        fn a_sidecar_written_reads_back_and_is_not_overwritten() {
            // Rule: write_sidecar writes sidecar_bytes atomically and refuses to replace a
            // file; read_sidecar reads it back.
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("jump07.json");
            let meta = TrialMeta {
                citation: Some("CC-BY 4.0".into()),
                ..full()
            };
            write_sidecar(&path, &meta).unwrap();
            assert_eq!(std::fs::read(&path).unwrap(), sidecar_bytes(&meta));
            assert_eq!(read_sidecar(&path).unwrap(), meta);
            assert!(matches!(
                write_sidecar(&path, &TrialMeta::default()),
                Err(IoError::AlreadyExists { .. })
            ));
            assert_eq!(read_sidecar(&path).unwrap(), meta);
        }

        #[test]
        fn a_null_value_of_an_unknown_key_is_still_an_unknown_key() {
            // Rule: null counts as absent only for a known key.
            let err = parse_sidecar(p(), br#"{"mass": null}"#).unwrap_err();
            assert!(
                matches!(&err, IoError::SidecarUnknownKey { key, .. } if key == "mass"),
                "{err}"
            );
            assert_eq!(
                parse_sidecar(p(), br#"{"citation": null}"#).unwrap(),
                TrialMeta::default()
            );
        }

        #[test]
        fn the_text_keys_are_read_and_a_number_there_is_taken_as_text() {
            // Rule: athlete, trial, source and citation are texts; a number is written as
            // its JSON text; anything else is a type error.
            let m = parse_sidecar(
                p(),
                br#"{"athlete": 12, "trial": 7.5, "source": "lab", "citation": "CC-BY 4.0"}"#,
            )
            .unwrap();
            assert_eq!(m.athlete.as_deref(), Some("12"));
            assert_eq!(m.trial.as_deref(), Some("7.5"));
            assert_eq!(m.source.as_deref(), Some("lab"));
            assert_eq!(m.citation.as_deref(), Some("CC-BY 4.0"));
            let err = parse_sidecar(p(), br#"{"citation": true}"#).unwrap_err();
            assert_eq!(
                err.to_string(),
                "jump07.json, key citation: expected a text in quotes, found true; write it as \"citation\": \"...\""
            );
        }

        #[test]
        fn every_number_key_is_read() {
            let m = parse_sidecar(
                p(),
                br#"{"mass_kg": 72.5, "leg_length_m": 1.02, "angle_of_attack_deg": 61, "jump_distance_m": 7.45, "touchdown_velocity_m_s": [9.6, -0.3]}"#,
            )
            .unwrap();
            assert_eq!(
                m,
                TrialMeta {
                    mass_kg: Some(72.5),
                    leg_length_m: Some(1.02),
                    angle_of_attack_deg: Some(61.0),
                    jump_distance_m: Some(7.45),
                    touchdown_velocity_m_s: Some([9.6, -0.3]),
                    ..Default::default()
                }
            );
            let err = parse_sidecar(p(), br#"{"leg_length_m": [1]}"#).unwrap_err();
            assert_eq!(
                err.to_string(),
                "jump07.json, key leg_length_m: expected a number in m, found an array of 1 values; write a number in m"
            );
        }

        #[test]
        fn a_non_finite_word_after_a_multibyte_character_is_a_syntax_error() {
            // Rule: serde_json's error column counts bytes; inside a multi-byte character
            // it is moved back to the character's start, and the token is read from there.
            // Source: by hand: in `{"mass_kg": €Infinity}` the value starts with '€' (3
            // bytes): the token at '€' is empty, so this is a plain syntax error, not
            // "Infinity is not a JSON number".
            let err = parse_sidecar(p(), "{\"mass_kg\": \u{20ac}Infinity}".as_bytes()).unwrap_err();
            assert!(matches!(err, IoError::SidecarSyntax { .. }), "{err}");
        }

        fn implausible(meta: TrialMeta) -> String {
            validate_meta(&meta, Path::new("jump07.csv"))
                .unwrap_err()
                .to_string()
        }

        fn ok(meta: TrialMeta) {
            validate_meta(&meta, Path::new("jump07.csv")).unwrap();
        }

        #[test]
        fn a_mass_of_exactly_1000_kg_is_not_called_grams() {
            // Rule: above 1000 (strictly) a mass looks like grams or newtons.
            let mass = |m: f64| TrialMeta {
                mass_kg: Some(m),
                ..Default::default()
            };
            assert_eq!(
                implausible(mass(1000.0)),
                "jump07.csv, mass_kg = 1000: outside 20–200 kg; give the athlete's body mass in kg"
            );
            assert_eq!(
                implausible(mass(1000.5)),
                "jump07.csv, mass_kg = 1000.5: outside 20–200 kg; this looks like grams or newtons: give the body mass in kg"
            );
            ok(mass(20.0));
            ok(mass(200.0));
        }

        #[test]
        fn a_touchdown_speed_of_exactly_15_m_s_is_plausible() {
            // Rule: |v| above limits::MAX_SPEED_M_S (15 m/s), strictly, is implausible; vx
            // must be above 0.
            // Source: by hand: [12, −9] has |v| = √(144 + 81) = 15 exactly (asserted);
            // [12, −9.01] has 15.0072; [0, −3] has vx = 0.
            let v = |vx: f64, vy: f64| TrialMeta {
                touchdown_velocity_m_s: Some([vx, vy]),
                ..Default::default()
            };
            assert_eq!(12.0f64.hypot(-9.0), 15.0);
            ok(v(12.0, -9.0));
            assert_eq!(
                implausible(v(12.0, -9.01)),
                "jump07.csv, touchdown_velocity_m_s = [12, -9.01]: the speed 15.01 m/s is above 15 m/s; give the velocity in m/s (km/h ÷ 3.6)"
            );
            assert!(
                implausible(v(0.0, -3.0)).contains("the horizontal velocity vx is not positive"),
                "{}",
                implausible(v(0.0, -3.0))
            );
        }

        #[test]
        fn each_implausible_angle_gets_the_fix_of_its_band() {
            // Rule: 0 < a < 1.6 radians; 90 < a < 180 measured from the other side; else
            // the plain fix. 30 and 90 themselves are plausible.
            let angle = |a: f64| TrialMeta {
                angle_of_attack_deg: Some(a),
                ..Default::default()
            };
            let plain = "give the angle between the leg and the horizontal in degrees";
            let other_side = "the angle is measured between the leg and the horizontal ahead of the body; use 180° minus this value";
            assert_eq!(
                implausible(angle(20.0)),
                format!("jump07.csv, angle_of_attack_deg = 20: outside 30–90°; {plain}")
            );
            assert!(implausible(angle(179.5)).ends_with(other_side));
            assert!(
                implausible(angle(180.0)).ends_with(plain),
                "{}",
                implausible(angle(180.0))
            );
            assert!(implausible(angle(-10.0)).ends_with(plain));
            ok(angle(30.0));
            ok(angle(90.0));
        }

        #[test]
        fn a_leg_length_of_exactly_50_is_not_called_millimetres() {
            // Rule: above 50 (strictly) a leg length looks like mm or cm.
            let leg = |r: f64| TrialMeta {
                leg_length_m: Some(r),
                ..Default::default()
            };
            assert_eq!(
                implausible(leg(50.0)),
                "jump07.csv, leg_length_m = 50: outside 0.5–1.5 m; give the distance from the centre of gravity to the ball of the foot in m"
            );
            assert!(implausible(leg(50.5))
                .ends_with("this looks like millimetres or centimetres: give the leg length in m"));
            ok(leg(0.5));
            ok(leg(1.5));
        }

        #[test]
        fn a_jump_distance_is_above_0_and_at_most_10_m() {
            // Rule: 0 < d ≤ 10 m.
            let d = |d: f64| TrialMeta {
                jump_distance_m: Some(d),
                ..Default::default()
            };
            ok(d(10.0));
            ok(d(0.01));
            assert_eq!(
                implausible(d(10.5)),
                "jump07.csv, jump_distance_m = 10.5: outside 0–10 m; give the measured distance in m"
            );
            assert!(implausible(d(0.0)).contains("outside 0–10 m"));
        }
    }
}
