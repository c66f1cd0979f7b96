//! Which parameters a record determines (issue 13): the verdicts, the
//! intervals on the Fukuchi stance where they were degenerate, profiles
//! from the command line, and a not-identified value kept out of Table 1.

mod common;

use common::*;
use serde_json::Value;

const STANCE: &str = "real/fukuchi2017/RBDS008_rearfoot_stance001.csv";

fn two_mass_fit(extra: &[&str]) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture(STANCE);
    let mut args = vec![
        "fit",
        trial.to_str().unwrap(),
        "--model",
        "two-mass",
        "--json",
    ];
    args.extend_from_slice(extra);
    run_json(dir.path(), &args, 0)
}

fn verdict<'a>(fit: &'a Value, name: &str) -> (&'a str, &'a str) {
    let v = &fit["identifiability"][name];
    (
        v["verdict"].as_str().unwrap(),
        v["reason"].as_str().unwrap(),
    )
}

#[test]
fn the_fukuchi_stance_says_which_parameters_it_does_not_determine() {
    // Source: issue 13, measured on this stance before the change: c's
    // bootstrap interval had zero width ([5.527e7, 5.527e7]), its Jacobian
    // interval [−4.3e8, 5.4e8] reached below its lower bound 0, d's
    // [2.5e3, 1.2e11] left both bounds; nothing said they were undetermined.
    let fit = two_mass_fit(&[]);
    let free: Vec<&str> = fit["free"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        fit["identifiability"].as_object().unwrap().len(),
        free.len()
    );
    for name in &free {
        let (v, reason) = verdict(&fit, name);
        assert!(
            ["identified", "weakly identified", "not identified"].contains(&v),
            "{name}: {v}"
        );
        assert!(!reason.is_empty(), "{name}");
        let p = &fit["parameters"][name];
        let value = p["value"].as_f64().unwrap();
        let (lo, hi) = (
            fit["parameters"][name]["ci95"][0].as_f64(),
            fit["parameters"][name]["ci95"][1].as_f64(),
        );
        // Every interval inside the bounds, every estimate inside its own
        // reported interval, no interval of zero width.
        if let Some(b) = p["ci95_bootstrap"].as_array() {
            let (a, b) = (b[0].as_f64().unwrap(), b[1].as_f64().unwrap());
            assert!(
                a <= value && value <= b,
                "{name}: {value} outside [{a}, {b}]"
            );
            assert!(b > a, "{name}: zero-width [{a}, {b}]");
        }
        if let (Some(lo), Some(hi)) = (lo, hi) {
            assert!(lo <= hi, "{name}");
        }
    }
    // c: not identified, whichever way the record shows it (on the
    // optimum this seed reaches, 74.3 N, its bootstrap interval reaches
    // the lower bound 0: the record does not exclude c = 0).
    let (c, reason) = verdict(&fit, "c");
    assert_eq!(c, "not identified", "{reason}");
    assert!(
        reason.contains("leaves the bounds")
            || reason.contains("spans its bounds")
            || reason.contains("reaches its lower bound 0"),
        "{reason}"
    );
    // Every Jacobian interval is shown inside the bounds, and one that was
    // clipped says so.
    for name in &free {
        let p = &fit["parameters"][name];
        let (Some(lo), Some(hi)) = (p["ci95"][0].as_f64(), p["ci95"][1].as_f64()) else {
            continue;
        };
        let (a, reason) = verdict(&fit, name);
        if reason.contains("leaves the bounds") {
            assert_eq!(a, "not identified");
            assert!(
                p["note"]
                    .as_str()
                    .unwrap()
                    .contains("clipped to the bounds"),
                "{name}: {}",
                p["note"]
            );
        }
        assert!(lo <= hi, "{name}");
    }
    assert!(fit["parameters"]["c"]["ci95"][0].as_f64().unwrap() >= 0.0);
    // d (the coupling's damping) is not determined as well as an
    // identified parameter on this stance.
    assert_ne!(
        verdict(&fit, "d").0,
        "identified",
        "{}",
        verdict(&fit, "d").1
    );
    // Every parameter whose optimum lies on a bound is not identified, and
    // says which bound (on this stance lambda ends on its lower bound 0.05).
    let mut on_bound = 0;
    for name in &free {
        if fit["parameters"][name]["at_bound"].as_bool().unwrap() {
            on_bound += 1;
            let (a, reason) = verdict(&fit, name);
            assert_eq!(a, "not identified", "{name}");
            assert!(reason.starts_with("at its "), "{name}: {reason}");
        }
    }
    assert!(
        on_bound >= 1,
        "no parameter on a bound: the rule is not exercised"
    );
    // The leg stiffness is determined locally: its Jacobian interval is
    // finite and inside the bounds (at the 74.3 N optimum, [2234, 8012]
    // N/m). Only the bootstrap, whose resampled records fall into other
    // basins of this 74 N structured misfit (a soft leg with a heavy swing
    // mass, mu 0.70, beside a stiff one, mu 0.03), may deny it: then the
    // reason names the bootstrap, not the curvature.
    let (k, reason) = verdict(&fit, "k");
    let kp = &fit["parameters"]["k"];
    let (lo, hi) = (
        kp["ci95"][0].as_f64().unwrap(),
        kp["ci95"][1].as_f64().unwrap(),
    );
    assert!(
        1000.0 < lo && lo < hi && hi < 1e6,
        "k's Jacobian interval [{lo}, {hi}]"
    );
    if k == "not identified" {
        assert!(reason.starts_with("its bootstrap 95% interval"), "{reason}");
    }
}

#[test]
fn profiles_from_the_command_line_decide_the_verdict() {
    let fit = two_mass_fit(&["--profile", "k,mu", "--profile-points", "6"]);
    for name in ["k", "mu"] {
        let p = &fit["profiles"][name];
        assert_eq!(p["threshold"].as_f64().unwrap(), 3.841_458_820_694_124);
        let values = p["values"].as_array().unwrap();
        assert!(values.len() >= 6, "{name}: {p}");
        assert_eq!(values.len(), p["delta"].as_array().unwrap().len());
        assert!(
            values.windows(2).all(|w| w[0].as_f64() < w[1].as_f64()),
            "{name}: ascending grid"
        );
        assert!(
            verdict(&fit, name).1.contains("profile"),
            "{:?}",
            verdict(&fit, name)
        );
    }
    // Drawn in the report, one panel per parameter, and shown in its table.
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture(STANCE);
    let (code, _, err) = run(
        dir.path(),
        &[
            "fit",
            trial.to_str().unwrap(),
            "--model",
            "two-mass",
            "--profile",
            "k,mu",
            "--profile-points",
            "4",
            "--report",
            "rep",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(dir.path().join("rep/profiles.svg")).unwrap();
    assert_eq!(
        svg.matches("95% threshold 3.84").count(),
        2,
        "one panel each"
    );
    let html = std::fs::read_to_string(dir.path().join("rep/index.html")).unwrap();
    assert!(html.contains("determined by the record?") && html.contains("not identified"));
    // Not a free parameter: the fix in the error.
    let (code, _, err) = run(
        dir.path(),
        &[
            "fit",
            trial.to_str().unwrap(),
            "--free",
            "k",
            "--profile",
            "mu",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--profile mu: not a free parameter"), "{err}");
}

#[test]
fn the_text_marks_the_parameters_and_explains_the_marks() {
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture(STANCE);
    let (code, out, err) = run(
        dir.path(),
        &["fit", trial.to_str().unwrap(), "--model", "two-mass"],
    );
    assert_eq!(code, 0, "{err}");
    // The parameter table's row of c (a mark, a space, the name).
    let c_row = out
        .lines()
        .find(|l| l.get(2..).is_some_and(|r| r.starts_with("c ")))
        .unwrap();
    assert!(c_row.starts_with('!'), "{c_row}");
    assert!(out.contains("      not identified: its "), "{out}");
    assert!(out.contains("! not identified ("), "{out}");
}

#[test]
fn table1_leaves_a_not_identified_value_out_of_the_squad_mean() {
    // Source: arithmetic: two fits with k 10 and 20 kN/m, the second's k
    // not identified: the squad's k is 10.0 kN/m from one fit.
    let text = std::fs::read_to_string(root().join("tests/golden/demo/fit.json")).unwrap();
    let mut a: takeoff_fit::FitResult = serde_json::from_str(&text).unwrap();
    let set_k = |r: &mut takeoff_fit::FitResult, v: f64| {
        let p = r.parameters.0.iter_mut().find(|(n, _)| n == "k").unwrap();
        p.1.value = v;
    };
    set_k(&mut a, 10_000.0);
    let mut b = a.clone();
    set_k(&mut b, 20_000.0);
    b.identifiability.set(
        "k",
        takeoff_fit::identifiability::ParamVerdict {
            verdict: takeoff_fit::identifiability::Verdict::NotIdentified,
            reason: "test".into(),
        },
    );
    let t = takeoff_fit::table1::compare(&[a, b]);
    let k = &t.rows[0];
    assert_eq!(k.symbol, "k");
    let m = k.squad_model.unwrap();
    assert_eq!((m.mean, m.n), (10.0, 1));
    assert_eq!(k.squad_not_identified, 1);
    assert!(t
        .to_text()
        .contains("left out of the squad model (not identified by the record): 1 of 2 (k)"));
}
