//! Hardening from the audit (issue 15): input files and values. Each case is a file the
//! audit gave the binary; each must be refused with exit 2 and a message naming the file,
//! the line or column where there is one, and the fix (or, for clipping, fitted with the
//! clipped samples censored and said so).

use super::common::*;
use super::{bad, contact_csv, demo_negated, trial, META};
use std::path::{Path, PathBuf};

/// The demo trial with its lines passed through `edit` (header included), beside a copy of
/// its sidecar, as `name.csv`.
fn demo_edited(dir: &Path, name: &str, edit: impl Fn(usize, &str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let out: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| edit(i, l) + "\n")
        .collect();
    let sidecar = std::fs::read_to_string(fixture("trials/demo.json")).unwrap();
    trial(dir, name, &out, Some(&sidecar))
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_as_a_trial_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.csv");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    // Opening a FIFO blocks until a writer comes: that the message arrives
    // at all shows it was refused without being opened.
    bad(
        dir.path(),
        &fifo,
        &[],
        &[
            "pipe.csv is a FIFO (named pipe), not a trial file",
            "regular file",
        ],
    );
    let zero = dir.path().join("zero.csv");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    bad(
        dir.path(),
        &zero,
        &[],
        &["zero.csv is a device, not a trial file"],
    );
}

#[cfg(unix)]
#[test]
fn a_sidecar_that_is_a_folder_or_a_fifo_is_an_error_with_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    let csv = trial(
        dir.path(),
        "j",
        &contact_csv(1800.0, &[(0.05, 0.17)], 0.25),
        None,
    );
    std::fs::create_dir(dir.path().join("j.json")).unwrap();
    bad(
        dir.path(),
        &csv,
        &[],
        &["j.json is a folder, not a sidecar", "remove or rename"],
    );
    std::fs::remove_dir(dir.path().join("j.json")).unwrap();
    std::process::Command::new("mkfifo")
        .arg(dir.path().join("j.json"))
        .status()
        .unwrap();
    bad(
        dir.path(),
        &csv,
        &[],
        &["j.json is a FIFO (named pipe), not a sidecar"],
    );
}

#[test]
fn a_folder_as_a_manifest_trial_is_called_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("jump1.csv")).unwrap();
    std::fs::write(dir.path().join("m.csv"), "trial,file\na,jump1.csv\n").unwrap();
    let (c, _, err) = run(dir.path(), &["batch", "m.csv", "--out", "fits"]);
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("m.csv line 2, column file:")
            && err.contains("jump1.csv is a folder, not a trial file"),
        "{err}"
    );
    assert!(!err.contains("does not exist"), "{err}");
}

#[test]
fn a_mass_of_zero_in_the_manifest_names_the_manifest_line() {
    let dir = tempfile::tempdir().unwrap();
    trial(
        dir.path(),
        "j",
        &contact_csv(1800.0, &[(0.05, 0.17)], 0.25),
        Some(META),
    );
    std::fs::write(
        dir.path().join("m.csv"),
        "trial,file,mass_kg\na,j.csv,75\nb,j.csv,0\n",
    )
    .unwrap();
    let (c, _, err) = run(dir.path(), &["batch", "m.csv", "--out", "fits"]);
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("m.csv line 3, column mass_kg: mass_kg = 0: a mass must be positive"),
        "{err}"
    );
    assert!(!dir.path().join("fits").join("a.json").exists());
}

#[test]
fn forces_no_plate_measures_are_bad_input_named_by_their_line() {
    let dir = tempfile::tempdir().unwrap();
    // Line 60 of the demo trial is inside the contact; line 20 in the flight before it.
    for (value, line, needle) in [
        ("1e308", 60, "is above 50 kN"),
        ("1e30", 60, "is above 50 kN"),
        ("1e16", 60, "is above 50 kN"),
        ("1e6", 60, "is above 50 kN"),
        ("3000", 20, "is more than 50 times its neighbours"),
    ] {
        let name = format!("spike_{}", value.replace('+', ""));
        let path = demo_edited(dir.path(), &name, |i, l| {
            if i + 1 == line {
                let cells: Vec<&str> = l.split(',').collect();
                format!("{},{},{value}", cells[0], cells[1])
            } else {
                l.to_string()
            }
        });
        bad(
            dir.path(),
            &path,
            &[],
            &[
                &format!("{name}.csv line {line}, column fy_N:"),
                needle,
                "remove the sample or interpolate it",
            ],
        );
        // The report is never asked to draw it: the same refusal, no hang.
        let (c, _, err) = run(
            dir.path(),
            &[
                "fit",
                path.to_str().unwrap(),
                "--model",
                "spring-mass",
                "--report",
                "rep",
            ],
        );
        assert_eq!(c, 2, "{err}");
    }
}

#[test]
fn times_in_milliseconds_say_divide_by_1000_and_time_ms_is_read() {
    let dir = tempfile::tempdir().unwrap();
    // Times × 1000 under time_s (what renaming time_ms to time_s gives).
    let x1000 = demo_edited(dir.path(), "x1000", |i, l| {
        if i == 0 {
            return l.to_string();
        }
        let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
        cells[0] = format!("{}", cells[0].parse::<f64>().unwrap() * 1000.0);
        cells.join(",")
    });
    bad(
        dir.path(),
        &x1000,
        &[],
        &[
            "x1000.csv column time_s",
            "the times look like milliseconds",
            "divide the times by 1000",
        ],
    );
    // The same file with its column named time_ms is read in milliseconds: the demo's fit.
    let ms = demo_edited(dir.path(), "ms", |i, l| {
        if i == 0 {
            return l.replacen("time_s", "time_ms", 1);
        }
        let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
        cells[0] = format!("{}", cells[0].parse::<f64>().unwrap() * 1000.0);
        cells.join(",")
    });
    let v = run_json(
        dir.path(),
        &[
            "fit",
            ms.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--json",
        ],
        0,
    );
    let tc = v["measured_contact_time_s"].as_f64().unwrap();
    assert!((0.1..0.2).contains(&tc), "{tc}");
    // Another millisecond name gets the advice to call it time_ms or divide by 1000.
    let other = demo_edited(dir.path(), "tms", |i, l| {
        if i == 0 {
            l.replacen("time_s", "t_ms", 1)
        } else {
            l.to_string()
        }
    });
    bad(
        dir.path(),
        &other,
        &[],
        &["rename it to time_ms", "divide it by 1000"],
    );
}

#[test]
fn a_utf16_trial_says_save_as_utf8_without_raw_nul_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let mut bytes = vec![0xFF, 0xFE];
    for u in text.encode_utf16() {
        bytes.extend_from_slice(&u.to_le_bytes());
    }
    let path = dir.path().join("u16.csv");
    std::fs::write(&path, bytes).unwrap();
    let (c, _, err) = run(dir.path(), &["fit", path.to_str().unwrap()]);
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("saved as UTF-16") && err.contains("save it as UTF-8"),
        "{err}"
    );
    assert!(!err.contains('\0') && !err.contains("missing"), "{err:?}");
}

#[test]
fn sidecar_numbers_json_lacks_and_duplicate_keys_get_their_own_fix() {
    let dir = tempfile::tempdir().unwrap();
    let csv = contact_csv(1800.0, &[(0.05, 0.17)], 0.25);
    for (name, side, needles) in [
        (
            "nan",
            r#"{"mass_kg": NaN, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            vec!["nan.json line 1: NaN is not a JSON number", "write a finite number"],
        ),
        (
            "inf",
            r#"{"mass_kg": Infinity, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            vec!["Infinity is not a JSON number"],
        ),
        (
            "huge",
            r#"{"mass_kg": 1e400, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            vec!["1e400 is not a JSON number", "1.8e308"],
        ),
        (
            "dup",
            "{\"mass_kg\": 75,\n \"touchdown_velocity_m_s\": [8.2, 0],\n \"leg_length_m\": 1.19,\n \"angle_of_attack_deg\": 65,\n \"mass_kg\": 57}",
            vec!["dup.json line 5: key \"mass_kg\" appears twice (first on line 1)", "remove the duplicate"],
        ),
    ] {
        let path = trial(dir.path(), name, &csv, Some(side));
        let (c, _, err) = run(dir.path(), &["fit", path.to_str().unwrap()]);
        assert_eq!(c, 2, "{err}");
        for n in needles {
            assert!(err.contains(n), "`{n}` not in {err}");
        }
        assert!(!err.contains("quote the keys"), "{err}");
    }
}

#[test]
fn trailing_commas_make_an_empty_column_that_is_ignored_or_named() {
    let dir = tempfile::tempdir().unwrap();
    // Two trailing commas on every line, header included: accepted.
    let two = demo_edited(dir.path(), "two", |_, l| format!("{l},,"));
    let (c, _, err) = run(
        dir.path(),
        &[
            "fit",
            two.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
        ],
    );
    assert_eq!(c, 0, "{err}");
    // An empty name inside the header: named, never `column : ""`.
    let mid = demo_edited(dir.path(), "mid", |i, l| {
        if i == 0 {
            "time_s,,fx_N,fy_N".to_string()
        } else {
            let c: Vec<&str> = l.split(',').collect();
            format!("{},,{},{}", c[0], c[1], c[2])
        }
    });
    bad(
        dir.path(),
        &mid,
        &[],
        &[
            "mid.csv line 1: the header's column 2 has no name",
            "name the column, or remove it",
        ],
    );
    // More trailing cells in the rows than the header has empty names: the fix says why.
    let rows = demo_edited(dir.path(), "rows", |i, l| {
        if i == 0 {
            format!("{l},")
        } else {
            format!("{l},,1")
        }
    });
    let (c, _, err) = run(dir.path(), &["fit", rows.to_str().unwrap()]);
    assert_eq!(c, 2, "{err}");
    assert!(!err.contains("column :"), "{err}");
}

#[test]
fn fx_against_the_direction_of_travel_is_refused_with_negate_fx() {
    let dir = tempfile::tempdir().unwrap();
    let fx = demo_negated(dir.path(), "fx_N");
    bad(
        dir.path(),
        &fx,
        &[],
        &[
            "negated_fx_N.csv, column fx_N: the horizontal force pushes forward in the first half",
            "+1.10 body weights",
            "negate fx_N (multiply the column by -1)",
        ],
    );
}

#[test]
fn a_clipped_trial_is_fitted_with_the_clipped_samples_censored_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    // The demo trial clipped at 80 % of its peak.
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let peak = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    let level = (0.8 * peak).round();
    let path = demo_edited(dir.path(), "clipped", |i, l| {
        if i == 0 {
            return l.to_string();
        }
        let c: Vec<&str> = l.split(',').collect();
        let fy: f64 = c[2].parse().unwrap();
        format!("{},{},{}", c[0], c[1], fy.min(level))
    });
    let (c, out, err) = run(
        dir.path(),
        &[
            "fit",
            path.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--json",
        ],
    );
    assert_eq!(c, 0, "{err}");
    assert!(
        err.contains("probably saturated") && err.contains("censored"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["censored"]["fy_max_N"].as_f64(), Some(level), "{out}");
    assert!(v["censored"]["samples"].as_u64().unwrap() >= 3, "{out}");
    // The shipped trial is not clipped: no such key.
    let v = run_json(
        dir.path(),
        &[
            "fit",
            fixture("trials/demo.csv").to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--json",
        ],
        0,
    );
    assert!(v["censored"].is_null());
}

#[test]
fn an_absurd_rayon_thread_count_is_refused_before_any_work() {
    // Source: the audit: RAYON_NUM_THREADS=5000 made a spring-mass fit of
    // the demo run for over a minute (5000 threads for a GA of 100). The
    // limit is the one of --jobs, 256; 0 and empty mean one per core.
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv");
    let fit = |threads: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_takeoff"))
            .args(["fit", demo.to_str().unwrap(), "--model", "spring-mass"])
            .args(["--bootstrap", "0", "--json", "-q"])
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(dir.path())
            .output()
            .unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (c, err) = fit("5000");
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("RAYON_NUM_THREADS=5000: at most 256"), "{err}");
    let (c, err) = fit("two");
    assert_eq!(c, 2, "{err}");
    assert!(
        err.contains("RAYON_NUM_THREADS=two: not a whole number"),
        "{err}"
    );
    // At the limit and at the defaults the fit runs.
    for ok in ["256", "0", "", "1"] {
        let (c, err) = fit(ok);
        assert_eq!(c, 0, "RAYON_NUM_THREADS={ok:?}: {err}");
    }
    let (c, _) = fit("257");
    assert_eq!(c, 2, "one above the limit");
}
