//! Data with a hidden effect (`fixtures/hidden/`): the diagnosis must find
//! the effect it was not told about, and must not invent one where there is
//! none. Each fixture's truth is in `<name>.truth.json` beside it.

mod common;

use common::*;

fn truth(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(fixture(&format!("hidden/{name}.truth.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn diagnose(name: &str) -> serde_json::Value {
    let t = truth(name);
    let start = t["start_model"].as_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = fixture(&format!("hidden/{name}.csv"));
    run_json(
        dir.path(),
        &[
            "diagnose",
            csv.to_str().unwrap(),
            "--model",
            start,
            "--json",
            "--bootstrap",
            "0",
        ],
        0,
    )
}

fn check_hidden(name: &str) {
    let t = truth(name);
    let hidden = t["hidden_effect"].as_str().unwrap();
    let d = diagnose(name);
    let c = d["candidates"].as_array().unwrap();
    // Ranked first, and significant.
    assert_eq!(
        c[0]["effect"],
        hidden,
        "{name}: ranking {:?}",
        c.iter().map(|c| &c["effect"]).collect::<Vec<_>>()
    );
    assert!(
        c[0]["significant"].as_bool().unwrap(),
        "{name}: {}",
        c[0]["explanation"]
    );
    // After adding it: RMSE within 15% of the noise level, residual white.
    let noise = d["noise_floor_N"].as_f64().unwrap();
    let after = c[0]["rmse_after_N"].as_f64().unwrap();
    assert!(
        after <= 1.15 * noise,
        "{name}: RMSE after {after} N, noise floor {noise} N"
    );
    assert!(
        c[0]["residual_white_after"].as_bool().unwrap(),
        "{name}: residual not white after adding {hidden}"
    );
    // Before: not white, well above the noise (the effect is really missing).
    assert!(!d["residual_white"].as_bool().unwrap());
    assert!(d["rmse_N"].as_f64().unwrap() > 2.0 * noise);
    // The explanation is a sentence with numbers.
    let e = c[0]["explanation"].as_str().unwrap();
    assert!(e.contains("BW") && e.contains("phase"), "{e}");
    // The noise floor estimate is close to the fixture's 1% body weight.
    let bw = 9.80665 * t["parameters"]["mass_kg"].as_f64().unwrap();
    assert!(
        (noise / (0.01 * bw) - 1.0).abs() < 0.1,
        "noise floor {noise} vs {}",
        0.01 * bw
    );
}

#[test]
fn hidden_centre_of_pressure_shift_is_found() {
    check_hidden("cop-shift");
}

#[test]
fn hidden_leg_damping_is_found() {
    check_hidden("leg-damping");
}

#[test]
fn hidden_stiffening_spring_is_found() {
    check_hidden("stiffening-spring");
}

#[test]
fn hidden_leg_lengthening_is_found() {
    check_hidden("leg-lengthening");
}

#[test]
fn hidden_swing_mass_is_found() {
    check_hidden("swing-mass");
}

#[test]
fn controls_report_no_significant_effect() {
    for name in [
        "control-two-mass",
        "control-spring-mass",
        "control-lengthening",
    ] {
        let d = diagnose(name);
        let sig: Vec<&serde_json::Value> = d["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["significant"].as_bool().unwrap())
            .collect();
        assert!(
            sig.is_empty(),
            "{name}: invented {:?}",
            sig.iter().map(|c| &c["effect"]).collect::<Vec<_>>()
        );
        assert!(d["residual_white"].as_bool().unwrap(), "{name}");
        assert!(
            d["verdict"]
                .as_str()
                .unwrap()
                .starts_with("no effect is missing"),
            "{name}: {}",
            d["verdict"]
        );
        // The JSON carries the phases with bias and RMS per component.
        let phases = d["phases"].as_array().unwrap();
        assert_eq!(phases.len(), 6);
        assert!(phases
            .iter()
            .all(|p| p["bias_N"].is_number() && p["rms_N"].is_number()));
    }
}

#[test]
fn the_papers_ladder_lowers_the_error_at_each_rung() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fixture("hidden/paper-ladder.csv");
    let v = run_json(
        dir.path(),
        &["ladder", csv.to_str().unwrap(), "--paper", "--json"],
        0,
    );
    let rungs = v["rungs"].as_array().unwrap();
    let names: Vec<&str> = rungs.iter().map(|r| r["model"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["spring-mass", "spring-mass-lengthening", "two-mass"]
    );
    for w in rungs.windows(2) {
        assert!(
            w[1]["rmse_N"].as_f64().unwrap() < w[0]["rmse_N"].as_f64().unwrap(),
            "error did not fall: {w:?}"
        );
    }
    // Each rung's diagnosis lists the effect the paper added next.
    let sig = |i: usize| -> Vec<String> {
        rungs[i]["significant"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect()
    };
    // Rung 0: the paper adds leg lengthening first, but with the swing mass
    // still missing its refit gains about 2% of a residual 130 times the
    // noise floor (942.8 -> 922.3 N), below the practical gain of issue 12
    // (5% of the RMSE): not significant. The swing mass (942.8 -> 385.9 N,
    // the impact peak reproduced) is.
    assert!(sig(0).contains(&"swing-mass".to_string()), "{:?}", sig(0));
    assert!(
        !sig(0).contains(&"leg-lengthening".to_string()),
        "{:?}",
        sig(0)
    );
    assert!(sig(1).contains(&"swing-mass".to_string()), "{:?}", sig(1));
    // The last rung fits to the noise.
    assert!(rungs[2]["residual_white"].as_bool().unwrap());
    assert!(sig(2).is_empty(), "{:?}", sig(2));
}

#[test]
fn the_automatic_ladder_ends_at_the_true_model() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fixture("hidden/paper-ladder.csv");
    let v = run_json(
        dir.path(),
        &[
            "ladder",
            csv.to_str().unwrap(),
            "--from",
            "spring-mass",
            "--json",
        ],
        0,
    );
    let rungs = v["rungs"].as_array().unwrap();
    let last = rungs.last().unwrap();
    let mut effects: Vec<&str> = last["effects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_str().unwrap())
        .collect();
    effects.sort();
    assert_eq!(effects, ["leg-lengthening", "leg-spring", "swing-mass"]);
    assert!(last["residual_white"].as_bool().unwrap());
    for w in rungs.windows(2) {
        assert!(w[1]["rmse_N"].as_f64().unwrap() < w[0]["rmse_N"].as_f64().unwrap());
        assert!(w[1]["added"].is_string());
    }
}
