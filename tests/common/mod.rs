//! A small harness for running the built `takeoff` binary in a temporary folder.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root (where `fixtures/` lives).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fixture path.
pub fn fixture(rel: &str) -> PathBuf {
    root().join("fixtures").join(rel)
}

/// Runs `takeoff` with `args` in `dir`; stdin closed, so progress bars stay hidden.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args(args)
        .current_dir(dir)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run takeoff")
}

/// Runs and returns (exit code, stdout, stderr).
pub fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = run_in(dir, args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// Runs, expects exit code `code`, and parses stdout as JSON.
pub fn run_json(dir: &Path, args: &[&str], code: i32) -> serde_json::Value {
    let (c, out, err) = run(dir, args);
    assert_eq!(
        c, code,
        "takeoff {args:?} exited {c}\nstdout: {out}\nstderr: {err}"
    );
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}): {out}"))
}

/// Reads a parameter value out of a fit result.
pub fn param(v: &serde_json::Value, name: &str) -> f64 {
    v["parameters"][name]["value"]
        .as_f64()
        .unwrap_or_else(|| panic!("no parameter {name}"))
}

/// The true parameters of a fixture (`*.truth.csv` or `truth.csv` row).
pub fn truth_row(path: &Path, trial: Option<&str>) -> Vec<(String, f64)> {
    let mut r = csv::Reader::from_path(path).expect("truth file");
    let headers: Vec<String> = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    for rec in r.records() {
        let rec = rec.expect("row");
        let offset = usize::from(trial.is_some());
        if trial.is_none_or(|t| &rec[0] == t) {
            return headers[offset..]
                .iter()
                .zip(rec.iter().skip(offset))
                .map(|(h, v)| (h.clone(), v.parse().expect("number")))
                .collect();
        }
    }
    panic!("no truth for {trial:?} in {}", path.display());
}

/// The exit code a fit document implies (`src/cli/fitted.rs::status_of`,
/// docs/reliability.md): 3 when its best refinement did not converge (its
/// best point is still reported), else 0. A best minimum reached by one start
/// only (`converged` false with a converged `termination`) is a warning, not
/// exit 3.
#[allow(dead_code)]
pub fn fit_exit(doc: &serde_json::Value) -> i32 {
    let termination = doc["termination"]
        .as_str()
        .unwrap_or_else(|| panic!("not a fit document: no `termination`: {doc}"));
    // Every converged termination reads "converged (…)".
    if termination.starts_with("converged") {
        0
    } else {
        3
    }
}

/// The fit document in the file `path`.
#[allow(dead_code)]
pub fn fit_file(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The exit code a batch's output folder implies: 3 when one of its fits
/// (`NAME.json` of kind `fit`) did not converge, else 0.
#[allow(dead_code)]
pub fn batch_exit(folder: &Path) -> i32 {
    let mut fits = 0;
    let mut code = 0;
    for entry in std::fs::read_dir(folder).expect("the batch folder") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let doc = fit_file(&path);
            if doc["kind"] == "fit" {
                fits += 1;
                code = code.max(fit_exit(&doc));
            }
        }
    }
    assert!(fits > 0, "no fit in {}", folder.display());
    code
}
