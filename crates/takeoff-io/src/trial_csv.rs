//! The trial CSV format: reading ([`parse_trial_csv`]) and writing ([`trial_csv_bytes`]).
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

use std::path::Path;

use crate::atomic::{sha256_hex, write_atomic};
use crate::checks::{find_clipping, find_impossible_force};
use crate::columns::TimeUnit;
use crate::error::{IoError, Location};
use crate::meta::{number_fix, TrialMeta};
use crate::suggest::closest;
use crate::trial::{Channel, Trial, MIN_ROWS, REQUIRED_COLUMNS};

/// A time column in milliseconds that a takeoff CSV may have instead of `time_s`: read and
/// converted to seconds.
pub const TIME_MS_COLUMN: &str = "time_ms";

/// Largest relative deviation of one sampling interval from the file's mean interval.
///
/// 25 % tolerates times printed with few decimals (1500 Hz written to 4 decimals deviates by
/// up to 15 %) and still catches a dropped sample (100 %).
pub const SAMPLING_TOLERANCE: f64 = 0.25;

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
/// Clipped (saturated) forces are reported as [`crate::TrialWarning::Clipped`], not as errors.
///
/// This is the strict comma-separated reader; [`crate::parse_trial_text`] also reads tab-
/// and semicolon-separated text, decimal commas and other column names.
pub fn parse_trial_csv(path: &Path, bytes: &[u8]) -> Result<Trial, IoError> {
    crate::file::check_not_utf16(path, bytes)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    parse_table(path, bytes, bytes, Dialect::CSV, |header| {
        resolve_columns(path, header).map(Resolved::takeoff)
    })
    .map(|table| table.trial)
}

/// How the cells of a table are written.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dialect {
    /// The byte between cells.
    pub delimiter: u8,
    /// Whether a number may be written with a decimal comma (`12,5`): only where the comma
    /// does not separate cells.
    pub decimal_comma: bool,
    /// The line of the file the table's header is on (1 for a plain CSV).
    pub header_line: u64,
}

impl Dialect {
    /// The takeoff trial CSV: commas, decimal dots, the header on line 1.
    pub const CSV: Dialect = Dialect {
        delimiter: b',',
        decimal_comma: false,
        header_line: 1,
    };
}

/// The columns a table's header resolves to.
pub(crate) struct Resolved {
    /// The time column and its unit; `None`: sample i is at i / `rate_hz`.
    pub time: Option<(usize, TimeUnit)>,
    /// The sampling rate given with the file (for frames or no time column).
    pub rate_hz: Option<f64>,
    /// The candidate force plates (one for a plain table), each (label, fx, fy) with the
    /// column index and the factor to newtons.
    pub plates: Vec<PlateColumns>,
    /// The plate asked for (index into `plates`); `None`: the only one, or the one with
    /// the largest vertical impulse.
    pub asked: Option<usize>,
}

/// The force columns of one plate.
pub(crate) struct PlateColumns {
    /// How the plate is named in messages (`R_`, `1_`, or empty for a plain table).
    pub label: String,
    /// The fore-aft column and its factor to newtons.
    pub fx: (usize, f64),
    /// The vertical column and its factor to newtons.
    pub fy: (usize, f64),
}

impl Resolved {
    /// The takeoff columns `time_s`, `fx_N`, `fy_N`, read as they are.
    pub(crate) fn takeoff(c: Columns) -> Resolved {
        Resolved {
            time: Some((c.time, c.time_unit)),
            rate_hz: None,
            plates: vec![PlateColumns {
                label: String::new(),
                fx: (c.fx, 1.0),
                fy: (c.fy, 1.0),
            }],
            asked: None,
        }
    }
}

/// Why the plate read was read: as asked, the only one, or the largest vertical impulse.
pub(crate) type PlateChoice = (usize, &'static str);

/// A table read into a trial ([`parse_table`]).
pub(crate) struct Table {
    /// The trial.
    pub trial: Trial,
    /// The plate read and why.
    pub choice: PlateChoice,
    /// The file's line of each sample.
    pub lines: Vec<u64>,
}

impl Table {
    /// The first force sample no force plate measures ([`find_impossible_force`], without a
    /// body weight), as an error naming its line.
    pub(crate) fn check_forces(&self) -> Result<(), IoError> {
        let t = &self.trial;
        match find_impossible_force(&t.fx_n, &t.fy_n, None) {
            Some(bad) => Err(bad.error(
                Location::cell(&t.path, self.lines[bad.index], bad.column),
                t.time_s[bad.index],
            )),
            None => Ok(()),
        }
    }
}

/// Reads a table of numbers (`table`: from its header line on) into a trial; `whole` is the
/// file as read, for the checksum. `resolve` finds the columns in the header (trimmed,
/// without a trailing empty name).
pub(crate) fn parse_table(
    path: &Path,
    whole: &[u8],
    table: &[u8],
    dialect: Dialect,
    resolve: impl FnOnce(&[String]) -> Result<Resolved, IoError>,
) -> Result<Table, IoError> {
    if table.iter().all(|b| b.is_ascii_whitespace()) {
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
        .delimiter(dialect.delimiter)
        .trim(csv::Trim::Headers)
        .from_reader(table);
    let offset = dialect.header_line - 1;
    let mut header: Vec<String> = reader
        .byte_headers()
        .map_err(|e| csv_error(path, &e, offset))?
        .iter()
        .map(|h| String::from_utf8_lossy(h).trim().to_string())
        .collect();
    // Trailing delimiters (`a;b;c;`, as some exports write every line) are no columns:
    // empty names at the end of the header are dropped, and the rows' cells under them must
    // be empty (they are ignored).
    let mut trailing = 0;
    while header.len() > 1 && header.last().is_some_and(String::is_empty) {
        header.pop();
        trailing += 1;
    }
    if let Some(i) = header.iter().position(String::is_empty) {
        return Err(IoError::EmptyColumnName {
            at: Location::line(path, dialect.header_line),
            position: i + 1,
            found: header.clone(),
            fix: "name the column, or remove it (two separators in a row make an empty column)"
                .to_string(),
        });
    }
    let resolved = resolve(&header)?;

    let n_cols = header.len();
    // One row per line at most: reserve exactly that (a guess from the byte count would
    // grow the columns by doubling, up to twice the memory they need).
    let rows_max = table.iter().filter(|b| **b == b'\n').count() + 1;
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(rows_max); n_cols];
    let mut lines: Vec<u64> = Vec::with_capacity(rows_max);
    let mut record = csv::ByteRecord::new();
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(path, &e, offset)),
        }
        let line = record.position().map(|p| p.line()).unwrap_or(0) + offset;
        if record.len() == 1 && record.get(0).is_some_and(|c| c.trim_ascii().is_empty()) {
            // A line holding only spaces.
            continue;
        }
        // Empty cells after the last named column (trailing separators) are ignored, as
        // many as the header has empty names at its end, and at least one.
        let beyond = record.len().saturating_sub(n_cols);
        let cells = if beyond > 0
            && beyond <= trailing.max(1)
            && record
                .iter()
                .skip(n_cols)
                .all(|c| c.trim_ascii().is_empty())
        {
            n_cols
        } else {
            record.len()
        };
        if cells != n_cols {
            let extra_empty_named = cells > n_cols && trailing > 0;
            let fix = if extra_empty_named {
                "the header ends in separators with no column names, so the cells under them are ignored only when empty; remove the trailing separators or name the columns"
            } else if cells > n_cols && dialect.delimiter == b',' {
                "if the numbers use a decimal comma (12,5), use a dot; otherwise remove the extra cells"
            } else if cells > n_cols {
                "remove the extra cells, or name their columns in the header"
            } else {
                "fill in the missing cells or remove the row"
            };
            return Err(IoError::RaggedRow {
                at: Location::line(path, line),
                expected: n_cols,
                found: cells,
                fix: fix.to_string(),
            });
        }
        for (c, cell) in record.iter().take(n_cols).enumerate() {
            let v = parse_cell(cell, dialect.decimal_comma).ok_or_else(|| {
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
    let (time, sample_rate_hz, time_index) = match resolved.time {
        Some((i, unit)) => {
            let name = header[i].clone();
            let raw = std::mem::take(&mut values[i]);
            let (time, rate) = match (unit, resolved.rate_hz) {
                (TimeUnit::Frame, Some(rate)) => {
                    (raw.iter().map(|f| (f - 1.0) / rate).collect(), Some(rate))
                }
                (TimeUnit::Milliseconds, _) => (raw.iter().map(|t| t / 1000.0).collect(), None),
                _ => (raw, None),
            };
            let found = check_time(path, &time, &lines, &name)?;
            (time, rate.unwrap_or(found), Some(i))
        }
        None => {
            let rate = resolved.rate_hz.unwrap_or(1.0);
            ((0..rows).map(|k| k as f64 / rate).collect(), rate, None)
        }
    };
    let (chosen, how) = match resolved.asked {
        Some(k) => (k, "as requested"),
        None if resolved.plates.len() == 1 => (0, "the only one"),
        None => {
            // The take-off plate carries the largest vertical impulse (as in the C3D reader).
            let impulse =
                |p: &PlateColumns| values[p.fy.0].iter().sum::<f64>().abs() * p.fy.1.abs();
            let best = resolved
                .plates
                .iter()
                .enumerate()
                .max_by(|a, b| impulse(a.1).total_cmp(&impulse(b.1)))
                .map_or(0, |(k, _)| k);
            (best, "the largest vertical impulse")
        }
    };
    let plate = &resolved.plates[chosen];
    let scaled = |v: Vec<f64>, s: f64| -> Vec<f64> {
        if s == 1.0 {
            v
        } else {
            v.into_iter().map(|x| x * s).collect()
        }
    };
    let (ix, iy) = (plate.fx.0, plate.fy.0);
    let fx = scaled(std::mem::take(&mut values[ix]), plate.fx.1);
    let fy = scaled(std::mem::take(&mut values[iy]), plate.fy.1);
    let extra = header
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != time_index && *i != ix && *i != iy)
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
        checksum: sha256_hex(whole),
        warnings: Vec::new(),
    };
    trial.warnings = find_clipping(&trial);
    Ok(Table {
        trial,
        choice: (chosen, how),
        lines,
    })
}

/// Parses one cell (surrounding spaces allowed) as f64 without allocating; with
/// `decimal_comma`, a cell that is not a number with a dot is read again with its one comma
/// as the decimal point (`-12,5`; not `1,000,5`).
fn parse_cell(cell: &[u8], decimal_comma: bool) -> Option<f64> {
    let text = std::str::from_utf8(cell.trim_ascii()).ok()?;
    match text.parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) if decimal_comma && text.bytes().filter(|b| *b == b',').count() == 1 => {
            if text.contains('.') {
                return None;
            }
            text.replacen(',', ".", 1).parse::<f64>().ok()
        }
        Err(_) => None,
    }
}

fn csv_error(path: &Path, e: &csv::Error, offset: u64) -> IoError {
    let line = e.position().map(|p| p.line() + offset);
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
pub(crate) struct Columns {
    time: usize,
    /// Seconds for `time_s`; milliseconds for a `time_ms` column read in its place.
    time_unit: TimeUnit,
    fx: usize,
    fy: usize,
}

pub(crate) fn resolve_columns(path: &Path, header: &[String]) -> Result<Columns, IoError> {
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
    let mut time_unit = TimeUnit::Seconds;
    for (k, required) in REQUIRED_COLUMNS.iter().enumerate() {
        // Times in milliseconds are read as such from a column named time_ms.
        let ms = (k == 0).then(|| find(TIME_MS_COLUMN)).flatten();
        match find(required).or(ms) {
            Some(i) => {
                if Some(i) == ms {
                    time_unit = TimeUnit::Milliseconds;
                }
                idx[k] = i
            }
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
        time_unit,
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
    // A time column in milliseconds under another name: it must be called time_ms to be
    // read as milliseconds (renaming it time_s would make every time 1000 times too long).
    if required == REQUIRED_COLUMNS[0] {
        if let Some(h) = header.iter().find(|h| {
            let l = h.to_ascii_lowercase();
            l.starts_with('t') && (l.ends_with("ms") || l.contains("(ms)") || l.contains("msec"))
        }) {
            return format!(
                "if column {h:?} holds milliseconds, rename it to {TIME_MS_COLUMN} (read in ms and converted to s), or divide it by 1000 and name it {required}"
            );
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

/// Checks that time (in the column `column`, converted to s) increases uniformly; returns
/// the sampling rate in Hz.
fn check_time(path: &Path, time: &[f64], lines: &[u64], column: &str) -> Result<f64, IoError> {
    let at = |i: usize| Location::cell(path, lines[i], column);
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
        // A header alone without its line end (no '\n' at all: the reservation is for
        // 0 + 1 rows) is the same: no rows, refused, and no panic.
        let err = parse("time_s,fx_N,fy_N").unwrap_err();
        assert!(
            matches!(
                err,
                IoError::TooFewRows {
                    rows: 0,
                    min: 10,
                    ..
                }
            ),
            "a header without a newline has 0 rows: {err}"
        );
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
    fn write_refuses_to_overwrite() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let t = parse(&csv("time_s,fx_N,fy_N", 12)).unwrap();
        write_trial_csv(&path, &t).unwrap();
        assert!(matches!(
            write_trial_csv(&path, &t),
            Err(IoError::AlreadyExists { .. })
        ));
        let back = crate::read::read_trial_file(&path, &Default::default()).unwrap();
        assert_eq!(back.fy_n, t.fy_n);
    }

    #[test]
    fn a_cell_that_is_not_utf8_is_named_with_its_line() {
        let mut bytes = b"time_s,fx_N,fy_N\n0,1,2\n0.001,".to_vec();
        bytes.extend([0xff, 0xfe]);
        bytes.extend(b",3\n");
        let err = parse_trial_csv(Path::new("jump07.csv"), &bytes).unwrap_err();
        // Cells are read as bytes and shown with the replacement character:
        // the cell is named by line and column like any other that is not a
        // number.
        let msg = err.to_string();
        assert_eq!(
            msg,
            "jump07.csv line 3, column fx_N: \"\u{fffd}\u{fffd}\" is not a number; write a plain number, for example 812.5"
        );
    }

    #[test]
    fn a_row_against_a_header_with_trailing_separators_gets_the_fix_for_its_shape() {
        // Rule: when the header ends in separators (empty names), a row with a filled cell
        // under them is told about the trailing separators; a row short of cells is told
        // to fill them in.
        // Source: by hand: header `time_s,fx_N,fy_N,` has 3 columns and 1 trailing empty
        // name. Row `0,1,2,5` has 4 cells, the 4th filled (5): the trailing-separator fix.
        // Row `0,1` has 2 cells, fewer than 3: fill in the missing cells.
        let extra = parse("time_s,fx_N,fy_N,\n0,1,2,5\n")
            .unwrap_err()
            .to_string();
        assert!(
            extra.contains("the header ends in separators with no column names"),
            "a filled cell under a trailing separator: {extra}"
        );
        let short = parse("time_s,fx_N,fy_N,\n0,1\n").unwrap_err().to_string();
        assert!(
            short.contains("fill in the missing cells or remove the row")
                && !short.contains("the header ends in separators"),
            "a row short of cells is a short row, whatever the header's end: {short}"
        );
    }

    #[test]
    fn a_time_column_in_ms_by_any_usual_name_is_pointed_to_time_ms() {
        // Rule: a missing time_s with a column starting with t and ending in "ms", or
        // holding "(ms)" or "msec", suggests renaming it to time_ms.
        // Source: by hand: "Time msec" starts with t and holds "msec" (it neither ends in
        // "ms" nor holds "(ms)"); "t (ms)" holds "(ms)".
        for name in ["Time msec", "t (ms)"] {
            let header = vec![name.to_string(), "fx_N".to_string(), "fy_N".to_string()];
            let fix = missing_column_fix("time_s", &header);
            assert!(
                fix.contains(&format!(
                    "if column {name:?} holds milliseconds, rename it to time_ms"
                )),
                "{name}: {fix}"
            );
        }
    }

    /// Boundaries and arms of the table reader, each with a hand-computed consequence.
    mod shapes {
        use super::*;

        /// `parse_table` over `text` with this delimiter (a decimal comma where it is not a
        /// comma), the header on line `header_line`, the takeoff columns.
        fn table(text: &str, delimiter: u8, header_line: u64) -> Result<Table, IoError> {
            let dialect = Dialect {
                delimiter,
                decimal_comma: delimiter != b',',
                header_line,
            };
            parse_table(p(), text.as_bytes(), text.as_bytes(), dialect, |h| {
                resolve_columns(p(), h).map(Resolved::takeoff)
            })
        }

        fn ragged_fix(err: IoError) -> (usize, usize, String) {
            match err {
                IoError::RaggedRow {
                    expected,
                    found,
                    fix,
                    ..
                } => (expected, found, fix),
                other => panic!("{other}"),
            }
        }

        #[test]
        fn each_ragged_row_gets_the_fix_for_its_shape() {
            // Rule: a row with more cells than the header is told about the header's
            // trailing separators if it has some, else (comma-separated) about decimal
            // commas, else to remove or name the extra cells; a row with fewer cells, to
            // fill them in.
            // Source: by hand: the header time_s, fx_N, fy_N has 3 columns; `0,1,2,5` has
            // 4 cells, `0,1` 2.
            let trailing = "the header ends in separators with no column names, so the cells under them are ignored only when empty; remove the trailing separators or name the columns";
            let comma = "if the numbers use a decimal comma (12,5), use a dot; otherwise remove the extra cells";
            let extra = "remove the extra cells, or name their columns in the header";
            let short = "fill in the missing cells or remove the row";
            let cases: [(&str, u8, usize, &str); 6] = [
                ("time_s,fx_N,fy_N,\n0,1,2,5\n", b',', 4, trailing),
                ("time_s;fx_N;fy_N;\n0;1;2;5\n", b';', 4, trailing),
                ("time_s,fx_N,fy_N\n0,1,2,5\n", b',', 4, comma),
                ("time_s;fx_N;fy_N\n0;1;2;5\n", b';', 4, extra),
                ("time_s,fx_N,fy_N\n0,1\n", b',', 2, short),
                ("time_s;fx_N;fy_N\n0;1\n", b';', 2, short),
            ];
            for (text, delimiter, found, fix) in cases {
                let err = table(text, delimiter, 1).err().expect("a ragged row");
                assert_eq!(
                    err.to_string(),
                    format!(
                        "jump07.csv line 2: the row has {found} cells but the header has 3; {fix}"
                    ),
                    "{text:?}"
                );
                assert_eq!(ragged_fix(err), (3, found, fix.to_string()), "{text:?}");
            }
        }

        /// `rows` rows of 1 kHz time and forces, each followed by `after`.
        fn rows(header: &str, n: usize, after: &str) -> String {
            let mut s = format!("{header}\n");
            for i in 0..n {
                s += &format!("{},{},{}{after}\n", i as f64 / 1000.0, 10 + i, 700 + i);
            }
            s
        }

        #[test]
        fn empty_cells_past_the_header_are_ignored_as_many_as_its_trailing_separators() {
            // Rule: empty cells after the last named column are ignored, as many as the
            // header has empty names at its end, and at least one; more are a ragged row.
            // Source: by hand: a header without trailing separators takes one empty cell
            // (`0,10,700,`) but not two (5 cells); one with two (`fy_N,,`) takes two but
            // not three (6 cells).
            let t = parse(&rows("time_s,fx_N,fy_N", 12, ",")).unwrap();
            assert_eq!((t.len(), t.extra.len(), t.fy_n[11]), (12, 0, 711.0));
            let (_, found, fix) =
                ragged_fix(parse(&rows("time_s,fx_N,fy_N", 12, ",,")).unwrap_err());
            assert_eq!(found, 5);
            assert!(
                fix.starts_with("if the numbers use a decimal comma"),
                "{fix}"
            );
            let t = parse(&rows("time_s,fx_N,fy_N,,", 12, ",,")).unwrap();
            assert_eq!((t.len(), t.extra.len(), t.fx_n[3]), (12, 0, 13.0));
            let (expected, found, fix) =
                ragged_fix(parse(&rows("time_s,fx_N,fy_N,,", 12, ",,,")).unwrap_err());
            assert_eq!((expected, found), (3, 6));
            assert!(fix.starts_with("the header ends in separators"), "{fix}");
        }

        #[test]
        fn an_empty_column_name_is_named_by_its_position() {
            // Rule: an empty name inside the header (not at its end) is an error with its
            // position counted from 1; a header that is one empty name is that too.
            // Source: by hand: `time_s,,fx_N,fy_N` has the empty name second; a first line
            // of spaces is one name, empty once trimmed, at position 1.
            match parse(&rows("time_s,,fx_N,fy_N", 12, "")).unwrap_err() {
                IoError::EmptyColumnName {
                    at,
                    position,
                    found,
                    ..
                } => {
                    assert_eq!((at.line, position), (Some(1), 2));
                    assert_eq!(found, ["time_s", "", "fx_N", "fy_N"]);
                }
                other => panic!("{other}"),
            }
            match parse(&format!("   \n{}", rows("time_s,fx_N,fy_N", 12, ""))).unwrap_err() {
                IoError::EmptyColumnName {
                    position, found, ..
                } => {
                    assert_eq!((position, found), (1, vec![String::new()]));
                }
                other => panic!("{other}"),
            }
        }

        #[test]
        fn a_line_of_spaces_is_skipped_and_a_lone_cell_is_a_short_row() {
            // Rule: a line holding only spaces is no row; a line with one cell that is not
            // blank is a row of one cell, and a row whose first cell is blank is read.
            // Source: by hand: 12 rows with a line of spaces after the 5th (line 7) read
            // as 12 rows, the next row on line 8; a row `5` has 1 cell of 3; a row
            // `,10,700` has an empty time.
            let text = rows("time_s,fx_N,fy_N", 12, "").replacen("0.005,", "   \n0.005,", 1);
            let t = parse(&text).unwrap();
            assert_eq!((t.len(), t.time_s[5], t.fy_n[5]), (12, 0.005, 705.0));
            let text = rows("time_s,fx_N,fy_N", 12, "").replacen("0.005,15,705", "5", 1);
            let (_, found, fix) = ragged_fix(parse(&text).unwrap_err());
            assert_eq!(
                (found, fix.as_str()),
                (1, "fill in the missing cells or remove the row")
            );
            let text = rows("time_s,fx_N,fy_N", 12, "").replacen("0.005,", ",", 1);
            let err = parse(&text).unwrap_err();
            assert_eq!(
                err.to_string(),
                "jump07.csv line 7, column time_s: \"\" is not a number; fill in the value or remove the row"
            );
        }

        #[test]
        fn line_numbers_count_from_the_tables_header_line() {
            // Rule: a table whose header is on line h numbers its rows from h + 1.
            // Source: by hand: header on line 3 (two lines before it in the file), the
            // 2nd row holds "x": line 3 + 2 = 5.
            let text = "time_s,fx_N,fy_N\n0,1,2\n0.001,x,2\n";
            let err = table(text, b',', 3).err().expect("not a number");
            assert_eq!(err.line(), Some(5));
            assert!(
                err.to_string()
                    .starts_with("jump07.csv line 5, column fx_N:"),
                "{err}"
            );
        }

        #[test]
        fn exactly_min_rows_rows_are_enough() {
            // Rule: a trial needs at least MIN_ROWS (10) rows; 10 are enough, 9 are not.
            let t = parse(&rows("time_s,fx_N,fy_N", 10, "")).unwrap();
            assert_eq!((t.len(), MIN_ROWS), (10, 10));
            assert!(matches!(
                parse(&rows("time_s,fx_N,fy_N", 9, "")),
                Err(IoError::TooFewRows { rows: 9, .. })
            ));
        }

        #[test]
        fn a_time_ms_column_is_read_in_milliseconds() {
            // Rule: without time_s, a column time_ms is read and divided by 1000; with
            // both, time_s is the time and time_ms an extra channel.
            // Source: by hand: times 0, 1, …, 11 ms are 0, 0.001, …, 0.011 s: 1000 Hz.
            let mut text = String::from("time_ms,fx_N,fy_N\n");
            for i in 0..12 {
                text += &format!("{i},1,{}\n", 700 + i);
            }
            let t = parse(&text).unwrap();
            assert_eq!(t.time_s[3], 0.003);
            assert_eq!(t.time_s[11], 0.011);
            assert!(
                (t.sample_rate_hz - 1000.0).abs() < 1e-9,
                "{}",
                t.sample_rate_hz
            );
            assert!(t.extra.is_empty());
            let mut text = String::from("time_s,time_ms,fx_N,fy_N\n");
            for i in 0..12 {
                text += &format!("{},{i},1,{}\n", i as f64 / 500.0, 700 + i);
            }
            let t = parse(&text).unwrap();
            assert_eq!(t.time_s[3], 0.006, "time_s is read as seconds");
            assert_eq!(t.extra.len(), 1);
            assert_eq!(t.extra[0].name, "time_ms");
            assert_eq!(t.extra[0].values[3], 3.0);
        }

        #[test]
        fn a_force_column_in_body_weights_or_kilonewtons_gets_its_conversion() {
            // Rule: fy_BW and fx_kN (any case) are named with the factor to newtons.
            let err = parse(&csv("time_s,fx_N,fy_BW", 12)).unwrap_err();
            assert!(
                err.to_string().ends_with(
                    "column fy_BW is not in newtons: multiply by the body weight m·g (mass in kg × 9.81) and name the column fy_N"
                ),
                "{err}"
            );
            let err = parse(&csv("time_s,fx_KN,fy_N", 12)).unwrap_err();
            assert!(
                err.to_string().ends_with(
                    "column fx_KN is not in newtons: multiply by 1000 and name the column fx_N"
                ),
                "{err}"
            );
        }

        #[test]
        fn time_that_goes_backwards_names_both_times() {
            // Rule: a time not above the one before is named with both values.
            // Source: by hand: the row at 0.005 s (line 7) written as 0.001 s follows
            // 0.004 s.
            let text = rows("time_s,fx_N,fy_N", 12, "").replacen("0.005,", "0.001,", 1);
            assert_eq!(
                parse(&text).unwrap_err().to_string(),
                "jump07.csv line 7, column time_s: time goes from 0.004 s to 0.001 s (goes backwards); sort the rows by time or cut the file into separate trials"
            );
        }

        #[test]
        fn the_rate_of_a_record_that_starts_late_is_from_its_span() {
            // Rule: the rate is (rows − 1) / (last time − first time).
            // Source: by hand: 12 rows from 5 s to 5.011 s: 11 / 0.011 s = 1000 Hz.
            let mut text = String::from("time_s,fx_N,fy_N\n");
            for i in 0..12 {
                text += &format!("{},1,{}\n", 5.0 + i as f64 / 1000.0, 700 + i);
            }
            let t = parse(&text).unwrap();
            assert!(
                (t.sample_rate_hz - 1000.0).abs() < 1e-6,
                "{}",
                t.sample_rate_hz
            );
        }

        /// 12 rows at 1024 Hz (times k / 1024, exact), the 6th (index 5) moved by `shift`
        /// of an interval.
        fn shifted(shift: f64) -> String {
            let mut s = String::from("time_s,fx_N,fy_N\n");
            for k in 0..12 {
                let t = (k as f64 + if k == 5 { shift } else { 0.0 }) / 1024.0;
                s += &format!("{t},1,{}\n", 700 + k);
            }
            s
        }

        #[test]
        fn an_interval_exactly_a_quarter_off_the_mean_is_regular() {
            // Rule: an interval is irregular when it deviates from the mean interval by more
            // than SAMPLING_TOLERANCE (25%), strictly.
            // Source: by hand: times k / 1024 with the 6th at 5.25 / 1024: intervals
            // 1.25 and 0.75 of the mean 1 / 1024 (11 / 1024 over 11), deviations exactly
            // 0.25 / 1024 (all exact in binary): regular, 1024 Hz. At 5.375 / 1024 the
            // interval is 1.375 / 1024 = 0.001343 s against 0.000977 s: irregular, on the
            // 6th row's line 7.
            let t = parse(&shifted(0.25)).unwrap();
            assert_eq!(t.sample_rate_hz, 1024.0);
            assert_eq!(
                parse(&shifted(0.375)).unwrap_err().to_string(),
                "jump07.csv line 7, column time_s: irregular sampling: the interval before this line is 0.001343 s but the file's mean interval is 0.000977 s (1024.0 Hz); resample the trial to a uniform rate, or cut out the gap"
            );
        }

        #[test]
        fn of_several_plates_the_largest_vertical_impulse_is_read_unless_one_is_asked() {
            // Rule: a table with several plates reads the one asked for, or else the one
            // whose |Σ fy| × |scale| is largest; its columns are scaled, the others kept.
            // Source: by hand: 12 rows; plate 1 fy = 100 (Σ 1200, × 1), plate 2 fy = 60
            // (Σ 720, × 2 = 1440): plate 2, its fy 120 N and its fx −3 (× −1).
            let mut text = String::from("time_s,fx1,fy1,fx2,fy2\n");
            for i in 0..12 {
                text += &format!("{},5,100,3,60\n", i as f64 / 1000.0);
            }
            let read = |asked: Option<usize>, plates: Vec<PlateColumns>| {
                parse_table(p(), text.as_bytes(), text.as_bytes(), Dialect::CSV, |_| {
                    Ok(Resolved {
                        time: Some((0, TimeUnit::Seconds)),
                        rate_hz: None,
                        plates,
                        asked,
                    })
                })
                .map_err(|e| e.to_string())
                .unwrap()
            };
            let two = || {
                vec![
                    PlateColumns {
                        label: "1_".into(),
                        fx: (1, 1.0),
                        fy: (2, 1.0),
                    },
                    PlateColumns {
                        label: "2_".into(),
                        fx: (3, -1.0),
                        fy: (4, 2.0),
                    },
                ]
            };
            let t = read(None, two());
            assert_eq!(t.choice, (1, "the largest vertical impulse"));
            assert_eq!((t.trial.fx_n[0], t.trial.fy_n[0]), (-3.0, 120.0));
            let names: Vec<&str> = t.trial.extra.iter().map(|c| c.name.as_str()).collect();
            assert_eq!(names, ["fx1", "fy1"]);
            assert_eq!(t.lines[0], 2);
            let t = read(Some(0), two());
            assert_eq!(t.choice, (0, "as requested"));
            assert_eq!((t.trial.fx_n[0], t.trial.fy_n[0]), (5.0, 100.0));
            let t = read(None, two().into_iter().take(1).collect());
            assert_eq!(t.choice, (0, "the only one"));
        }

        #[test]
        fn a_table_checks_its_forces_naming_the_line() {
            // Rule: Table::check_forces refuses a force no plate measures, by its line.
            // Source: by hand: 60 kN at 0.002 s, the 3rd row (line 4), between 0 N rows
            // (above 50 kN; no spike test reaches it first).
            let text =
                rows("time_s,fx_N,fy_N", 12, "").replacen("0.002,12,702", "0.002,12,60000", 1);
            let t = table(&text, b',', 1).map_err(|e| e.to_string()).unwrap();
            let err = t.check_forces().unwrap_err();
            assert!(
                err.to_string().starts_with(
                    "jump07.csv line 4, column fy_N: 60000.0 N at 0.002 s is above 50 kN"
                ),
                "{err}"
            );
            assert!(table(&rows("time_s,fx_N,fy_N", 12, ""), b',', 1)
                .map_err(|e| e.to_string())
                .unwrap()
                .check_forces()
                .is_ok());
        }

        #[test]
        fn a_decimal_comma_is_read_only_where_allowed_and_alone() {
            // Rule: parse_cell reads `12,5` as 12.5 only with decimal commas, and only with
            // one comma and no dot.
            assert_eq!(parse_cell(b" 12,5 ", true), Some(12.5));
            assert_eq!(parse_cell(b"-0,25", true), Some(-0.25));
            assert_eq!(parse_cell(b"12,5", false), None);
            assert_eq!(parse_cell(b"1,2,5", true), None);
            assert_eq!(parse_cell(b"1.2,5", true), None);
            assert_eq!(parse_cell(b"abc", true), None);
            assert_eq!(parse_cell(b" 7.5 ", false), Some(7.5));
        }
    }
}
