//! The C3D twin of a synthetic CSV fixture: `fixtures/twin/swing-mass.c3d`
//! holds the forces of `fixtures/hidden/swing-mass.csv` as a float C3D
//! stores them (f32: within 1.2e-4 N of the CSV's values below 2 kN), on a
//! type-2 plate with the direction of travel −X, so that the C3D and the
//! CSV of one trial can be held to the same ladder (`tests/nested.rs`).
//!
//! Made by [`write_twin`] from the CSV alone (deterministic: the same
//! samples on every run; the committed file was written by c3dio, before
//! takeoff wrote its test files itself, so its bytes differ from a fresh
//! one's in the parameter section). To write it again after a change of the CSV or of the
//! writer: `TAKEOFF_WRITE_TWIN=1 cargo test --release -p takeoff-io twin`.

use std::path::{Path, PathBuf};

use super::testfile::{write_frames, PlateSpec};
use super::*;
use crate::read::read_trial_file;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The CSV the twin is made from, and the twin.
fn paths() -> (PathBuf, PathBuf) {
    let r = root();
    (
        r.join("fixtures/hidden/swing-mass.csv"),
        r.join("fixtures/twin/swing-mass.c3d"),
    )
}

/// Writes the C3D twin of the CSV trial `csv` to `out`: a 600 × 900 mm type-2
/// plate (corners (0,0)–(900,600) mm, ORIGIN (0, 0, −40) mm), the athlete
/// running towards −X, so the lab force is (−fx, 0, fy); the centre of
/// pressure moves 0.2 m along the travel during the contact (where fy is
/// above 50 N) from (0.5, 0.3) m, and stays at its ends outside it.
fn write_twin(csv: &Path, out: &Path) {
    let t = read_trial_file(csv, &C3dOptions::default()).expect("the CSV fixture reads");
    let n = t.len();
    let rate = t.sample_rate_hz;
    let on: Vec<usize> = (0..n).filter(|&i| t.fy_n[i] > 50.0).collect();
    let (first, last) = (on[0] as f64, *on.last().expect("a contact") as f64);
    let grf: Vec<[f64; 3]> = (0..n).map(|i| [-t.fx_n[i], 0.0, t.fy_n[i]]).collect();
    let cop: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let tau = ((i as f64 - first) / (last - first)).clamp(0.0, 1.0);
            [0.5 - 0.2 * tau, 0.3, 0.0]
        })
        .collect();
    let plate = PlateSpec {
        plate_type: 2,
        corners: [
            [0.0, 0.0, 0.0],
            [0.0, 600.0, 0.0],
            [900.0, 600.0, 0.0],
            [900.0, 0.0, 0.0],
        ],
        origin: [0.0, 0.0, -40.0],
        grf_lab: grf,
        cop_lab: cop,
        tz: 0.0,
        sign: 1.0,
    };
    write_frames(out, rate, &[plate], 1.0, None, true, 1);
}

#[test]
fn the_c3d_twin_is_what_its_generator_writes() {
    // The committed file and a fresh one differ in the bytes of their
    // parameter sections; what they hold is compared: every sample of every channel and
    // the rate, exactly (the committed file's metadata are its sidecar's).
    let (csv, twin) = paths();
    if std::env::var_os("TAKEOFF_WRITE_TWIN").is_some() {
        write_twin(&csv, &twin);
    }
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("swing-mass.c3d");
    write_twin(&csv, &fresh);
    let a = read_trial_file(&fresh, &C3dOptions::default()).unwrap();
    let b = read_trial_file(&twin, &C3dOptions::default())
        .expect("fixtures/twin/swing-mass.c3d is committed");
    let same = a.time_s == b.time_s
        && a.fx_n == b.fx_n
        && a.fy_n == b.fy_n
        && a.sample_rate_hz == b.sample_rate_hz
        && a.extra.len() == b.extra.len()
        && a.extra
            .iter()
            .zip(&b.extra)
            .all(|(x, y)| x.values == y.values);
    assert!(
        same,
        "fixtures/twin/swing-mass.c3d differs from what write_twin makes of the CSV \
         (write it again: TAKEOFF_WRITE_TWIN=1 cargo test --release -p takeoff-io twin)"
    );
}

#[test]
fn the_c3d_twin_holds_the_csvs_forces() {
    // Source: the CSV itself; a float C3D stores f32, whose rounding is at
    // most 2^-24 of the value (1.2e-4 N at 2 kN); the plate's moment
    // channels and the axes' projection add a few ulps.
    let (csv, twin) = paths();
    let a = read_trial_file(&csv, &C3dOptions::default()).unwrap();
    let b = read_trial_file(&twin, &C3dOptions::default()).unwrap();
    assert_eq!(a.len(), b.len());
    assert_eq!(a.sample_rate_hz, b.sample_rate_hz);
    // The direction of travel (−X) is inferred from the braking impulse:
    // were it +X, fx would have the opposite sign and differ by 2|fx|.
    let mut worst: f64 = 0.0;
    for i in 0..a.len() {
        assert!((a.time_s[i] - b.time_s[i]).abs() < 1e-9, "time {i}");
        worst = worst
            .max((a.fx_n[i] - b.fx_n[i]).abs())
            .max((a.fy_n[i] - b.fy_n[i]).abs());
    }
    assert!(worst < 5e-4, "largest force difference {worst:e} N");
    assert!(worst > 0.0, "the twin is stored in f32, not a copy");
}
