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
