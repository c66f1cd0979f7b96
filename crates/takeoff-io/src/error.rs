//! The one error type of this crate, [`IoError`].
//!
//! Every variant names the file it is about and, where it applies, the line (1-based, as a
//! text editor counts) and the column. Its `Display` is one sentence: where, what is wrong,
//! and what to do about it, for example
//! `jump07.csv line 214, column fy_N: "12,5" is not a number; use a dot as the decimal separator`.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::contact::ContactError;

/// Where a problem is: a file and, optionally, a line and a column name.
///
/// Displayed as `jump07.csv line 214, column fy_N`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, as the caller named it.
    pub path: PathBuf,
    /// The line, counted from 1 as a text editor does (the header of a CSV is line 1).
    pub line: Option<u64>,
    /// The column (CSV header name) or key (JSON) the problem is in.
    pub column: Option<String>,
}

impl Location {
    /// A location that is a whole file.
    pub fn file(path: &Path) -> Self {
        Location {
            path: path.to_path_buf(),
            line: None,
            column: None,
        }
    }

    /// A location on one line of a file.
    pub fn line(path: &Path, line: u64) -> Self {
        Location {
            path: path.to_path_buf(),
            line: Some(line),
            column: None,
        }
    }

    /// A location on one line and in one column of a file.
    pub fn cell(path: &Path, line: u64, column: &str) -> Self {
        Location {
            path: path.to_path_buf(),
            line: Some(line),
            column: Some(column.to_string()),
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(line) = self.line {
            write!(f, " line {line}")?;
        }
        if let Some(column) = &self.column {
            if self.line.is_some() {
                write!(f, ",")?;
            }
            write!(f, " column {column}")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong reading or writing takeoff's files.
///
/// Each variant carries where the problem is, what was expected and a `fix`: one sentence
/// telling the user what to do. `Display` joins them into one sentence.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The file could not be opened or read (missing, no permission, a directory, ...).
    #[error("cannot read {}: {source}; check the path and that you may read the file", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },

    /// The path exists but is not a regular file (a folder, a FIFO, a device).
    #[error("{} is {kind}, not a {role}; {fix}", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What the file was to be ("trial file", "sidecar", "manifest").
        role: String,
        /// What it is instead ("a folder", "a FIFO (named pipe)", "a device").
        kind: String,
        /// What to do.
        fix: String,
    },

    /// The file is larger than the reader holds ([`crate::file::FileRole::limit`]).
    #[error("{} is {size}, more than the {limit} a {role} may have; {fix}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What the file is ("trial file", "sidecar", "manifest").
        role: String,
        /// Its size, in words.
        size: String,
        /// The limit, in words.
        limit: String,
        /// What to do.
        fix: String,
    },

    /// The text is not UTF-8 (UTF-16 with or without a byte-order mark, or NUL bytes).
    #[error("{}: the file is saved as {found}, not as UTF-8 text; save it as UTF-8 (in a spreadsheet: Save As, \"CSV UTF-8\"; in an editor: encoding UTF-8)", path.display())]
    Encoding {
        /// The file.
        path: PathBuf,
        /// What it looks like ("UTF-16 (little-endian, with a byte-order mark)").
        found: String,
    },

    /// A force sample no force plate measures: above the plausible ceiling, or a single
    /// sample far above both its neighbours.
    #[error("{at}: {value} N at {time_s} s {problem}; {fix}")]
    ImpossibleForce {
        /// File, line (text files) and column.
        at: Location,
        /// The value, formatted (`1e+30`, `61250`).
        value: String,
        /// Time of the sample, s.
        time_s: f64,
        /// Why no plate measures it.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// The times are not in the unit their column says (milliseconds in `time_s`).
    #[error("{at}: {problem}; {fix}")]
    TimeUnits {
        /// File and column.
        at: Location,
        /// What the times look like.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// A header names a column with an empty name.
    #[error(
        "{at}: the header's column {position} has no name (the header has {}); {fix}",
        shown(found)
    )]
    EmptyColumnName {
        /// File and line of the header.
        at: Location,
        /// The column's position, from 1.
        position: usize,
        /// The header's names.
        found: Vec<String>,
        /// What to do.
        fix: String,
    },

    /// A sidecar key appears twice (JSON keeps the last one silently).
    #[error("{at}: key {key:?} appears twice (first on line {first_line}); remove the duplicate and keep the value you mean (JSON readers silently use the last one)")]
    SidecarDuplicateKey {
        /// Sidecar file and the line of the second occurrence.
        at: Location,
        /// The key.
        key: String,
        /// The line of the first occurrence.
        first_line: u64,
    },

    /// A sidecar value is written as a number JSON does not have (`NaN`, `Infinity`, or one
    /// out of range such as `1e400`).
    #[error("{at}: {text} is not a JSON number{why}; {fix}")]
    SidecarNumber {
        /// Sidecar file and line.
        at: Location,
        /// The text found.
        text: String,
        /// Why, where there is more to say (" (it is beyond the largest number, about 1.8e308)").
        why: String,
        /// What to do.
        fix: String,
    },

    /// A C3D parameter has a value no recording has (`ANALOG:RATE` of 1e-30 Hz).
    #[error("{}: {parameter} {problem}; {fix}", path.display())]
    C3dImplausible {
        /// The file.
        path: PathBuf,
        /// The parameter, `GROUP:NAME`.
        parameter: String,
        /// What is wrong with its value.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// The horizontal force pushes forward in the first half of the contact by far more
    /// than any real stance ([`crate::checks::REVERSED_FX_ERROR_BW`]): the x axis points
    /// against the direction of travel.
    #[error("{}, column fx_N: the horizontal force pushes forward in the first half of the contact (mean {early_mean_n:+.0} N, {early_bw:+.2} body weights) and {late} in the second (mean {late_mean_n:+.0} N), but a take-off brakes first (every real stance tried brakes, by 0.12 body weights or more): the horizontal axis points against the direction of travel; {fix}", path.display(), late = if late_mean_n < early_mean_n { "less so" } else { "more" })]
    ReversedFx {
        /// The file.
        path: PathBuf,
        /// Mean fx over the first half of the contact, N.
        early_mean_n: f64,
        /// Mean fx over the second half, N.
        late_mean_n: f64,
        /// The first half's mean in body weights.
        early_bw: f64,
        /// What to do (negate fx_N; for a C3D file, give the direction of travel).
        fix: String,
    },

    /// The C3D plate chosen carries no load.
    #[error("{}: plate {plate} carries no load (its vertical force stays within {peak_n:.1} N); {fix}", path.display())]
    C3dUnloadedPlate {
        /// The file.
        path: PathBuf,
        /// The plate (1-based).
        plate: usize,
        /// The largest |vertical force| of the plate, N.
        peak_n: f64,
        /// What to do.
        fix: String,
    },

    /// The file could not be written.
    #[error("cannot write {}: {source}; check that the folder exists, that you may write to it and that the disk is not full", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },

    /// An output file exists and the caller did not allow replacing it.
    #[error("{} already exists and was left untouched; ask to overwrite it, or choose another output name", path.display())]
    AlreadyExists {
        /// The existing file.
        path: PathBuf,
    },

    /// The file extension is not one this crate reads.
    #[error("{}: files ending in {extension:?} are not trial files; give a .csv trial (or .tsv, .txt; with a .json sidecar), an OpenSim .mot or .sto file, or a .c3d file", path.display())]
    UnsupportedExtension {
        /// The file.
        path: PathBuf,
        /// Its extension (empty if none).
        extension: String,
    },

    /// The file has no content at all.
    #[error("{} is empty; {fix}", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// What to do.
        fix: String,
    },

    /// The header uses another separator than a comma.
    #[error("{}: the header is separated by {separator:?}, not by commas; save the file as comma-separated values (and with a dot as the decimal separator)", path.display())]
    Separator {
        /// The file.
        path: PathBuf,
        /// The separator found (";" or a tab).
        separator: String,
    },

    /// A required column is not in the header.
    #[error("{}: required column {column} is missing (the header has {}); {fix}", path.display(), shown(found))]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column that is required.
        column: String,
        /// The column names the header has.
        found: Vec<String>,
        /// What to do, with the closest name found if there is one.
        fix: String,
    },

    /// A column name appears twice in the header.
    #[error("{}: column {} appears twice in the header; keep one of them", path.display(), printable(column))]
    DuplicateColumn {
        /// The file.
        path: PathBuf,
        /// The repeated name.
        column: String,
    },

    /// A column is known but not allowed here (for example an unknown manifest column).
    #[error("{}: unknown column {}; {fix}", path.display(), printable(column))]
    UnknownColumn {
        /// The file.
        path: PathBuf,
        /// The unknown column.
        column: String,
        /// What to do, with the closest known name.
        fix: String,
    },

    /// A row has more or fewer cells than the header.
    #[error("{at}: the row has {found} cells but the header has {expected}; {fix}")]
    RaggedRow {
        /// File and line.
        at: Location,
        /// Cells in the header.
        expected: usize,
        /// Cells in this row.
        found: usize,
        /// What to do.
        fix: String,
    },

    /// A cell that must hold a number does not.
    #[error("{at}: {value:?} is not a number; {fix}")]
    NotANumber {
        /// File, line and column.
        at: Location,
        /// The text of the cell.
        value: String,
        /// What to do.
        fix: String,
    },

    /// A cell holds NaN or an infinite value.
    #[error("{at}: {value:?} is not a finite number; fill the gap (for example by interpolating) or cut the file before it")]
    NotFinite {
        /// File, line and column.
        at: Location,
        /// The text of the cell.
        value: String,
    },

    /// The file is not valid CSV or not valid UTF-8.
    #[error("{at}: {message}; save the file as plain UTF-8 comma-separated text")]
    Csv {
        /// File and, where known, line.
        at: Location,
        /// What the CSV parser said.
        message: String,
    },

    /// Time does not increase from one row to the next.
    #[error("{at}: time goes from {previous_s} s to {value_s} s ({what}); {fix}")]
    TimeNotIncreasing {
        /// File, line and column `time_s`.
        at: Location,
        /// Time on the line before.
        previous_s: f64,
        /// Time on this line.
        value_s: f64,
        /// "duplicated" or "goes backwards".
        what: String,
        /// What to do.
        fix: String,
    },

    /// The sampling interval is not uniform.
    #[error("{at}: irregular sampling: the interval before this line is {found_s:.6} s but the file's mean interval is {expected_s:.6} s ({rate_hz:.1} Hz); resample the trial to a uniform rate, or cut out the gap")]
    IrregularSampling {
        /// File, line and column `time_s`.
        at: Location,
        /// The mean interval over the file.
        expected_s: f64,
        /// The interval found before this line.
        found_s: f64,
        /// The mean sampling rate.
        rate_hz: f64,
    },

    /// Too few samples to analyse.
    #[error("{}: only {rows} data rows; a trial needs at least {min} samples (a take-off at 300 Hz has about 40)", path.display())]
    TooFewRows {
        /// The file.
        path: PathBuf,
        /// Rows found.
        rows: usize,
        /// Rows required.
        min: usize,
    },

    /// The forces look like kilonewtons or body weights rather than newtons.
    #[error("{}, column {column}: the peak is {peak}, only {peak_bw:.4} body weights for {mass_kg} kg, so the forces do not look like newtons; {fix}", path.display())]
    ForceUnits {
        /// The file.
        path: PathBuf,
        /// The column checked (`fy_N`).
        column: String,
        /// Its peak value.
        peak: f64,
        /// The peak divided by body weight (m g).
        peak_bw: f64,
        /// The body mass used.
        mass_kg: f64,
        /// What the values probably are and how to convert them.
        fix: String,
    },

    /// The vertical force is negative where a contact should be: the force on the plate,
    /// not on the athlete.
    #[error("{}, column {column}: the vertical force reaches {extreme_n:.0} N ({extreme_bw:.2} body weights for {mass_kg} kg) downwards and at most {peak_n:.0} N upwards, so it is the force on the plate, not on the athlete; negate the column (multiply {column} by -1)", path.display())]
    ForceSign {
        /// The file.
        path: PathBuf,
        /// The column checked (`fy_N`).
        column: String,
        /// Its most negative value, N.
        extreme_n: f64,
        /// That value's magnitude in body weights (m g).
        extreme_bw: f64,
        /// Its largest value, N.
        peak_n: f64,
        /// The body mass used.
        mass_kg: f64,
    },

    /// The JSON sidecar is not valid JSON.
    #[error("{at}: the sidecar is not valid JSON ({message}); fix the syntax, e.g. quote the keys and separate entries with commas")]
    SidecarSyntax {
        /// File and line.
        at: Location,
        /// What the JSON parser said.
        message: String,
    },

    /// The sidecar has a key this crate does not know.
    #[error("{}: unknown key {key:?}; {fix}", path.display())]
    SidecarUnknownKey {
        /// The file.
        path: PathBuf,
        /// The unknown key.
        key: String,
        /// What to do, with the closest known key.
        fix: String,
    },

    /// A sidecar value has the wrong type.
    #[error("{}, key {key}: expected {expected}, found {found}; {fix}", path.display())]
    SidecarType {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// What was expected ("a number in kg").
        expected: String,
        /// What was found (`"72 kg"`).
        found: String,
        /// What to do.
        fix: String,
    },

    /// A metadata value is outside its plausible range.
    #[error("{}, {key} = {value}: {problem}; {fix}", path.display())]
    Implausible {
        /// The file the metadata belongs to.
        path: PathBuf,
        /// The metadata key.
        key: String,
        /// The value, formatted.
        value: String,
        /// What is wrong ("outside 20–200 kg").
        problem: String,
        /// What to do.
        fix: String,
    },

    /// A metadata value given as text, `key=value` ([`crate::TrialMeta::set`]), is malformed.
    #[error("{key}={value}: {problem}; {fix}")]
    InvalidSetting {
        /// The key.
        key: String,
        /// The value text.
        value: String,
        /// What is wrong.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// After all overrides, the touch-down state (body mass, velocity, leg length, angle of
    /// attack) is not complete, so no model can start from it.
    #[error("{}: the touch-down state is incomplete: {} missing; put the values in the sidecar {} or give them with the trial", path.display(), missing.join(", "), sidecar.display())]
    IncompleteTouchdown {
        /// The trial file.
        path: PathBuf,
        /// The metadata keys without a value (`mass_kg`, `touchdown_velocity_m_s`,
        /// `leg_length_m`, `angle_of_attack_deg`).
        missing: Vec<String>,
        /// The sidecar the values can be written to.
        sidecar: PathBuf,
    },

    /// Contact detection failed.
    #[error("{}: {source}", path.display())]
    Contact {
        /// The trial file.
        path: PathBuf,
        /// What went wrong.
        #[source]
        source: ContactError,
    },

    /// A manifest row names a trial file that does not exist.
    #[error("{at}: trial file {} does not exist; correct the path (it is relative to the manifest's folder) or remove the row", file.display())]
    ManifestMissingFile {
        /// Manifest file and line.
        at: Location,
        /// The resolved trial path.
        file: PathBuf,
    },

    /// Two manifest rows have the same trial name.
    #[error("{at}: trial name {trial:?} is already used on line {first_line}; give every row its own trial name")]
    ManifestDuplicate {
        /// Manifest file and line.
        at: Location,
        /// The repeated name.
        trial: String,
        /// Where it was first used.
        first_line: u64,
    },

    /// A manifest cell is invalid (an empty trial name, half a velocity, ...).
    #[error("{at}: {problem}; {fix}")]
    ManifestCell {
        /// Manifest file, line and column.
        at: Location,
        /// What is wrong.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// The C3D file ends before the data its header announces.
    #[error("{}: the C3D file is truncated: {what} needs {expected_bytes} bytes but the file has {found_bytes}; copy or export the file again", path.display())]
    C3dTruncated {
        /// The file.
        path: PathBuf,
        /// Which section is cut.
        what: String,
        /// Bytes needed.
        expected_bytes: u64,
        /// Bytes present.
        found_bytes: u64,
    },

    /// The C3D file is damaged or not a C3D file.
    #[error("{}: not a readable C3D file ({problem}); {fix}", path.display())]
    C3dInvalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
        /// What to do.
        fix: String,
    },

    /// The C3D file has no force plate.
    #[error("{}: the C3D file describes no force plate (FORCE_PLATFORM:USED is 0 or missing); export the trial with its force-plate channels", path.display())]
    C3dNoForcePlate {
        /// The file.
        path: PathBuf,
    },

    /// The requested plate does not exist.
    #[error("{}: plate {plate} was requested but the file has {count} force plates; choose a plate from 1 to {count}", path.display())]
    C3dPlateOutOfRange {
        /// The file.
        path: PathBuf,
        /// The plate asked for (1-based).
        plate: usize,
        /// Plates in the file.
        count: usize,
    },

    /// The plate's type is not supported.
    #[error("{}: plate {plate} is of TYPE {plate_type}, which takeoff does not read (it reads types 1 to 4); {fix}", path.display())]
    C3dUnsupportedPlate {
        /// The file.
        path: PathBuf,
        /// The plate (1-based).
        plate: usize,
        /// Its C3D type number.
        plate_type: u8,
        /// What to do.
        fix: String,
    },

    /// The way a text or OpenSim file is to be read (the column mapping, the sampling rate,
    /// the plate) does not fit the file.
    #[error("{}: {problem}; {fix}", path.display())]
    TextLayout {
        /// The file.
        path: PathBuf,
        /// What does not fit, with the header line where it applies.
        problem: String,
        /// What to do.
        fix: String,
        /// Which reading option the fix is about (for a program to name its own option).
        remedy: LayoutRemedy,
    },
}

/// Which reading option fixes an [`IoError::TextLayout`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutRemedy {
    /// The sampling rate ([`crate::TextOptions::rate_hz`]) is missing or wrong.
    Rate,
    /// The rate is given where the file's times give it: drop it.
    DropRate,
    /// The column mapping ([`crate::TextOptions::columns`]) is missing or wrong.
    Columns,
    /// The plate asked for is not in the file, which has this many.
    Plate(usize),
}

impl IoError {
    /// The file the error is about, if there is one (`InvalidSetting` has none).
    pub fn path(&self) -> Option<&Path> {
        use IoError::*;
        match self {
            Read { path, .. }
            | NotAFile { path, .. }
            | TooLarge { path, .. }
            | Encoding { path, .. }
            | C3dUnloadedPlate { path, .. }
            | C3dImplausible { path, .. }
            | ReversedFx { path, .. }
            | Write { path, .. }
            | AlreadyExists { path }
            | UnsupportedExtension { path, .. }
            | Empty { path, .. }
            | Separator { path, .. }
            | TextLayout { path, .. }
            | MissingColumn { path, .. }
            | DuplicateColumn { path, .. }
            | UnknownColumn { path, .. }
            | TooFewRows { path, .. }
            | ForceUnits { path, .. }
            | ForceSign { path, .. }
            | SidecarUnknownKey { path, .. }
            | SidecarType { path, .. }
            | Implausible { path, .. }
            | IncompleteTouchdown { path, .. }
            | Contact { path, .. }
            | C3dTruncated { path, .. }
            | C3dInvalid { path, .. }
            | C3dNoForcePlate { path }
            | C3dPlateOutOfRange { path, .. }
            | C3dUnsupportedPlate { path, .. } => Some(path),
            RaggedRow { at, .. }
            | NotANumber { at, .. }
            | NotFinite { at, .. }
            | Csv { at, .. }
            | TimeNotIncreasing { at, .. }
            | IrregularSampling { at, .. }
            | SidecarSyntax { at, .. }
            | ImpossibleForce { at, .. }
            | TimeUnits { at, .. }
            | EmptyColumnName { at, .. }
            | SidecarDuplicateKey { at, .. }
            | SidecarNumber { at, .. }
            | ManifestMissingFile { at, .. }
            | ManifestDuplicate { at, .. }
            | ManifestCell { at, .. } => Some(&at.path),
            InvalidSetting { .. } => None,
        }
    }

    /// The 1-based line the error is on, if it is about one line.
    pub fn line(&self) -> Option<u64> {
        use IoError::*;
        match self {
            RaggedRow { at, .. }
            | NotANumber { at, .. }
            | NotFinite { at, .. }
            | Csv { at, .. }
            | TimeNotIncreasing { at, .. }
            | IrregularSampling { at, .. }
            | SidecarSyntax { at, .. }
            | ImpossibleForce { at, .. }
            | TimeUnits { at, .. }
            | EmptyColumnName { at, .. }
            | SidecarDuplicateKey { at, .. }
            | SidecarNumber { at, .. }
            | ManifestMissingFile { at, .. }
            | ManifestDuplicate { at, .. }
            | ManifestCell { at, .. } => at.line,
            _ => None,
        }
    }
}

/// `text` as a message may quote it: control characters (a tab, a NUL byte
/// of a file saved as UTF-16) written as escapes (`\t`, `\u{0}`), so that a
/// message never carries raw bytes of a file to the terminal.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The header's names as a message lists them: [`printable`], comma-separated.
fn shown(names: &[String]) -> String {
    names
        .iter()
        .map(|n| printable(n))
        .collect::<Vec<_>>()
        .join(", ")
}
