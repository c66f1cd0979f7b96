//! Squad manifests: one CSV row per jump, naming the trial file and (optionally) its
//! metadata.
//!
//! ```text
//! trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg
//! anna-1,anna/jump1.csv,61.5,9.1,-0.35,0.98,62
//! anna-2,anna/jump2.c3d,61.5,,,,
//! ```
//!
//! `trial` and `file` are required; file paths are relative to the manifest's folder. The
//! metadata columns are optional and their cells may be empty: a filled cell overrides the
//! trial's sidecar, an empty one falls back to it. `athlete` and `jump_distance_m` columns
//! are also allowed. `vx_m_s` and `vy_m_s` (the touch-down velocity) go together.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{IoError, Location};
use crate::meta::{number_fix, TrialMeta};
use crate::read::{read_trial, LoadedTrial, ReadOptions};
use crate::suggest::closest;

/// Columns a manifest must have.
pub const MANIFEST_REQUIRED: [&str; 2] = ["trial", "file"];
/// Every column a manifest may have.
pub const MANIFEST_COLUMNS: [&str; 9] = [
    "trial",
    "file",
    "mass_kg",
    "vx_m_s",
    "vy_m_s",
    "leg_length_m",
    "angle_of_attack_deg",
    "athlete",
    "jump_distance_m",
];

/// One row of a manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestRow {
    /// Line of the row in the manifest (1-based; the header is line 1).
    pub line: u64,
    /// Trial name, unique in the manifest.
    pub trial: String,
    /// The trial file, resolved against the manifest's folder.
    pub file: PathBuf,
    /// The row's metadata; only the filled cells are `Some`. `trial` is always set.
    pub overrides: TrialMeta,
}

impl ManifestRow {
    /// The options to read this row's trial with: `base`'s, with the row's metadata over
    /// the sidecar's and under `base`'s own overrides (values given for the run win).
    pub fn read_options(&self, base: &ReadOptions) -> ReadOptions {
        let mut options = base.clone();
        options.overrides.meta = self.overrides.merged(&base.overrides.meta);
        options
    }

    /// Reads the row's trial ([`read_trial`]) with the row's metadata over its sidecar's
    /// ([`ManifestRow::read_options`]).
    pub fn read(&self, base: &ReadOptions) -> Result<LoadedTrial, IoError> {
        read_trial(&self.file, &self.read_options(base))
    }
}

/// A squad manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The manifest file.
    pub path: PathBuf,
    /// Its rows, in file order.
    pub rows: Vec<ManifestRow>,
}

/// Reads a manifest and checks that every trial file exists.
///
/// Errors: a missing or misnamed column (with the closest name), an unknown column, a
/// duplicate trial name (with the line of the first use), an empty trial or file cell, a
/// metadata cell that is not a number, half a velocity, and a file that does not exist
/// (with the row's line).
pub fn read_manifest(path: &Path) -> Result<Manifest, IoError> {
    let bytes = crate::file::read_input(path, crate::file::FileRole::Manifest)?;
    let manifest = parse_manifest(path, &bytes)?;
    for row in &manifest.rows {
        let Some(found) = crate::file::exists(&row.file) else {
            return Err(IoError::ManifestMissingFile {
                at: Location::line(path, row.line),
                file: row.file.clone(),
            });
        };
        if let Some(kind) = crate::file::not_a_file_kind(&found) {
            let fix = if kind == "a folder" {
                "name the trial file inside the folder (the path is relative to the manifest's folder), or remove the row"
            } else {
                "save the trial to a regular file and name that, or remove the row"
            };
            return Err(IoError::ManifestCell {
                at: Location::cell(path, row.line, "file"),
                problem: format!("{} is {kind}, not a trial file", row.file.display()),
                fix: fix.to_string(),
            });
        }
    }
    Ok(manifest)
}

/// Parses manifest bytes and resolves the file paths against `path`'s folder, without
/// touching the file system.
pub fn parse_manifest(path: &Path, bytes: &[u8]) -> Result<Manifest, IoError> {
    crate::file::check_not_utf16(path, bytes)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(IoError::Empty {
            path: path.to_path_buf(),
            fix: format!(
                "write a header line {} and one row per jump",
                MANIFEST_COLUMNS[..7].join(",")
            ),
        });
    }
    let base = path.parent().unwrap_or(Path::new(""));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let csv_err = |e: csv::Error| IoError::Csv {
        at: Location {
            path: path.to_path_buf(),
            line: e.position().map(|p| p.line()),
            column: None,
        },
        message: e.to_string(),
    };
    let header: Vec<String> = reader
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(str::to_string)
        .collect();
    for (i, h) in header.iter().enumerate() {
        if header[..i].contains(h) {
            return Err(IoError::DuplicateColumn {
                path: path.to_path_buf(),
                column: h.clone(),
            });
        }
    }
    for required in MANIFEST_REQUIRED {
        if !header.iter().any(|h| h == required) {
            let near = header
                .iter()
                .filter(|h| !MANIFEST_COLUMNS.contains(&h.as_str()))
                .find(|h| closest(h, [required]).is_some());
            return Err(IoError::MissingColumn {
                path: path.to_path_buf(),
                column: required.to_string(),
                found: header.clone(),
                fix: match near {
                    Some(h) => format!("rename column {h:?} to {required}"),
                    None => format!("add a column {required}"),
                },
            });
        }
    }
    for h in &header {
        if !MANIFEST_COLUMNS.contains(&h.as_str()) {
            let fix = match closest(h, MANIFEST_COLUMNS) {
                Some(k) => format!(
                    "did you mean {k}? (a manifest may have {})",
                    MANIFEST_COLUMNS.join(", ")
                ),
                None => format!("a manifest may have {}", MANIFEST_COLUMNS.join(", ")),
            };
            return Err(IoError::UnknownColumn {
                path: path.to_path_buf(),
                column: h.clone(),
                fix,
            });
        }
    }
    let col = |name: &str| header.iter().position(|h| h == name);
    let mut rows = Vec::new();
    let mut seen: HashMap<String, u64> = HashMap::new();
    for record in reader.records() {
        let record = record.map_err(csv_err)?;
        let line = record.position().map_or(0, |p| p.line());
        if record.iter().all(str::is_empty) {
            continue;
        }
        if record.len() != header.len() {
            return Err(IoError::RaggedRow {
                at: Location::line(path, line),
                expected: header.len(),
                found: record.len(),
                fix: "give every row one cell per header column (empty cells are allowed)"
                    .to_string(),
            });
        }
        let cell = |name: &str| col(name).and_then(|i| record.get(i)).unwrap_or("");
        let number = |name: &str| -> Result<Option<f64>, IoError> {
            let text = cell(name);
            if text.is_empty() {
                return Ok(None);
            }
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(IoError::NotANumber {
                    at: Location::cell(path, line, name),
                    value: text.to_string(),
                    fix: number_fix(text).to_string(),
                }),
            }
        };
        let required = |name: &str, what: &str| -> Result<String, IoError> {
            let text = cell(name);
            if text.is_empty() {
                return Err(IoError::ManifestCell {
                    at: Location::cell(path, line, name),
                    problem: format!("the {what} is empty"),
                    fix: format!("give every row a {what}"),
                });
            }
            Ok(text.to_string())
        };
        let trial = required("trial", "trial name")?;
        let file = required("file", "trial file")?;
        if let Some(&first_line) = seen.get(&trial) {
            return Err(IoError::ManifestDuplicate {
                at: Location::cell(path, line, "trial"),
                trial,
                first_line,
            });
        }
        seen.insert(trial.clone(), line);
        let velocity = match (number("vx_m_s")?, number("vy_m_s")?) {
            (Some(vx), Some(vy)) => Some([vx, vy]),
            (None, None) => None,
            (vx, _) => {
                let (given, missing) = if vx.is_some() {
                    ("vx_m_s", "vy_m_s")
                } else {
                    ("vy_m_s", "vx_m_s")
                };
                return Err(IoError::ManifestCell {
                    at: Location::cell(path, line, missing),
                    problem: format!("{given} is given but {missing} is empty"),
                    fix: "fill in both components of the touch-down velocity, or neither (to use the sidecar's)".to_string(),
                });
            }
        };
        let athlete = cell("athlete");
        let overrides = TrialMeta {
            mass_kg: number("mass_kg")?,
            touchdown_velocity_m_s: velocity,
            leg_length_m: number("leg_length_m")?,
            angle_of_attack_deg: number("angle_of_attack_deg")?,
            athlete: (!athlete.is_empty()).then(|| athlete.to_string()),
            trial: Some(trial.clone()),
            jump_distance_m: number("jump_distance_m")?,
            source: None,
            citation: None,
        };
        check_row_values(path, line, &overrides)?;
        rows.push(ManifestRow {
            line,
            trial,
            file: base.join(file),
            overrides,
        });
    }
    Ok(Manifest {
        path: path.to_path_buf(),
        rows,
    })
}

/// The plausibility checks of [`crate::validate_meta`] on a row's own values, so that a
/// wrong value (a mass of 0) is named by its manifest line and column rather than blamed on
/// the trial file.
fn check_row_values(path: &Path, line: u64, row: &TrialMeta) -> Result<(), IoError> {
    match crate::meta::validate_meta(row, path) {
        Err(IoError::Implausible {
            key,
            value,
            problem,
            fix,
            ..
        }) => {
            let column = if key == "touchdown_velocity_m_s" {
                "vx_m_s, vy_m_s".to_string()
            } else {
                key.clone()
            };
            Err(IoError::ManifestCell {
                at: Location::cell(path, line, &column),
                problem: format!("{key} = {value}: {problem}"),
                fix: format!("{fix} (in this row of the manifest)"),
            })
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n";

    fn parse(text: &str) -> Result<Manifest, IoError> {
        parse_manifest(Path::new("squad/manifest.csv"), text.as_bytes())
    }

    /// A number that parses but is not finite (`inf`, `NaN`) is not a number for a
    /// manifest cell: the error names the file, the line and the column.
    #[test]
    fn a_cell_that_is_not_finite_is_refused() {
        for bad in ["inf", "NaN", "-inf"] {
            let e = parse(&format!("{HEADER}a1,a/j1.csv,{bad},9.1,-0.35,0.98,62\n")).unwrap_err();
            assert!(matches!(e, IoError::NotANumber { .. }), "{bad}: {e:?}");
            let text = e.to_string();
            assert!(
                text.contains("manifest.csv") && text.contains("line 2"),
                "{text}"
            );
            assert!(text.contains("mass_kg"), "{text}");
        }
    }

    #[test]
    fn parses_rows_and_resolves_paths() {
        let m = parse(&format!(
            "{HEADER}a1,a/j1.csv,61.5,9.1,-0.35,0.98,62\na2,a/j2.c3d,,,,,\n"
        ))
        .unwrap();
        assert_eq!(m.rows.len(), 2);
        assert_eq!(m.rows[0].file, Path::new("squad/a/j1.csv"));
        assert_eq!(m.rows[0].line, 2);
        assert_eq!(
            m.rows[0].overrides.touchdown_velocity_m_s,
            Some([9.1, -0.35])
        );
        assert_eq!(m.rows[1].overrides.mass_kg, None);
        assert_eq!(m.rows[1].overrides.trial.as_deref(), Some("a2"));
        // Only trial and file are required.
        let m = parse("file,trial\nj.csv,x\n").unwrap();
        assert_eq!(m.rows[0].trial, "x");
    }

    #[test]
    fn a_row_overrides_the_sidecar_and_the_run_overrides_the_row() {
        let m = parse(&format!("{HEADER}a1,a/j1.csv,61.5,9.1,-0.35,,\n")).unwrap();
        let mut base = ReadOptions::default();
        base.contact.which = Some(2);
        base.overrides.meta.mass_kg = Some(63.0);
        base.overrides.vy_m_s = Some(-0.2);
        let o = m.rows[0].read_options(&base);
        assert_eq!(o.contact.which, Some(2));
        assert_eq!(o.overrides.meta.mass_kg, Some(63.0), "the run's value wins");
        assert_eq!(o.overrides.meta.trial.as_deref(), Some("a1"));
        let sidecar = TrialMeta {
            leg_length_m: Some(1.0),
            touchdown_velocity_m_s: Some([8.0, -0.5]),
            ..TrialMeta::default()
        };
        let merged = o.overrides.apply(&sidecar);
        assert_eq!(
            merged.leg_length_m,
            Some(1.0),
            "an empty cell keeps the sidecar's"
        );
        assert_eq!(merged.touchdown_velocity_m_s, Some([9.1, -0.2]));
    }

    #[test]
    fn missing_and_unknown_columns() {
        let err = parse("trial,path,mass_kg\na,b,70\n").unwrap_err();
        assert!(
            matches!(err, IoError::MissingColumn { ref column, .. } if column == "file"),
            "{err}"
        );
        let err = parse("trial,files\na,b\n").unwrap_err();
        assert!(
            err.to_string().ends_with("rename column \"files\" to file"),
            "{err}"
        );
        let err = parse("trial,file,mass\na,b,70\n").unwrap_err();
        assert!(matches!(err, IoError::UnknownColumn { .. }), "{err}");
        assert!(
            err.to_string()
                .contains("unknown column mass; did you mean mass_kg?"),
            "{err}"
        );
    }

    #[test]
    fn duplicate_trial_names() {
        let err = parse(&format!(
            "{HEADER}a,j1.csv,,,,,\nb,j2.csv,,,,,\na,j3.csv,,,,,\n"
        ))
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "squad/manifest.csv line 4, column trial: trial name \"a\" is already used on line 2; give every row its own trial name"
        );
    }

    #[test]
    fn bad_cells() {
        let err = parse(&format!("{HEADER}a,j1.csv,\"61,5\",,,,\n")).unwrap_err();
        assert!(
            err.to_string().starts_with(
                "squad/manifest.csv line 2, column mass_kg: \"61,5\" is not a number; use a dot"
            ),
            "{err}"
        );
        let err = parse(&format!("{HEADER}a,j1.csv,,9.1,,,\n")).unwrap_err();
        assert!(
            err.to_string()
                .contains("vx_m_s is given but vy_m_s is empty"),
            "{err}"
        );
        let err = parse(&format!("{HEADER},j1.csv,,,,,\n")).unwrap_err();
        assert!(
            err.to_string()
                .contains("column trial: the trial name is empty"),
            "{err}"
        );
        let err = parse(&format!("{HEADER}a,j1.csv,,\n")).unwrap_err();
        assert!(matches!(err, IoError::RaggedRow { .. }), "{err}");
        assert!(matches!(parse(""), Err(IoError::Empty { .. })));
    }

    #[test]
    fn an_implausible_value_is_named_by_its_manifest_line() {
        let err = parse(&format!(
            "{HEADER}a,j1.csv,61,9.1,-0.3,1.0,62\nb,j2.csv,0,,,,\n"
        ))
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "squad/manifest.csv line 3, column mass_kg: mass_kg = 0: a mass must be positive; give the athlete's body mass in kg, e.g. mass_kg=72.5 (in this row of the manifest)"
        );
        let err = parse(&format!("{HEADER}a,j1.csv,61,34,-1,1.0,62\n")).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("squad/manifest.csv line 2, column vx_m_s, vy_m_s: touchdown_velocity_m_s = [34, -1]"),
            "{err}"
        );
    }

    #[test]
    fn a_folder_as_a_trial_is_called_a_folder() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("j1.csv")).unwrap();
        let path = dir.path().join("manifest.csv");
        std::fs::write(&path, format!("{HEADER}a,j1.csv,,,,,\n")).unwrap();
        let err = read_manifest(&path).unwrap_err();
        assert!(
            err.to_string().contains("line 2, column file:")
                && err.to_string().contains(
                    "j1.csv is a folder, not a trial file; name the trial file inside the folder"
                ),
            "{err}"
        );
        let err = read_manifest(dir.path()).unwrap_err();
        assert!(
            err.to_string().contains("is a folder, not a manifest"),
            "{err}"
        );
    }

    #[test]
    fn missing_file_names_the_row() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("j1.csv"), "x").unwrap();
        let path = dir.path().join("manifest.csv");
        std::fs::write(&path, format!("{HEADER}a,j1.csv,,,,,\nb,nope.csv,,,,,\n")).unwrap();
        let err = read_manifest(&path).unwrap_err();
        assert!(matches!(err, IoError::ManifestMissingFile { .. }), "{err}");
        assert_eq!(err.line(), Some(3));
        assert!(err.to_string().contains("nope.csv does not exist"), "{err}");
    }

    #[test]
    fn an_athlete_cell_names_the_athlete_and_an_empty_one_names_none() {
        let m = parse("trial,file,athlete\na1,a/j1.csv,Ann\na2,a/j2.csv,\n").unwrap();
        assert_eq!(m.rows[0].overrides.athlete.as_deref(), Some("Ann"));
        assert_eq!(m.rows[1].overrides.athlete, None);
    }
}
