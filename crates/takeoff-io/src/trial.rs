//! A force-plate trial ([`Trial`]) and its CSV file format.
//!
//! A trial CSV has a header line and one row per sample:
//!
//! ```text
//! time_s,fx_N,fy_N,fz_N
//! 0.0000,0.31,-2.10,0.05
//! 0.0005,0.12,1.72,-0.20
//! ...
//! ```
//!
//! `time_s` (s), `fx_N` (N, horizontal, positive in the running direction) and `fy_N` (N,
//! vertical, positive up) are required, in any order; every other column is kept as a named
//! extra [`Channel`]. Sampling must be uniform, at any rate. Rows may include flight before
//! touch-down and after take-off.

use std::path::{Path, PathBuf};

use crate::atomic::{sha256_hex, write_atomic};
use crate::c3d::{read_trial_c3d, C3dOptions};
use crate::contact::{detect_contact, Contact, ContactOptions};
use crate::error::{IoError, Location};
use crate::meta::{number_fix, read_sidecar, sidecar_path, TrialMeta};
use crate::suggest::closest;

/// Name of the time column, s.
pub const TIME_COLUMN: &str = "time_s";
/// Name of the horizontal force column, N, + in the running direction.
pub const FX_COLUMN: &str = "fx_N";
/// Name of the vertical force column, N, + up.
pub const FY_COLUMN: &str = "fy_N";
/// The required columns.
pub const REQUIRED_COLUMNS: [&str; 3] = [TIME_COLUMN, FX_COLUMN, FY_COLUMN];
/// Fewest samples a trial may have.
pub const MIN_ROWS: usize = 10;
/// Largest relative deviation of one sampling interval from the file's mean interval.
///
/// 25 % tolerates times printed with few decimals (1500 Hz written to 4 decimals deviates by
/// up to 15 %) and still catches a dropped sample (100 %).
pub const SAMPLING_TOLERANCE: f64 = 0.25;
/// Standard gravity, m/s² (used to express forces in body weights).
pub const G: f64 = 9.80665;

/// One extra channel of a trial (a column other than time, fx and fy).
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The column name as in the header (units in the name, e.g. `fz_N`, `cop_x_m`).
    pub name: String,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// Something suspicious in a trial that does not stop the analysis.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TrialWarning {
    /// A force channel sits at its extreme value for several samples in a row: the
    /// amplifier or converter probably saturated, and the true peak is higher.
    Clipped {
        /// The channel (`fy_N`, `fx_N`).
        column: String,
        /// The value it is stuck at, N.
        value_n: f64,
        /// Time of the first sample of the run, s.
        start_s: f64,
        /// Samples in the run.
        samples: usize,
    },
}

impl std::fmt::Display for TrialWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrialWarning::Clipped {
                column,
                value_n,
                start_s,
                samples,
            } => write!(
                f,
                "column {column} stays at its extreme {value_n} N for {samples} samples from {start_s} s: \
                 the force plate probably saturated, so the peak force is underestimated; \
                 record again with a larger amplifier range"
            ),
        }
    }
}

/// A force-plate trial: uniformly sampled ground-reaction forces on the athlete, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The data file it was read from.
    pub path: PathBuf,
    /// Sample times, s, strictly increasing and uniform.
    pub time_s: Vec<f64>,
    /// Horizontal ground-reaction force on the athlete, N, + in the running direction.
    pub fx_n: Vec<f64>,
    /// Vertical ground-reaction force on the athlete, N, + up.
    pub fy_n: Vec<f64>,
    /// Other channels, in file order.
    pub extra: Vec<Channel>,
    /// Sampling rate, Hz: (samples − 1) / (last time − first time).
    pub sample_rate_hz: f64,
    /// Metadata: the sidecar's (if any), for a C3D file also what the C3D holds.
    pub meta: TrialMeta,
    /// SHA-256 (hex) of the raw bytes of the data file.
    pub checksum: String,
    /// Suspicious things found while reading ([`TrialWarning`]); the CLI shows them.
    pub warnings: Vec<TrialWarning>,
}

impl Trial {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the trial has no samples (never true for a trial that was read).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The values of a channel by column name (`time_s`, `fx_N`, `fy_N` or an extra).
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        match name {
            TIME_COLUMN => Some(&self.time_s),
            FX_COLUMN => Some(&self.fx_n),
            FY_COLUMN => Some(&self.fy_n),
            _ => self
                .extra
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.values.as_slice()),
        }
    }

    /// Detects the contact in this trial's vertical force (see [`detect_contact`]).
    pub fn detect_contact(&self, options: &ContactOptions) -> Result<Contact, IoError> {
        detect_contact(&self.time_s, &self.fy_n, options).map_err(|source| IoError::Contact {
            path: self.path.clone(),
            source,
        })
    }
}

/// Reads a trial, dispatching on the extension (`.csv` or `.c3d`, any case), and its
/// sidecar `NAME.json` if there is one.
///
/// For a C3D file the default [`C3dOptions`] are used (use [`read_trial_c3d`] to choose the
/// plate); sidecar values override what the C3D says. When the body mass is known and
/// plausible, the force units are checked ([`check_force_units`]). The metadata are *not*
/// validated here, since overrides may still come: call [`crate::validate_meta`] after
/// merging them.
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
/// let trial = takeoff_io::read_trial(&path).unwrap();
/// assert_eq!(trial.len(), 20);
/// assert!((trial.sample_rate_hz - 1000.0).abs() < 1e-9);
/// assert_eq!(trial.meta.mass_kg, Some(71.5));
/// ```
pub fn read_trial(path: &Path) -> Result<Trial, IoError> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "csv" => read_trial_csv(path),
        "c3d" => read_trial_c3d(path, &C3dOptions::default()),
        _ => Err(IoError::UnsupportedExtension {
            path: path.to_path_buf(),
            extension: ext,
        }),
    }
}

/// Reads the sidecar beside `path` if it exists and merges it over `meta`.
pub(crate) fn attach_sidecar(path: &Path, meta: &mut TrialMeta) -> Result<(), IoError> {
    let side = sidecar_path(path);
    if side.is_file() {
        meta.merge(&read_sidecar(&side)?);
    }
    Ok(())
}

/// Runs the checks that need the body mass, if it is known and plausible.
pub(crate) fn check_with_mass(trial: &Trial) -> Result<(), IoError> {
    match trial.meta.mass_kg {
        Some(m)
            if (crate::meta::limits::MASS_KG.0..=crate::meta::limits::MASS_KG.1).contains(&m) =>
        {
            check_force_units(trial)
        }
        _ => Ok(()),
    }
}

/// Reads a trial CSV and its sidecar (if present). See [`parse_trial_csv`] for the checks.
pub fn read_trial_csv(path: &Path) -> Result<Trial, IoError> {
    let bytes = std::fs::read(path).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut trial = parse_trial_csv(path, &bytes)?;
    attach_sidecar(path, &mut trial.meta)?;
    check_with_mass(&trial)?;
    Ok(trial)
}

/// Parses trial CSV bytes (`path` is used in messages and stored in the trial; no sidecar
/// is read).
///
/// Errors, each naming the file and, where it applies, the line and the column: an empty
/// file; a header separated by `;` or tabs; a missing or misnamed required column (with the
/// closest name found, e.g. `Fy` → `fy_N`) or one in kN or body weights (`fy_kN`); a
/// repeated column; a row with the wrong number of cells; a cell that is not a number
/// (e.g. a decimal comma), NaN or infinite; time that does not increase or is not uniformly
/// sampled (the expected and found interval); fewer than [`MIN_ROWS`] rows.
///
/// Clipped (saturated) forces are reported as [`TrialWarning::Clipped`], not as errors.
pub fn parse_trial_csv(path: &Path, bytes: &[u8]) -> Result<Trial, IoError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(IoError::Empty {
            path: path.to_path_buf(),
            fix: "export the trial again: a header line time_s,fx_N,fy_N and one row per sample"
                .to_string(),
        });
    }
    // Cells are trimmed by `parse_cell`, which is much faster than the csv crate's
    // per-record trimming.
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::Headers)
        .from_reader(bytes);
    let header: Vec<String> = reader
        .byte_headers()
        .map_err(|e| csv_error(path, &e))?
        .iter()
        .map(|h| String::from_utf8_lossy(h).trim().to_string())
        .collect();
    let columns = resolve_columns(path, &header)?;

    let n_cols = header.len();
    let mut values: Vec<Vec<f64>> =
        vec![Vec::with_capacity(bytes.len() / (8 * n_cols) + 1); n_cols];
    let mut lines: Vec<u64> = Vec::with_capacity(bytes.len() / (8 * n_cols) + 1);
    let mut record = csv::ByteRecord::new();
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(path, &e)),
        }
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        if record.len() == 1 && record.get(0).is_some_and(|c| c.trim_ascii().is_empty()) {
            // A line holding only spaces.
            continue;
        }
        if record.len() != n_cols {
            let fix = if record.len() > n_cols {
                "if the numbers use a decimal comma (12,5), use a dot; otherwise remove the extra cells"
            } else {
                "fill in the missing cells or remove the row"
            };
            return Err(IoError::RaggedRow {
                at: Location::line(path, line),
                expected: n_cols,
                found: record.len(),
                fix: fix.to_string(),
            });
        }
        for (c, cell) in record.iter().enumerate() {
            let v = parse_cell(cell).ok_or_else(|| {
                let text = String::from_utf8_lossy(cell.trim_ascii()).to_string();
                IoError::NotANumber {
                    at: Location::cell(path, line, &header[c]),
                    fix: number_fix(&text).to_string(),
                    value: text,
                }
            })?;
            if !v.is_finite() {
                return Err(IoError::NotFinite {
                    at: Location::cell(path, line, &header[c]),
                    value: String::from_utf8_lossy(cell.trim_ascii()).to_string(),
                });
            }
            values[c].push(v);
        }
        lines.push(line);
    }
    let rows = lines.len();
    if rows < MIN_ROWS {
        return Err(IoError::TooFewRows {
            path: path.to_path_buf(),
            rows,
            min: MIN_ROWS,
        });
    }
    let time = std::mem::take(&mut values[columns.time]);
    let sample_rate_hz = check_time(path, &time, &lines)?;
    let fx = std::mem::take(&mut values[columns.fx]);
    let fy = std::mem::take(&mut values[columns.fy]);
    let extra = header
        .iter()
        .enumerate()
        .filter(|(i, _)| ![columns.time, columns.fx, columns.fy].contains(i))
        .map(|(i, name)| Channel {
            name: name.clone(),
            values: std::mem::take(&mut values[i]),
        })
        .collect();
    let mut trial = Trial {
        path: path.to_path_buf(),
        time_s: time,
        fx_n: fx,
        fy_n: fy,
        extra,
        sample_rate_hz,
        meta: TrialMeta::default(),
        checksum: sha256_hex(bytes),
        warnings: Vec::new(),
    };
    trial.warnings = find_clipping(&trial);
    Ok(trial)
}

/// Parses one cell (surrounding spaces allowed) as f64 without allocating.
fn parse_cell(cell: &[u8]) -> Option<f64> {
    std::str::from_utf8(cell.trim_ascii())
        .ok()?
        .parse::<f64>()
        .ok()
}

fn csv_error(path: &Path, e: &csv::Error) -> IoError {
    let line = e.position().map(|p| p.line());
    let message = match e.kind() {
        csv::ErrorKind::Utf8 { err, .. } => format!("a cell is not valid UTF-8 text ({err})"),
        csv::ErrorKind::Io(err) => err.to_string(),
        _ => e.to_string(),
    };
    IoError::Csv {
        at: Location {
            path: path.to_path_buf(),
            line,
            column: None,
        },
        message,
    }
}

/// Indices of the required columns in the header.
struct Columns {
    time: usize,
    fx: usize,
    fy: usize,
}

fn resolve_columns(path: &Path, header: &[String]) -> Result<Columns, IoError> {
    if header.len() == 1 {
        for (sep, name) in [(';', ";"), ('\t', "a tab")] {
            if header[0].contains(sep) {
                return Err(IoError::Separator {
                    path: path.to_path_buf(),
                    separator: name.to_string(),
                });
            }
        }
    }
    for (i, h) in header.iter().enumerate() {
        if header[..i].contains(h) {
            return Err(IoError::DuplicateColumn {
                path: path.to_path_buf(),
                column: h.clone(),
            });
        }
    }
    let find = |name: &str| header.iter().position(|h| h == name);
    let mut idx = [0usize; 3];
    for (k, required) in REQUIRED_COLUMNS.iter().enumerate() {
        match find(required) {
            Some(i) => idx[k] = i,
            None => {
                return Err(IoError::MissingColumn {
                    path: path.to_path_buf(),
                    column: required.to_string(),
                    found: header.to_vec(),
                    fix: missing_column_fix(required, header),
                })
            }
        }
    }
    Ok(Columns {
        time: idx[0],
        fx: idx[1],
        fy: idx[2],
    })
}

/// The fix sentence for a required column that is not in the header.
fn missing_column_fix(required: &str, header: &[String]) -> String {
    // A force column in other units: fy_kN, fy_BW.
    if let Some(axis) = required.strip_suffix("_N") {
        for h in header {
            let lower = h.to_ascii_lowercase();
            if let Some(unit) = lower.strip_prefix(&format!("{axis}_")) {
                let conversion = match unit {
                    "kn" => Some("multiply by 1000"),
                    "bw" => Some("multiply by the body weight m·g (mass in kg × 9.81)"),
                    _ => None,
                };
                if let Some(conversion) = conversion {
                    return format!(
                        "column {h} is not in newtons: {conversion} and name the column {required}"
                    );
                }
            }
        }
    }
    // Only header names that are not already a required column are candidates.
    let candidates = header
        .iter()
        .filter(|h| !REQUIRED_COLUMNS.contains(&h.as_str()))
        .map(String::as_str);
    let best = candidates
        .filter(|h| closest(h, [required]).is_some())
        .min_by_key(|h| crate::suggest::name_distance(h, required));
    match best {
        Some(h) => format!("rename column {h:?} to {required}"),
        None => format!(
            "add a column {required} (the header must name {})",
            REQUIRED_COLUMNS.join(", ")
        ),
    }
}

/// Checks that time increases uniformly; returns the sampling rate in Hz.
fn check_time(path: &Path, time: &[f64], lines: &[u64]) -> Result<f64, IoError> {
    let at = |i: usize| Location::cell(path, lines[i], TIME_COLUMN);
    for i in 1..time.len() {
        if time[i] <= time[i - 1] {
            let duplicated = time[i] == time[i - 1];
            return Err(IoError::TimeNotIncreasing {
                at: at(i),
                previous_s: time[i - 1],
                value_s: time[i],
                what: if duplicated {
                    "duplicated"
                } else {
                    "goes backwards"
                }
                .to_string(),
                fix: if duplicated {
                    "remove the repeated row, or write times with more decimals".to_string()
                } else {
                    "sort the rows by time or cut the file into separate trials".to_string()
                },
            });
        }
    }
    let n = time.len();
    let mean = (time[n - 1] - time[0]) / (n - 1) as f64;
    for i in 1..n {
        let dt = time[i] - time[i - 1];
        if (dt - mean).abs() > SAMPLING_TOLERANCE * mean {
            return Err(IoError::IrregularSampling {
                at: at(i),
                expected_s: mean,
                found_s: dt,
                rate_hz: 1.0 / mean,
            });
        }
    }
    Ok(1.0 / mean)
}

/// Samples in a row at the extreme value that count as clipping.
pub const CLIP_RUN: usize = 3;
/// Extremes smaller than this (N) are never called clipped (flat zeros outside contact).
pub const CLIP_MIN_N: f64 = 50.0;

/// Runs of at least [`CLIP_RUN`] identical samples at a channel's maximum (for `fx_N` and
/// `fy_N`) or minimum (for `fx_N`), with |value| ≥ [`CLIP_MIN_N`].
pub fn find_clipping(trial: &Trial) -> Vec<TrialWarning> {
    let mut out = Vec::new();
    let mut scan = |name: &str, values: &[f64], high: bool| {
        let extreme = if high {
            values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        } else {
            values.iter().copied().fold(f64::INFINITY, f64::min)
        };
        if !extreme.is_finite() || extreme.abs() < CLIP_MIN_N {
            return;
        }
        let mut i = 0;
        while i < values.len() {
            if values[i] == extreme {
                let start = i;
                while i < values.len() && values[i] == extreme {
                    i += 1;
                }
                if i - start >= CLIP_RUN {
                    out.push(TrialWarning::Clipped {
                        column: name.to_string(),
                        value_n: extreme,
                        start_s: trial.time_s[start],
                        samples: i - start,
                    });
                    return;
                }
            } else {
                i += 1;
            }
        }
    };
    scan(FY_COLUMN, &trial.fy_n, true);
    scan(FX_COLUMN, &trial.fx_n, true);
    scan(FX_COLUMN, &trial.fx_n, false);
    out
}

/// Below this many body weights, a peak vertical force is not a contact in newtons.
pub const MIN_PEAK_BW: f64 = 0.2;
/// Peak vertical forces of a real contact lie within this range of body weights.
const PLAUSIBLE_PEAK_BW: (f64, f64) = (0.5, 15.0);

/// Checks, using `trial.meta.mass_kg`, that the vertical force is in newtons.
///
/// A take-off's vertical force peaks at several body weights (m·g). If the peak of `fy_N`
/// is below [`MIN_PEAK_BW`] body weights, the values are not newtons; if they would be
/// plausible (0.5–15 BW) as kilonewtons or as body weights, the error says so and how to
/// convert. Does nothing without a mass.
pub fn check_force_units(trial: &Trial) -> Result<(), IoError> {
    let Some(mass) = trial.meta.mass_kg.filter(|m| *m > 0.0) else {
        return Ok(());
    };
    let weight = mass * G;
    let peak = trial.fy_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !peak.is_finite() || peak >= MIN_PEAK_BW * weight {
        return Ok(());
    }
    let plausible = |newtons: f64| {
        let bw = newtons / weight;
        bw >= PLAUSIBLE_PEAK_BW.0 && bw <= PLAUSIBLE_PEAK_BW.1
    };
    let as_kn = plausible(peak * 1000.0);
    let as_bw = plausible(peak * weight);
    let kn = format!(
        "kilonewtons (× 1000 gives a peak of {:.0} N = {:.1} body weights)",
        peak * 1000.0,
        peak * 1000.0 / weight
    );
    let bw = format!(
        "body weights (× m·g = {weight:.1} N gives a peak of {:.0} N)",
        peak * weight
    );
    let fix = match (as_kn, as_bw) {
        (true, true) => {
            format!("they look like {kn} or {bw}; convert the force columns to newtons")
        }
        (true, false) => format!("they look like {kn}; convert the force columns to newtons"),
        (false, true) => format!("they look like {bw}; convert the force columns to newtons"),
        (false, false) => {
            "check that the file holds a contact and that the forces are in newtons".to_string()
        }
    };
    Err(IoError::ForceUnits {
        path: trial.path.clone(),
        column: FY_COLUMN.to_string(),
        peak,
        peak_bw: peak / weight,
        mass_kg: mass,
        fix,
    })
}

/// The CSV text of a trial: header `time_s,fx_N,fy_N,<extras>`, numbers written with the
/// shortest representation that reads back to the same f64 (an exact round trip).
pub fn trial_csv_bytes(trial: &Trial) -> Vec<u8> {
    use std::fmt::Write;
    let mut out = String::with_capacity(trial.len() * 16 * (3 + trial.extra.len()));
    out.push_str("time_s,fx_N,fy_N");
    for c in &trial.extra {
        out.push(',');
        if c.name.contains([',', '"', '\n', '\r']) {
            out.push('"');
            out.push_str(&c.name.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(&c.name);
        }
    }
    out.push('\n');
    for i in 0..trial.len() {
        let _ = write!(
            out,
            "{},{},{}",
            trial.time_s[i], trial.fx_n[i], trial.fy_n[i]
        );
        for c in &trial.extra {
            let _ = write!(out, ",{}", c.values.get(i).copied().unwrap_or(0.0));
        }
        out.push('\n');
    }
    out.into_bytes()
}

/// Writes a trial CSV atomically ([`write_atomic`]); refuses to replace an existing file.
/// The sidecar is not written (use [`crate::write_sidecar`]).
pub fn write_trial_csv(path: &Path, trial: &Trial) -> Result<(), IoError> {
    write_atomic(path, &trial_csv_bytes(trial), false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("jump07.csv")
    }

    /// A valid CSV: 1000 Hz, `rows` rows, a 700 N plateau.
    fn csv(header: &str, rows: usize) -> String {
        let mut s = format!("{header}\n");
        let names: Vec<&str> = header.split(',').collect();
        for i in 0..rows {
            let mut cells = Vec::new();
            for (k, name) in names.iter().enumerate() {
                if *name == "time_s" || k == 0 && !names.contains(&"time_s") {
                    cells.push(format!("{}", i as f64 / 1000.0));
                } else {
                    cells.push(format!("{}", 700.0 + k as f64 + (i % 7) as f64));
                }
            }
            s += &cells.join(",");
            s.push('\n');
        }
        s
    }

    fn parse(text: &str) -> Result<Trial, IoError> {
        parse_trial_csv(p(), text.as_bytes())
    }

    #[test]
    fn reads_required_and_extra_columns_in_any_order() {
        let t = parse(&csv("fy_N,time_s,cop_x_m,fx_N", 12)).unwrap();
        assert_eq!(t.len(), 12);
        assert_eq!(t.extra.len(), 1);
        assert_eq!(t.extra[0].name, "cop_x_m");
        assert_eq!(t.fy_n[0], 700.0);
        assert_eq!(t.fx_n[0], 703.0);
        assert!((t.sample_rate_hz - 1000.0).abs() < 1e-6);
        assert_eq!(t.checksum.len(), 64);
        assert_eq!(t.channel("cop_x_m").unwrap().len(), 12);
    }

    #[test]
    fn empty_file() {
        for text in ["", "  \n\n"] {
            let err = parse(text).unwrap_err();
            assert!(matches!(err, IoError::Empty { .. }), "{err}");
            assert!(err
                .to_string()
                .starts_with("jump07.csv is empty; export the trial again"));
        }
    }

    #[test]
    fn missing_columns_suggest_the_closest_name() {
        let err = parse(&csv("time_s,fx_N,Fy", 12)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "jump07.csv: required column fy_N is missing (the header has time_s, fx_N, Fy); rename column \"Fy\" to fy_N"
        );
        let err = parse(&csv("time,fx_N,fy_N", 12)).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("rename column \"time\" to time_s"),
            "{err}"
        );
        let err = parse(&csv("time_s,Fx,Fy,Fz", 12)).unwrap_err();
        assert!(
            err.to_string().ends_with("rename column \"Fx\" to fx_N"),
            "{err}"
        );
        let err = parse(&csv("time_s,fx_N,vertical", 12)).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("add a column fy_N (the header must name time_s, fx_N, fy_N)"),
            "{err}"
        );
        let err = parse(&csv("time_s,fx_N,fy_kN", 12)).unwrap_err();
        assert!(
            err.to_string().ends_with(
                "column fy_kN is not in newtons: multiply by 1000 and name the column fy_N"
            ),
            "{err}"
        );
    }

    #[test]
    fn duplicate_column() {
        let err = parse(&csv("time_s,fx_N,fy_N,fx_N", 12)).unwrap_err();
        assert!(matches!(err, IoError::DuplicateColumn { .. }), "{err}");
    }

    #[test]
    fn semicolon_separated_file() {
        let err = parse("time_s;fx_N;fy_N\n0;1,5;700\n").unwrap_err();
        assert!(matches!(err, IoError::Separator { .. }), "{err}");
        assert!(err.to_string().contains("separated by \";\""), "{err}");
    }

    #[test]
    fn non_numeric_cell_names_file_line_and_column() {
        // Line 214 is the row at 0.212 s (the header is line 1).
        let text: String = csv("time_s,fx_N,fy_N", 300)
            .lines()
            .map(|l| {
                if l.starts_with("0.212,") {
                    "0.212,-3.0,\"12,5\"\n".to_string()
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let err = parse(&text).unwrap_err();
        assert_eq!(
            err.to_string(),
            "jump07.csv line 214, column fy_N: \"12,5\" is not a number; use a dot as the decimal separator"
        );
        assert_eq!(err.line(), Some(214));
        let err = parse(&csv("time_s,fx_N,fy_N", 12).replacen("701", "701 N", 1)).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("write a plain number without units or other text, for example 812.5"),
            "{err}"
        );
        let err = parse(&csv("time_s,fx_N,fy_N", 12).replacen(",701", ",", 1)).unwrap_err();
        assert!(
            err.to_string()
                .contains("\"\" is not a number; fill in the value"),
            "{err}"
        );
    }

    #[test]
    fn unquoted_decimal_commas_make_ragged_rows() {
        let err = parse("time_s,fx_N,fy_N\n0,1,5,700,2\n").unwrap_err();
        assert!(matches!(err, IoError::RaggedRow { .. }));
        assert!(err.to_string().starts_with("jump07.csv line 2: the row has 5 cells but the header has 3; if the numbers use a decimal comma"), "{err}");
    }

    #[test]
    fn nan_and_infinity_are_rejected() {
        for bad in ["NaN", "inf", "-infinity"] {
            let text = csv("time_s,fx_N,fy_N", 12).replacen(",701", &format!(",{bad}"), 1);
            let err = parse(&text).unwrap_err();
            assert!(matches!(err, IoError::NotFinite { .. }), "{err}");
            assert!(
                err.to_string()
                    .starts_with("jump07.csv line 2, column fx_N:"),
                "{err}"
            );
        }
    }

    #[test]
    fn time_must_increase_uniformly() {
        let base = csv("time_s,fx_N,fy_N", 20);
        let dup = base.replacen("0.005,", "0.004,", 1);
        let err = parse(&dup).unwrap_err();
        assert!(
            err.to_string().starts_with(
                "jump07.csv line 7, column time_s: time goes from 0.004 s to 0.004 s (duplicated)"
            ),
            "{err}"
        );
        let back = base.replacen("0.005,", "0.001,", 1);
        let err = parse(&back).unwrap_err();
        assert!(
            err.to_string().contains("(goes backwards); sort the rows"),
            "{err}"
        );
        // A dropped sample: remove the row at 0.010 s.
        let dropped: String = base
            .lines()
            .filter(|l| !l.starts_with("0.01,"))
            .map(|l| format!("{l}\n"))
            .collect();
        let err = parse(&dropped).unwrap_err();
        assert!(matches!(err, IoError::IrregularSampling { .. }), "{err}");
        assert!(err.to_string().starts_with("jump07.csv line 12, column time_s: irregular sampling: the interval before this line is 0.002000 s but the file's mean interval is 0.001056 s"), "{err}");
    }

    #[test]
    fn too_few_rows() {
        let err = parse(&csv("time_s,fx_N,fy_N", 9)).unwrap_err();
        assert!(
            matches!(
                err,
                IoError::TooFewRows {
                    rows: 9,
                    min: 10,
                    ..
                }
            ),
            "{err}"
        );
        let err = parse("time_s,fx_N,fy_N\n").unwrap_err();
        assert!(matches!(err, IoError::TooFewRows { rows: 0, .. }), "{err}");
    }

    #[test]
    fn force_in_kilonewtons_or_body_weights_is_detected() {
        let mut t = parse(&csv("time_s,fx_N,fy_N", 12)).unwrap();
        t.meta.mass_kg = Some(70.0);
        check_force_units(&t).unwrap();
        // 2.4 kN peak: plausible as kN (3.5 BW) and as BW.
        t.fy_n = vec![2.4; 12];
        let err = check_force_units(&t).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.starts_with(
                "jump07.csv, column fy_N: the peak is 2.4, only 0.0035 body weights for 70 kg"
            ),
            "{msg}"
        );
        assert!(
            msg.contains(
                "kilonewtons (× 1000 gives a peak of 2400 N = 3.5 body weights) or body weights"
            ),
            "{msg}"
        );
        // 12 as kN would be 17 BW: only body weights fit.
        t.fy_n = vec![12.0; 12];
        let msg = check_force_units(&t).unwrap_err().to_string();
        assert!(
            msg.contains("they look like body weights (× m·g = 686.5 N gives a peak of 8238 N)"),
            "{msg}"
        );
        // 0.9 as BW is 0.9 BW, as kN 1.3 BW: both.
        t.fy_n = vec![0.0004; 12];
        let msg = check_force_units(&t).unwrap_err().to_string();
        assert!(msg.contains("check that the file holds a contact"), "{msg}");
        t.meta.mass_kg = None;
        check_force_units(&t).unwrap();
    }

    #[test]
    fn clipped_peak_is_a_warning() {
        let mut text = String::from("time_s,fx_N,fy_N\n");
        let fy = [
            0.0, 100.0, 900.0, 2000.0, 2000.0, 2000.0, 2000.0, 900.0, 100.0, 0.0, 0.0, 0.0,
        ];
        for (i, f) in fy.iter().enumerate() {
            text += &format!("{},{},{}\n", i as f64 * 0.001, 0.0, f);
        }
        let t = parse(&text).unwrap();
        assert_eq!(t.warnings.len(), 1);
        assert_eq!(
            t.warnings[0],
            TrialWarning::Clipped {
                column: "fy_N".into(),
                value_n: 2000.0,
                start_s: 0.003,
                samples: 4
            }
        );
        assert!(t.warnings[0]
            .to_string()
            .contains("the force plate probably saturated"));
        // Two equal samples at the peak are normal.
        let t = parse(&text.replacen("0.005,0,2000", "0.005,0,1999", 1).replacen(
            "0.006,0,2000",
            "0.006,0,1998",
            1,
        ))
        .unwrap();
        assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    }

    #[test]
    fn round_trip_is_exact() {
        let mut t = parse(&csv("time_s,fx_N,fy_N,fz_N", 15)).unwrap();
        t.fx_n[3] = 0.1 + 0.2;
        t.fy_n[4] = -1e-300;
        t.extra[0].values[2] = 123456.789e10;
        let bytes = trial_csv_bytes(&t);
        let back = parse_trial_csv(p(), &bytes).unwrap();
        assert_eq!(back.time_s, t.time_s);
        assert_eq!(back.fx_n, t.fx_n);
        assert_eq!(back.fy_n, t.fy_n);
        assert_eq!(back.extra, t.extra);
    }

    #[test]
    fn odd_channel_names_round_trip() {
        let mut t = parse(&csv("time_s,fx_N,fy_N,x", 12)).unwrap();
        t.extra[0].name = "cop \"x\", m".to_string();
        let back = parse_trial_csv(p(), &trial_csv_bytes(&t)).unwrap();
        assert_eq!(back.extra, t.extra);
    }

    #[test]
    fn a_2khz_10_s_recording_reads_completely() {
        // 20 001 rows of time and four forces, as a 2 kHz, 10 s recording.
        // (Its speed is measured in docs/performance.md, not asserted here.)
        let mut text = String::from("time_s,fx_N,fy_N,fz_N,cop_x_m\n");
        for i in 0..20_001 {
            let t = i as f64 / 2000.0;
            text += &format!(
                "{t},{:.3},{:.3},{:.3},{:.5}\n",
                -123.456 + t,
                1834.5 - t,
                12.25,
                0.1 + t / 100.0
            );
        }
        let trial = parse(&text).unwrap();
        assert_eq!(trial.len(), 20_001);
        assert!((trial.sample_rate_hz - 2000.0).abs() < 1e-6);
        assert_eq!(trial.channel("cop_x_m").unwrap().len(), 20_001);
    }

    #[test]
    fn bom_and_crlf_and_spaces_are_accepted() {
        let text = "\u{feff}time_s , fx_N,fy_N\r\n".to_string()
            + &(0..12)
                .map(|i| format!("{} , 1 ,2\r\n", i as f64 * 0.5))
                .collect::<String>();
        let t = parse(&text).unwrap();
        assert_eq!(t.len(), 12);
        assert!((t.sample_rate_hz - 2.0).abs() < 1e-12);
    }

    #[test]
    fn unsupported_extension() {
        let err = read_trial(Path::new("jump07.xlsx")).unwrap_err();
        assert!(matches!(err, IoError::UnsupportedExtension { .. }));
        assert!(err.to_string().contains("give a .csv trial"));
    }

    #[test]
    fn missing_file_is_a_read_error() {
        let err = read_trial(Path::new("/no/such/jump07.csv")).unwrap_err();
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
        // Without a sidecar there is no mass, so no unit check.
        read_trial(&path).unwrap();
        std::fs::write(dir.path().join("j.json"), r#"{"mass_kg": 70}"#).unwrap();
        let err = read_trial(&path).unwrap_err();
        assert!(matches!(err, IoError::ForceUnits { .. }), "{err}");
        std::fs::write(dir.path().join("j.json"), r#"{"mass": 70}"#).unwrap();
        let err = read_trial(&path).unwrap_err();
        assert!(matches!(err, IoError::SidecarUnknownKey { .. }), "{err}");
        assert!(err.to_string().contains("j.json"), "{err}");
    }

    #[test]
    fn write_refuses_to_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let t = parse(&csv("time_s,fx_N,fy_N", 12)).unwrap();
        write_trial_csv(&path, &t).unwrap();
        assert!(matches!(
            write_trial_csv(&path, &t),
            Err(IoError::AlreadyExists { .. })
        ));
        let back = read_trial_csv(&path).unwrap();
        assert_eq!(back.fy_n, t.fy_n);
    }
}
