//! Every local minimum counted (issue 13, item 2), on every fixture of
//! `fixtures/hidden` and `fixtures/realistic` (the model their truth names)
//! and on the Fukuchi stances (two-mass): seeds 1–5 each. A seed's RMSE lies
//! within 2% of the best over the seeds, or its result says honestly that its
//! optimum is not unique: more than one distinct minimum, or a status that is
//! not "converged". And every result's own account holds together: the best
//! minimum is the result, the minima are ordered and count every start, and
//! `converged` and `status` say what the minima say.
//!
//! The fits run without the bootstrap (it does not touch the search); the
//! three groups run in parallel (about 50 s of one core in all).

mod common;

use common::*;
use serde_json::Value;
use std::path::Path;

/// Seeds 1–5 of each fixture.
const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];

/// The model a fixture is fitted with: its truth's effects, else two-mass.
fn model_args(csv: &Path) -> Vec<String> {
    let truth = csv.with_extension("truth.json");
    match std::fs::read_to_string(&truth) {
        Ok(t) => {
            let v: Value = serde_json::from_str(&t).unwrap();
            let effects: Vec<&str> = v["effects"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| e.as_str().unwrap())
                .collect();
            vec!["--effects".into(), effects.join(",")]
        }
        Err(_) => vec!["--model".into(), "two-mass".into()],
    }
}

/// The fit of `csv` with `seed`.
fn fit(csv: &Path, seed: u64) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<String> = vec!["fit".into(), csv.display().to_string()];
    args.extend(model_args(csv));
    let seed = seed.to_string();
    args.extend(
        ["--seed", &seed, "--bootstrap", "0", "--json", "-q"]
            .iter()
            .map(|s| s.to_string()),
    );
    // The stance-only records need the plate's zero (their README says so).
    let name = csv.file_name().unwrap().to_string_lossy().to_string();
    if name.starts_with("stance-") {
        args.extend(["--baseline".to_string(), "0".to_string()]);
    }
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(dir.path(), &a);
    assert!(code == 0 || code == 3, "takeoff {a:?} exited {code}\n{err}");
    // (Which of the two is the document's to say: checked below.)
    let v: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    // Exit 3 exactly when the best refinement did not converge.
    let lm_converged = v["termination"].as_str().unwrap().starts_with("converged");
    assert_eq!(
        code == 0,
        lm_converged,
        "{name} seed {seed}: exit {code}, {}",
        v["termination"]
    );
    v
}

/// The result's own account of its minima holds together.
fn check_account(name: &str, seed: u64, r: &Value) {
    let at = format!("{name} seed {seed}");
    let minima = r["minima"].as_array().unwrap();
    assert!(!minima.is_empty(), "{at}: no minimum");
    let rmse = r["rmse_N"].as_f64().unwrap();
    let best_rmse = minima[0]["rmse_N"].as_f64().unwrap();
    assert!(
        (best_rmse - rmse).abs() <= 1e-9 * rmse,
        "{at}: best minimum {best_rmse} N vs result {rmse} N"
    );
    let costs: Vec<f64> = minima.iter().map(|m| m["cost"].as_f64().unwrap()).collect();
    assert!(
        costs.windows(2).all(|w| w[0] <= w[1]),
        "{at}: minima not best first: {costs:?}"
    );
    let counted: u64 = minima.iter().map(|m| m["starts"].as_u64().unwrap()).sum();
    assert_eq!(
        counted as usize,
        r["starts"].as_array().unwrap().len(),
        "{at}"
    );
    assert_eq!(minima[0]["equal_to_best"], true, "{at}");
    for m in minima {
        assert_eq!(
            m["from"].as_array().unwrap().len() as u64,
            m["starts"].as_u64().unwrap(),
            "{at}"
        );
    }
    let reached = minima[0]["starts"].as_u64().unwrap();
    let lm_converged = r["termination"].as_str().unwrap().starts_with("converged");
    let converged = r["converged"].as_bool().unwrap();
    assert_eq!(
        converged,
        lm_converged && reached >= 2,
        "{at}: {}",
        r["status"]
    );
    let status = r["status"].as_str().unwrap();
    assert_eq!(
        status.starts_with("converged:"),
        converged,
        "{at}: {status}"
    );
    assert_eq!(
        status.contains("reached once"),
        reached == 1,
        "{at}: {status}"
    );
    assert!(
        status.contains(&format!(
            "best of {} starts",
            r["starts"].as_array().unwrap().len()
        )),
        "{at}: {status}"
    );
}

/// Seeds 1–5 on every CSV of `dir` matching `keep`.
fn seeds_agree_or_say_so(dir: &str, keep: impl Fn(&str) -> bool) {
    let mut files: Vec<_> = std::fs::read_dir(fixture(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .filter(|p| keep(&p.file_name().unwrap().to_string_lossy()))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{dir}: no fixture");
    let mut unsettled = Vec::new();
    for csv in &files {
        let name = csv.file_name().unwrap().to_string_lossy().to_string();
        let results: Vec<Value> = SEEDS.iter().map(|&s| fit(csv, s)).collect();
        for (r, &s) in results.iter().zip(&SEEDS) {
            check_account(&name, s, r);
        }
        let best = results
            .iter()
            .map(|r| r["rmse_N"].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min);
        for (r, &s) in results.iter().zip(&SEEDS) {
            let rmse = r["rmse_N"].as_f64().unwrap();
            if rmse <= 1.02 * best {
                continue;
            }
            // Source: issue 13's acceptance (seeds 1–5 within 2% of the best
            // RMSE, or the result honestly reports distinct minima).
            let distinct = r["minima"].as_array().unwrap().len();
            let converged = r["converged"].as_bool().unwrap();
            assert!(
                distinct >= 2 || !converged,
                "{name} seed {s}: RMSE {rmse:.2} N against {best:.2} N from another seed, yet one minimum and `{}`",
                r["status"]
            );
            unsettled.push(format!(
                "{name}/{s}: {rmse:.1} vs {best:.1} N, {distinct} minima"
            ));
        }
    }
    eprintln!("{dir}: seeds beyond 2% of the best: {}", unsettled.len());
    for u in &unsettled {
        eprintln!("  {u}");
    }
}

#[test]
fn hidden_fixtures_seeds_agree_or_say_so() {
    seeds_agree_or_say_so("hidden", |_| true);
}

#[test]
fn realistic_fixtures_seeds_agree_or_say_so() {
    seeds_agree_or_say_so("realistic", |_| true);
}

#[test]
fn fukuchi_stances_seeds_agree_or_say_so() {
    seeds_agree_or_say_so("real/fukuchi2017", |n| n.contains("_stance"));
}

/// `--starts 1`: the best is reached once, a warning with the fix, exit 0;
/// `--restarts 1`: the spread over seeds 1 and 2; `--starts 0`: refused.
#[test]
fn the_command_line_says_reached_once_and_reports_restarts() {
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv").display().to_string();
    let base = [
        "fit",
        &demo,
        "--model",
        "spring-mass",
        "--bootstrap",
        "0",
        "-q",
    ];
    let (code, out, err) = run(dir.path(), &[&base[..], &["--starts", "1"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines().nth(1).unwrap().starts_with("  converged ("),
        "{out}"
    );
    assert!(
        out.contains("  search: best of 1 start, reached once: its refinement converged, but no other start confirmed the minimum\n"),
        "{out}"
    );
    assert!(out.contains("--restarts 3 reruns the fit"), "{out}");
    let v = run_json(
        dir.path(),
        &[&base[..], &["--restarts", "1", "--json"]].concat(),
        0,
    );
    let x = &v["restarts"];
    assert_eq!(x["seeds"], serde_json::json!([1, 2]), "{x}");
    assert_eq!(v["settings"]["lm_starts"], 6);
    let rmse = v["rmse_N"].as_f64().unwrap();
    assert!(
        (x["rmse_N"][0].as_f64().unwrap() - rmse).abs() <= 1e-9 * rmse,
        "{x}"
    );
    assert!(x["parameters"]["k"][0].as_f64().unwrap() <= x["parameters"]["k"][1].as_f64().unwrap());
    let (code, _, err) = run(dir.path(), &[&base[..], &["--starts", "0"]].concat());
    assert_eq!(code, 2);
    assert!(err.contains("--starts 0: give at least 1"), "{err}");
}
