//! End-to-end runs of the reports: `fit --report`, `takeoff report` on a fit
//! result, a sweep, a 3-jump batch and the demo folder, and `takeoff demo`.
//! Every SVG must be well-formed XML with labelled axes (units in
//! parentheses), and index.html must show every figure and the fitted numbers.
//! (How the pages look is checked by scripts/check-report.sh in Chromium.)

mod common;

use common::*;
use quick_xml::events::Event;
use std::path::Path;

/// The text of every `<text>` element of an SVG, which must parse as XML.
fn svg_texts(path: &Path) -> Vec<String> {
    let s = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(s.contains("<svg"), "{} is not an SVG", path.display());
    let mut reader = quick_xml::Reader::from_str(&s);
    let mut texts = Vec::new();
    let mut in_text = false;
    let mut depth = 0i64;
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                depth += 1;
                in_text = e.name().as_ref() == b"text";
            }
            Ok(Event::End(_)) => {
                depth -= 1;
                in_text = false;
            }
            Ok(Event::Text(t)) if in_text => {
                texts.push(t.unescape().expect("text").trim().to_string())
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!(
                "{} is not well-formed XML at {}: {e}",
                path.display(),
                reader.buffer_position()
            ),
        }
    }
    assert_eq!(depth, 0, "{}: unbalanced elements", path.display());
    texts
}

/// Checks a report folder: the expected files exist, every SVG parses, has a
/// title and axis labels with units, and index.html shows every SVG.
fn check_report(dir: &Path, expected: &[&str]) -> String {
    let index = dir.join("index.html");
    let html =
        std::fs::read_to_string(&index).unwrap_or_else(|e| panic!("{}: {e}", index.display()));
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    // Self-contained: no scripts, no external style sheets or images.
    for bad in ["<script", "http://", "https://", "<link"] {
        assert!(!html.contains(bad), "index.html contains {bad}");
    }
    for name in expected {
        assert!(
            dir.join(name).is_file(),
            "{name} missing in {}",
            dir.display()
        );
    }
    let mut svgs = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "svg") {
            svgs += 1;
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            assert!(
                html.contains(&format!("src=\"{name}\"")),
                "index.html does not show {name}"
            );
            let texts = svg_texts(&path);
            let with_unit = texts
                .iter()
                .filter(|t| t.contains('(') && t.ends_with(')'))
                .count();
            assert!(
                with_unit >= 1,
                "{name}: no axis label with a unit in {texts:?}"
            );
        }
    }
    assert!(svgs >= expected.iter().filter(|n| n.ends_with(".svg")).count());
    html
}

const FIT_FIGURES: [&str; 8] = [
    "grf.svg",
    "fx_fy.svg",
    "paths.svg",
    "force_length.svg",
    "fig5_x_jump.svg",
    "fig5_dr_max.svg",
    "fig5_f_max.svg",
    "index.html",
];

#[test]
fn fit_report_and_report_of_the_fit_result() {
    let dir = tempfile::tempdir().unwrap();
    let trial = fixture("trials/demo.csv");
    let (c, out, err) = run(
        dir.path(),
        &[
            "fit",
            trial.to_str().unwrap(),
            "--out",
            "fit.json",
            "--report",
            "R",
            "--bootstrap",
            "50",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    assert!(err.contains("R/index.html"), "{err}");
    let html = check_report(&dir.path().join("R"), &FIT_FIGURES);
    let fit: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("fit.json")).unwrap())
            .unwrap();
    let k = param(&fit, "k");
    // The fitted k as written in the result, exactly, and as shown (4 significant digits).
    assert!(
        html.contains(&format!("data-param=\"k\" data-value=\"{k}\"")),
        "k = {k} not in index.html"
    );
    assert!(html.contains(&format!(">{k:.0}<")), "k = {k:.0} not shown");
    let texts = svg_texts(&dir.path().join("R/grf.svg"));
    for label in [
        "time from touch-down (ms)",
        "Fx, Fy (N)",
        "model − measured (N)",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "grf.svg lacks {label}: {texts:?}"
        );
    }
    let texts = svg_texts(&dir.path().join("R/fig5_x_jump.svg"));
    for label in ["angle of attack (deg)", "k (kN/m)", "x_JUMP (m)"] {
        assert!(
            texts.iter().any(|t| t == label),
            "fig5_x_jump.svg lacks {label}: {texts:?}"
        );
    }
    // A second --report into the same folder needs --force (and fails before fitting).
    let (c, _, err) = run(
        dir.path(),
        &["fit", trial.to_str().unwrap(), "--report", "R"],
    );
    assert_eq!(c, 2, "{err}");
    assert!(err.contains("--force"), "{err}");

    // `takeoff report` on the result: the default folder beside it.
    let (c, out, err) = run(dir.path(), &["report", "fit.json"]);
    assert_eq!(c, 0, "{out}\n{err}");
    assert!(out.contains("fit-report/index.html"), "{out}");
    let html2 = check_report(&dir.path().join("fit-report"), &FIT_FIGURES);
    assert!(html2.contains(&format!("data-value=\"{k}\"")));
    let (c, _, err) = run(dir.path(), &["report", "fit.json"]);
    assert_eq!(c, 2);
    assert!(err.contains("--force"), "{err}");
    let (c, _, err) = run(dir.path(), &["report", "fit.json", "--force"]);
    assert_eq!(c, 0, "{err}");
    // Not a result: the message says what is expected.
    std::fs::write(dir.path().join("other.json"), "{\"x\": 1}").unwrap();
    let (c, _, err) = run(dir.path(), &["report", "other.json"]);
    assert_eq!(c, 2);
    assert!(err.contains("not a takeoff result"), "{err}");
}

#[test]
fn sweep_report_and_report_of_the_sweep_folder() {
    let dir = tempfile::tempdir().unwrap();
    let (c, out, err) = run(
        dir.path(),
        &[
            "sweep",
            "--model",
            "spring-mass",
            "--alpha",
            "50:80:7",
            "--stiffness",
            "10000:40000:7",
            "--out",
            "grid",
            "--report",
            "R",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let maps = [
        "fig5_x_jump.svg",
        "fig5_dr_max.svg",
        "fig5_f_max.svg",
        "index.html",
    ];
    check_report(&dir.path().join("R"), &maps);
    let texts = svg_texts(&dir.path().join("R/fig5_f_max.svg"));
    assert!(texts.iter().any(|t| t == "F_MAX (N)"), "{texts:?}");
    let (c, out, err) = run(dir.path(), &["report", "grid"]);
    assert_eq!(c, 0, "{out}\n{err}");
    check_report(&dir.path().join("grid-report"), &maps);
}

#[test]
fn batch_report_of_three_jumps() {
    let dir = tempfile::tempdir().unwrap();
    let mut manifest =
        String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for j in ["jump01", "jump02", "jump03"] {
        manifest += &format!(
            "{j},{},,,,,\n",
            fixture(&format!("squad/{j}.csv")).display()
        );
    }
    std::fs::write(dir.path().join("manifest.csv"), manifest).unwrap();
    let (c, out, err) = run(
        dir.path(),
        &[
            "batch",
            "manifest.csv",
            "--out",
            "fits",
            "--report",
            "R",
            "--bootstrap",
            "0",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let html = check_report(
        &dir.path().join("R"),
        &["table1.svg", "squad_fy.svg", "index.html"],
    );
    for text in [
        "Leg stiffness",
        "jump01",
        "jump03",
        "paper: model",
        "squad: model",
    ] {
        assert!(html.contains(text), "index.html lacks {text}");
    }
    let texts = svg_texts(&dir.path().join("R/squad_fy.svg"));
    assert!(texts.iter().any(|t| t == "Fy (N)"), "{texts:?}");
    let (c, out, err) = run(dir.path(), &["report", "fits", "--out", "R2"]);
    assert_eq!(c, 0, "{out}\n{err}");
    check_report(
        &dir.path().join("R2"),
        &["table1.svg", "squad_fy.svg", "index.html"],
    );
}

#[test]
fn demo_writes_a_report_with_the_diagnosis_and_the_ladder() {
    let dir = tempfile::tempdir().unwrap();
    // (The demo's speed is measured in docs/performance.md, not here.)
    let (c, out, err) = run(dir.path(), &["demo", "--out", "D"]);
    assert_eq!(c, 0, "{out}\n{err}");
    assert!(out.contains("D/index.html"), "{out}");
    let mut expected = FIT_FIGURES.to_vec();
    expected.extend([
        "diagnosis.svg",
        "ladder.svg",
        "fit.json",
        "diagnosis.json",
        "ladder.json",
    ]);
    let html = check_report(&dir.path().join("D"), &expected);
    for text in [
        "Diagnosis",
        "Model ladder",
        "spring-mass-lengthening",
        "noise floor",
    ] {
        assert!(html.contains(text), "index.html lacks {text}");
    }
    let texts = svg_texts(&dir.path().join("D/ladder.svg"));
    assert!(
        texts.iter().any(|t| t == "RMSE (N), log scale"),
        "{texts:?}"
    );
    assert_eq!(
        texts.iter().filter(|t| t.as_str() == "Fy (N)").count(),
        3,
        "one panel per rung: {texts:?}"
    );
    // The demo folder drawn again from its files.
    let (c, out, err) = run(dir.path(), &["report", "D", "--out", "D2"]);
    assert_eq!(c, 0, "{out}\n{err}");
    check_report(
        &dir.path().join("D2"),
        &["grf.svg", "diagnosis.svg", "ladder.svg", "index.html"],
    );
}

/// Every SVG of folder `a` is in `b` with the same bytes, and `b` has no other.
fn same_figures(a: &Path, b: &Path) {
    let svgs = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".svg"))
            .collect();
        v.sort();
        v
    };
    let names = svgs(a);
    assert!(!names.is_empty(), "no figures in {}", a.display());
    assert_eq!(names, svgs(b), "{} and {}", a.display(), b.display());
    for n in &names {
        assert!(
            std::fs::read(a.join(n)).unwrap() == std::fs::read(b.join(n)).unwrap(),
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

// The acceptance of issue 11: `takeoff report` of each document redraws the
// figures of the command that wrote it, from the document alone (the trial
// read again with the recorded options, at the recorded contact).
#[test]
fn the_report_of_each_document_redraws_the_figures_of_its_command() {
    let dir = tempfile::tempdir().unwrap();
    let demo = fixture("trials/demo.csv");
    let damping = fixture("hidden/leg-damping.csv");
    let runs: [(&str, Vec<&str>); 3] = [
        (
            "fit",
            vec![
                "fit",
                demo.to_str().unwrap(),
                "--bootstrap",
                "0",
                "--contact",
                "1",
            ],
        ),
        (
            "diagnosis",
            vec![
                "diagnose",
                damping.to_str().unwrap(),
                "--model",
                "spring-mass",
            ],
        ),
        ("ladder", vec!["ladder", demo.to_str().unwrap(), "--paper"]),
    ];
    for (name, args) in runs {
        let doc = format!("{name}.json");
        let mut args = args.clone();
        args.extend(["--out", &doc, "--report", name]);
        let (c, out, err) = run(dir.path(), &args);
        assert_eq!(c, 0, "{args:?}\n{out}\n{err}");
        let again = format!("{name}-again");
        let (c, out, err) = run(dir.path(), &["report", &doc, "--out", &again]);
        assert_eq!(c, 0, "{out}\n{err}");
        same_figures(&dir.path().join(name), &dir.path().join(&again));
    }
    // The two folder documents: a sweep's grid.json and a batch's
    // summary.json (with the jumps' fit documents beside it).
    let (c, out, err) = run(
        dir.path(),
        &[
            "sweep",
            "--model",
            "spring-mass",
            "--alpha",
            "55:75:5",
            "--stiffness",
            "10000:30000:5",
            "--out",
            "grid",
            "--report",
            "sweep",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    let mut manifest = String::from("trial,file\n");
    for j in ["jump01", "jump02"] {
        manifest += &format!("{j},{}\n", fixture(&format!("squad/{j}.csv")).display());
    }
    std::fs::write(dir.path().join("manifest.csv"), manifest).unwrap();
    let (c, out, err) = run(
        dir.path(),
        &[
            "batch",
            "manifest.csv",
            "--model",
            "spring-mass",
            "--bootstrap",
            "0",
            "--out",
            "fits",
            "--report",
            "batch",
        ],
    );
    assert_eq!(c, 0, "{out}\n{err}");
    for (name, doc) in [("sweep", "grid/grid.json"), ("batch", "fits/summary.json")] {
        let again = format!("{name}-again");
        let (c, out, err) = run(dir.path(), &["report", doc, "--out", &again]);
        assert_eq!(c, 0, "{doc}: {out}\n{err}");
        same_figures(&dir.path().join(name), &dir.path().join(&again));
    }
}
