//! Synthetic take-offs recorded like real force plates
//! (`fixtures/realistic/`, made by `examples/make_realistic.rs`): coloured
//! noise, hum and drift at measured magnitudes, zero-thresholded plates,
//! 300 and 1500 Hz, wrong sidecars, stance-only records. Each fixture's
//! `NAME.truth.json` holds the truth and the verdict a correct tool should
//! reach (`expected`, issue 12). These tests hold that every file reads as
//! written, the contact is found where the truth puts it, the measured
//! passive peak is where the model's is, and (below) the diagnosis's
//! expected verdicts on the recordings with flight and a correct sidecar,
//! its noise floor, its verdicts on the real Fukuchi 2017 stances, and the
//! touch-down-state verdicts of the `sidecar-*` fixtures and the controls.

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
    cheap_fit_with(name, &[])
}

/// [`cheap_fit`] with more arguments.
fn cheap_fit_with(name: &str, extra: &[&str]) -> (i32, Option<Value>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = csv(name);
    let mut args = vec![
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
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = run(dir.path(), &args);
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
            // coloured noise, drift, zeros and every rate; within one and a
            // half where the force starts with a step (a leg damper), which
            // the plate's filter spreads over the half sample before it
            // (docs/physics.md §4.3).
            let step = f(&t["contact"]["touchdown_step_N"]) > 1.0;
            let tol = if step { 1.5 * dt } else { dt };
            assert!(
                (f(&c["touchdown_s"]) - td).abs() <= tol,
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
    // kN), so it must land within 1 ms (in the record's time) and 1% of the
    // noise-free model's (the truth's `passive_peak`), and not exist where
    // the truth has none.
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
                let (force, time) = (f(&measured["force_N"]), f(&measured["time_s"]));
                let (tf, tt) = (f(&p["force_N"]), f(&p["time_after_touchdown_s"]));
                assert!(
                    (force / tf - 1.0).abs() < 0.01,
                    "{name}: {force} N vs {tf} N"
                );
                // In the record's time: the measured peak is timed from the
                // detected touch-down, the truth's from the true one.
                let detected = f(&d["fit"]["contact"]["touchdown_s"]);
                let true_td = f(&t["contact"]["touchdown_s"]);
                let (at, truly) = (detected + time, true_td + tt);
                assert!(
                    (at - truly).abs() <= 1e-3,
                    "{name}: at {at} s in the record, truly {truly} s"
                );
            }
        }
    }
}

#[test]
fn stance_only_records_are_warned_with_the_consequence_or_refused_with_the_fix() {
    // The truth's `expected.no_flight_warned` and `contact_cut` on the three stance-only
    // fixtures: refused without flight on one side with the fix `--baseline 0`; with it
    // (the synthetic plate reads 0 N unloaded) the contact is used and the warning says
    // that it may be longer than the record shows; never silently cut.
    for name in [
        "stance-cut-start",
        "stance-only-no-flight-after",
        "stance-only-no-flight-before",
    ] {
        let t = truth(name);
        assert_eq!(t["expected"]["no_flight_warned"], true, "{name}");
        let dt = 1.0 / f(&t["recording"]["rate_hz"]);
        let cut_by_start = t["recording"]["start_in_contact"]
            .as_u64()
            .is_some_and(|k| k > 0);
        let cut_by_end = !t["recording"]["end_in_contact"].is_null();
        let (code, _, err) = cheap_fit(name);
        if cut_by_start || cut_by_end {
            assert_eq!(code, 2, "{name}: {err}");
            assert!(err.contains("cut off by the"), "{name}: {err}");
            assert!(err.contains("pass --baseline 0"), "{name}: {err}");
        }
        let (code, v, err) = cheap_fit_with(name, &["--baseline", "0"]);
        assert_eq!(code, 0, "{name}: {err}");
        let v = v.unwrap();
        assert_eq!(v["read_options"]["contact"]["baseline_n"], 0.0, "{name}");
        let c = &v["contact"];
        let tc = f(&c["contact_time_s"]);
        let true_tc = f(&t["contact"]["contact_time_s"]);
        if cut_by_start || cut_by_end {
            let edge = if cut_by_start { "start" } else { "end" };
            assert!(
                err.contains(&format!(
                    "warning: the contact is cut off by the {edge} of the record"
                )),
                "{name}: {err}"
            );
            assert!(err.contains("may be longer than the"), "{name}: {err}");
            // The record shows less than the truth: 3.3 ms are missing before the first
            // sample of stance-cut-start, the take-off side of the other.
            assert!(tc < true_tc, "{name}: {tc} s vs {true_tc} s");
            if cut_by_start {
                assert_eq!(f(&c["touchdown_s"]), 0.0, "{name}");
                assert!(t["expected"]["contact_cut"] == true);
                // Within a sample of the truth's take-off.
                assert!((f(&c["takeoff_s"]) - f(&t["contact"]["takeoff_s"])).abs() <= dt);
            }
        } else {
            // The first sample is 0.14 ms after touch-down, below the threshold: the
            // short-flight warning, and the contact within one and a half samples of
            // the truth (the vertical force falls to zero continuously at take-off, so
            // the threshold, set from one flight only, ends the contact about a
            // sample early).
            assert!(
                err.contains("of flight before the contact"),
                "{name}: {err}"
            );
            assert!(err.contains("may be short"), "{name}: {err}");
            assert!(
                (tc - true_tc).abs() <= 1.5 * dt,
                "{name}: {tc} s vs {true_tc} s"
            );
        }
    }
}

#[test]
fn zero_thresholded_plates_are_recognised_and_their_noise_is_not_zero() {
    // zero-threshold: zeros below 15 N, 138 of 161 flight samples; the plate's noise is
    // AR(1) of 1.5% BW = 11.0 N (with 0.2% BW of hum). The contact's noise is the
    // censored normal's: within 25% of it (a share from ~150 samples).
    let (code, v, err) = cheap_fit("zero-threshold");
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("zero-thresholded plate (exact zeros below 15."),
        "{err}"
    );
    let sd = f(&v.unwrap()["contact"]["noise_sd_N"]);
    let truth_sd = 0.015 * f(&truth("zero-threshold")["body_weight_N"]);
    assert!((sd / truth_sd - 1.0).abs() < 0.25, "{sd} N vs {truth_sd} N");
    // zero-threshold-quiet: every flight sample is zero; said, not measured.
    let (code, _, err) = cheap_fit("zero-threshold-quiet");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("the threshold cannot be measured"), "{err}");
    // A plate with continuous noise says nothing of the kind.
    let (_, _, err) = cheap_fit("control-two-mass");
    assert!(!err.contains("zero-thresholded"), "{err}");
}

#[test]
fn with_contact_n_only_that_stance_is_the_fits_flight() {
    // Two seconds of the raw Fukuchi RBDS008 file (fixtures/real/fukuchi2017): five
    // stances and the start of a sixth cut by the record's end. Before the neighbourhood
    // window, every other stance was "flight": noise floor 470–474 N (issue 12: 475.6 N
    // on the whole file). Each stance's own flights give 6–8 N (the censored-normal noise
    // of these plates is about 10 N: README of fixtures/realistic).
    let dir = tempfile::tempdir().unwrap();
    let path = fixture("real/fukuchi2017/RBDS008_rearfoot_multi.csv");
    let p = path.to_str().unwrap();
    let (code, _, err) = run(dir.path(), &["fit", p, "--bootstrap", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("5 contacts found"), "{err}");
    assert!(
        err.contains("pass --contact N to choose one (1 to 5)"),
        "{err}"
    );
    // The dataset's stance windows (RBDS008_run3.5ms_rearfoot_stances_summary.csv).
    for (k, t_start) in [(1, 0.11333), (3, 0.85667), (5, 1.6)] {
        let k_text = k.to_string();
        // Exit 3 (a fit not converged) still writes the diagnosis.
        let (code, out, err) = run(
            dir.path(),
            &[
                "diagnose",
                p,
                "--contact",
                &k_text,
                "--bootstrap",
                "0",
                "--json",
            ],
        );
        let d: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(code, fit_exit(&d["fit"]), "contact {k}: exit {code}: {err}");
        let floor = f(&d["noise_floor_N"]);
        // The plate is zero-thresholded at 300 Hz: the floor comes from the
        // in-contact residual (24-37 N on these stances, docs/diagnosis.md),
        // an upper bound of the sensor's ~10 N; what the neighbourhood must
        // prevent is the 470-474 N of the other stances counted as flight.
        assert!(
            floor > 0.0 && floor < 50.0,
            "contact {k}: noise floor {floor} N"
        );
        let td = f(&d["fit"]["contact"]["touchdown_s"]);
        assert!(
            (td - t_start).abs() < 2.0 / 300.0,
            "contact {k}: touch-down {td} s"
        );
    }
}

#[test]
fn the_report_reads_the_same_neighbourhood_and_baseline_again() {
    // `takeoff report` reads the trial again with the options the result records
    // (`read_options`): `--contact 3` gives the same crop of the multi-stance record, and
    // `--baseline 0` the same cut contact, so the figures are drawn again byte for byte.
    let dir = tempfile::tempdir().unwrap();
    let multi = fixture("real/fukuchi2017/RBDS008_rearfoot_multi.csv");
    let cut = csv("stance-cut-start");
    for (name, trial, extra) in [
        ("multi", &multi, ["--contact", "3"]),
        ("cut", &cut, ["--baseline", "0"]),
    ] {
        let out = format!("{name}.json");
        let first = format!("{name}-R1");
        let mut args = vec![
            "fit",
            trial.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--population",
            "20",
            "--generations",
            "5",
            "--out",
            &out,
            "--report",
            &first,
        ];
        args.extend_from_slice(&extra);
        let (code, _, err) = run(dir.path(), &args);
        let doc = fit_file(&dir.path().join(&out));
        assert_eq!(code, fit_exit(&doc), "{name}: exit {code}: {err}");
        let second = format!("{name}-R2");
        let (code, _, err) = run(dir.path(), &["report", &out, "--out", &second]);
        assert_eq!(code, 0, "{name}: {err}");
        for svg in ["grf.svg", "fx_fy.svg"] {
            let a = std::fs::read(dir.path().join(&first).join(svg)).unwrap();
            let b = std::fs::read(dir.path().join(&second).join(svg)).unwrap();
            assert!(a == b, "{name}: {svg} differs when drawn again");
        }
    }
}

// ---------------------------------------------------------------------------
// The diagnosis's verdicts (issue 12, items 1-5): the recordings with flight
// on both sides and a correct sidecar. (The sidecar and stance-only cases are
// tested apart.)

/// The realistic fixtures whose expected verdict is the diagnosis's alone.
const DIAGNOSIS_CASES: [&str; 8] = [
    "control-lengthening",
    "control-two-mass",
    "cop-shift",
    "leg-damping",
    "zero-threshold",
    "zero-threshold-quiet",
    "rate-300hz",
    "rate-1500hz",
];

/// `takeoff diagnose FILE --model MODEL --json --bootstrap 0`.
fn diagnosis_of(path: &std::path::Path, model: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    run_json(
        dir.path(),
        &[
            "diagnose",
            path.to_str().unwrap(),
            "--model",
            model,
            "--json",
            "--bootstrap",
            "0",
        ],
        0,
    )
}

/// The truth's pooled noise SD (N): √((σx² + σy²)/2) of the AR(1) noise,
/// the white noise and the hum (amplitude A, SD A/√2; 0.3 of it on Fx).
fn true_pooled_noise(t: &Value) -> f64 {
    let r = &t["recording"];
    let bw = f(&t["parameters"]["mass_kg"]) * 9.81;
    let (white, hum) = (f(&r["white_noise_bw"]), f(&r["hum_bw"]));
    let var = |c: &str, hum_share: f64| {
        f(&r["ar1_noise"][c]["sd_bw"]).powi(2) + white.powi(2) + (hum_share * hum).powi(2) / 2.0
    };
    (bw * bw * (var("fx", f(&r["hum_on_fx"])) + var("fy", 1.0)) / 2.0).sqrt()
}

fn significant(d: &Value) -> Vec<String> {
    d["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["significant"] == true)
        .map(|c| c["effect"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn the_diagnosis_reaches_the_expected_verdict() {
    // The truth file's `expected`: nothing significant on the controls
    // (coloured noise, hum, drift, zeros, 300 and 1500 Hz), the hidden effect
    // first and significant, with its signature in the record.
    for name in DIAGNOSIS_CASES {
        let t = truth(name);
        let d = diagnosis_of(&csv(name), t["start_model"].as_str().unwrap());
        let expected: Vec<String> = t["expected"]["significant"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect();
        assert_eq!(significant(&d), expected, "{name}: {}", d["verdict"]);
        if let Some(first) = t["expected"]["first_candidate"].as_str() {
            let c = &d["candidates"][0];
            assert_eq!(c["effect"], first, "{name}");
            assert_eq!(c["signature_present"], true, "{name}: {}", c["judgement"]);
            assert_eq!(c["identified"], true, "{name}: {}", c["judgement"]);
            // The rule's ΔBIC is the one shown, and it is below −10.
            assert!(f(&c["delta_bic"]) < -10.0, "{name}: {}", c["delta_bic"]);
            assert!(d["verdict"].as_str().unwrap().starts_with(first), "{name}");
        }
        for c in d["candidates"].as_array().unwrap() {
            // Significant only with the signature.
            if c["significant"] == true {
                assert_eq!(c["signature_present"], true, "{name}: {c}");
            }
        }
        assert!(f(&d["noise_floor_N"]) > 0.0, "{name}");
        assert_eq!(
            d["peaks"]["measured_passive"].is_null(),
            t["expected"]["passive_peak"] == false,
            "{name}: {}",
            d["peaks"]["measured_passive"]
        );
    }
}

#[test]
fn the_hidden_leg_damping_is_found_and_takes_the_fit_to_the_floor() {
    // Missed before issue 12: the screen (damping alone, the two-mass
    // parameters held) removes nothing, because the two-mass fit absorbed
    // the damping (c on its bound). The refit of all takes it back.
    let t = truth("leg-damping");
    let d = diagnosis_of(&csv("leg-damping"), "two-mass");
    let c = &d["candidates"][0];
    assert_eq!(c["effect"], "leg-damping");
    let floor = f(&d["noise_floor_N"]);
    assert!(f(&d["rmse_N"]) > 5.0 * floor, "{}", d["rmse_N"]);
    assert!(
        f(&c["rmse_after_N"]) < 1.15 * floor,
        "{}",
        c["rmse_after_N"]
    );
    // The refitted damping within 20% of the truth's b.
    let b = f(&c["fitted"]["b"]);
    let tb = f(&t["parameters"]["b"]);
    assert!((b / tb - 1.0).abs() < 0.2, "b {b} vs {tb}");
}

#[test]
fn the_noise_floor_is_the_recordings_noise() {
    // Within ±25% of the truth's pooled SD, also at 300 Hz and on both
    // zero-thresholded plates (zero-threshold-quiet: all flight samples are
    // zeros, 0.0 N before issue 12).
    for name in DIAGNOSIS_CASES {
        let t = truth(name);
        let d = diagnosis_of(&csv(name), t["start_model"].as_str().unwrap());
        let (floor, truth) = (f(&d["noise_floor_N"]), true_pooled_noise(&t));
        assert!(
            (floor / truth - 1.0).abs() < 0.25,
            "{name}: floor {floor:.2} N, truly {truth:.2} N ({})",
            d["noise_source"]
        );
    }
    let d = diagnosis_of(&csv("zero-threshold-quiet"), "two-mass");
    assert!(
        d["noise_source"]
            .as_str()
            .unwrap()
            .contains("zero-thresholded"),
        "{}",
        d["noise_source"]
    );
}

/// A copy of `name` (CSV and sidecar) in `dir` that keeps `keep` samples of
/// flight farther than 10 ms from the contact on each side (and the samples
/// within 10 ms of it).
fn with_flight(dir: &std::path::Path, name: &str, keep: usize) -> PathBuf {
    let t = truth(name);
    let (td, to) = (
        f(&t["contact"]["touchdown_s"]),
        f(&t["contact"]["takeoff_s"]),
    );
    let text = std::fs::read_to_string(csv(name)).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<(f64, &str)> = lines
        .map(|l| (l.split(',').next().unwrap().parse::<f64>().unwrap(), l))
        .collect();
    let before: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].0 < td - 0.01).collect();
    let after: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].0 > to + 0.01).collect();
    let first = before[before.len() - keep];
    let last = after[keep - 1];
    let mut out = String::from(header);
    out.push('\n');
    for r in &rows[first..=last] {
        out.push_str(r.1);
        out.push('\n');
    }
    let path = dir.join(format!("{name}-flight{keep}.csv"));
    std::fs::write(&path, out).unwrap();
    std::fs::copy(
        fixture(&format!("realistic/{name}.json")),
        path.with_extension("json"),
    )
    .unwrap();
    path
}

#[test]
fn the_noise_floor_does_not_hinge_on_a_few_flight_samples() {
    // Issue 12: 12 instead of 20 flight samples moved the floor from 6 N to
    // 54 N on a 300 Hz stance. Removing 8 of 20 (10 → 6 per side) moves it
    // by less than 20%, and both stay within 25% of the truth.
    let dir = tempfile::tempdir().unwrap();
    let t = truth("rate-300hz");
    let truth_sd = true_pooled_noise(&t);
    let floors: Vec<f64> = [10, 6]
        .iter()
        .map(|&k| {
            let d = diagnosis_of(&with_flight(dir.path(), "rate-300hz", k), "two-mass");
            f(&d["noise_floor_N"])
        })
        .collect();
    assert!(
        (floors[1] / floors[0] - 1.0).abs() < 0.2,
        "20 flight samples: {:.2} N; 12: {:.2} N",
        floors[0],
        floors[1]
    );
    for fl in &floors {
        assert!((fl / truth_sd - 1.0).abs() < 0.25, "{fl} vs {truth_sd}");
    }
}

// ---------------------------------------------------------------------------
// Real stances (fixtures/real/fukuchi2017, CC BY, Fukuchi et al. 2017): the
// diagnosis names a passive impact only with its signature.

fn fukuchi(name: &str) -> PathBuf {
    fixture(&format!("real/fukuchi2017/{name}.csv"))
}

#[test]
fn no_passive_impact_is_claimed_on_forefoot_stances() {
    // From the spring-mass model the swing mass is a candidate; on forefoot
    // stances it must never be significant (issue 12: it was declared on
    // both). Its refit may lower the RMSE, but the refitted model does not
    // reproduce the record's early transient as an impact.
    for name in ["RBDS002_forefoot_stance001", "RBDS002_forefoot_stance002"] {
        let d = diagnosis_of(&fukuchi(name), "spring-mass");
        let sm = d["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["effect"] == "swing-mass")
            .unwrap_or_else(|| panic!("{name}: no swing-mass row"));
        assert_eq!(sm["significant"], false, "{name}: {}", sm["judgement"]);
        assert!(
            !d["verdict"].as_str().unwrap().starts_with("swing-mass"),
            "{name}: {}",
            d["verdict"]
        );
        assert!(f(&d["noise_floor_N"]) > 0.0, "{name}");
    }
}

#[test]
fn a_swing_mass_named_on_a_rearfoot_stance_reproduces_its_impact_peak() {
    for name in [
        "RBDS008_rearfoot_stance001",
        "RBDS008_rearfoot_stance003",
        "RBDS008_rearfoot_stance005",
    ] {
        let d = diagnosis_of(&fukuchi(name), "spring-mass");
        for c in d["candidates"].as_array().unwrap() {
            if c["effect"] == "swing-mass" && c["significant"] == true {
                assert_eq!(c["signature_present"], true, "{name}");
                assert!(!d["peaks"]["measured_passive"].is_null(), "{name}");
                assert!(
                    c["judgement"]
                        .as_str()
                        .unwrap()
                        .contains("is reproduced by the refit"),
                    "{name}: {}",
                    c["judgement"]
                );
            }
        }
        assert!(f(&d["noise_floor_N"]) > 0.0, "{name}");
    }
}

#[test]
fn the_rearfoot_impact_peak_is_found_where_it_is() {
    // RBDS008 stance 3: the source's summary (impact peak 1366.1 N at 40 ms
    // after the stance window's start, the first contact sample; 300 Hz)
    // against the diagnosis's measured passive peak: within one sample and 1%.
    let d = diagnosis_of(&fukuchi("RBDS008_rearfoot_stance003"), "two-mass");
    let p = &d["peaks"]["measured_passive"];
    assert!(!p.is_null(), "no passive peak found");
    assert!((f(&p["force_N"]) / 1366.1 - 1.0).abs() < 0.01, "{p}");
    assert!((f(&p["time_s"]) - 0.040).abs() <= 1.0 / 300.0 + 1e-3, "{p}");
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
    c["fitted"][name]
        .as_f64()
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
