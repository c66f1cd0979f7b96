//! Synthetic take-offs recorded like real force plates
//! (`fixtures/realistic/`, made by `examples/make_realistic.rs`): coloured
//! noise, hum and drift at measured magnitudes, zero-thresholded plates,
//! 300 and 1500 Hz, wrong sidecars, stance-only records. Each fixture's
//! `NAME.truth.json` holds the truth and the verdict a correct tool should
//! reach (`expected`, issue 12). These tests hold what the tool does today
//! and must keep doing: every file reads as written, the contact is found
//! where the truth puts it, and the measured passive peak is where the
//! model's is. The expected verdicts are data for issue 12; the
//! touch-down-state verdicts of the `sidecar-*` fixtures and the controls are
//! tests below.

mod common;

use common::*;
use serde_json::Value;
use std::path::PathBuf;

/// Every fixture's name, from its truth file.
fn names() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(fixture("realistic"))
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".truth.json").map(String::from)
        })
        .collect();
    v.sort();
    v
}

fn truth(name: &str) -> Value {
    let text = std::fs::read_to_string(fixture(&format!("realistic/{name}.truth.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn csv(name: &str) -> PathBuf {
    fixture(&format!("realistic/{name}.csv"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn every_case_of_issue_12_has_a_fixture() {
    // Issue 12, item 5, and the fixtures' brief: controls with coloured
    // noise for two truths, two hidden effects, zero-thresholded plates,
    // 300 and 1500 Hz, two wrong sidecars, stance-only records.
    let n = names();
    for want in [
        "control-lengthening",
        "control-two-mass",
        "cop-shift",
        "leg-damping",
        "zero-threshold",
        "zero-threshold-quiet",
        "rate-300hz",
        "rate-1500hz",
        "sidecar-angle-plus6",
        "sidecar-vy-plus0.3",
        "stance-only-no-flight-before",
        "stance-only-no-flight-after",
        "stance-cut-start",
    ] {
        assert!(n.iter().any(|x| x == want), "no fixture {want} in {n:?}");
    }
    for name in &n {
        let t = truth(name);
        for key in [
            "significant",
            "first_candidate",
            "touchdown_state_flagged",
            "passive_peak",
        ] {
            assert!(t["expected"].get(key).is_some(), "{name}: expected.{key}");
        }
        // Coloured noise everywhere: lag-1 0.2 at 1 kHz, the same
        // correlation time at other rates.
        let rate = f(&t["recording"]["rate_hz"]);
        let lag1 = f(&t["recording"]["ar1_noise"]["fy"]["lag1"]);
        assert!((lag1 - 0.2f64.powf(1000.0 / rate)).abs() < 1e-12, "{name}");
    }
}

#[test]
fn every_fixture_reads_as_its_truth_says() {
    for name in names() {
        let t = truth(&name);
        let trial = takeoff_io::read_trial_file(&csv(&name), &Default::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let file = &t["file"];
        assert_eq!(
            trial.len() as u64,
            file["n_samples"].as_u64().unwrap(),
            "{name}"
        );
        // The sampling rate as recorded (300, 1000 or 1500 Hz), from the
        // time column rounded to 1 µs.
        let rate = f(&t["recording"]["rate_hz"]);
        assert!(
            (trial.sample_rate_hz / rate - 1.0).abs() < 1e-3,
            "{name}: {} Hz read, {rate} Hz recorded",
            trial.sample_rate_hz
        );
        // Exact zeros: as many as the truth counts, in fy and fx together,
        // and only on a zero-thresholded plate.
        let zeros = trial.fy_n.iter().filter(|v| **v == 0.0).count() as u64;
        assert_eq!(zeros, file["exact_zeros_fy"].as_u64().unwrap(), "{name}");
        let thresholded = f(&t["recording"]["zero_below_N"]) > 0.0;
        assert_eq!(zeros > 0, thresholded, "{name}: {zeros} exact zeros");
        for (x, y) in trial.fx_n.iter().zip(&trial.fy_n) {
            if *y == 0.0 {
                assert_eq!(*x, 0.0, "{name}: fx not zeroed with fy");
            }
        }
        if name == "zero-threshold-quiet" {
            // Every flight sample is zero, as on the Dorn and UWA plates.
            let flight = file["flight_samples_before"].as_u64().unwrap()
                + file["flight_samples_after"].as_u64().unwrap();
            assert_eq!(zeros, flight);
        }
        // The sidecar says what the truth says it says (wrong on purpose
        // in the sidecar-* fixtures).
        let side = &t["sidecar"];
        assert_eq!(
            trial.meta.angle_of_attack_deg,
            side["angle_of_attack_deg"].as_f64()
        );
        assert_eq!(
            trial.meta.touchdown_velocity_m_s.map(|v| v[1]),
            side["vy_m_s"].as_f64()
        );
        let err = &side["error"];
        assert!(
            (f(&side["angle_of_attack_deg"])
                - f(&side["true_angle_of_attack_deg"])
                - f(&err["angle_of_attack_deg"]))
            .abs()
                < 1e-9
        );
        assert!((f(&side["vy_m_s"]) - f(&side["true_vy_m_s"]) - f(&err["vy_m_s"])).abs() < 1e-9);
    }
}

/// `takeoff fit` with a cheap model: (exit code, result, stderr).
fn cheap_fit(name: &str) -> (i32, Option<Value>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = csv(name);
    let (code, out, err) = run(
        dir.path(),
        &[
            "fit",
            path.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--json",
            "--bootstrap",
            "0",
            "--population",
            "20",
            "--generations",
            "5",
        ],
    );
    (code, serde_json::from_str(&out).ok(), err)
}

#[test]
fn the_contact_is_found_where_the_truth_puts_it() {
    for name in names() {
        let t = truth(&name);
        let dt = 1.0 / f(&t["recording"]["rate_hz"]);
        let (td, to) = (
            f(&t["contact"]["touchdown_s"]),
            f(&t["contact"]["takeoff_s"]),
        );
        let (code, v, err) = cheap_fit(&name);
        let stance_only =
            t["file"]["flight_samples_before"] == 0 || t["file"]["flight_samples_after"] == 0;
        if !stance_only {
            assert_eq!(code, 0, "{name}: {err}");
            let c = &v.unwrap()["contact"];
            // Within one sample of the true touch-down and take-off, under
            // coloured noise, drift, zeros and every rate.
            assert!(
                (f(&c["touchdown_s"]) - td).abs() <= dt,
                "{name}: touch-down at {} s, truly {td} s",
                c["touchdown_s"]
            );
            assert!(
                (f(&c["takeoff_s"]) - to).abs() <= dt,
                "{name}: take-off at {} s, truly {to} s",
                c["takeoff_s"]
            );
            continue;
        }
        // A record without flight on one side: the contact is never cut
        // silently. Refused with the reason, or accepted with the warning
        // that names the side and the consequence (`checks::check_flight`).
        match code {
            2 => assert!(err.contains("cut off"), "{name}: {err}"),
            0 => {
                let side = if t["file"]["flight_samples_before"] == 0 {
                    "of flight before the contact"
                } else {
                    "of flight after the contact"
                };
                assert!(
                    err.contains("warning: only") && err.contains(side),
                    "{name}: accepted without the short-flight warning: {err}"
                );
                assert!(err.contains("may be short"), "{name}: {err}");
            }
            _ => panic!("{name}: exit {code}: {err}"),
        }
        if t["expected"]["contact_cut"] == true {
            // Three samples of the contact are missing from the file: it
            // cannot be found where it truly starts.
            assert!(td < -2.0 * dt, "{name}: touch-down {td} s");
        }
    }
}

#[test]
fn the_measured_passive_peak_is_where_the_model_has_it() {
    // The diagnosis reads the measured passive peak from the record; on
    // these fixtures the noise (≤ 11 N) is small beside the peak (5.7–7.3
    // kN), so it must land within 1 ms and 1% of the noise-free model's
    // (the truth's `passive_peak`), and not exist where the truth has none.
    for name in names() {
        let t = truth(&name);
        if t["file"]["flight_samples_before"] == 0 || t["file"]["flight_samples_after"] == 0 {
            continue;
        }
        let dir = tempfile::tempdir().unwrap();
        let path = csv(&name);
        let d = run_json(
            dir.path(),
            &[
                "diagnose",
                path.to_str().unwrap(),
                "--model",
                t["start_model"].as_str().unwrap(),
                "--json",
                "--bootstrap",
                "0",
            ],
            0,
        );
        let measured = &d["peaks"]["measured_passive"];
        match t["passive_peak"].as_object() {
            None => assert!(measured.is_null(), "{name}: passive peak {measured}"),
            Some(p) => {
                let (force, time) = (f(&measured[0]), f(&measured[1]));
                let (tf, tt) = (f(&p["force_N"]), f(&p["time_after_touchdown_s"]));
                assert!(
                    (force / tf - 1.0).abs() < 0.01,
                    "{name}: {force} N vs {tf} N"
                );
                assert!((time - tt).abs() <= 1e-3, "{name}: {time} s vs {tt} s");
            }
        }
    }
}

/// `takeoff diagnose NAME.csv --model START --json` (the truth's start model).
fn diagnose(name: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let t = truth(name);
    let path = csv(name);
    let start = t["start_model"].as_str().unwrap();
    let doc = run_json(
        dir.path(),
        &[
            "diagnose",
            path.to_str().unwrap(),
            "--model",
            start,
            "--json",
            "--bootstrap",
            "0",
        ],
        0,
    );
    doc
}

/// The `touchdown-state` candidate of a diagnosis.
fn touchdown_candidate(d: &Value) -> &Value {
    d["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["effect"] == "touchdown-state")
        .unwrap_or_else(|| panic!("no touchdown-state candidate: {}", d["candidates"]))
}

/// The estimate of `quantity` by `method` in a diagnosis's touch-down check.
fn estimate<'a>(d: &'a Value, quantity: &str, method: &str) -> &'a Value {
    d["touchdown_check"]["estimates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["quantity"] == quantity && e["method"] == method)
        .unwrap_or_else(|| panic!("no {method} estimate of {quantity}"))
}

/// The fitted value of `name` in a candidate's refit.
fn fitted(c: &Value, name: &str) -> f64 {
    c["fitted"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p[0] == name)
        .map(|p| f(&p[1]))
        .unwrap_or_else(|| panic!("{name} not fitted: {}", c["fitted"]))
}

// Issue 12: before, the diagnosis blamed `cop-shift` for a sidecar whose
// angle is 6° off (k 11.4 kN/m against the truth's 16). Measured on this
// branch: the contact time implies 66.6° (truth 65°, sidecar 71°), the refit
// finds 64.94° and the RMSE falls from 124.8 N to 8.0 N (noise floor 8.0 N).
#[test]
fn sidecar_angle_plus6_the_touchdown_state_comes_first_and_recovers_the_angle() {
    let name = "sidecar-angle-plus6";
    let t = truth(name);
    let d = diagnose(name);
    let truth_angle = f(&t["sidecar"]["true_angle_of_attack_deg"]);
    let c = &d["candidates"][0];
    assert_eq!(c["effect"], "touchdown-state", "{}", d["verdict"]);
    assert_eq!(c["significant"], true);
    assert_eq!(c["signature_present"], true);
    // The refit recovers the truth within 0.5° (measured 0.06°).
    let a = fitted(c, "angle_of_attack_deg");
    assert!((a - truth_angle).abs() < 0.5, "refit angle {a}");
    // …and reaches the noise floor (within 10%).
    assert!(f(&c["rmse_after_N"]) < 1.1 * f(&d["noise_floor_N"]));
    let check = &d["touchdown_check"];
    assert_eq!(check["consistent"], false);
    assert_eq!(f(&check["sidecar"]["angle_of_attack_deg"]), 71.0);
    // The model-free estimate lies within 2° of the truth (measured +1.6°)
    // and more than the 3° tolerance from the sidecar.
    let e = estimate(&d, "angle_of_attack_deg", "contact-time");
    assert!((f(&e["value"]) - truth_angle).abs() < 2.0, "{e}");
    assert_eq!(e["agrees"], false);
    let w = check["warnings"][0].as_str().unwrap();
    assert!(
        w.starts_with("angle of attack: the record's contact time implies 66.")
            && w.contains("the sidecar says 71.0 deg"),
        "{w}"
    );
    assert!(d["verdict"]
        .as_str()
        .unwrap()
        .starts_with("the touch-down state is wrong"));
}

// The truth note of `sidecar-vy-plus0.3`: with the wrong vy (0 instead of
// −0.3 m/s) the fit reaches the noise floor, the lengthening absorbing the
// error, so the residual cannot show it; the check must. Measured: the refit
// of the touch-down state finds vy −0.23 m/s, 0.23 m/s from the sidecar
// (tolerance 0.15), and flags it while not significant.
#[test]
fn sidecar_vy_plus0_3_is_flagged_by_the_touchdown_check() {
    let name = "sidecar-vy-plus0.3";
    let t = truth(name);
    let d = diagnose(name);
    let true_vy = f(&t["sidecar"]["true_vy_m_s"]);
    let check = &d["touchdown_check"];
    assert_eq!(check["consistent"], false, "{check}");
    let e = estimate(&d, "vy_m_s", "refit");
    assert_eq!(e["used"], true);
    assert!(f(&e["difference"]).abs() > 0.15, "{e}");
    assert!((f(&e["value"]) - true_vy).abs() < 0.1, "{e}");
    let c = touchdown_candidate(&d);
    assert_eq!(c["signature_present"], true);
    // The angle is right in this sidecar: the model-free estimate agrees.
    assert_eq!(
        estimate(&d, "angle_of_attack_deg", "contact-time")["agrees"],
        true
    );
    assert!(check["warnings"].as_array().unwrap().iter().any(|w| w
        .as_str()
        .unwrap()
        .starts_with("vertical velocity: the refit")));
}

// The controls: the sidecar holds the truth, so the touch-down state must
// not be significant and the check must agree (measured: contact-time
// estimates 66.7° and 62.4° for a true 65°; refit shifts of vy 0.14 and
// 0.01 m/s).
#[test]
fn on_the_controls_the_touchdown_state_is_not_significant() {
    for name in ["control-two-mass", "control-lengthening"] {
        let t = truth(name);
        let d = diagnose(name);
        let c = touchdown_candidate(&d);
        assert_eq!(c["significant"], false, "{name}: {c}");
        assert_eq!(c["signature_present"], false, "{name}: {c}");
        assert_eq!(d["touchdown_check"]["consistent"], true, "{name}");
        let e = estimate(&d, "angle_of_attack_deg", "contact-time");
        let truth_angle = f(&t["parameters"]["angle_of_attack_deg"]);
        assert!((f(&e["value"]) - truth_angle).abs() < 3.0, "{name}: {e}");
        assert!(d["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["significant"] == false));
    }
}

// Issue 12, item 1: where each value came from, in `fit --json`
// (`parameters.NAME.source`) and the text; the final free list printed.
#[test]
fn every_parameter_says_where_its_value_came_from() {
    let dir = tempfile::tempdir().unwrap();
    let path = csv("control-lengthening");
    let cheap = [
        "--bootstrap",
        "0",
        "--population",
        "20",
        "--generations",
        "5",
    ];
    let mut args = vec![
        "fit",
        path.to_str().unwrap(),
        "--model",
        "spring-mass-lengthening",
        "--set",
        "angle_of_attack_deg=64",
        "--set",
        "eps=0.0025",
        "--free",
        "-eps",
        "--json",
    ];
    args.extend(cheap);
    let v = run_json(dir.path(), &args, 0);
    let source = |n: &str| v["parameters"][n]["source"].as_str().unwrap().to_string();
    assert_eq!(source("mass_kg"), "sidecar");
    assert_eq!(source("vx_m_s"), "sidecar");
    assert_eq!(source("angle_of_attack_deg"), "set");
    assert_eq!(source("eps"), "set");
    assert_eq!(source("k"), "fitted");
    assert_eq!(source("touchdown_shift_s"), "fitted");
    assert_eq!(v["free"], serde_json::json!(["k", "touchdown_shift_s"]));
    // Not given and not free: the declared default.
    let mut args = vec![
        "fit",
        path.to_str().unwrap(),
        "--model",
        "spring-mass-lengthening",
        "--free",
        "k",
        "--json",
    ];
    args.extend(cheap);
    let v = run_json(dir.path(), &args, 0);
    assert_eq!(v["parameters"]["eps"]["source"], "default");
    assert_eq!(v["parameters"]["touchdown_shift_s"]["source"], "default");
    // The text prints the sources and the free list.
    let mut args = vec![
        "fit",
        path.to_str().unwrap(),
        "--model",
        "spring-mass-lengthening",
        "--free",
        "+angle_of_attack_deg",
    ];
    args.extend(cheap);
    let (code, out, err) = run(dir.path(), &args);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("  free: angle_of_attack_deg, k, eps, touchdown_shift_s\n"),
        "{out}"
    );
    // Freed: the fitted value, and the check compares with the sidecar's.
    assert!(
        out.contains("leg length 1.190 m (sidecar), angle of attack "),
        "{out}"
    );
    assert!(out.contains(" deg (fitted)\n"), "{out}");
    assert!(
        out.contains("    angle of attack: given 65.0 deg (sidecar); contact-time 62.4 deg\n"),
        "{out}"
    );
    // An unknown name: an error that lists the model's parameters (exit 2).
    let (code, _, err) = run(
        dir.path(),
        &["fit", path.to_str().unwrap(), "--free", "+alpha"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`alpha` is not a parameter of the two-mass model"),
        "{err}"
    );
}

// A significant touch-down state is a rung of the ladder: the model stays,
// and the angle of attack and vy stay free on the rungs after it.
#[test]
fn the_ladder_frees_a_wrong_touchdown_state_for_the_next_rungs() {
    let dir = tempfile::tempdir().unwrap();
    let path = csv("sidecar-angle-plus6");
    let v = run_json(
        dir.path(),
        &[
            "ladder",
            path.to_str().unwrap(),
            "--from",
            "two-mass",
            "--max-added",
            "1",
            "--json",
        ],
        0,
    );
    let rungs = v["rungs"].as_array().unwrap();
    assert_eq!(rungs.len(), 2, "{v}");
    assert_eq!(rungs[0]["significant"][0], "touchdown-state");
    assert_eq!(rungs[1]["added"], "touchdown-state");
    assert_eq!(rungs[1]["model"], rungs[0]["model"]);
    let free: Vec<&str> = rungs[1]["free"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert!(
        free.contains(&"angle_of_attack_deg") && free.contains(&"vy_m_s"),
        "{free:?}"
    );
    // The rung's fit is the refit: 124.8 N → the noise floor (8.0 N).
    assert!(f(&rungs[1]["rmse_N"]) < 1.1 * f(&rungs[1]["noise_floor_N"]));
    assert_eq!(
        rungs[1]["fit"]["parameters"]["angle_of_attack_deg"]["source"],
        "fitted"
    );
}
