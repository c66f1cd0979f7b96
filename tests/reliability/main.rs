//! Reliability of the binary: bad input gets exit code 2 and a message that
//! names the file and the fix; nothing half-written; an interrupted batch
//! resumes; the same seed gives byte-identical results at any thread count;
//! a fit that runs out of budget says so with its own exit code.

#[path = "../common/mod.rs"]
mod common;
mod fuzz;
mod input;
mod model;
mod output;

use common::*;
use std::path::Path;

/// Runs `fit` on a file and expects exit 2 with all `needles` in stderr.
fn bad(dir: &Path, file: &Path, extra: &[&str], needles: &[&str]) {
    let mut args = vec![
        "fit",
        file.to_str().unwrap(),
        "--model",
        "spring-mass",
        "--bootstrap",
        "0",
    ];
    args.extend_from_slice(extra);
    let (c, out, err) = run(dir, &args);
    assert_eq!(c, 2, "{file:?}: exit {c}\nstdout {out}\nstderr {err}");
    for n in needles {
        assert!(err.contains(n), "{file:?}: `{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

/// Writes a trial CSV with a sidecar into `dir`.
fn trial(dir: &Path, name: &str, csv: &str, sidecar: Option<&str>) -> std::path::PathBuf {
    let p = dir.join(format!("{name}.csv"));
    std::fs::write(&p, csv).unwrap();
    if let Some(s) = sidecar {
        std::fs::write(dir.join(format!("{name}.json")), s).unwrap();
    }
    p
}

const META: &str = r#"{"mass_kg": 75, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#;

/// A contact: 50 ms flight, a half-sine of 120 ms, 50 ms flight, at 1 kHz.
fn contact_csv(peak: f64, contacts: &[(f64, f64)], total: f64) -> String {
    let mut s = String::from("time_s,fx_N,fy_N\n");
    let n = (total * 1000.0) as usize;
    for i in 0..n {
        let t = i as f64 / 1000.0;
        let mut f = 0.0;
        for &(a, b) in contacts {
            if t > a && t < b {
                f = peak * (std::f64::consts::PI * (t - a) / (b - a)).sin();
            }
        }
        s += &format!("{t},{},{}\n", -0.1 * f, f);
    }
    s
}

#[test]
fn reader_errors_reach_the_user_with_file_and_fix() {
    let dir = tempfile::tempdir().unwrap();
    let io = |n: &str| fixture(&format!("io/{n}"));
    bad(
        dir.path(),
        &io("bad_empty.csv"),
        &[],
        &["bad_empty.csv", "empty"],
    );
    bad(
        dir.path(),
        &io("bad_header_misnamed.csv"),
        &[],
        &["rename column"],
    );
    bad(
        dir.path(),
        &io("bad_nan.csv"),
        &[],
        &["line", "not a finite number"],
    );
    bad(
        dir.path(),
        &io("bad_decimal_comma.csv"),
        &[],
        &["decimal separator"],
    );
    bad(
        dir.path(),
        &io("bad_time_duplicated.csv"),
        &[],
        &["duplicated"],
    );
    bad(
        dir.path(),
        &io("bad_time_gap.csv"),
        &[],
        &["irregular sampling"],
    );
    bad(
        dir.path(),
        &io("bad_kilonewtons.csv"),
        &[],
        &["kilonewtons"],
    );
    bad(
        dir.path(),
        &io("bad_sidecar_key.csv"),
        &[],
        &["did you mean"],
    );
    bad(
        dir.path(),
        &io("bad_sidecar_type.csv"),
        &[],
        &["bad_sidecar_type.json"],
    );
    bad(dir.path(), &io("bad_too_short.csv"), &[], &["at least 10"]);
}

#[test]
fn metadata_problems_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let csv = contact_csv(1800.0, &[(0.05, 0.17)], 0.25);
    // Missing sidecar: say which values are missing and how to give them.
    let p = trial(dir.path(), "nometa", &csv, None);
    bad(
        dir.path(),
        &p,
        &[],
        &[
            "nometa.csv",
            "touch-down state is incomplete",
            "--set mass_kg=",
        ],
    );
    // ... and --set fills it in.
    let (c, out, err) = run(
        dir.path(),
        &[
            "fit",
            p.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--set",
            "mass_kg=75",
            "--set",
            "vx_m_s=8.2",
            "--set",
            "vy_m_s=0",
            "--set",
            "leg_length_m=1.19",
            "--set",
            "angle_of_attack_deg=65",
            "--json",
        ],
    );
    let doc: serde_json::Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    assert_eq!(c, fit_exit(&doc), "{err}");
    // Implausible values.
    for (meta, needle) in [
        (
            r#"{"mass_kg": -3, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            "mass",
        ),
        (
            r#"{"mass_kg": 75, "touchdown_velocity_m_s": [18, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            "15 m/s",
        ),
        (
            r#"{"mass_kg": 75, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 2.4, "angle_of_attack_deg": 65}"#,
            "leg",
        ),
        (
            r#"{"mass_kg": 75, "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 110}"#,
            "angle",
        ),
        (
            r#"{"mass_kg": "seventy", "touchdown_velocity_m_s": [8.2, 0], "leg_length_m": 1.19, "angle_of_attack_deg": 65}"#,
            "mass_kg",
        ),
    ] {
        let p = trial(dir.path(), "meta", &csv, Some(meta));
        bad(dir.path(), &p, &[], &["meta", needle]);
    }
}

#[test]
fn contact_problems_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let flat = contact_csv(0.0, &[], 0.3);
    // A recording with no contact at all: the units check speaks first.
    bad(
        dir.path(),
        &trial(dir.path(), "flat", &flat, Some(META)),
        &[],
        &["flat.csv", "holds a contact"],
    );
    let two = contact_csv(1800.0, &[(0.05, 0.17), (0.3, 0.42)], 0.5);
    let p = trial(dir.path(), "two", &two, Some(META));
    bad(
        dir.path(),
        &p,
        &[],
        &[
            "two.csv",
            "contact",
            "hint: pass --contact N to choose one (1 to 2)",
        ],
    );
    // The contact asked for does not exist: the range to choose from.
    bad(
        dir.path(),
        &p,
        &["--contact", "3"],
        &["contact 3 was asked for", "hint: pass --contact 1 to 2"],
    );
    let cut = contact_csv(1800.0, &[(0.05, 0.4)], 0.2);
    bad(
        dir.path(),
        &trial(dir.path(), "cut", &cut, Some(META)),
        &[],
        &["cut.csv"],
    );
}

#[test]
fn a_manifest_naming_a_missing_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.csv"),
        "trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\njump01,nowhere.csv,,,,,\n",
    )
    .unwrap();
    let (c, _, err) = run(dir.path(), &["batch", "m.csv", "--out", "fits"]);
    assert_eq!(c, 2);
    assert!(
        err.contains("m.csv") && err.contains("line 2") && err.contains("nowhere.csv"),
        "{err}"
    );
    // Nothing was written.
    assert!(!dir.path().join("fits/summary.csv").exists());
}

#[test]
fn a_failed_jump_of_a_batch_says_which_flag_would_help() {
    let dir = tempfile::tempdir().unwrap();
    let csv = contact_csv(1800.0, &[(0.05, 0.17)], 0.25);
    trial(dir.path(), "nometa", &csv, None);
    std::fs::write(
        dir.path().join("m.csv"),
        "trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\njump01,nometa.csv,75,,,1.19,65\n",
    )
    .unwrap();
    let (c, _, err) = run(
        dir.path(),
        &["batch", "m.csv", "--out", "fits", "--bootstrap", "0"],
    );
    assert_eq!(c, 1, "{err}");
    let summary = std::fs::read_to_string(dir.path().join("fits/summary.csv")).unwrap();
    for text in [&err, &summary] {
        assert!(
            text.contains("touchdown_velocity_m_s missing")
                && text.contains("pass --set vx_m_s=… --set vy_m_s=…"),
            "{text}"
        );
    }
}

#[test]
fn a_truncated_c3d_file_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("broken.c3d");
    std::fs::write(&p, [0x02u8, 0x50, 0, 0, 0, 0, 0, 0]).unwrap();
    bad(dir.path(), &p, &[], &["broken.c3d"]);
}

#[test]
fn the_same_seed_gives_byte_identical_json_at_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv");
    let args = [
        "fit",
        demo.to_str().unwrap(),
        "--model",
        "spring-mass-lengthening",
        "--json",
        "--bootstrap",
        "40",
        "--seed",
        "9",
    ];
    let once = |threads: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_takeoff"))
            .args(args)
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    let (a, b, c) = (once("1"), once("2"), once("2"));
    assert_eq!(a, b, "1 vs 2 threads differ");
    assert_eq!(b, c, "two runs differ");
    // Provenance is recorded.
    let v: serde_json::Value = serde_json::from_slice(&a).unwrap();
    assert_eq!(v["seed"].as_u64(), Some(9));
    assert!(v["tool_version"].is_string() && v["settings"]["ga"]["population"].is_number());
    let checksum = v["input_checksum"].as_str().unwrap();
    assert_eq!(checksum.len(), 64, "sha256 hex of the input");
}

#[test]
fn a_fit_out_of_budget_exits_3_and_still_reports_its_best_point() {
    let dir = tempfile::tempdir().unwrap();
    // A real stance: ten free parameters in a sloppy landscape, which one
    // evaluation budget of Levenberg–Marquardt cannot finish (on the demo's
    // synthetic stance a GA of 4 can land where LM stalls at once, and
    // stalling counts as converged).
    let demo = fixture("real/fukuchi2017/RBDS008_rearfoot_stance001.csv");
    let (c, out, err) = run(
        dir.path(),
        &[
            "fit",
            demo.to_str().unwrap(),
            "--model",
            "two-mass",
            "--json",
            "--bootstrap",
            "0",
            "--population",
            "4",
            "--generations",
            "1",
            "--patience",
            "1",
        ],
    );
    assert_eq!(c, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["converged"], false);
    assert!(v["termination"].as_str().unwrap().contains("limit"));
    assert!(v["rmse_N"].as_f64().unwrap().is_finite());
}

#[test]
fn an_interrupted_batch_keeps_finished_jumps_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let squad = fixture("squad");
    let mut m = String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for j in 1..=8 {
        m += &format!(
            "jump{j:02},{},,,,,\n",
            squad.join(format!("jump{j:02}.csv")).display()
        );
    }
    std::fs::write(dir.path().join("m.csv"), m).unwrap();
    let args = [
        "batch",
        "m.csv",
        "--model",
        "two-mass",
        "--out",
        "fits",
        "--bootstrap",
        "0",
        "--jobs",
        "1",
    ];
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args(args)
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once two results exist (the jumps' fit documents; the batch's
    // summary.json is written last).
    let fits = dir.path().join("fits");
    let count = || {
        std::fs::read_dir(&fits)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                    .filter(|e| e.file_name() != "summary.json")
                    .count()
            })
            .unwrap_or(0)
    };
    let start = std::time::Instant::now();
    while count() < 2 && start.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = count();
    assert!((2..8).contains(&done), "{done} results when killed");
    // Every result on disk is complete JSON (atomic writes), no temporary files left visible as results.
    let mut kept = Vec::new();
    for e in std::fs::read_dir(&fits).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let text = std::fs::read_to_string(&p).unwrap();
            let v: serde_json::Value = serde_json::from_str(&text).expect("complete JSON");
            assert!(v["parameters"].is_object());
            kept.push((p, text));
        }
    }
    let mut resume = args.to_vec();
    resume.push("--resume");
    let (c, out, err) = run(dir.path(), &resume);
    assert_eq!(c, 0, "{out}{err}");
    assert!(
        out.contains(&format!("{done} kept from an earlier run")),
        "{out}"
    );
    assert_eq!(count(), 8);
    for (p, text) in kept {
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            text,
            "{p:?} was refitted"
        );
    }
    let summary = std::fs::read_to_string(fits.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 9);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fits.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["kind"], "batch");
    assert_eq!(summary["jumps"].as_array().unwrap().len(), 8);
}

/// The demo trial with one force column negated, beside a copy of its sidecar.
fn demo_negated(dir: &Path, column: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(fixture("trials/demo.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let col = header.split(',').position(|c| c == column).unwrap();
    let mut out = format!("{header}\n");
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        let v: f64 = cells[col].parse().unwrap();
        cells[col] = format!("{}", -v);
        out += &cells.join(",");
        out.push('\n');
    }
    let sidecar = std::fs::read_to_string(fixture("trials/demo.json")).unwrap();
    trial(dir, &format!("negated_{column}"), &out, Some(&sidecar))
}

// Issue 12's sign checks: a vertical force on the plate is named as such (not as
// kilonewtons) and refused with the fix; a horizontal axis against the direction of
// travel is a warning with the fix, and the fit goes on.
#[test]
fn force_signs_are_checked_with_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    let fy = demo_negated(dir.path(), "fy_N");
    bad(
        dir.path(),
        &fy,
        &[],
        &[
            "negated_fy_N.csv, column fy_N",
            "so it is the force on the plate, not on the athlete",
            "multiply fy_N by -1",
        ],
    );
    let (_, _, err) = run(
        dir.path(),
        &["fit", fy.to_str().unwrap(), "--model", "spring-mass"],
    );
    assert!(!err.contains("kilonewtons"), "{err}");

    // fx negated on the demo trial (+1.1 BW forward in the first half) is refused:
    // tests/reliability/input.rs::fx_against_the_direction_of_travel_is_refused_with_negate_fx.
    // The shipped trial itself brakes first: no such warning.
    let (c, _, err) = run(
        dir.path(),
        &[
            "fit",
            fixture("trials/demo.csv").to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
        ],
    );
    assert_eq!(c, 0, "{err}");
    assert!(!err.contains("pushes forward"), "{err}");
}
