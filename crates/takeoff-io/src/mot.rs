//! OpenSim motion and storage files (`.mot`, `.sto`) of ground-reaction forces
//! ([`parse_trial_mot`]).
//!
//! ```text
//! Run_500 02_newCOP3_v24.mot
//! datacolumns 19
//! ...
//! endheader
//! time  R_ground_force_vx  R_ground_force_vy  R_ground_force_vz  ...  L_ground_force_vx  ...
//! 0.03  0  0  0  ...  -173.214783  ...
//! ```
//!
//! (columns separated by tabs). Header lines up to `endheader`, then a tab-separated table whose first line names the
//! columns. OpenSim's ground frame has y up and x in the direction of progression, and its
//! `ground_force_v*` columns are the force the ground applies to the body: so `fx_N` is
//! `…ground_force_vx` and `fy_N` is `…ground_force_vy`, as recorded. A plate is every prefix
//! of a `ground_force_vx` column with its `ground_force_vy` (`""`, `1_`, `2_`, `R_`, `l_`,
//! …); the plate asked for (`plate`, counted from 1: the `N_` prefix where the prefixes are
//! numbers, else in the order of the columns), else the one with the largest vertical
//! impulse, as the C3D reader does. Which one was read, and why, is written in
//! `meta.source`. The other columns (the other plates, the centre of pressure `p*`, the
//! torques) are kept as extra channels under their OpenSim names. A [`ColumnMap`] in
//! [`TextOptions::columns`] replaces all of this.
//!
//! No maintained Rust crate reads these files (crates.io and docs.rs searched, December
//! 2026), so the header is found here and the table is split by the `csv` crate, as for
//! text files.
//!
//! [`ColumnMap`]: crate::ColumnMap

use std::path::Path;

use crate::columns::TimeUnit;
use crate::error::{IoError, LayoutRemedy};
use crate::meta::TrialMeta;
use crate::text::{
    check_mapped_time, dialect, find_column, first_line, resolve_mapped, skip_lines, TextOptions,
};
use crate::trial::Trial;
use crate::trial_csv::{parse_table, PlateColumns, Resolved};

const VX: &str = "ground_force_vx";
const VY: &str = "ground_force_vy";

/// Parses an OpenSim `.mot`/`.sto` file of ground-reaction forces: `plate` chooses a force
/// plate (counted from 1), `options` may give a column mapping instead (see the [module
/// docs](self)).
///
/// Errors: no `endheader` line; no `time` column or no `ground_force_vx`/`vy` pair (the
/// header's names listed); a plate out of range (the plates listed); and those of the
/// table ([`crate::parse_trial_text`]).
///
/// ```
/// use std::path::Path;
/// let mut mot = String::from("grf.mot\nversion=1\nnRows=12\nnColumns=7\ninDegrees=no\nendheader\n");
/// mot += "time\t1_ground_force_vx\t1_ground_force_vy\t1_ground_force_vz\t2_ground_force_vx\t2_ground_force_vy\t2_ground_force_vz\n";
/// for i in 0..12 {
///     mot += &format!("{}\t-50\t{}\t3\t0\t0\t0\n", i as f64 / 1000.0, 700 + i);
/// }
/// let trial = takeoff_io::parse_trial_mot(Path::new("grf.mot"), mot.as_bytes(), None, &Default::default()).unwrap();
/// assert_eq!(trial.fy_n[2], 702.0);
/// assert!(trial.meta.source.unwrap().contains("plate 1_ of 1_, 2_ (the largest vertical impulse)"));
/// ```
pub fn parse_trial_mot(
    path: &Path,
    bytes: &[u8],
    plate: Option<usize>,
    options: &TextOptions,
) -> Result<Trial, IoError> {
    options.check(path)?;
    crate::file::check_not_utf16(path, bytes)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let end = bytes
        .split(|b| *b == b'\n')
        .position(|l| String::from_utf8_lossy(l).trim().eq_ignore_ascii_case("endheader"))
        .ok_or_else(|| IoError::TextLayout {
            path: path.to_path_buf(),
            problem: "no line \"endheader\": this is not an OpenSim .mot/.sto file".to_string(),
            fix: "export the forces from OpenSim again, or save them as a .csv/.tsv/.txt table with a column mapping".to_string(),
            remedy: LayoutRemedy::Columns,
        })? as u64;
    let after = skip_lines(bytes, end + 1);
    let (k, header) = first_line(after);
    let header_line = end + 1 + k;
    let table = skip_lines(after, k - 1);
    let dialect = dialect(options, &header, header_line);
    let mut labels = Vec::new();
    let table = parse_table(path, bytes, table, dialect, |h| {
        if let Some(map) = &options.columns {
            return resolve_mapped(path, h, map, options.rate_hz, header_line);
        }
        let resolved = resolve_plates(path, h, plate, header_line)?;
        labels = resolved.plates.iter().map(|p| p.label.clone()).collect();
        Ok(resolved)
    })?;
    table.check_forces()?;
    let (mut trial, (chosen, how)) = (table.trial, table.choice);
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().to_string());
    trial.meta = TrialMeta {
        source: Some(match options.columns.as_ref() {
            Some(map) => format!("OpenSim {name}: columns mapped as {map}"),
            None => {
                let label = &labels[chosen];
                let shown = |l: &str| {
                    if l.is_empty() {
                        "(no prefix)".to_string()
                    } else {
                        l.to_string()
                    }
                };
                format!(
                    "OpenSim {name}: plate {} of {} ({how}): fx_N = {label}{VX}, fy_N = {label}{VY} (OpenSim's y is vertical)",
                    shown(label),
                    labels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", "),
                )
            }
        }),
        ..TrialMeta::default()
    };
    check_mapped_time(path, &trial, options)?;
    Ok(trial)
}

/// The time column and the plates of an OpenSim header.
fn resolve_plates(
    path: &Path,
    header: &[String],
    asked: Option<usize>,
    header_line: u64,
) -> Result<Resolved, IoError> {
    let layout = |problem: String, fix: &str, remedy| IoError::TextLayout {
        path: path.to_path_buf(),
        problem,
        fix: fix.to_string(),
        remedy,
    };
    let Some(time) = find_column(header, "time") else {
        return Err(layout(
            format!(
                "no column \"time\" in the header (line {header_line}: {})",
                crate::error::printable(&header.join(", "))
            ),
            "name the columns with a mapping, e.g. time=NAME,fx=NAME,fy=NAME",
            LayoutRemedy::Columns,
        ));
    };
    let mut plates = Vec::new();
    for (i, h) in header.iter().enumerate() {
        let lower = h.to_ascii_lowercase();
        let Some(prefix) = lower.strip_suffix(VX) else {
            continue;
        };
        let label = &h[..prefix.len()];
        if let Some(j) = find_column(header, &format!("{label}{VY}")) {
            plates.push(PlateColumns {
                label: label.to_string(),
                fx: (i, 1.0),
                fy: (j, 1.0),
            });
        }
    }
    if plates.is_empty() {
        return Err(layout(
            format!(
                "no force plate in the header (line {header_line}: {}): OpenSim names them …ground_force_vx and …ground_force_vy",
                crate::error::printable(&header.join(", "))
            ),
            "name the columns with a mapping, e.g. time=time,fx=NAME,fy=NAME",
            LayoutRemedy::Columns,
        ));
    }
    let names: Vec<String> = plates
        .iter()
        .map(|p| {
            if p.label.is_empty() {
                "(no prefix)".to_string()
            } else {
                p.label.clone()
            }
        })
        .collect();
    let asked = match asked {
        None => None,
        Some(n) => {
            // Numbered prefixes (1_, 2_) are the plates' numbers; others count in column order.
            let by_number = plates
                .iter()
                .position(|p| p.label.trim_end_matches('_') == n.to_string());
            match by_number.or_else(|| (n >= 1 && n <= plates.len()).then(|| n - 1)) {
                Some(k) => Some(k),
                None => return Err(layout(
                    format!(
                        "there is no plate {n}: the file has {} ({})",
                        plates.len(),
                        names.join(", ")
                    ),
                    "choose a plate from 1 to the number of plates, in the order of the columns",
                    LayoutRemedy::Plate(plates.len()),
                )),
            }
        }
    };
    Ok(Resolved {
        time: Some((time, TimeUnit::Seconds)),
        rate_hz: None,
        plates,
        asked,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("grf.mot")
    }

    /// An OpenSim 4 style file with plates R_ and L_; L_ carries the larger impulse.
    fn two_plates(eol: &str) -> String {
        let mut s = [
            "Run_500 02_newCOP3_v24.mot",
            "datacolumns 7",
            "datarows 20",
            "range 0.030000 0.049000",
            "DataType=double",
            "version=3",
            "OpenSimVersion=4.3-2021-08-27-4bc7ad9",
            "endheader",
            "time\tR_ground_force_vx\tR_ground_force_vy\tR_ground_force_px\tL_ground_force_vx\tL_ground_force_vy\tL_ground_force_px",
        ]
        .join(eol)
            + eol;
        for i in 0..20 {
            let t = 0.03 + i as f64 / 1000.0;
            s += &format!(
                "{t}\t{}\t{}\t0.1\t{}\t{}\t0.8{eol}",
                -1.5 * i as f64,
                10.0 * i as f64,
                -173.25 + i as f64,
                1143.5 - i as f64
            );
        }
        s
    }

    fn read(text: &str, plate: Option<usize>) -> Result<Trial, IoError> {
        parse_trial_mot(p(), text.as_bytes(), plate, &TextOptions::default())
    }

    #[test]
    fn the_plate_with_the_largest_impulse_is_read_and_named() {
        let t = read(&two_plates("\n"), None).unwrap();
        assert_eq!(t.fx_n[0], -173.25);
        assert_eq!(t.fy_n[1], 1142.5);
        assert!((t.sample_rate_hz - 1000.0).abs() < 1e-6);
        assert_eq!(t.time_s[0], 0.03);
        let names: Vec<&str> = t.extra.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "R_ground_force_vx",
                "R_ground_force_vy",
                "R_ground_force_px",
                "L_ground_force_px"
            ]
        );
        assert_eq!(
            t.meta.source.as_deref(),
            Some("OpenSim grf.mot: plate L_ of R_, L_ (the largest vertical impulse): fx_N = L_ground_force_vx, fy_N = L_ground_force_vy (OpenSim's y is vertical)")
        );
        // The header's line numbers count the lines above endheader: the table starts on line 9.
        let bad = two_plates("\n").replacen("1141.5", "x", 1);
        let err = read(&bad, None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "grf.mot line 12, column L_ground_force_vy: \"x\" is not a number; write a plain number, for example 812.5"
        );
    }

    #[test]
    fn a_plate_is_chosen_by_number() {
        let t = read(&two_plates("\r\n"), Some(1)).unwrap();
        assert_eq!(t.fy_n[1], 10.0);
        assert!(t
            .meta
            .source
            .unwrap()
            .contains("plate R_ of R_, L_ (as requested)"));
        let err = read(&two_plates("\n"), Some(3)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "grf.mot: there is no plate 3: the file has 2 (R_, L_); choose a plate from 1 to the number of plates, in the order of the columns"
        );
        // Numbered prefixes are the plates' numbers, whatever their order.
        let numbered = two_plates("\n").replace("R_", "2_").replace("L_", "1_");
        let t = read(&numbered, Some(2)).unwrap();
        assert_eq!(t.fy_n[1], 10.0);
    }

    #[test]
    fn unprefixed_columns_and_the_old_header() {
        let mut s = String::from("grf\nversion=1\nnRows=12\nnColumns=3\ninDegrees=no\nendheader\ntime\tground_force_vx\tground_force_vy\n");
        for i in 0..12 {
            s += &format!("{}\t-5\t{}\n", i as f64 / 100.0, 600 + i);
        }
        let t = read(&s, None).unwrap();
        assert_eq!(t.fy_n[11], 611.0);
        assert!(t
            .meta
            .source
            .unwrap()
            .contains("plate (no prefix) of (no prefix) (the only one)"));
    }

    #[test]
    fn layout_errors_name_the_header() {
        let err = read("time\tFx\n0\t1\n", None).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("grf.mot: no line \"endheader\""),
            "{err}"
        );
        let err = read("x\nendheader\ntime\tFx\tFy\n0\t1\t2\n", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "grf.mot: no force plate in the header (line 3: time, Fx, Fy): OpenSim names them …ground_force_vx and …ground_force_vy; name the columns with a mapping, e.g. time=time,fx=NAME,fy=NAME"
        );
        let err = read(
            "x\nendheader\nt\tground_force_vx\tground_force_vy\n0\t1\t2\n",
            None,
        )
        .unwrap_err();
        assert!(
            err.to_string()
                .starts_with("grf.mot: no column \"time\" in the header (line 3:"),
            "{err}"
        );
    }

    #[test]
    fn a_mapping_replaces_the_plates() {
        let options = TextOptions {
            columns: Some(
                "time=time,fx=-R_ground_force_vx,fy=R_ground_force_vy"
                    .parse()
                    .unwrap(),
            ),
            ..Default::default()
        };
        let t = parse_trial_mot(p(), two_plates("\n").as_bytes(), None, &options).unwrap();
        assert_eq!(t.fx_n[2], 3.0);
        assert_eq!(t.fy_n[2], 20.0);
        assert_eq!(
            t.meta.source.as_deref(),
            Some("OpenSim grf.mot: columns mapped as time=time,fx=-R_ground_force_vx,fy=R_ground_force_vy")
        );
    }
}
