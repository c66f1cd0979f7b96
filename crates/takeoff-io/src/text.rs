//! Delimited text as labs export it ([`parse_trial_text`]): comma-, tab- or
//! semicolon-separated, with a decimal comma where commas do not separate cells, and the
//! lab's own column names through a [`ColumnMap`].
//!
//! The cells are split by the `csv` crate (quotes, CRLF, blank lines); what this module adds
//! is what no crate does for us: choosing the separator from the header line, reading
//! `12,5` as 12.5 when the separator is not a comma (the `csv` crate splits cells but does
//! not parse numbers, and Rust's `f64` parser knows only the dot), and finding the mapped
//! columns by name without regard to case.
//!
//! Without a mapping the header must name `time_s`, `fx_N` and `fy_N` (the takeoff CSV,
//! [`crate::trial_csv`]); with one ([`TextOptions::columns`]) any names, units and signs.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::columns::{ColumnMap, TimeUnit};
use crate::error::{IoError, LayoutRemedy};
use crate::suggest::closest;
use crate::trial::Trial;
use crate::trial_csv::{parse_table, resolve_columns, Dialect, PlateColumns, Resolved};

/// The character between the cells of a text file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Delimiter {
    /// `,` (numbers with a decimal dot).
    Comma,
    /// A tab (numbers with a decimal dot or comma).
    Tab,
    /// `;` (numbers with a decimal dot or comma, as European spreadsheets write them).
    Semicolon,
}

impl Delimiter {
    fn byte(self) -> u8 {
        match self {
            Delimiter::Comma => b',',
            Delimiter::Tab => b'\t',
            Delimiter::Semicolon => b';',
        }
    }

    /// The separator of a header line: a tab if there is one outside quotes, else `;` if
    /// there is one, else a comma. (Presence, not counts: units written in header names,
    /// `Fx, N;Fy, N` or `Fx, N<TAB>Fy, N`, must not outvote the separator.)
    ///
    /// ```
    /// use takeoff_io::Delimiter;
    /// assert_eq!(Delimiter::detect("Time\tFx\tFy"), Delimiter::Tab);
    /// assert_eq!(Delimiter::detect("Time, s\tFx, N\tFy, N"), Delimiter::Tab);
    /// assert_eq!(Delimiter::detect("Fx, N;Fy, N;t"), Delimiter::Semicolon);
    /// assert_eq!(Delimiter::detect("\"a;b\",fx_N,fy_N"), Delimiter::Comma);
    /// assert_eq!(Delimiter::detect("time_s,fx_N,fy_N"), Delimiter::Comma);
    /// ```
    pub fn detect(header_line: &str) -> Delimiter {
        let (mut tab, mut semicolon) = (false, false);
        let mut quoted = false;
        for c in header_line.chars() {
            match c {
                '"' => quoted = !quoted,
                '\t' if !quoted => tab = true,
                ';' if !quoted => semicolon = true,
                _ => {}
            }
        }
        if tab {
            Delimiter::Tab
        } else if semicolon {
            Delimiter::Semicolon
        } else {
            Delimiter::Comma
        }
    }
}

impl fmt::Display for Delimiter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Delimiter::Comma => "comma",
            Delimiter::Tab => "tab",
            Delimiter::Semicolon => "semicolon",
        })
    }
}

impl FromStr for Delimiter {
    type Err = String;
    fn from_str(s: &str) -> Result<Delimiter, String> {
        // Trim whitespace but a tab: a tab typed as itself (`$'\t'` in a
        // shell) is the separator, not padding.
        let name = s.trim_matches(|c: char| c.is_whitespace() && c != '\t');
        match name.to_ascii_lowercase().as_str() {
            "comma" | "," => Ok(Delimiter::Comma),
            "tab" | "\\t" | "\t" => Ok(Delimiter::Tab),
            "semicolon" | ";" => Ok(Delimiter::Semicolon),
            _ => Err(format!(
                "{s:?} is not a separator; use comma, tab or semicolon"
            )),
        }
    }
}

/// How to read a text or OpenSim file: the separator, the columns, the sampling rate.
///
/// `Default` detects the separator and expects the takeoff names (`time_s`, `fx_N`,
/// `fy_N`; for OpenSim, `time` and the `ground_force_v*` columns).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TextOptions {
    /// The separator; `None`: detected from the header line ([`Delimiter::detect`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<Delimiter>,
    /// Which columns hold the time and the forces; `None`: the format's own names.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub columns: Option<ColumnMap>,
    /// The sampling rate, Hz: for a time column in frames, or for no time column.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
}

impl TextOptions {
    /// Whether these are the defaults (nothing to record in a result).
    pub fn is_default(&self) -> bool {
        *self == TextOptions::default()
    }

    /// Checks that the rate and the mapping fit each other (before the file is read).
    pub(crate) fn check(&self, path: &Path) -> Result<(), IoError> {
        let err = |problem: String, fix: &str, remedy| IoError::TextLayout {
            path: path.to_path_buf(),
            problem,
            fix: fix.to_string(),
            remedy,
        };
        if let Some(rate) = self.rate_hz {
            if !(rate.is_finite() && rate > 0.0) {
                return Err(err(
                    format!("a sampling rate of {rate} Hz"),
                    "give the rate in Hz as a positive number, e.g. 1000",
                    LayoutRemedy::Rate,
                ));
            }
        }
        let time = self.columns.as_ref().map(|c| c.time.as_ref());
        match (time, self.rate_hz) {
            (None, Some(rate)) => Err(err(
                format!("a sampling rate ({rate} Hz) is given but no column mapping"),
                "the rate is for a time column in frames (time=NAME:frame) or for a file without time (map fx and fy only); give the mapping too, or drop the rate",
                LayoutRemedy::Columns,
            )),
            (Some(Some(t)), None) if t.unit == TimeUnit::Frame => Err(err(
                format!("time={}:frame counts frames, but no sampling rate is given", t.name),
                "give the rate in Hz (frame n is at (n − 1) / rate)",
                LayoutRemedy::Rate,
            )),
            (Some(None), None) => Err(err(
                "the column mapping has no time column and no sampling rate is given".to_string(),
                "name the time column (time=NAME, in s; :ms or :frame for others) or give the rate in Hz",
                LayoutRemedy::Rate,
            )),
            (Some(Some(t)), Some(rate)) if t.unit != TimeUnit::Frame => Err(err(
                format!(
                    "a sampling rate ({rate} Hz) is given but time={} is in {}: the file's times give the rate",
                    t.name,
                    if t.unit == TimeUnit::Milliseconds { "ms" } else { "s" }
                ),
                "drop the rate, or write time=NAME:frame if the column counts frames",
                LayoutRemedy::DropRate,
            )),
            _ => Ok(()),
        }
    }
}

/// The lines of `bytes` up to the first line that is not blank: (its 1-based number, text).
pub(crate) fn first_line(bytes: &[u8]) -> (u64, String) {
    let mut n = 0;
    for line in bytes.split(|b| *b == b'\n') {
        n += 1;
        if !line.iter().all(u8::is_ascii_whitespace) {
            return (n, String::from_utf8_lossy(line).trim_end().to_string());
        }
    }
    (1, String::new())
}

/// The dialect of a table whose header is `header` (on line `header_line`).
pub(crate) fn dialect(options: &TextOptions, header: &str, header_line: u64) -> Dialect {
    let delimiter = options
        .delimiter
        .unwrap_or_else(|| Delimiter::detect(header));
    Dialect {
        delimiter: delimiter.byte(),
        decimal_comma: delimiter != Delimiter::Comma,
        header_line,
    }
}

/// Parses delimited text (`.csv`, `.tsv`, `.txt`) with `options`: the separator detected
/// or given, a decimal comma accepted where the separator is not a comma, the columns by
/// the takeoff names or by [`TextOptions::columns`].
///
/// Errors: those of [`crate::parse_trial_csv`]; with a mapping, a mapped column that is not
/// in the header (the header's names and the closest one), two keys on one column, and a
/// rate that does not fit the mapping ([`IoError::TextLayout`]).
///
/// ```
/// use std::path::Path;
/// use takeoff_io::{parse_trial_text, TextOptions};
/// // A European export: semicolons, decimal commas, frames at 500 Hz, forces in kN.
/// let mut text = String::from("Frame;Fx;Fz\n");
/// for i in 1..=20 {
///     text += &format!("{i};-0,1;{},5\n", i % 3);
/// }
/// let options = TextOptions {
///     columns: Some("time=Frame:frame,fx=Fx:kN,fy=Fz:kN".parse().unwrap()),
///     rate_hz: Some(500.0),
///     ..Default::default()
/// };
/// let trial = parse_trial_text(Path::new("jump.csv"), text.as_bytes(), &options).unwrap();
/// assert_eq!(trial.time_s[1], 0.002);
/// assert_eq!(trial.fx_n[0], -100.0);
/// assert_eq!(trial.fy_n[0], 1500.0);
/// assert_eq!(trial.sample_rate_hz, 500.0);
/// ```
pub fn parse_trial_text(
    path: &Path,
    bytes: &[u8],
    options: &TextOptions,
) -> Result<Trial, IoError> {
    options.check(path)?;
    crate::file::check_not_utf16(path, bytes)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let (header_line, header) = first_line(bytes);
    let dialect = dialect(options, &header, 1);
    // Blank lines before the header are skipped by the csv crate; count them in line numbers.
    let dialect = Dialect {
        header_line,
        ..dialect
    };
    let table = skip_lines(bytes, header_line - 1);
    let table = parse_table(path, bytes, table, dialect, |h| match &options.columns {
        None => resolve_columns(path, h).map(Resolved::takeoff),
        Some(map) => resolve_mapped(path, h, map, options.rate_hz, header_line),
    })?;
    table.check_forces()?;
    let trial = table.trial;
    check_mapped_time(path, &trial, options)?;
    if options.columns.is_none() {
        check_plain_time(path, &trial)?;
    }
    Ok(trial)
}

/// The slowest sampling a force plate is believed to have: a mapped time column whose
/// rate comes out below it is taken for frame numbers read as seconds.
const MIN_PLAUSIBLE_RATE_HZ: f64 = 20.0;

/// With a mapping, the time column must be what the mapping says: frame numbers are whole
/// numbers, and times in s or ms give a force plate's rate (not 1 Hz, as frame numbers read
/// as seconds would).
pub(crate) fn check_mapped_time(
    path: &Path,
    trial: &Trial,
    options: &TextOptions,
) -> Result<(), IoError> {
    let Some(time) = options.columns.as_ref().and_then(|c| c.time.as_ref()) else {
        return Ok(());
    };
    let err = |problem: String, fix: String| IoError::TextLayout {
        path: path.to_path_buf(),
        problem,
        fix,
        remedy: LayoutRemedy::Columns,
    };
    match (time.unit, options.rate_hz) {
        (TimeUnit::Frame, Some(rate)) => {
            if let Some(t) = trial.time_s.iter().find(|t| {
                let frame = *t * rate + 1.0;
                (frame - frame.round()).abs() > 1e-6
            }) {
                return Err(err(
                    format!(
                        "time={}:frame, but the column holds {} (not a frame number)",
                        time.name,
                        ((t * rate + 1.0) * 1e6).round() / 1e6
                    ),
                    format!(
                        "if it is in seconds, write time={} and drop the rate",
                        time.name
                    ),
                ));
            }
        }
        (TimeUnit::Seconds | TimeUnit::Milliseconds, _)
            if trial.sample_rate_hz < MIN_PLAUSIBLE_RATE_HZ =>
        {
            let unit = if time.unit == TimeUnit::Seconds {
                "s"
            } else {
                "ms"
            };
            return Err(err(
                format!(
                    "the times in {} step by {} {unit} ({:.3} Hz), too slow for a force plate",
                    time.name,
                    if time.unit == TimeUnit::Seconds {
                        1.0 / trial.sample_rate_hz
                    } else {
                        1000.0 / trial.sample_rate_hz
                    },
                    trial.sample_rate_hz
                ),
                format!(
                    "if they are frame numbers, write time={}:frame and give the rate",
                    time.name
                ),
            ));
        }
        _ => {}
    }
    Ok(())
}

/// Without a mapping the times are in `time_s` (or `time_ms`, converted): times that step
/// too slowly for a force plate (below 20 Hz) are milliseconds written as seconds, as a
/// `time_ms` column renamed to `time_s` gives.
fn check_plain_time(path: &Path, trial: &Trial) -> Result<(), IoError> {
    if trial.sample_rate_hz >= MIN_PLAUSIBLE_RATE_HZ {
        return Ok(());
    }
    Err(IoError::TimeUnits {
        at: crate::error::Location {
            path: path.to_path_buf(),
            line: None,
            column: Some(crate::trial::TIME_COLUMN.to_string()),
        },
        problem: format!(
            "the times step by {} s ({:.3} Hz), too slow for a force plate: the times look like milliseconds",
            1.0 / trial.sample_rate_hz,
            trial.sample_rate_hz
        ),
        fix: format!(
            "divide the times by 1000, or name the column {} (read in milliseconds)",
            crate::trial_csv::TIME_MS_COLUMN
        ),
    })
}

/// `bytes` after its first `n` lines.
pub(crate) fn skip_lines(bytes: &[u8], n: u64) -> &[u8] {
    let mut rest = bytes;
    for _ in 0..n {
        match rest.iter().position(|b| *b == b'\n') {
            Some(i) => rest = &rest[i + 1..],
            None => return &rest[rest.len()..],
        }
    }
    rest
}

/// The index of `name` in `header`, without regard to case or surrounding spaces.
pub(crate) fn find_column(header: &[String], name: &str) -> Option<usize> {
    let name = name.trim();
    header
        .iter()
        .position(|h| h == name)
        .or_else(|| header.iter().position(|h| h.eq_ignore_ascii_case(name)))
}

/// The error for a mapped column `name` (key `key`) that is not in the header.
pub(crate) fn mapped_missing(
    path: &Path,
    header: &[String],
    key: &str,
    name: &str,
    header_line: u64,
) -> IoError {
    let fix = match closest(name, header.iter().map(String::as_str)) {
        Some(c) => format!("did you mean {c:?}? write {key}={c} in the column mapping"),
        None => format!("write {key}= and one of the header's names in the column mapping"),
    };
    IoError::TextLayout {
        path: path.to_path_buf(),
        problem: format!(
            "the column mapping's {key}={name} names no column of the header (line {header_line}: {})",
            crate::error::printable(&header.join(", "))
        ),
        fix,
        remedy: LayoutRemedy::Columns,
    }
}

/// The columns of `map` in `header`.
pub(crate) fn resolve_mapped(
    path: &Path,
    header: &[String],
    map: &ColumnMap,
    rate_hz: Option<f64>,
    header_line: u64,
) -> Result<Resolved, IoError> {
    let find = |key: &str, name: &str| {
        find_column(header, name)
            .ok_or_else(|| mapped_missing(path, header, key, name, header_line))
    };
    let time = match &map.time {
        Some(t) => Some((find("time", &t.name)?, t.unit)),
        None => None,
    };
    let fx = find("fx", &map.fx.name)?;
    let fy = find("fy", &map.fy.name)?;
    let keys = [
        ("time", time.map(|t| t.0)),
        ("fx", Some(fx)),
        ("fy", Some(fy)),
    ];
    for (a, (ka, ia)) in keys.iter().enumerate() {
        for (kb, ib) in &keys[a + 1..] {
            if ia.is_some() && ia == ib {
                return Err(IoError::TextLayout {
                    path: path.to_path_buf(),
                    problem: format!(
                        "the column mapping reads column {} as both {ka} and {kb}",
                        header[ia.unwrap_or(0)]
                    ),
                    fix: "map each of time, fx and fy to a column of its own".to_string(),
                    remedy: LayoutRemedy::Columns,
                });
            }
        }
    }
    Ok(Resolved {
        time,
        rate_hz,
        plates: vec![PlateColumns {
            label: String::new(),
            fx: (fx, map.fx.scale()),
            fy: (fy, map.fy.scale()),
        }],
        asked: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_default_options_are_default() {
        // A document leaves the text options out only when none was given.
        assert!(TextOptions::default().is_default());
        let rate = TextOptions {
            rate_hz: Some(300.0),
            ..TextOptions::default()
        };
        assert!(!rate.is_default());
    }

    fn p() -> &'static Path {
        Path::new("lab.txt")
    }

    /// 20 rows at 1 kHz of a known signal, written with `sep` and decimal `dec`.
    fn table(header: &[&str], sep: &str, dec: char, eol: &str) -> String {
        let mut s = header.join(sep) + eol;
        for i in 0..20 {
            let t = i as f64 / 1000.0;
            let row = [t, -12.5 + i as f64, 700.25 + 3.0 * i as f64];
            let cells: Vec<String> = row
                .iter()
                .map(|v| format!("{v}").replace('.', &dec.to_string()))
                .collect();
            s += &(cells.join(sep) + eol);
        }
        s
    }

    fn read(text: &str, options: &TextOptions) -> Result<Trial, IoError> {
        parse_trial_text(p(), text.as_bytes(), options)
    }

    fn mapped(columns: &str, rate: Option<f64>) -> TextOptions {
        TextOptions {
            columns: Some(columns.parse().unwrap()),
            rate_hz: rate,
            ..Default::default()
        }
    }

    #[test]
    fn every_separator_and_decimal_gives_the_same_forces() {
        let names = ["time_s", "fx_N", "fy_N"];
        let reference = read(&table(&names, ",", '.', "\n"), &TextOptions::default()).unwrap();
        assert_eq!(reference.fx_n[0], -12.5);
        assert_eq!(reference.fy_n[19], 757.25);
        for (sep, dec, eol) in [
            ("\t", '.', "\n"),
            ("\t", ',', "\r\n"),
            (";", ',', "\n"),
            (";", '.', "\r\n"),
            (",", '.', "\r\n"),
        ] {
            let t = read(&table(&names, sep, dec, eol), &TextOptions::default()).unwrap();
            assert_eq!(t.time_s, reference.time_s, "{sep:?} {dec}");
            assert_eq!(t.fx_n, reference.fx_n, "{sep:?} {dec}");
            assert_eq!(t.fy_n, reference.fy_n, "{sep:?} {dec}");
        }
    }

    #[test]
    fn bom_blank_lines_quoted_headers_and_a_trailing_separator() {
        let text = "\u{feff}\n\"time_s\";\"fx_N\";\"fy_N\";\r\n".to_string()
            + &(0..12)
                .map(|i| format!("0,{:03};-3,5;701,25;\r\n\r\n", i))
                .collect::<String>();
        let t = read(&text, &TextOptions::default()).unwrap();
        assert_eq!(t.len(), 12);
        assert_eq!(t.fx_n[3], -3.5);
        assert_eq!(t.fy_n[11], 701.25);
        assert!(t.extra.is_empty(), "the trailing separator is no column");
        assert!((t.sample_rate_hz - 1000.0).abs() < 1e-6);
    }

    #[test]
    fn a_chosen_separator_is_used() {
        let text = table(&["time_s", "fx_N", "fy_N"], ";", '.', "\n");
        let options = TextOptions {
            delimiter: Some(Delimiter::Comma),
            ..Default::default()
        };
        let err = read(&text, &options).unwrap_err();
        assert!(matches!(err, IoError::Separator { .. }), "{err}");
        let options = TextOptions {
            delimiter: Some(Delimiter::Semicolon),
            ..Default::default()
        };
        assert_eq!(read(&text, &options).unwrap().len(), 20);
        assert_eq!("tab".parse::<Delimiter>(), Ok(Delimiter::Tab));
        assert_eq!(";".parse::<Delimiter>(), Ok(Delimiter::Semicolon));
        assert!("pipe".parse::<Delimiter>().is_err());
    }

    #[test]
    fn a_non_numeric_cell_names_its_line_and_column() {
        // Line 1 is the header, so the row at index 7 is line 9.
        let text = table(&["Time", "Fx", "Fz"], "\t", ',', "\n").replacen("\t709,25", "\tn/a", 1);
        let err = read(&text, &mapped("time=Time,fx=Fx,fy=Fz", None)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "lab.txt line 5, column Fz: \"n/a\" is not a number; write a plain number, for example 812.5"
        );
        // Two commas are no decimal comma.
        let text =
            table(&["time_s", "fx_N", "fy_N"], ";", ',', "\n").replacen("-11,5", "-1,1,5", 1);
        let err = read(&text, &TextOptions::default()).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("lab.txt line 3, column fx_N: \"-1,1,5\" is not a number"),
            "{err}"
        );
    }

    #[test]
    fn a_mapping_reads_any_names_units_and_signs() {
        let text = table(&["Zeit [ms]", "Fx", "FZ"], ";", ',', "\n").replace(";0,0", ";0");
        // The times are in ms: 0, 0.001, ... ms read as ms give 1 MHz.
        // (Fz as kN would be 700 kN, which no plate measures: read as N × 2 here.)
        let t = read(&text, &mapped("time=zeit [MS]:ms,fx=-fx,fy=Fz*2", None)).unwrap();
        assert_eq!(t.fx_n[0], 12.5);
        assert_eq!(t.fy_n[0], 1400.5);
        let err = read(&text, &mapped("time=zeit [MS]:ms,fx=-fx,fy=Fz:kN", None)).unwrap_err();
        assert!(
            err.to_string().starts_with(
                "lab.txt line 2, column fy_N: 700250.0 N at 0 s is above 50 kN: no force plate measures that"
            ),
            "{err}"
        );
        assert!(
            (t.sample_rate_hz - 1e6).abs() < 1e-3,
            "{}",
            t.sample_rate_hz
        );
        // Frames at 300 Hz: frame n at (n − 1)/300.
        let frames: String = std::iter::once("Time\tFx\tFy\n".to_string())
            .chain((1..=15).map(|i| format!("{i}\t{}\t{}\n", i, 10 * i)))
            .collect();
        let t = read(&frames, &mapped("time=Time:frame,fx=Fx,fy=Fy", Some(300.0))).unwrap();
        assert_eq!(t.time_s[0], 0.0);
        assert_eq!(t.time_s[3], 3.0 / 300.0);
        assert_eq!(t.sample_rate_hz, 300.0);
        assert_eq!(t.fy_n[2], 30.0);
        // No time column: sample i at i / rate; the unmapped Time column is an extra channel.
        let t = read(&frames, &mapped("fx=Fx,fy=Fy*0.5", Some(250.0))).unwrap();
        assert_eq!(t.time_s[4], 4.0 / 250.0);
        assert_eq!(t.fy_n[2], 15.0);
        assert_eq!(t.extra[0].name, "Time");
    }

    #[test]
    fn a_missing_mapped_column_lists_the_header_and_the_closest() {
        let text = table(&["Time", "Fx", "Fy", "Fz"], "\t", '.', "\n");
        let err = read(&text, &mapped("time=Time,fx=Fx,fy=Fy1", None)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "lab.txt: the column mapping's fy=Fy1 names no column of the header (line 1: Time, Fx, Fy, Fz); did you mean \"Fy\"? write fy=Fy in the column mapping"
        );
        let err = read(&text, &mapped("time=Time,fx=Fx,fy=vertical", None)).unwrap_err();
        assert!(err.to_string().ends_with("(line 1: Time, Fx, Fy, Fz); write fy= and one of the header's names in the column mapping"), "{err}");
        let err = read(&text, &mapped("time=Time,fx=Fx,fy=Fx", None)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "lab.txt: the column mapping reads column Fx as both fx and fy; map each of time, fx and fy to a column of its own"
        );
        // Without a mapping the takeoff names are required, as in a CSV.
        let err = read(&text, &TextOptions::default()).unwrap_err();
        assert!(matches!(err, IoError::MissingColumn { .. }), "{err}");
    }

    #[test]
    fn the_rate_must_fit_the_mapping() {
        let text = table(&["Time", "Fx", "Fy"], "\t", '.', "\n");
        let cases = [
            (mapped("time=Time:frame,fx=Fx,fy=Fy", None), "lab.txt: time=Time:frame counts frames, but no sampling rate is given; give the rate in Hz (frame n is at (n − 1) / rate)"),
            (mapped("fx=Fx,fy=Fy", None), "lab.txt: the column mapping has no time column and no sampling rate is given; name the time column (time=NAME, in s; :ms or :frame for others) or give the rate in Hz"),
            (mapped("time=Time,fx=Fx,fy=Fy", Some(300.0)), "lab.txt: a sampling rate (300 Hz) is given but time=Time is in s: the file's times give the rate; drop the rate, or write time=NAME:frame if the column counts frames"),
            (mapped("time=Time:frame,fx=Fx,fy=Fy", Some(-3.0)), "lab.txt: a sampling rate of -3 Hz; give the rate in Hz as a positive number, e.g. 1000"),
            (TextOptions { rate_hz: Some(300.0), ..Default::default() }, "lab.txt: a sampling rate (300 Hz) is given but no column mapping; the rate is for a time column in frames (time=NAME:frame) or for a file without time (map fx and fy only); give the mapping too, or drop the rate"),
        ];
        for (options, expected) in cases {
            assert_eq!(read(&text, &options).unwrap_err().to_string(), expected);
        }
    }

    #[test]
    fn a_time_column_that_is_not_what_the_mapping_says() {
        let frames: String = std::iter::once("Time\tFx\tFy\n".to_string())
            .chain((1..=15).map(|i| format!("{i}\t1\t{}\n", 10 * i)))
            .collect();
        let err = read(&frames, &mapped("time=Time,fx=Fx,fy=Fy", None)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "lab.txt: the times in Time step by 1 s (1.000 Hz), too slow for a force plate; if they are frame numbers, write time=Time:frame and give the rate"
        );
        let seconds = table(&["Time", "Fx", "Fy"], "\t", '.', "\n");
        let err = read(
            &seconds,
            &mapped("time=Time:frame,fx=Fx,fy=Fy", Some(1000.0)),
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "lab.txt: time=Time:frame, but the column holds 0.001 (not a frame number); if it is in seconds, write time=Time and drop the rate"
        );
    }

    #[test]
    fn options_round_trip_through_json() {
        let o = TextOptions {
            delimiter: Some(Delimiter::Semicolon),
            columns: Some("time=Time:frame,fx=-Fx,fy=Fy".parse().unwrap()),
            rate_hz: Some(300.0),
        };
        let json = serde_json::to_string(&o).unwrap();
        assert_eq!(
            json,
            r#"{"delimiter":"semicolon","columns":"time=Time:frame,fx=-Fx,fy=Fy","rate_hz":300.0}"#
        );
        assert_eq!(serde_json::from_str::<TextOptions>(&json).unwrap(), o);
        assert_eq!(
            serde_json::to_string(&TextOptions::default()).unwrap(),
            "{}"
        );
    }

    #[test]
    fn separators_are_named_in_words_or_by_the_character() {
        for (text, d) in [
            ("comma", Delimiter::Comma),
            (",", Delimiter::Comma),
            (" Comma ", Delimiter::Comma),
            ("tab", Delimiter::Tab),
            ("\\t", Delimiter::Tab),
            ("\t", Delimiter::Tab),
            ("semicolon", Delimiter::Semicolon),
            (";", Delimiter::Semicolon),
        ] {
            assert_eq!(text.parse::<Delimiter>(), Ok(d), "{text:?}");
        }
        let err = "pipe".parse::<Delimiter>().unwrap_err();
        assert_eq!(
            err,
            "\"pipe\" is not a separator; use comma, tab or semicolon"
        );
    }

    #[test]
    fn a_tab_inside_quotes_is_not_the_separator() {
        // Rule: the separator is a tab only if a tab stands outside quotes.
        // Source: by hand: in `"Fx\tN";Fy;t` the only tab is inside the quoted name, the
        // semicolons are outside: semicolon. In `"a\tb",fx_N,fy_N` neither a tab nor a
        // semicolon is outside quotes: comma.
        assert_eq!(
            Delimiter::detect("\"Fx\tN\";Fy;t"),
            Delimiter::Semicolon,
            "a quoted tab is part of a name, not the separator"
        );
        assert_eq!(
            Delimiter::detect("\"a\tb\",fx_N,fy_N"),
            Delimiter::Comma,
            "a quoted tab is part of a name, not the separator"
        );
    }

    #[test]
    fn a_mapped_time_column_at_exactly_20_hz_is_a_force_plate_rate() {
        // Rule: mapped times in s or ms are refused as frame numbers only when their rate
        // is below MIN_PLAUSIBLE_RATE_HZ (20 Hz); 20 Hz itself is accepted.
        // Source: by hand: 21 rows at 0, 0.05, …, 1 s span 1 s in 20 steps: the mean step
        // is 1 / 20 = 0.05 s and the rate 1 / 0.05 = 20 Hz (20.0 in f64, asserted); at
        // 0.0625 s steps (exact in binary) the rate is 16 Hz, below 20: refused.
        let rows = |step: f64| -> String {
            std::iter::once("Time\tFx\tFy\n".to_string())
                .chain((0..=20).map(|k| format!("{}\t1\t{}\n", k as f64 * step, 700 + k)))
                .collect()
        };
        let options = mapped("time=Time,fx=Fx,fy=Fy", None);
        let t = read(&rows(0.05), &options)
            .expect("times 0.05 s apart are 20 Hz, the slowest force-plate rate: accepted");
        assert_eq!(t.sample_rate_hz, 20.0, "1 s over 20 steps is 20 Hz");
        let err = read(&rows(0.0625), &options).unwrap_err().to_string();
        assert!(
            err.contains("(16.000 Hz), too slow for a force plate"),
            "16 Hz is below 20 Hz: refused as frame numbers read as seconds: {err}"
        );
    }

    /// Each arm and boundary of the separator, the options and the time checks.
    mod arms {
        use super::*;

        #[test]
        fn separators_are_named_in_words() {
            assert_eq!(Delimiter::Comma.to_string(), "comma");
            assert_eq!(Delimiter::Tab.to_string(), "tab");
            assert_eq!(Delimiter::Semicolon.to_string(), "semicolon");
        }

        #[test]
        fn a_quoted_semicolon_is_no_separator_and_a_tab_outranks_a_semicolon() {
            // Rule: a semicolon counts only outside quotes; a tab anywhere outside quotes
            // makes the separator a tab, even with semicolons.
            assert_eq!(Delimiter::detect("\"a;b\",fx_N,fy_N"), Delimiter::Comma);
            assert_eq!(Delimiter::detect("\"a;b\";fx_N"), Delimiter::Semicolon);
            assert_eq!(Delimiter::detect("a;b\tc"), Delimiter::Tab);
            assert_eq!(Delimiter::detect("\"a\";\"b\""), Delimiter::Semicolon);
        }

        #[test]
        fn a_rate_of_zero_or_infinity_is_refused() {
            // Rule: the rate must be finite and above 0.
            let text = table(&["Time", "Fx", "Fy"], "\t", '.', "\n");
            for (rate, words) in [(0.0, "0"), (f64::INFINITY, "inf"), (f64::NAN, "NaN")] {
                let err =
                    read(&text, &mapped("time=Time:frame,fx=Fx,fy=Fy", Some(rate))).unwrap_err();
                assert_eq!(
                    err.to_string(),
                    format!("lab.txt: a sampling rate of {words} Hz; give the rate in Hz as a positive number, e.g. 1000")
                );
            }
        }

        #[test]
        fn a_rate_with_a_time_column_in_ms_names_the_unit() {
            let text = table(&["Time", "Fx", "Fy"], "\t", '.', "\n");
            let err = read(&text, &mapped("time=Time:ms,fx=Fx,fy=Fy", Some(300.0))).unwrap_err();
            assert_eq!(
                err.to_string(),
                "lab.txt: a sampling rate (300 Hz) is given but time=Time is in ms: the file's times give the rate; drop the rate, or write time=NAME:frame if the column counts frames"
            );
        }

        #[test]
        fn blank_lines_before_the_header_count_in_the_line_numbers() {
            // Rule: line numbers are the file's, blank lines before the header included.
            // Source: by hand: without them the row at index 3 is line 5 (the test
            // `a_non_numeric_cell_names_its_line_and_column`); after two blank lines it is
            // line 7.
            let text = "\n  \n".to_string()
                + &table(&["Time", "Fx", "Fz"], "\t", ',', "\n").replacen("\t709,25", "\tn/a", 1);
            let err = read(&text, &mapped("time=Time,fx=Fx,fy=Fz", None)).unwrap_err();
            assert_eq!(
                err.to_string(),
                "lab.txt line 7, column Fz: \"n/a\" is not a number; write a plain number, for example 812.5"
            );
            let t = read(
                &text.replacen("\tn/a", "\t709,25", 1),
                &mapped("time=Time,fx=Fx,fy=Fz", None),
            )
            .unwrap();
            assert_eq!((t.len(), t.fy_n[3]), (20, 709.25));
        }

        #[test]
        fn plain_times_in_milliseconds_are_refused_as_too_slow() {
            // Rule: without a mapping, times stepping slower than 20 Hz are milliseconds
            // written as seconds; 20 Hz itself is a plate's rate.
            // Source: by hand: times 0, 1, 2, … "s" step by 1 s (1 Hz); 0, 0.05, … step by
            // 0.05 s: 1 / 0.05 = 20 Hz.
            let rows = |step: f64| -> String {
                std::iter::once("time_s,fx_N,fy_N\n".to_string())
                    .chain((0..=20).map(|k| format!("{},1,{}\n", k as f64 * step, 700 + k)))
                    .collect()
            };
            let err = read(&rows(1.0), &TextOptions::default()).unwrap_err();
            assert!(matches!(err, IoError::TimeUnits { .. }), "{err}");
            assert_eq!(
                err.to_string(),
                "lab.txt column time_s: the times step by 1 s (1.000 Hz), too slow for a force plate: the times look like milliseconds; divide the times by 1000, or name the column time_ms (read in milliseconds)"
            );
            let t = read(&rows(0.05), &TextOptions::default()).unwrap();
            assert_eq!(t.sample_rate_hz, 20.0);
        }

        #[test]
        fn mapped_times_in_ms_that_step_too_slowly_are_named_in_ms() {
            // Rule: a mapped time column in ms below 20 Hz is taken for frame numbers; the
            // step is given in ms.
            // Source: by hand: 0, 100, 200, … ms step by 100 ms: 10 Hz.
            let text: String = std::iter::once("T\tFx\tFy\n".to_string())
                .chain((0..15).map(|k| format!("{}\t1\t{}\n", 100 * k, 700 + k)))
                .collect();
            let err = read(&text, &mapped("time=T:ms,fx=Fx,fy=Fy", None)).unwrap_err();
            assert_eq!(
                err.to_string(),
                "lab.txt: the times in T step by 100 ms (10.000 Hz), too slow for a force plate; if they are frame numbers, write time=T:frame and give the rate"
            );
        }

        #[test]
        fn the_first_line_is_the_first_that_is_not_blank() {
            // Rule: (its number from 1, its text without the line end).
            assert_eq!(
                first_line(b"\n  \r\nTime\tFx\r\nx"),
                (3, "Time\tFx".to_string())
            );
            assert_eq!(first_line(b"a;b\n"), (1, "a;b".to_string()));
            assert_eq!(first_line(b"\n\n"), (1, String::new()));
            assert_eq!(first_line(b""), (1, String::new()));
        }

        #[test]
        fn skipping_lines_keeps_what_follows_them() {
            assert_eq!(skip_lines(b"a\nb\nc", 0), b"a\nb\nc");
            assert_eq!(skip_lines(b"a\nb\nc", 1), b"b\nc");
            assert_eq!(skip_lines(b"\n\nc", 2), b"c");
            assert_eq!(skip_lines(b"a\nb", 5), b"");
        }

        #[test]
        fn a_column_is_found_by_its_exact_name_first_then_by_any_case() {
            let header: Vec<String> = ["fx", "FX", "Time"].map(String::from).to_vec();
            assert_eq!(find_column(&header, "FX"), Some(1));
            assert_eq!(find_column(&header, " fx "), Some(0));
            assert_eq!(find_column(&header, "TIME"), Some(2));
            assert_eq!(find_column(&header, "fy"), None);
        }

        #[test]
        fn the_dialect_is_the_given_separator_or_the_detected_one() {
            // Rule: a decimal comma wherever the separator is not a comma.
            let d = dialect(&TextOptions::default(), "a;b", 4);
            assert_eq!(
                (d.delimiter, d.decimal_comma, d.header_line),
                (b';', true, 4)
            );
            let d = dialect(&TextOptions::default(), "a,b", 1);
            assert_eq!((d.delimiter, d.decimal_comma), (b',', false));
            let given = TextOptions {
                delimiter: Some(Delimiter::Tab),
                ..Default::default()
            };
            let d = dialect(&given, "a;b", 1);
            assert_eq!((d.delimiter, d.decimal_comma), (b'\t', true));
        }
    }
}
