//! `takeoff convert`, end to end: the listing, a plate written as a CSV, a file cut short,
//! and bad input (exit 2, with the file and the fix). The C3D file is the repository's
//! synthetic twin of `fixtures/hidden/swing-mass.csv` (`fixtures/twin/README.md`): one
//! TYPE-2 plate, 280 samples at 1 kHz, the athlete running towards −X.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(rel)
}

fn takeoff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The numeric columns of a CSV with a header line.
fn columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let s = std::fs::read_to_string(path).unwrap();
    let mut lines = s.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn list_shows_the_plates_and_their_load() {
    let twin = fixture("twin/swing-mass.c3d");
    let out = takeoff(&["convert", twin.to_str().unwrap(), "--list"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("C3D, Intel floating point; 0 markers"), "{s}");
    assert!(
        s.contains("6 analog channels at 1000 Hz, 280 samples each"),
        "{s}"
    );
    assert!(
        s.contains("plate 1: TYPE 2 (Fx, Fy, Fz, Mx, My, Mz); channels 1 CH0, 2 CH1"),
        "{s}"
    );
    assert!(s.contains("carries a load: peak vertical force"), "{s}");
    let json = takeoff(&["convert", twin.to_str().unwrap(), "--list", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["plates"][0]["plate_type"], 2);
    assert_eq!(v["plates"][0]["load"], "carries");
    assert_eq!(v["analog_samples"], 280);
}

#[test]
fn a_plate_is_written_as_the_csv_takeoff_reads() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("plate.csv");
    let twin = fixture("twin/swing-mass.c3d");
    let args = [
        "convert",
        twin.to_str().unwrap(),
        "--plate",
        "1",
        "--out",
        csv.to_str().unwrap(),
    ];
    let out = takeoff(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(
        s.contains("plate 1 (TYPE 2), 280 samples at 1000 Hz"),
        "{s}"
    );
    assert!(s.contains("direction of travel -X"), "{s}");
    let (header, rows) = columns(&csv);
    assert_eq!(
        header,
        ["time_s", "fx_N", "fy_N", "fz_N", "cop_x_m", "cop_z_m"]
    );
    // Every sample from the first, as the CSV the twin was made from (f32: 5e-4 N).
    let (_, truth) = columns(&fixture("hidden/swing-mass.csv"));
    assert_eq!(rows.len(), truth.len());
    for (r, t) in rows.iter().zip(&truth) {
        assert!((r[0] - t[0]).abs() < 1e-9);
        assert!((r[1] - t[1]).abs() < 5e-4, "fx {} vs {}", r[1], t[1]);
        assert!((r[2] - t[2]).abs() < 5e-4, "fy {} vs {}", r[2], t[2]);
        assert!(r[3].abs() < 1e-9, "no lateral force in the twin");
    }
    // Written atomically, never over an existing file unless asked.
    let again = takeoff(&args);
    assert_eq!(again.status.code(), Some(2));
    let err = text(&again.stderr);
    assert!(
        err.contains("plate.csv") && err.contains("already exists"),
        "{err}"
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    assert_eq!(takeoff(&forced).status.code(), Some(0));
}

#[test]
fn a_file_cut_short_is_converted_as_far_as_it_goes_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = std::fs::read(fixture("twin/swing-mass.c3d")).unwrap();
    // 6 float channels: 24 bytes a frame, from the header's first data block
    // (word 9, 1-based 512-byte blocks); 50 bytes less than the 280 frames
    // leaves 277 whole frames (the padding of the last block goes first).
    let first_block = u16::from_le_bytes([bytes[16], bytes[17]]) as usize;
    let data_end = (first_block - 1) * 512 + 280 * 24;
    assert!(data_end <= bytes.len());
    let cut = dir.path().join("cut.c3d");
    std::fs::write(&cut, &bytes[..data_end - 50]).unwrap();
    let csv = dir.path().join("cut.csv");
    let out = takeoff(&[
        "convert",
        cut.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains(
            "cut.c3d: the C3D file ends 3 frames, 0.003 s before the 280 frames its header announces"
        ),
        "{err}"
    );
    assert_eq!(columns(&csv).1.len(), 277);
}

#[test]
fn bad_input_exits_2_naming_the_file_and_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    let twin = fixture("twin/swing-mass.c3d");
    let csv = dir.path().join("p.csv");
    let out = takeoff(&[
        "convert",
        twin.to_str().unwrap(),
        "--plate",
        "3",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("swing-mass.c3d: plate 3 was requested but the file has 1 force plates; choose a plate from 1 to 1"),
        "{err}"
    );
    assert!(!csv.exists());

    let junk = dir.path().join("junk.c3d");
    std::fs::write(&junk, [7u8; 2048]).unwrap();
    let out = takeoff(&["convert", junk.to_str().unwrap(), "--list"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("junk.c3d: not a readable C3D file") && err.contains("export it again"),
        "{err}"
    );

    let out = takeoff(&["convert", twin.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--out"), "{}", text(&out.stderr));
}
