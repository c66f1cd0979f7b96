//! The shipped squad (30 synthetic two-mass jumps drawn from Table 1):
//! `takeoff batch` must recover the squad's true means of k, ε, μ, λ within
//! 5% and their SDs within 25%, and `takeoff table1` must print every row.

mod common;

use common::*;

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    )
}

#[test]
fn batch_fit_of_the_squad_recovers_its_means_and_spreads() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = fixture("squad/manifest.csv");
    let (c, out, err) = run(
        dir.path(),
        &[
            "batch",
            manifest.to_str().unwrap(),
            "--model",
            "two-mass",
            "--out",
            "fits",
            "--bootstrap",
            "0",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let mut summary = csv::Reader::from_path(dir.path().join("fits/summary.csv")).unwrap();
    let headers = summary.headers().unwrap().clone();
    let col = |n: &str| headers.iter().position(|h| h == n).unwrap();
    let rows: Vec<csv::StringRecord> = summary.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 30);
    for name in ["k", "eps", "mu", "lambda"] {
        let fitted: Vec<f64> = rows.iter().map(|r| r[col(name)].parse().unwrap()).collect();
        let truth: Vec<f64> = rows
            .iter()
            .map(|r| {
                truth_row(&fixture("squad/truth.csv"), Some(&r[0]))
                    .into_iter()
                    .find(|(n, _)| n == name)
                    .unwrap()
                    .1
            })
            .collect();
        let (mf, sf) = mean_sd(&fitted);
        let (mt, st) = mean_sd(&truth);
        assert!(
            (mf / mt - 1.0).abs() < 0.05,
            "{name}: mean {mf} vs true {mt}"
        );
        assert!((sf / st - 1.0).abs() < 0.25, "{name}: SD {sf} vs true {st}");
    }
    let (c, out, _) = run(dir.path(), &["table1", "fits"]);
    assert_eq!(c, 0);
    assert_eq!(
        out.lines().filter(|l| l.contains(" ± ")).count(),
        7,
        "{out}"
    );
}
