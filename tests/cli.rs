//! End-to-end runs of the `takeoff` binary on the shipped fixtures: exit
//! codes, JSON parsed with real assertions, files written.

mod common;

use common::*;

#[test]
fn simulate_prints_the_issue_fields_and_lists_the_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let v = run_json(
        dir.path(),
        &[
            "simulate", "--model", "two-mass", "--set", "k=15000", "--json",
        ],
        0,
    );
    // Source: the paper's ranges (see crates/takeoff-model/tests/paper.rs).
    let tc = v["contact_time_s"].as_f64().unwrap();
    assert!((0.10..0.16).contains(&tc), "{tc}");
    assert!(v["took_off"].as_bool().unwrap());
    let x = v["x_jump_m"].as_f64().unwrap();
    assert!((5.0..8.0).contains(&x));
    assert_eq!(v["takeoff_velocity_m_s"].as_array().unwrap().len(), 2);
    for key in ["dr_max_m", "f_max_N", "fy_max_N", "passive_impulse_share"] {
        assert!(v[key].as_f64().is_some(), "{key} missing: {v}");
    }
    let defaulted: Vec<&str> = v["defaulted"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert!(defaulted.contains(&"mass_kg") && !defaulted.contains(&"k"));
}

#[test]
fn simulate_writes_the_time_series() {
    let dir = tempfile::tempdir().unwrap();
    let (c, _, err) = run(
        dir.path(),
        &[
            "simulate",
            "--model",
            "spring-mass",
            "--out",
            "stance.csv",
            "--dt",
            "0.002",
        ],
    );
    assert_eq!(c, 0, "{err}");
    let text = std::fs::read_to_string(dir.path().join("stance.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header
        .starts_with("time_s,fx_N,fy_N,cg_x_m,cg_y_m,body_distance_m,rest_length_m,k_dyn_N_per_m"));
    let rows: Vec<&str> = lines.collect();
    // Spring–mass at the paper's means: contact about 112 ms → 57 rows at 2 ms.
    assert!((50..65).contains(&rows.len()), "{} rows", rows.len());
    // Refuses to overwrite without --force.
    let (c, _, err) = run(
        dir.path(),
        &["simulate", "--model", "spring-mass", "--out", "stance.csv"],
    );
    assert_eq!(c, 2);
    assert!(err.contains("--force"), "{err}");
}

#[test]
fn sweep_writes_the_fig5_grids() {
    let dir = tempfile::tempdir().unwrap();
    let (c, out, err) = run(
        dir.path(),
        &[
            "sweep",
            "--model",
            "spring-mass",
            "--alpha",
            "50:70:5",
            "--stiffness",
            "10000:30000:3",
            "--out",
            "grid",
        ],
    );
    assert_eq!(c, 0, "{err}");
    assert!(out.contains("optimum angle of attack"));
    for f in [
        "sweep.csv",
        "x_jump_m.csv",
        "dr_max_m.csv",
        "f_max_N.csv",
        "grid.json",
    ] {
        assert!(dir.path().join("grid").join(f).exists(), "{f}");
    }
    let long = std::fs::read_to_string(dir.path().join("grid/sweep.csv")).unwrap();
    assert_eq!(long.lines().count(), 1 + 15);
    let matrix = std::fs::read_to_string(dir.path().join("grid/x_jump_m.csv")).unwrap();
    assert_eq!(matrix.lines().count(), 1 + 5);
    assert_eq!(matrix.lines().nth(1).unwrap().split(',').count(), 1 + 3);
}

#[test]
fn fit_recovers_the_demo_trial() {
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv");
    let v = run_json(
        dir.path(),
        &[
            "fit",
            demo.to_str().unwrap(),
            "--model",
            "two-mass",
            "--json",
            "--bootstrap",
            "50",
        ],
        0,
    );
    let truth = truth_row(&fixture("trials/demo.truth.csv"), None);
    for (name, t) in &truth {
        if ["k", "eps", "mu", "lambda"].contains(&name.as_str()) {
            let got = param(&v, name);
            assert!((got / t - 1.0).abs() < 0.05, "{name}: {got} vs truth {t}");
            let p = &v["parameters"][name];
            assert!(p["stderr"].as_f64().unwrap() > 0.0);
            assert_eq!(p["ci95"].as_array().unwrap().len(), 2);
            assert!(!p["at_bound"].as_bool().unwrap());
        }
    }
    for key in ["rmse_N", "rmse_bw", "rmse_fx_N", "rmse_fy_N", "bic"] {
        assert!(v[key].as_f64().is_some(), "{key}");
    }
    assert!(v["converged"].as_bool().unwrap());
    assert!(v["n_evaluations"].as_u64().unwrap() > 100);
    assert_eq!(v["seed"].as_u64().unwrap(), 1);
    // Noise of the fixture: 0.5% body weight white + 0.1% hum → RMSE ≈ 3.7 N.
    let rmse = v["rmse_N"].as_f64().unwrap();
    assert!(rmse < 4.5, "rmse {rmse}");
}

#[test]
fn fit_of_a_missing_file_is_a_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let (c, _, err) = run(dir.path(), &["fit", "nope.csv"]);
    assert_eq!(c, 2);
    assert!(err.contains("nope.csv"), "{err}");
}

#[test]
fn a_fit_with_nothing_free_names_the_flag_to_use() {
    // The fit crate says what is wrong; the binary adds the flag (issue 11).
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture("trials/demo.csv");
    let (c, _, err) = run(dir.path(), &["fit", trial.to_str().unwrap(), "--free", ""]);
    assert_eq!(c, 2);
    assert!(
        err.contains(
            "error: no parameter is free: name at least one with --free (for example --free k,eps)"
        ),
        "{err}"
    );
}

#[test]
fn unknown_parameters_suggest_the_closest_name() {
    let dir = tempfile::tempdir().unwrap();
    let (c, _, err) = run(dir.path(), &["simulate", "--set", "lamda=0.3"]);
    assert_eq!(c, 2);
    assert!(err.contains("did you mean `lambda`"), "{err}");
}

#[test]
fn batch_fits_writes_a_summary_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    // A three-jump manifest pointing into the shipped squad.
    let squad = fixture("squad");
    let mut m = String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for j in ["jump01", "jump02", "jump03"] {
        m += &format!("{j},{},,,,,\n", squad.join(format!("{j}.csv")).display());
    }
    std::fs::write(dir.path().join("manifest.csv"), m).unwrap();
    let args = [
        "batch",
        "manifest.csv",
        "--model",
        "spring-mass-lengthening",
        "--out",
        "fits",
        "--bootstrap",
        "0",
    ];
    let (c, out, err) = run(dir.path(), &args);
    assert_eq!(c, 0, "{out}\n{err}");
    let summary = std::fs::read_to_string(dir.path().join("fits/summary.csv")).unwrap();
    let header = summary.lines().next().unwrap();
    assert!(header.starts_with("trial,status,k,eps"), "{header}");
    assert!(header.contains("rmse_N"));
    assert_eq!(summary.lines().count(), 4);
    // A second run refuses to overwrite; --resume keeps the three results.
    let (c, _, err) = run(dir.path(), &args);
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--resume"));
    let before = std::fs::read(dir.path().join("fits/jump02.json")).unwrap();
    let mut resume = args.to_vec();
    resume.push("--resume");
    let (c, out, _) = run(dir.path(), &resume);
    assert_eq!(c, 0);
    assert!(out.contains("3 kept from an earlier run"), "{out}");
    assert_eq!(
        before,
        std::fs::read(dir.path().join("fits/jump02.json")).unwrap()
    );
    // table1 over the folder prints every row.
    let (c, out, _) = run(dir.path(), &["table1", "fits"]);
    assert_eq!(c, 0);
    for row in [
        "Leg stiffness",
        "Leg lengthening constant",
        "Positional relation",
        "Mass relation",
        "log d",
        "Initial velocity of swing mass",
        "Initial direction of v2",
    ] {
        assert!(out.contains(row), "{row} missing:\n{out}");
    }
    let t = run_json(dir.path(), &["table1", "fits", "--json"], 0);
    assert_eq!(t["rows"].as_array().unwrap().len(), 7);
    assert_eq!(t["n_fits"].as_u64().unwrap(), 3);
}

#[test]
fn help_has_a_worked_example_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["simulate", "sweep", "fit", "batch", "table1"] {
        let (c, out, _) = run(dir.path(), &[cmd, "--help"]);
        assert_eq!(c, 0);
        assert!(
            out.contains("Examples:") && out.contains(&format!("takeoff {cmd}")),
            "{cmd}: {out}"
        );
    }
}
