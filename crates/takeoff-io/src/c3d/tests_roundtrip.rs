//! Synthetic C3D files (`testfile`), with known forces, read back.

use std::path::{Path, PathBuf};

use super::testfile::{self, contact, dorn_corners, write, write_with, PlateSpec};
use super::*;
use crate::error::IoError;
use crate::read::read_trial_file;

const RATE: f64 = 1000.0;

fn tmp(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

/// [`testfile::two_plates`] at this file's rate.
fn two_plates(sign: f64, plate_type: u8) -> Vec<PlateSpec> {
    testfile::two_plates(RATE, sign, plate_type)
}

/// Largest |difference| between the trial and the known lab forces and COP (travel +Y,
/// up +Z, right +X).
fn max_errors(trial: &Trial, plate: &PlateSpec) -> (f64, f64) {
    let fz = trial.channel("fz_N").unwrap();
    let cx = trial.channel("cop_x_m").unwrap();
    let cz = trial.channel("cop_z_m").unwrap();
    let mut force: f64 = 0.0;
    let mut cop: f64 = 0.0;
    for i in 0..trial.len() {
        let g = plate.grf_lab[i];
        force = force
            .max((trial.fx_n[i] - g[1]).abs())
            .max((trial.fy_n[i] - g[2]).abs())
            .max((fz[i] - g[0]).abs());
        if g[2] > COP_MIN_FZ_N * 2.0 {
            let c = plate.cop_lab[i];
            cop = cop.max((cx[i] - c[1]).abs()).max((cz[i] - c[0]).abs());
        }
    }
    (force, cop)
}

#[test]
fn type2_round_trip_to_1e_3_newton() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "type2.c3d");
    let plates = two_plates(1.0, 2);
    write(&path, RATE, &plates, 1.0, Some(72.5));
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert_eq!(trial.len(), plates[1].grf_lab.len());
    assert_eq!(trial.sample_rate_hz, RATE);
    assert_eq!(trial.time_s[1], 1.0 / RATE);
    let (force, cop) = max_errors(&trial, &plates[1]);
    assert!(force < 1e-3, "force error {force} N");
    assert!(cop < 1e-4, "COP error {cop} m");
    assert_eq!(trial.meta.mass_kg, Some(72.5));
    let source = trial.meta.source.as_deref().unwrap();
    assert!(
        source.contains("plate 2 of 2 (TYPE 2, the largest vertical impulse)"),
        "{source}"
    );
    assert!(
        source.contains("direction of travel +Y from the braking force"),
        "{source}"
    );
    assert!(source.contains("PROCESSING:BODYMASS"), "{source}");
    // Where there is no force, the COP is the plate centre.
    assert!((trial.channel("cop_x_m").unwrap()[0] - -3.157).abs() < 1e-6);
    let c = trial
        .detect_contact(&crate::ContactOptions::default())
        .unwrap();
    assert!((c.contact_time_s() - 0.15).abs() < 1e-3, "{c}");
}

#[test]
fn type4_calibration_matrix_round_trip_to_1e_3_newton() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "type4.c3d");
    let plates = two_plates(1.0, 4);
    write(&path, RATE, &plates, 1.0, None);
    let trial = read_trial_file(
        &path,
        &C3dOptions {
            plate: Some(2),
            travel: None,
        },
    )
    .unwrap();
    let (force, cop) = max_errors(&trial, &plates[1]);
    assert!(force < 1e-3, "force error {force} N");
    assert!(cop < 1e-4, "COP error {cop} m");
    assert!(trial
        .meta
        .source
        .as_deref()
        .unwrap()
        .contains("TYPE 4, as requested"));
    assert_eq!(trial.meta.mass_kg, None);
}

#[test]
fn type4_moments_are_in_point_units_whatever_analog_units_says() {
    // A type-4 plate's channels are raw (volts here); CAL_MATRIX makes them forces in N
    // and moments in N·(POINT:UNITS) (m in this file), so ANALOG:UNITS of the raw channels
    // does not scale the moments. The active plate's moment channels (10 to 12) relabelled
    // "Nmm" read the same forces and the same COP, to 1e-4 m (× 0.001 would move it by
    // tens of cm).
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "type4-nmm.c3d");
    let plates = two_plates(1.0, 4);
    write(&path, RATE, &plates, 1.0, None);
    let mut bytes = std::fs::read(&path).unwrap();
    let raw = raw::parse(&path, &bytes).unwrap();
    let units = raw.get("ANALOG", "UNITS").unwrap();
    assert_eq!(units.dims[0], 4, "4 characters per unit");
    for channel in 10..=12 {
        let at = units.data_offset + 4 * (channel - 1);
        bytes[at..at + 4].copy_from_slice(b"Nmm ");
    }
    std::fs::write(&path, &bytes).unwrap();
    let raw = raw::parse(&path, &bytes).unwrap();
    let read_units = raw.get("ANALOG", "UNITS").unwrap().strings().unwrap();
    assert_eq!(read_units[9..12], ["Nmm", "Nmm", "Nmm"], "the patch took");
    let trial = read_trial_file(
        &path,
        &C3dOptions {
            plate: Some(2),
            travel: None,
        },
    )
    .unwrap();
    let (force, cop) = max_errors(&trial, &plates[1]);
    assert!(force < 1e-3, "force error {force} N");
    assert!(
        cop < 1e-4,
        "COP error {cop} m: type-4 moments must be N·(POINT:UNITS), not ANALOG:UNITS"
    );
}

#[test]
fn analog_scale_is_applied_exactly_once() {
    let dir = tempfile::tempdir().unwrap();
    let plates = two_plates(1.0, 2);
    // The writer stores value / SCALE; the reader takes (value − OFFSET)·SCALE·GEN_SCALE.
    let path = tmp(&dir, "scaled.c3d");
    write(&path, RATE, &plates, 0.25, None);
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert!(max_errors(&trial, &plates[1]).0 < 1e-3);
    // Doubling ANALOG:SCALE in the bytes doubles every force: the reader applies it once.
    let bytes = std::fs::read(&path).unwrap();
    let raw = raw::parse(&path, &bytes).unwrap();
    let p = raw.get("ANALOG", "SCALE").unwrap();
    let mut patched = bytes.clone();
    let count = p.numbers().unwrap().len();
    for k in 0..count {
        let at = p.data_offset + 4 * k;
        patched[at..at + 4].copy_from_slice(&0.5f32.to_le_bytes());
    }
    let doubled = parse_trial_c3d(&path, &patched, &C3dOptions::default()).unwrap();
    for i in 0..trial.len() {
        assert!((doubled.fy_n[i] - 2.0 * trial.fy_n[i]).abs() < 1e-6);
    }
}

#[test]
fn force_on_the_plate_convention_is_flipped() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "flipped.c3d");
    let plates = two_plates(-1.0, 2);
    write(&path, RATE, &plates, 1.0, None);
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    let (force, cop) = max_errors(&trial, &plates[1]);
    assert!(force < 1e-3 && cop < 1e-4, "{force} {cop}");
}

#[test]
fn travel_direction_option_and_inference() {
    let dir = tempfile::tempdir().unwrap();
    // Running towards −X on a plate rotated by 90°.
    let corners = [
        [0.0, 0.0, 0.0],
        [0.0, 600.0, 0.0],
        [900.0, 600.0, 0.0],
        [900.0, 0.0, 0.0],
    ];
    let (grf, cop) = contact(RATE, 0.04, 0.12, 0.04, [-1.0, 0.0, 0.0], [0.5, 0.3, 0.0]);
    let plate = PlateSpec {
        plate_type: 2,
        corners,
        origin: [0.0, 0.0, -40.0],
        grf_lab: grf,
        cop_lab: cop,
        tz: 0.0,
        sign: 1.0,
    };
    let path = tmp(&dir, "minus_x.c3d");
    write(&path, RATE, std::slice::from_ref(&plate), 1.0, None);
    let inferred = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert!(inferred
        .meta
        .source
        .as_deref()
        .unwrap()
        .contains("direction of travel -X"));
    let given = read_trial_file(
        &path,
        &C3dOptions {
            plate: None,
            travel: Some(TravelDirection::MinusX),
        },
    )
    .unwrap();
    assert_eq!(inferred.fx_n, given.fx_n);
    let right = cross([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]); // +Y
    let fz = given.channel("fz_N").unwrap();
    for (i, g) in plate.grf_lab.iter().enumerate() {
        assert!((given.fx_n[i] - -g[0]).abs() < 1e-3);
        assert!((given.fy_n[i] - g[2]).abs() < 1e-3);
        assert!((fz[i] - (g[0] * right[0] + g[1] * right[1])).abs() < 1e-3);
    }
    // The opposite direction mirrors fx.
    let back = read_trial_file(
        &path,
        &C3dOptions {
            plate: None,
            travel: Some(TravelDirection::PlusX),
        },
    )
    .unwrap();
    assert!(back.fx_n.iter().zip(&given.fx_n).all(|(a, b)| a == &-b));
    let err = read_trial_file(
        &path,
        &C3dOptions {
            plate: None,
            travel: Some(TravelDirection::PlusZ),
        },
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("is the lab's vertical axis"),
        "{err}"
    );
}

#[test]
fn sidecar_overrides_the_c3d_mass() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "jump.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, Some(55.14));
    assert_eq!(
        read_trial_file(&path, &C3dOptions::default())
            .unwrap()
            .meta
            .mass_kg,
        Some(55.14)
    );
    std::fs::write(path.with_extension("json"), r#"{"mass_kg": 69.3}"#).unwrap();
    assert_eq!(
        read_trial_file(&path, &C3dOptions::default())
            .unwrap()
            .meta
            .mass_kg,
        Some(69.3)
    );
}

#[test]
fn plate_number_out_of_range_and_unsupported_type() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "two.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    let err = read_trial_file(
        &path,
        &C3dOptions {
            plate: Some(3),
            travel: None,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            IoError::C3dPlateOutOfRange {
                plate: 3,
                count: 2,
                ..
            }
        ),
        "{err}"
    );
    assert!(
        err.to_string().ends_with(
            "plate 3 was requested but the file has 2 force plates; choose a plate from 1 to 2"
        ),
        "{err}"
    );
    let err = read_trial_file(
        &path,
        &C3dOptions {
            plate: Some(0),
            travel: None,
        },
    )
    .unwrap_err();
    assert!(matches!(err, IoError::C3dPlateOutOfRange { .. }), "{err}");

    let mut plates = two_plates(1.0, 2);
    // TYPE 5 (eight channels through a calibration matrix) is not read.
    plates[0].plate_type = 5;
    let path = tmp(&dir, "type5.c3d");
    write(&path, RATE, &plates, 1.0, None);
    let err = read_trial_file(
        &path,
        &C3dOptions {
            plate: Some(1),
            travel: None,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            IoError::C3dUnsupportedPlate {
                plate: 1,
                plate_type: 5,
                ..
            }
        ),
        "{err}"
    );
    // Two plates: the fix offers the other one.
    assert!(
        err.to_string()
            .contains("choose another plate (1 to 2) or export forces and moments (TYPE 2)"),
        "{err}"
    );
    // Without a choice, the supported plate is used.
    read_trial_file(&path, &C3dOptions::default()).unwrap();
    // One plate, unsupported: there is no other to choose.
    let path = tmp(&dir, "one-type5.c3d");
    write(&path, RATE, &plates[..1], 1.0, None);
    let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
    assert!(
        matches!(err, IoError::C3dUnsupportedPlate { plate: 1, .. }),
        "{err}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains(
            "export the plate as forces and moments (TYPE 2) from the acquisition software"
        ),
        "{msg}"
    );
    assert!(!msg.contains("choose another plate"), "{msg}");
}

/// `path` with the integer parameter `group:name` set to `values` in place.
fn patch_counts(path: &Path, group: &str, name: &str, values: &[u16]) {
    let mut bytes = std::fs::read(path).unwrap();
    let raw = raw::parse(path, &bytes).unwrap();
    let p = raw.get(group, name).unwrap();
    assert!(
        matches!(&p.data, raw::Data::Int(v) if v.len() == values.len()),
        "{group}:{name}"
    );
    for (i, v) in values.iter().enumerate() {
        let at = p.data_offset + 2 * i;
        bytes[at..at + 2].copy_from_slice(&v.to_le_bytes());
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn force_platform_zero_subtracts_each_channels_mean_over_its_frames() {
    // FORCE_PLATFORM:ZERO = [2, 11]: frames 2 to 11, analog samples 4..44
    // at 4 per frame. The active plate reads 50 N more vertically over its
    // first 20 samples, so the window's mean is 16 × 50 / 40 = 20 N: every
    // sample of the zeroed record is 20 N below the raw one (the stance is
    // far above that, so the plate is not loaded in the window and is
    // zeroed).
    let dir = tempfile::tempdir().unwrap();
    let mut plates = two_plates(1.0, 2);
    for f in plates[1].grf_lab.iter_mut().take(20) {
        f[2] += 50.0;
    }
    let path = tmp(&dir, "zero.c3d");
    write(&path, RATE, &plates, 1.0, None);
    let raw_trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    patch_counts(&path, "FORCE_PLATFORM", "ZERO", &[2, 11]);
    let zeroed = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert_eq!(raw_trial.time_s, zeroed.time_s);
    let window: f64 = raw_trial.fy_n[4..44].iter().sum::<f64>() / 40.0;
    assert!((window.abs() - 20.0).abs() < 1e-3, "window mean {window} N");
    for (i, (a, b)) in raw_trial.fy_n.iter().zip(&zeroed.fy_n).enumerate() {
        assert!(
            (a - b - window).abs() < 1e-3,
            "sample {i}: {a} N raw, {b} N zeroed"
        );
    }
    // Horizontal channels carried nothing in the window: unchanged.
    for (a, b) in raw_trial.fx_n.iter().zip(&zeroed.fx_n) {
        assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    }
}

#[test]
fn force_platform_zero_from_frame_0_is_no_window() {
    // Frames count from 1: FORCE_PLATFORM:ZERO = [0, 11] names no valid window, so no
    // baseline is subtracted and the forces are as recorded (were frames 1 to 11 taken,
    // the first 44 samples' mean, 20 × 50 / 44 = 22.7 N, would be subtracted from fy).
    let dir = tempfile::tempdir().unwrap();
    let mut plates = two_plates(1.0, 2);
    for f in plates[1].grf_lab.iter_mut().take(20) {
        f[2] += 50.0;
    }
    let path = tmp(&dir, "zero0.c3d");
    write(&path, RATE, &plates, 1.0, None);
    let recorded = read_trial_file(&path, &C3dOptions::default()).unwrap();
    patch_counts(&path, "FORCE_PLATFORM", "ZERO", &[0, 11]);
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert_eq!(
        trial.fy_n, recorded.fy_n,
        "ZERO = [0, 11] starts before frame 1: no zeroing"
    );
    assert_eq!(trial.fx_n, recorded.fx_n);
}

#[test]
fn no_force_plate() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "none.c3d");
    write_with(&path, RATE, &two_plates(1.0, 2), 1.0, None, false);
    let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::C3dNoForcePlate { .. }), "{err}");
    assert!(err.to_string().contains("describes no force plate"));
}

#[test]
fn truncated_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "full.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    let bytes = std::fs::read(&path).unwrap();
    // Cut in the header or the parameter section: an error.
    for cut in [0, 100, 511, 700, 1023] {
        let err = parse_trial_c3d(Path::new("jump.c3d"), &bytes[..cut], &C3dOptions::default())
            .unwrap_err();
        assert!(
            matches!(err, IoError::C3dTruncated { .. }),
            "cut at {cut}: {err}"
        );
        assert!(
            err.to_string()
                .starts_with("jump.c3d: the C3D file is truncated:"),
            "{err}"
        );
    }
    // Cut in the data section: read as far as it goes, with a warning. The file has 12
    // channels × 4 samples per frame × 4 bytes = 192 bytes per frame (1 kHz: 4 ms).
    let data_start = 512 * (usize::from(bytes[16]) - 1);
    let frames = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
    let whole = parse_trial_c3d(Path::new("jump.c3d"), &bytes, &C3dOptions::default()).unwrap();
    assert!(whole.warnings.is_empty(), "{:?}", whole.warnings);
    let cut = data_start + 192 * (frames - 3) + 100;
    let short =
        parse_trial_c3d(Path::new("jump.c3d"), &bytes[..cut], &C3dOptions::default()).unwrap();
    assert_eq!(short.len(), whole.len() - 12);
    assert_eq!(short.fy_n[..], whole.fy_n[..short.len()]);
    let [crate::TrialWarning::C3dTruncated {
        frames_read,
        frames_expected,
        missing_s,
    }] = short.warnings[..]
    else {
        panic!("{:?}", short.warnings)
    };
    assert_eq!(frames_expected - frames_read, 3);
    assert!((missing_s.unwrap() - 0.012).abs() < 1e-9);
    let text = short.warnings[0].to_string();
    assert!(
        text.starts_with("the C3D file ends 3 frames, 0.012 s before the"),
        "{text}"
    );
    // Cut before the first whole frame: nothing to read.
    let err = parse_trial_c3d(
        Path::new("jump.c3d"),
        &bytes[..data_start + 100],
        &C3dOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, IoError::C3dTruncated { .. }), "{err}");
}

#[test]
fn header_announcing_huge_marker_data_is_rejected_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "full.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    let mut bytes = std::fs::read(&path).unwrap();
    // 65535 markers × 65535 frames: about 69 GB of data announced; nothing is allocated.
    bytes[2..4].copy_from_slice(&u16::MAX.to_le_bytes());
    bytes[6..8].copy_from_slice(&1u16.to_le_bytes());
    bytes[8..10].copy_from_slice(&u16::MAX.to_le_bytes());
    let err = parse_trial_c3d(&path, &bytes, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::C3dTruncated { .. }), "{err}");
    assert!(
        err.to_string()
            .contains("the marker data the header announces (65535 frames of 65535 markers)"),
        "{err}"
    );
}

#[test]
fn not_a_c3d_file() {
    let err =
        parse_trial_c3d(Path::new("x.c3d"), &[7u8; 2048], &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::C3dInvalid { .. }), "{err}");
    assert!(err.to_string().contains("not a readable C3D file"));
}

#[test]
fn damaged_files_never_panic() {
    // Deterministic mutations of a valid file: single bytes of the header and the
    // parameter section set to extreme values. Each read returns Ok or Err (a panic fails
    // the test).
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "m.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, Some(70.0));
    let bytes = std::fs::read(&path).unwrap();
    let param_end = 512 * (usize::from(bytes[16]) - 1);
    let mut errors = 0;
    for at in 0..param_end {
        for value in [0u8, 1, 0x7f, 0x80, 0xff] {
            let mut m = bytes.clone();
            m[at] = value;
            if parse_trial_c3d(&path, &m, &C3dOptions::default()).is_err() {
                errors += 1;
            }
        }
    }
    assert!(errors > 0);
}

#[test]
fn a_stored_mass_is_held_to_the_weight_the_plate_measured_standing() {
    // The issue's file: 55.14 kg stored for a 69.3 kg athlete. Here the athlete stands on
    // the plate for 0.4 s (679.6 N), steps off, and runs across it.
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "standing.c3d");
    let (mut grf, cop) = contact(RATE, 0.5, 0.15, 0.05, [0.0, 1.0, 0.0], [0.33, -3.257, 0.0]);
    for g in grf.iter_mut().take(400) {
        *g = [0.0, 0.0, 69.3 * crate::trial::G];
    }
    let plate = PlateSpec {
        plate_type: 2,
        corners: dorn_corners(0.0),
        origin: [4.0, -6.0, 69.0],
        grf_lab: grf,
        cop_lab: cop,
        tz: 0.0,
        sign: 1.0,
    };
    write(&path, RATE, &[plate], 1.0, Some(55.14));
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    let [crate::TrialWarning::C3dMass {
        stored_kg,
        plate_kg,
        start_s,
        duration_s,
    }] = trial.warnings[..]
    else {
        panic!("{:?}", trial.warnings)
    };
    assert_eq!(stored_kg, 55.14);
    // Stored as f32 in the file's analog channels: 1e-3 N.
    assert!((plate_kg - 69.3).abs() < 1e-3, "{plate_kg}");
    assert_eq!(start_s, 0.0);
    assert!((duration_s - 0.399).abs() < 1e-9, "{duration_s}");
    // A mass given with the trial replaces the C3D's: the check is moot.
    let mut options = crate::ReadOptions::default();
    for (k, v) in [
        ("mass_kg", "69.3"),
        ("leg_length_m", "1.0"),
        ("angle_of_attack_deg", "62"),
    ] {
        options.overrides.meta.set(k, v).unwrap();
    }
    options.overrides.vx_m_s = Some(8.0);
    options.overrides.vy_m_s = Some(-0.3);
    let loaded = crate::read_trial(&path, &options).unwrap();
    assert!(
        loaded.trial.warnings.is_empty(),
        "{:?}",
        loaded.trial.warnings
    );
    // So does a sidecar's.
    std::fs::write(path.with_extension("json"), r#"{"mass_kg": 69.3}"#).unwrap();
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert!(trial.warnings.is_empty(), "{:?}", trial.warnings);
}

/// `path` with the float parameter `group:name` set to `value` in place.
fn patch_float(path: &Path, group: &str, name: &str, value: f32) {
    let mut bytes = std::fs::read(path).unwrap();
    let raw = raw::parse(path, &bytes).unwrap();
    let p = raw.get(group, name).unwrap();
    assert!(matches!(p.data, raw::Data::Float(_)), "{group}:{name}");
    bytes[p.data_offset..p.data_offset + 4].copy_from_slice(&value.to_le_bytes());
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn implausible_rates_and_scales_are_named_with_the_parameter() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "rate.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    patch_float(&path, "ANALOG", "RATE", 1e-30);
    let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::C3dImplausible { .. }), "{err}");
    assert!(
        err.to_string().contains("ANALOG:RATE is 1e-30 Hz, not a force plate's sampling rate (10 Hz to 200 kHz); correct ANALOG:RATE"),
        "{err}"
    );
    let path = tmp(&dir, "gen.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    patch_float(&path, "ANALOG", "GEN_SCALE", 1e30);
    let err = read_trial_file(&path, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::ImpossibleForce { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("is above 50 kN"), "{msg}");
    assert!(
        msg.contains("ANALOG:GEN_SCALE (here 1e30, usually 1)"),
        "{msg}"
    );
}

#[test]
fn an_unloaded_plate_is_called_so_not_not_newtons() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "two.c3d");
    write(&path, RATE, &two_plates(1.0, 2), 1.0, None);
    std::fs::write(path.with_extension("json"), r#"{"mass_kg": 70}"#).unwrap();
    let asked = C3dOptions {
        plate: Some(1),
        travel: None,
    };
    let err = read_trial_file(&path, &asked).unwrap_err();
    assert!(
        matches!(err, IoError::C3dUnloadedPlate { plate: 1, .. }),
        "{err}"
    );
    let msg = err.to_string();
    assert!(msg.contains("plate 1 carries no load"), "{msg}");
    assert!(
        msg.contains("choose the plate the athlete stood on (1 to 2)"),
        "{msg}"
    );
    assert!(!msg.contains("newtons"), "{msg}");
    // The loaded plate is read.
    read_trial_file(&path, &C3dOptions::default()).unwrap();
}

#[test]
fn messages_never_show_the_readers_internals() {
    // The issue's example: a parameter stored as a byte where 16-bit integers are usual.
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "bytes.c3d");
    let layout = testfile::FileLayout {
        counts_as_bytes: true,
        ..testfile::FileLayout::default()
    };
    let plates = two_plates(1.0, 2);
    std::fs::write(
        &path,
        testfile::file_bytes(&layout, RATE, &plates, None, true, 4),
    )
    .unwrap();
    let trial = read_trial_file(&path, &C3dOptions::default()).unwrap();
    assert!(max_errors(&trial, &plates[1]).0 < 1e-3);
    // A plate whose CHANNEL names a channel the file lacks: in the format's words.
    let mut bytes = std::fs::read(&path).unwrap();
    let raw = raw::parse(&path, &bytes).unwrap();
    let at = raw.get("FORCE_PLATFORM", "CHANNEL").unwrap().data_offset;
    bytes[at] = 99;
    let err = parse_trial_c3d(
        &path,
        &bytes,
        &C3dOptions {
            plate: Some(1),
            travel: None,
        },
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains(
            "FORCE_PLATFORM:CHANNEL of plate 1 names analog channel 99, but the file has 12"
        ),
        "{msg}"
    );
    for internal in ["Byte(", "Int(", "Float(", "InvalidData", "{", "u16"] {
        assert!(!msg.contains(internal), "{msg}");
    }
}

/// Two copies of `two_plates`' take-off on two plates 902 mm apart (the same axes, so the
/// same lab forces), written with the channel signs `signs` (+1: the force on the athlete,
/// −1: on the plate).
fn twin_plates(signs: [f64; 2]) -> Vec<PlateSpec> {
    let active = two_plates(1.0, 2).remove(1);
    let mut first = active.clone();
    first.corners = dorn_corners(902.0);
    first.cop_lab.iter_mut().for_each(|c| c[1] += 0.902);
    first.sign = signs[0];
    let mut second = active;
    second.sign = signs[1];
    vec![first, second]
}

#[test]
fn of_plates_with_equal_impulses_the_first_is_chosen() {
    // Rule: without a plate asked for, the readable plate with the largest |vertical
    // impulse| is chosen; of equals, the first.
    // Source: by hand: the two plates hold the same channel values (the same force in the
    // same plate axes; only the position and so the moments differ), so their impulses
    // are equal to the last bit: plate 1, not 2.
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "twins.c3d");
    write(&path, RATE, &twin_plates([1.0, 1.0]), 1.0, None);
    let bytes = std::fs::read(&path).unwrap();
    let (_, plate) = parse_plate(&path, &bytes, &C3dOptions::default()).unwrap();
    assert_eq!(
        plate.k + 1,
        1,
        "two plates with equal impulses: the first must be chosen"
    );
}

#[test]
fn the_impulse_that_chooses_the_plate_is_signless() {
    // Rule: the plate is chosen by the size of its vertical impulse, ∫ F_up dt = Σ F_up ·
    // dt, whatever the software's sign convention: a force on the plate (−) weighs as
    // much as the same force on the athlete (+).
    // Source: by hand: plate 1 stores the take-off as the force on the plate (every
    // channel negated, exactly), plate 2 the same take-off as the force on the athlete:
    // impulses −J and +J, |−J| = |J|, a tie, so plate 1 (the first) is chosen and turned
    // to face the athlete, giving exactly plate 2's forces. (Σ F_up + dt instead of
    // Σ F_up · dt would weigh |−S + 0.001| < |S + 0.001| and choose plate 2.)
    let dir = tempfile::tempdir().unwrap();
    let path = tmp(&dir, "mirrored.c3d");
    write(&path, RATE, &twin_plates([-1.0, 1.0]), 1.0, None);
    let bytes = std::fs::read(&path).unwrap();
    let (trial, plate) = parse_plate(&path, &bytes, &C3dOptions::default()).unwrap();
    assert_eq!(
        plate.k + 1,
        1,
        "the force-on-the-plate plate has the same |impulse| and comes first: plate 1"
    );
    let second = C3dOptions {
        plate: Some(2),
        travel: None,
    };
    let (other, _) = parse_plate(&path, &bytes, &second).unwrap();
    assert_eq!(
        trial.fy_n, other.fy_n,
        "plate 1, turned to face the athlete, holds plate 2's vertical force"
    );
    assert!(
        trial.fy_n.iter().any(|f| *f > 2000.0),
        "the vertical force is upwards, on the athlete"
    );
}
