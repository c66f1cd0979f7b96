//! A real recording: a heel-strike running stance from Fukuchi et al. (2017)
//! (CC BY 4.0, `fixtures/real/fukuchi2017/`). Not a long jump, but it has
//! the impact peak the two-mass model was made for: the ladder from the
//! spring–mass model must run end to end, diagnose the missing impact
//! (swing mass), and adding it must lower the error.

mod common;

use common::*;

#[test]
fn the_ladder_on_a_real_heel_strike_adds_the_swing_mass_first() {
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
    assert_eq!(rungs.len(), 2, "{v}");
    assert_eq!(rungs[0]["model"], "spring-mass");
    assert_eq!(
        rungs[0]["significant"][0], "swing-mass",
        "{}",
        rungs[0]["significant"]
    );
    assert_eq!(rungs[1]["added"], "swing-mass");
    let (before, after) = (
        rungs[0]["rmse_N"].as_f64().unwrap(),
        rungs[1]["rmse_N"].as_f64().unwrap(),
    );
    // Measured (docs/guide.md): 155 N → 94 N.
    assert!(after < 0.8 * before, "RMSE {before} N → {after} N");
}
