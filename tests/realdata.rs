//! A real recording: a heel-strike running stance from Fukuchi et al. (2017)
//! (CC BY 4.0, `fixtures/real/fukuchi2017/`). Not a long jump, but it has
//! the impact peak the two-mass model was made for. The ladder from the
//! spring–mass model must run end to end and find the impact in the record;
//! the swing mass is named only if its refit reproduces that impact (issue
//! 12), which on this stance it does not.

mod common;

use common::*;

#[test]
fn the_ladder_on_a_real_heel_strike_finds_the_impact_and_names_no_unreproduced_swing_mass() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fixture("real/fukuchi2017/RBDS008_rearfoot_stance001.csv");
    let v = run_json(
        dir.path(),
        &[
            "ladder",
            csv.to_str().unwrap(),
            "--from",
            "spring-mass",
            "--max-added",
            "1",
            "--json",
        ],
        0,
    );
    let rungs = v["rungs"].as_array().unwrap();
    assert_eq!(rungs[0]["model"], "spring-mass");
    // Issue 12, item 4: the swing mass is named only with its signature.
    // Here its refit lowers the RMSE (155 N -> 91 N), but 88% of that gain
    // lies in the active phase and the refitted model's passive peak (0.17
    // BW at 4 ms) is not the record's impact (1.77 BW at 41 ms, the source's
    // summary: 1195 N at 40 ms): not a passive impact, so the ladder does
    // not add it. (Before issue 12 it was added, on the strength of the
    // active phase.)
    assert!(
        !rungs[0]["significant"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s == "swing-mass"),
        "{}",
        rungs[0]["significant"]
    );
    let d = run_json(
        dir.path(),
        &[
            "diagnose",
            csv.to_str().unwrap(),
            "--model",
            "spring-mass",
            "--json",
            "--bootstrap",
            "0",
        ],
        0,
    );
    let p = &d["peaks"]["measured_passive"];
    assert!(
        (p["force_N"].as_f64().unwrap() / 1195.1 - 1.0).abs() < 0.01,
        "{p}"
    );
    assert!(
        (p["time_s"].as_f64().unwrap() - 0.040).abs() < 0.0045,
        "{p}"
    );
    let sm = d["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["effect"] == "swing-mass")
        .unwrap();
    assert!(sm["delta_rmse_N"].as_f64().unwrap() < -0.2 * d["rmse_N"].as_f64().unwrap());
    assert_eq!(sm["signature_present"], false, "{}", sm["judgement"]);
    assert!(
        sm["judgement"]
            .as_str()
            .unwrap()
            .contains("does not reproduce it"),
        "{}",
        sm["judgement"]
    );
}
