//! `docs/formats.md` against the documents the commands write: every key of
//! every result document is documented, and every documented key exists.
//!
//! The fit, diagnosis and ladder documents are the demo's golden copies
//! (`tests/golden/demo/`, which `tests/golden.rs` holds to a real run); the
//! batch summary and the sweep grid are written here by small real runs.
//! The tables of formats.md's "Result documents" sections are read by the
//! conventions that page states: the first column names the keys, and in the
//! meaning column `{a, b}` lists an object's keys (or those of each object
//! of an array), `name → {a, b}` those of each value of an object keyed by
//! name, and "a fit document" a nested fit document.

mod common;

use common::*;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// One documented key.
#[derive(Debug, Clone)]
struct Row {
    /// The keys of its objects, if the row lists them.
    nested: Option<Vec<String>>,
    /// `name → {…}`: an object keyed by name.
    by_name: bool,
    /// A nested fit document.
    fit_document: bool,
}

/// The keys of each document section of formats.md, by `kind`, in order.
fn documented() -> BTreeMap<String, Vec<(String, Row)>> {
    let text = std::fs::read_to_string(root().join("docs/formats.md")).unwrap();
    let mut sections = BTreeMap::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("### ") {
            current = h
                .split_once("`\"kind\": \"")
                .and_then(|(_, rest)| rest.split_once('"'))
                .map(|(k, _)| k.to_string());
            continue;
        }
        if line.starts_with("## ") {
            current = None;
        }
        let Some(kind) = &current else { continue };
        let cells: Vec<&str> = line.split(" | ").collect();
        if !line.starts_with("| `") || cells.len() < 2 {
            continue;
        }
        let meaning = cells[1..].join(" | ");
        let nested = meaning.split_once('{').and_then(|(_, rest)| {
            let inner = rest.split_once('}')?.0;
            Some(inner.split(',').map(|k| k.trim().to_string()).collect())
        });
        let by_name = meaning.trim_start().starts_with("name →");
        let row = Row {
            nested,
            by_name,
            fit_document: meaning.contains("a fit document"),
        };
        let entry = sections.entry(kind.clone()).or_insert_with(Vec::new);
        for key in cells[0].trim_start_matches("| ").split(", ") {
            entry.push((key.trim().trim_matches('`').to_string(), row.clone()));
        }
    }
    sections
}

/// Checks the keys of `v` against the section `kind`; collects what differs.
fn check(
    docs: &BTreeMap<String, Vec<(String, Row)>>,
    kind: &str,
    place: &str,
    v: &Value,
    problems: &mut Vec<String>,
) {
    let rows = docs
        .get(kind)
        .unwrap_or_else(|| panic!("formats.md has no section for kind {kind}"));
    let obj = v
        .as_object()
        .unwrap_or_else(|| panic!("{place} is not an object"));
    let got: Vec<&str> = obj.keys().map(String::as_str).collect();
    // `provenance` is written by `takeoff batch` only (docs/formats.md says so).
    let want: Vec<&str> = rows
        .iter()
        .map(|(k, _)| k.as_str())
        .filter(|k| *k != "provenance" || obj.contains_key("provenance"))
        .collect();
    if got != want {
        problems.push(format!("{place}: written {got:?}\n  documented {want:?}"));
    }
    for (key, row) in rows {
        let Some(value) = obj.get(key) else { continue };
        let here = format!("{place}.{key}");
        if row.fit_document {
            check(docs, "fit", &here, value, problems);
        } else if let Some(nested) = &row.nested {
            let objects: Vec<&Value> = match value {
                Value::Object(m) if row.by_name => m.values().collect(),
                Value::Object(_) => vec![value],
                Value::Array(items) => items.iter().filter(|x| x.is_object()).collect(),
                _ => Vec::new(),
            };
            if objects.is_empty() && !value.is_null() {
                problems.push(format!("{here}: documented as objects, written {value}"));
            }
            for o in objects {
                let keys: Vec<&str> = o.as_object().unwrap().keys().map(String::as_str).collect();
                if keys != nested.iter().map(String::as_str).collect::<Vec<_>>() {
                    problems.push(format!("{here}: written {keys:?}\n  documented {nested:?}"));
                }
            }
        }
    }
}

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn every_document_key_is_documented_and_every_documented_key_is_written() {
    let docs = documented();
    assert_eq!(
        docs.keys().map(String::as_str).collect::<Vec<_>>(),
        ["batch", "diagnosis", "fit", "ladder", "sweep"],
        "one section per document kind"
    );
    let dir = tempfile::tempdir().unwrap();
    let (c, out, err) = run(
        dir.path(),
        &[
            "batch",
            fixture("io/manifest.csv").to_str().unwrap(),
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--out",
            "fits",
            "--jobs",
            "1",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let (c, out, err) = run(
        dir.path(),
        &[
            "sweep",
            "--model",
            "spring-mass",
            "--alpha",
            "55:75:3",
            "--stiffness",
            "10000:30000:3",
            "--out",
            "grid",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let golden = root().join("tests/golden/demo");
    let written = [
        ("fit", read(&golden.join("fit.json"))),
        ("diagnosis", read(&golden.join("diagnosis.json"))),
        ("ladder", read(&golden.join("ladder.json"))),
        ("batch", read(&dir.path().join("fits/summary.json"))),
        ("fit", read(&dir.path().join("fits/synthetic-1.json"))),
        ("sweep", read(&dir.path().join("grid/grid.json"))),
    ];
    let mut problems = Vec::new();
    for (kind, v) in &written {
        assert_eq!(v["kind"], *kind);
        check(&docs, kind, kind, v, &mut problems);
    }
    assert!(
        problems.is_empty(),
        "docs/formats.md and the documents differ:\n{}",
        problems.join("\n")
    );
}

#[test]
fn a_missing_or_an_extra_key_is_seen() {
    let docs = documented();
    let mut v = read(&root().join("tests/golden/demo/ladder.json"));
    let mut problems = Vec::new();
    check(&docs, "ladder", "ladder", &v, &mut problems);
    assert!(problems.is_empty(), "{problems:?}");
    v.as_object_mut().unwrap().remove("sequence");
    v["contact"]["extra_N"] = 1.0.into();
    check(&docs, "ladder", "ladder", &v, &mut problems);
    assert_eq!(problems.len(), 2, "{problems:?}");
}
