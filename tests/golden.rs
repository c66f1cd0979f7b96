//! The demo's documents (fit.json, diagnosis.json, ladder.json) against the
//! golden copies in `tests/golden/demo/`, written by `takeoff demo` on the
//! shipped demo trial when the documents got their types (issue 11). They
//! hold the results of the commit before it apart from the fields added then
//! (`kind`, `schema_version`, `read_options`, the ladder's `contact`; the
//! ladder's `kind` renamed `sequence`) and the rounding of the equations of
//! motion written once (issue 11's item 5: at most 1.5e-8 relative in any
//! number of these documents). Regenerated for issue 15: the settings
//! record the take-off criterion (`settings.simulation.takeoff`), and the
//! swing mass's bounded first step for a non-integer ν makes those
//! simulations more accurate, which moves the fits (the demo's k by 4e-5
//! relative, its RMSE by 1.4e-6; the first rung's 346.6 N to 346.5 N).
//!
//! The comparison (keys, strings and numbers to 1e-9 relative) is the
//! crates' (`crates/testing/golden.rs`). To update the copies on purpose:
//! `takeoff demo --out tests/golden/demo` from the repository root, then
//! delete the report files written beside them.

mod common;
#[path = "../crates/testing/golden.rs"]
mod golden;

use common::*;
use golden::{assert_same, compare, read};

#[test]
fn the_demo_documents_match_their_golden_copies() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    // From the repository root, so that the trial is recorded as
    // fixtures/trials/demo.csv, as in the golden copies.
    let (c, stdout, err) = run(&root(), &["-q", "demo", "--out", out.to_str().unwrap()]);
    assert_eq!(c, 0, "{stdout}\n{err}");
    let mut diffs = Vec::new();
    for name in ["fit.json", "diagnosis.json", "ladder.json"] {
        let got = read(&out.join(name));
        let want = read(&root().join("tests/golden/demo").join(name));
        compare(name, &got, &want, &mut diffs);
    }
    assert_same("tests/golden/demo", &diffs);
}

#[test]
fn the_comparison_sees_a_change_in_a_late_digit_a_key_and_a_string() {
    let want = serde_json::json!({"a": 1.0, "b": "x", "c": [1, 2]});
    let mut diffs = Vec::new();
    compare(
        "d",
        &serde_json::json!({"a": 1.0 + 1e-12, "b": "x", "c": [1, 2]}),
        &want,
        &mut diffs,
    );
    assert!(diffs.is_empty(), "{diffs:?}");
    compare(
        "d",
        &serde_json::json!({"a": 1.0 + 1e-8, "b": "x", "c": [1, 2]}),
        &want,
        &mut diffs,
    );
    compare(
        "d",
        &serde_json::json!({"b": "x", "a": 1.0, "c": [1, 2]}),
        &want,
        &mut diffs,
    );
    compare(
        "d",
        &serde_json::json!({"a": 1.0, "b": "y", "c": [1, 2]}),
        &want,
        &mut diffs,
    );
    compare(
        "d",
        &serde_json::json!({"a": 1.0, "b": "x", "c": [1]}),
        &want,
        &mut diffs,
    );
    assert_eq!(diffs.len(), 4, "{diffs:?}");
}
