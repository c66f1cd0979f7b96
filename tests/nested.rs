//! Nested never worse and one canonical effect order (issue 13, item 1).
//!
//! * The ladder from spring-mass (the CLI's default) on every fixture of
//!   `fixtures/hidden` and `fixtures/realistic` and on every Fukuchi 2017
//!   stance of `fixtures/real/fukuchi2017`: each rung's cost is at most the
//!   previous rung's. The cost compared is the RMSE over both components at
//!   an equal sample count (every rung of a ladder compares the same
//!   samples, asserted; with the default equal weights the RMSE is then a
//!   monotone function of the fit's sum of squares). Two realistic
//!   recordings are left out because the binary refuses them by design
//!   (`stance-cut-start`, `stance-only-no-flight-after`: no contact to fit
//!   without `--stance-only`, tests/realistic.rs), asserted too.
//! * The paper's ladder (`--paper`) on the hidden paper-ladder trial, the demo
//!   trial and a Fukuchi stance of each kind: non-increasing too.
//! * Every permutation of a three-effect `--effects` list gives the same fit,
//!   byte for byte.
//! * The C3D twin of `fixtures/hidden/swing-mass.csv` (`fixtures/twin/`)
//!   and the CSV give the same ladder: the same effects added, the final
//!   RMSE within 1%.
//!
//! Every run is a `takeoff` process; they are computed once, two at a time
//! (the machine's cores), and shared between the tests: about 36 ladders of
//! 3–15 s each.

mod common;

use common::{fit_exit, fixture, root, run};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// Realistic recordings the binary refuses without `--stance-only`.
const REFUSED: [&str; 2] = ["stance-cut-start", "stance-only-no-flight-after"];

/// The effect set whose permutations are fitted.
const PERMUTED: [&str; 3] = ["swing-mass", "cop-shift", "leg-spring"];

/// One run: a name and the arguments after `takeoff -q`.
struct Job {
    name: String,
    args: Vec<String>,
}

/// What a run gave: exit code, stdout, stderr.
type Ran = (i32, String, String);

fn csvs(dir: &str, filter: impl Fn(&str) -> bool) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(fixture(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .filter(|p| filter(p.file_stem().unwrap().to_str().unwrap()))
        .collect();
    v.sort();
    v
}

/// Every ladder fixture, as (name, path).
fn ladder_fixtures() -> Vec<(String, PathBuf)> {
    let mut v = Vec::new();
    for (dir, filter) in [
        ("hidden", (|_: &str| true) as fn(&str) -> bool),
        ("realistic", |_: &str| true),
        ("real/fukuchi2017", |n: &str| n.contains("_stance")),
    ] {
        for p in csvs(dir, filter) {
            let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
            v.push((format!("{dir}/{stem}"), p));
        }
    }
    v
}

fn paper_fixtures() -> Vec<PathBuf> {
    vec![
        fixture("hidden/paper-ladder.csv"),
        fixture("trials/demo.csv"),
        fixture("real/fukuchi2017/RBDS008_rearfoot_stance001.csv"),
        fixture("real/fukuchi2017/RBDS002_forefoot_stance001.csv"),
    ]
}

fn permutations(v: &[&'static str]) -> Vec<Vec<&'static str>> {
    if v.len() <= 1 {
        return vec![v.to_vec()];
    }
    let mut out = Vec::new();
    for i in 0..v.len() {
        let mut rest = v.to_vec();
        let first = rest.remove(i);
        for mut p in permutations(&rest) {
            p.insert(0, first);
            out.push(p);
        }
    }
    out
}

fn jobs() -> Vec<Job> {
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let mut v = Vec::new();
    for (name, p) in ladder_fixtures() {
        v.push(Job {
            name: format!("ladder {name}"),
            args: vec!["ladder".into(), s(&p), "--json".into()],
        });
    }
    v.push(Job {
        name: "ladder twin/swing-mass.c3d".into(),
        args: vec![
            "ladder".into(),
            s(&fixture("twin/swing-mass.c3d")),
            "--json".into(),
        ],
    });
    for p in paper_fixtures() {
        v.push(Job {
            name: format!("paper {}", p.display()),
            args: vec!["ladder".into(), s(&p), "--paper".into(), "--json".into()],
        });
    }
    for perm in permutations(&PERMUTED) {
        v.push(Job {
            name: format!("fit {}", perm.join(",")),
            args: vec![
                "fit".into(),
                s(&fixture("hidden/cop-shift.csv")),
                "--effects".into(),
                perm.join(","),
                "--bootstrap".into(),
                "20".into(),
                "--json".into(),
            ],
        });
    }
    v
}

/// Every run, computed once, two at a time (from the end of the list).
fn results() -> &'static BTreeMap<String, Ran> {
    static R: OnceLock<BTreeMap<String, Ran>> = OnceLock::new();
    R.get_or_init(|| {
        let queue = Mutex::new(jobs());
        let out = Mutex::new(BTreeMap::new());
        let dir = root();
        std::thread::scope(|sc| {
            for _ in 0..2 {
                sc.spawn(|| loop {
                    let Some(job) = queue.lock().unwrap().pop() else {
                        break;
                    };
                    let mut args: Vec<&str> = vec!["-q"];
                    args.extend(job.args.iter().map(String::as_str));
                    let r = run(&dir, &args);
                    out.lock().unwrap().insert(job.name, r);
                });
            }
        });
        out.into_inner().unwrap()
    })
}

fn json(name: &str) -> Value {
    let (code, out, err) = results()
        .get(name)
        .unwrap_or_else(|| panic!("no run {name}"));
    assert_eq!(*code, 0, "{name} exited {code}: {err}");
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{name}: not JSON ({e}): {out}"))
}

/// The rungs' RMSE (N), after checking that they compare the same samples.
fn rung_rmse(name: &str, doc: &Value) -> Vec<f64> {
    let rungs = doc["rungs"].as_array().expect("rungs");
    let n: Vec<u64> = rungs
        .iter()
        .map(|r| r["fit"]["n_samples"].as_u64().unwrap())
        .collect();
    assert!(
        n.windows(2).all(|w| w[0] == w[1]),
        "{name}: rungs compare different samples {n:?}"
    );
    rungs
        .iter()
        .map(|r| r["rmse_N"].as_f64().unwrap())
        .collect()
}

/// Rungs whose RMSE rose above the previous one (beyond the 1e-9 relative
/// rounding of a printed f64).
fn rises(rmse: &[f64]) -> Vec<(usize, f64, f64)> {
    rmse.windows(2)
        .enumerate()
        .filter(|(_, w)| w[1] > w[0] * (1.0 + 1e-9))
        .map(|(i, w)| (i + 1, w[0], w[1]))
        .collect()
}

#[test]
fn every_rung_of_every_ladder_fits_at_least_as_well_as_the_one_before() {
    let mut bad = Vec::new();
    let mut walked = 0;
    for (name, _) in ladder_fixtures() {
        let key = format!("ladder {name}");
        if REFUSED.iter().any(|r| name.ends_with(r)) {
            let (code, _, err) = &results()[&key];
            assert_eq!(*code, 2, "{name} is refused ({err})");
            continue;
        }
        let doc = json(&key);
        let rmse = rung_rmse(&name, &doc);
        walked += 1;
        for (i, a, b) in rises(&rmse) {
            bad.push(format!(
                "{name}: rung {i} {b:.3} N > rung {} {a:.3} N",
                i - 1
            ));
        }
        // A rung's note is null, or says why the guarantee acted.
        for r in doc["rungs"].as_array().unwrap() {
            assert!(r.get("note").is_some(), "{name}: every rung has a note");
            if let Some(n) = r["note"].as_str() {
                assert!(n.contains("parent"), "{name}: {n}");
            }
        }
    }
    assert!(walked >= 30, "only {walked} ladders walked");
    assert!(
        bad.is_empty(),
        "rungs above their parents:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_papers_ladder_never_rises() {
    for p in paper_fixtures() {
        let name = format!("paper {}", p.display());
        let doc = json(&name);
        let rmse = rung_rmse(&name, &doc);
        assert_eq!(rmse.len(), 3, "{name}");
        assert!(rises(&rmse).is_empty(), "{name}: {rmse:?}");
    }
}

#[test]
fn the_order_of_effects_never_changes_a_fit() {
    let perms = permutations(&PERMUTED);
    assert_eq!(perms.len(), 6);
    let outs: Vec<&Ran> = perms
        .iter()
        .map(|p| &results()[&format!("fit {}", p.join(","))])
        .collect();
    let first = &outs[0].1;
    let doc: Value = serde_json::from_str(first).expect("JSON");
    assert_eq!(doc["model"], "spring-mass+swing-mass+cop-shift");
    assert_eq!(
        doc["effects"],
        serde_json::json!(["leg-spring", "swing-mass", "cop-shift"])
    );
    for (p, o) in perms.iter().zip(&outs) {
        assert_eq!(o.0, fit_exit(&doc), "{p:?} exited {}: {}", o.0, o.2);
        assert!(o.1 == *first, "{p:?} differs from {:?}", perms[0]);
    }
}

#[test]
fn the_c3d_twin_and_the_csv_give_the_same_ladder() {
    let csv = json("ladder hidden/swing-mass");
    let c3d = json("ladder twin/swing-mass.c3d");
    let added = |d: &Value| -> Vec<Value> {
        d["rungs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["added"].clone())
            .collect()
    };
    assert_eq!(added(&csv), added(&c3d));
    // Source: fixtures/hidden/swing-mass.truth.json, a two-mass truth; the
    // ladder reaches it through swing-mass and leg-lengthening.
    assert_eq!(
        added(&csv),
        [Value::Null, "swing-mass".into(), "leg-lengthening".into()]
    );
    let last = |d: &Value| {
        *rung_rmse("twin", d)
            .last()
            .expect("at least the first rung")
    };
    let (a, b) = (last(&csv), last(&c3d));
    assert!(
        (a - b).abs() <= 0.01 * a,
        "final RMSE {a} N (CSV) vs {b} N (C3D)"
    );
    assert_eq!(
        csv["rungs"].as_array().unwrap().last().unwrap()["model"],
        "two-mass"
    );
}
