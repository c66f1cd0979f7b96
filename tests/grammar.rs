//! One grammar for every command (issue 16): every document starts with the same keys,
//! name/value pairs are objects keyed by name, every model option takes the same specs,
//! and the documents written before still read.

mod common;
use common::*;
use serde_json::Value;

/// The keys every result document has.
const HEADER: [&str; 6] = [
    "kind",
    "schema_version",
    "tool",
    "tool_version",
    "trial",
    "model",
];

fn has_header(what: &str, v: &Value) {
    for k in HEADER {
        assert!(
            v.get(k).is_some(),
            "{what}: no `{k}` in {:?}",
            v.as_object().map(|o| o.keys().collect::<Vec<_>>())
        );
    }
    assert_eq!(v["tool"], "takeoff", "{what}");
    assert_eq!(v["tool_version"], env!("CARGO_PKG_VERSION"), "{what}");
}

/// Quick fits.
const QUICK: [&str; 12] = [
    "--model",
    "spring-mass",
    "--bootstrap",
    "0",
    "--population",
    "8",
    "--generations",
    "3",
    "--starts",
    "1",
    "--patience",
    "3",
];

#[test]
fn every_document_starts_with_the_same_keys() {
    for f in ["fit", "diagnosis", "ladder"] {
        let path = root().join(format!("tests/golden/demo/{f}.json"));
        let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        has_header(f, &v);
    }
    let dir = tempfile::tempdir().unwrap();
    let v = run_json(dir.path(), &["simulate", "--json"], 0);
    has_header("simulate", &v);
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["model"], "two-mass", "the default model");
    let v = run_json(
        dir.path(),
        &[
            "sweep",
            "--alpha",
            "60:65:2",
            "--stiffness",
            "10000:12000:2",
            "--out",
            "grid",
            "--json",
        ],
        0,
    );
    has_header("sweep", &v);
    assert_eq!(
        v["model"], "two-mass",
        "sweep's default model, without --model"
    );
    // A small squad: batch --json prints its summary document; table1 --json its table.
    let squad = fixture("squad");
    let mut m = String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for j in ["jump01", "jump02"] {
        m += &format!("{j},{},,,,,\n", squad.join(format!("{j}.csv")).display());
    }
    std::fs::write(dir.path().join("m.csv"), m).unwrap();
    let mut args = vec!["batch", "m.csv", "--out", "fits", "--json"];
    args.extend_from_slice(&QUICK);
    let (c, out, err) = run(dir.path(), &args);
    assert_eq!(c, batch_exit(&dir.path().join("fits")), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    has_header("batch", &v);
    assert_eq!(v["kind"], "batch");
    assert_eq!(v["model"], "spring-mass");
    assert_eq!(v["jumps"].as_array().unwrap().len(), 2);
    let on_disk: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("fits/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(on_disk, v, "--json prints summary.json");
    let v = run_json(dir.path(), &["table1", "fits", "--json"], 0);
    has_header("table1", &v);
    assert_eq!(v["kind"], "table1");
    assert_eq!(v["model"], "spring-mass");
}

#[test]
fn pairs_are_objects_keyed_by_name() {
    let path = root().join("tests/golden/demo/diagnosis.json");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for c in v["candidates"].as_array().unwrap() {
        assert!(c["fitted"].is_object(), "{}", c["fitted"]);
    }
    let p = &v["peaks"]["measured_active"];
    assert!(
        p["force_N"].as_f64().is_some() && p["time_s"].as_f64().is_some(),
        "{p}"
    );
}

/// A document as written before issue 16: without the new header keys, pairs as
/// arrays.
fn old_form(mut v: Value) -> Value {
    fn arrays(v: &mut Value) {
        match v {
            Value::Object(o) => {
                for (k, x) in o.iter_mut() {
                    if k == "fitted" {
                        if let Value::Object(m) = x {
                            *x = Value::Array(
                                m.iter()
                                    .map(|(n, y)| Value::Array(vec![n.clone().into(), y.clone()]))
                                    .collect(),
                            );
                        }
                    } else if k.ends_with("_passive") || k.ends_with("_active") {
                        if let Value::Object(p) = x {
                            *x = Value::Array(vec![p["force_N"].clone(), p["time_s"].clone()]);
                        }
                    } else {
                        arrays(x);
                    }
                }
            }
            Value::Array(a) => a.iter_mut().for_each(arrays),
            _ => {}
        }
    }
    arrays(&mut v);
    let o = v.as_object_mut().unwrap();
    let new: &[&str] = match o["kind"].as_str() {
        Some("diagnosis") => &["tool", "tool_version", "trial"],
        Some("ladder") => &["tool", "tool_version", "model"],
        _ => &[],
    };
    for k in new {
        o.remove(*k);
    }
    v
}

#[test]
fn documents_written_before_still_read() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["diagnosis", "ladder"] {
        let path = root().join(format!("tests/golden/demo/{f}.json"));
        let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let old = old_form(v);
        let text = serde_json::to_string_pretty(&old).unwrap();
        assert!(text.contains("\"measured_active\": [") || f == "ladder");
        let file = dir.path().join(format!("{f}.json"));
        std::fs::write(&file, &text).unwrap();
        takeoff_report::document::Document::from_json(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
        let (c, _, err) = run(
            dir.path(),
            &[
                "report",
                file.to_str().unwrap(),
                "--trial",
                fixture("trials/demo.csv").to_str().unwrap(),
            ],
        );
        assert_eq!(c, 0, "{f}: {err}");
        let (c, _, err) = run(dir.path(), &["simulate", "--from", file.to_str().unwrap()]);
        assert_eq!(c, 0, "{f}: {err}");
    }
}

#[test]
fn every_model_option_takes_the_same_specs() {
    let dir = tempfile::tempdir().unwrap();
    let by_list = run_json(
        dir.path(),
        &[
            "simulate",
            "--model",
            "leg-spring,leg-lengthening",
            "--json",
        ],
        0,
    );
    let by_effects = run_json(
        dir.path(),
        &[
            "simulate",
            "--effects",
            "leg-lengthening,leg-spring",
            "--json",
        ],
        0,
    );
    assert_eq!(by_list["model"], "spring-mass-lengthening");
    assert_eq!(by_list, by_effects);
    let one = run_json(
        dir.path(),
        &["simulate", "--model", "leg-spring", "--json"],
        0,
    );
    assert_eq!(one["model"], "spring-mass");
    let (c, _, err) = run(dir.path(), &["simulate", "--model", "no-such-model"]);
    assert_eq!(c, 2, "{err}");
}
