//! Curves out (`--curves`) and a fitted result simulated again (`simulate --from`).

mod common;
use common::*;

/// The rows of a curves CSV as maps column → cell.
fn rows(path: &std::path::Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    assert_eq!(header, takeoff_app::curves::COLUMNS);
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_string))
                .collect()
        })
        .collect()
}

fn num(row: &std::collections::BTreeMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap()
}

#[test]
fn a_fit_writes_its_curves_and_simulates_again_from_its_document() {
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv");
    let doc = run_json(
        dir.path(),
        &[
            "fit",
            demo.to_str().unwrap(),
            "--bootstrap",
            "0",
            "--json",
            "--out",
            "fit.json",
            "--curves",
            "curves.csv",
        ],
        0,
    );
    let rows = rows(&dir.path().join("curves.csv"));
    assert_eq!(rows.len() as u64, doc["n_samples"].as_u64().unwrap());
    let bw = num(&rows[0], "fx_measured_N") / num(&rows[0], "fx_measured_bw");
    assert!((bw / (73.5 * 9.81) - 1.0).abs() < 1e-3, "body weight {bw}");
    let mut ss = 0.0;
    for r in &rows {
        let rx = num(r, "fx_residual_N");
        let ry = num(r, "fy_residual_N");
        assert!((rx - (num(r, "fx_model_N") - num(r, "fx_measured_N"))).abs() < 1e-9);
        assert!((num(r, "fy_residual_bw") - ry / bw).abs() < 1e-12);
        assert_eq!(r["rung"], "0");
        assert_eq!(r["model"], "two-mass");
        ss += rx * rx + ry * ry;
    }
    // The residuals are the fit's: their RMSE is the document's.
    let rmse = (ss / (2 * rows.len()) as f64).sqrt();
    let want = doc["rmse_N"].as_f64().unwrap();
    assert!((rmse / want - 1.0).abs() < 1e-6, "{rmse} vs {want}");
    // The time on the recording's clock: the detected touch-down added.
    let td = doc["contact"]["touchdown_s"].as_f64().unwrap();
    let r0 = &rows[0];
    assert!((num(r0, "trial_time_s") - num(r0, "time_s") - td).abs() < 1e-12);

    // The fitted model simulated again: its summary is the fit's.
    let sim = run_json(
        dir.path(),
        &[
            "simulate",
            "--from",
            "fit.json",
            "--json",
            "--out",
            "stance.csv",
        ],
        0,
    );
    let tc = sim["contact_time_s"].as_f64().unwrap();
    let want = doc["model_summary"]["contact_time_s"].as_f64().unwrap();
    assert!((tc - want).abs() < 1e-9, "{tc} vs {want}");
    assert_eq!(sim["from"], "fit.json");
    assert_eq!(
        sim["parameters"]["k"]["value"].as_f64(),
        doc["parameters"]["k"]["value"].as_f64()
    );
    // --set overrides a fitted value.
    let stiff = run_json(
        dir.path(),
        &[
            "simulate", "--from", "fit.json", "--set", "k=30000", "--json",
        ],
        0,
    );
    assert_eq!(stiff["parameters"]["k"]["value"].as_f64(), Some(30000.0));
    assert!(stiff["contact_time_s"].as_f64().unwrap() < tc);
    // The curves are not replaced without --force.
    let (c, _, err) = run(
        dir.path(),
        &["fit", demo.to_str().unwrap(), "--curves", "curves.csv"],
    );
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--force"), "{err}");
}

#[test]
fn a_ladder_writes_one_block_of_curves_per_rung_from_any_model() {
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture("hidden/paper-ladder.csv");
    let doc = run_json(
        dir.path(),
        &[
            "ladder",
            trial.to_str().unwrap(),
            "--from",
            "leg-spring,leg-lengthening",
            "--max-added",
            "1",
            "--json",
            "--out",
            "ladder.json",
            "--curves",
            "curves.csv",
        ],
        0,
    );
    let rungs = doc["rungs"].as_array().unwrap();
    assert_eq!(rungs[0]["model"], "spring-mass-lengthening");
    let rows = rows(&dir.path().join("curves.csv"));
    for (i, rung) in rungs.iter().enumerate() {
        let mine: Vec<_> = rows.iter().filter(|r| r["rung"] == i.to_string()).collect();
        assert!(!mine.is_empty(), "rung {i}");
        assert!(mine
            .iter()
            .all(|r| r["model"] == rung["model"].as_str().unwrap()));
        let ss: f64 = mine
            .iter()
            .map(|r| num(r, "fx_residual_N").powi(2) + num(r, "fy_residual_N").powi(2))
            .sum();
        let rmse = (ss / (2 * mine.len()) as f64).sqrt();
        let want = rung["rmse_N"].as_f64().unwrap();
        assert!(
            (rmse / want - 1.0).abs() < 1e-3,
            "rung {i}: {rmse} vs {want}"
        );
    }
    // A rung of the ladder simulated again.
    let sim = run_json(
        dir.path(),
        &["simulate", "--from", "ladder.json", "--rung", "0", "--json"],
        0,
    );
    assert_eq!(sim["model"], "spring-mass-lengthening");
}
