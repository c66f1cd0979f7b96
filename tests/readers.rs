//! One real stance (Fukuchi et al. 2017, CC BY 4.0: `RBDS008_rearfoot_stance001.csv`)
//! written as labs write it — tab-separated, semicolons with decimal commas and the lab's
//! names, an OpenSim `.mot` with two plates, frames and kilonewtons with the fore-aft axis
//! backwards — reads to the same forces (to 1e-9 N) and gives the same fit.

mod common;

use std::path::{Path, PathBuf};

use common::*;
use takeoff_io::{read_trial, ReadOptions, Trial};

/// The stance as the takeoff CSV has it.
fn reference() -> (PathBuf, Trial) {
    let csv = fixture("real/fukuchi2017/RBDS008_rearfoot_stance001.csv");
    let trial = read_trial(&csv, &ReadOptions::default()).unwrap().trial;
    (csv, trial)
}

/// A variant of the stance: its file name, text, and the reading flags.
struct Variant {
    file: &'static str,
    text: String,
    flags: Vec<&'static str>,
}

fn variants(t: &Trial) -> Vec<Variant> {
    let n = t.len();
    let fz = &t.extra[0].values;
    let rows = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<String>();
    let comma = |v: f64| format!("{v}").replace('.', ",");
    vec![
        Variant {
            file: "stance.tsv",
            text: "time_s\tfx_N\tfy_N\tfz_N\n".to_string()
                + &rows(&|i| format!("{}\t{}\t{}\t{}\n", t.time_s[i], t.fx_n[i], t.fy_n[i], fz[i])),
            flags: vec![],
        },
        Variant {
            file: "stance_excel.csv",
            // A European spreadsheet: semicolons, decimal commas, CRLF, a trailing separator.
            text: "\u{feff}\"Zeit\";\"Fx\";\"Fy\";\"Fz\";\r\n".to_string()
                + &rows(&|i| {
                    format!(
                        "{};{};{};{};\r\n",
                        comma(t.time_s[i]),
                        comma(t.fx_n[i]),
                        comma(t.fy_n[i]),
                        comma(fz[i])
                    )
                }),
            flags: vec!["--columns", "time=zeit,fx=Fx,fy=Fy"],
        },
        Variant {
            file: "stance.mot",
            // OpenSim: the stance on plate L_, nothing on R_ (the other foot).
            text: "stance.mot\nversion=1\nnRows=92\nnColumns=7\ninDegrees=no\nendheader\n\
                   time\tR_ground_force_vx\tR_ground_force_vy\tR_ground_force_vz\tL_ground_force_vx\tL_ground_force_vy\tL_ground_force_vz\n"
                .to_string()
                + &rows(&|i| format!("{}\t0\t0\t0\t{}\t{}\t{}\n", t.time_s[i], t.fx_n[i], t.fy_n[i], fz[i])),
            flags: vec![],
        },
        Variant {
            file: "stance_frames.txt",
            // Frames counted from 1 at 300 Hz, kN, and the fore-aft axis pointing backwards.
            text: "Frame\tFx\tFy\n".to_string()
                + &rows(&|i| {
                    format!(
                        "{}\t{}\t{}\n",
                        (t.time_s[i] * 300.0).round() + 1.0,
                        -t.fx_n[i] / 1000.0,
                        t.fy_n[i] / 1000.0
                    )
                }),
            flags: vec!["--columns", "time=Frame:frame,fx=-Fx:kN,fy=Fy:kN", "--rate", "300"],
        },
    ]
}

/// The reading options the flags of `v` stand for.
fn options(v: &Variant) -> ReadOptions {
    let mut o = ReadOptions::default();
    let mut it = v.flags.iter();
    while let Some(flag) = it.next() {
        let value = it.next().unwrap();
        match *flag {
            "--columns" => o.text.columns = Some(value.parse().unwrap()),
            "--rate" => o.text.rate_hz = Some(value.parse().unwrap()),
            _ => unreachable!(),
        }
    }
    o
}

fn write_variants(dir: &Path, csv: &Path, t: &Trial) -> Vec<(PathBuf, Variant)> {
    let sidecar = std::fs::read(csv.with_extension("json")).unwrap();
    variants(t)
        .into_iter()
        .map(|v| {
            let path = dir.join(v.file);
            std::fs::write(&path, &v.text).unwrap();
            std::fs::write(path.with_extension("json"), &sidecar).unwrap();
            (path, v)
        })
        .collect()
}

fn assert_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= 1e-9, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn every_layout_gives_the_same_forces_and_contact() {
    let (csv, reference) = reference();
    let reference_loaded = read_trial(&csv, &ReadOptions::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (path, v) in write_variants(dir.path(), &csv, &reference) {
        let loaded = read_trial(&path, &options(&v)).unwrap();
        let t = &loaded.trial;
        assert_close(&t.time_s, &reference.time_s, &format!("{} time", v.file));
        assert_close(&t.fx_n, &reference.fx_n, &format!("{} fx", v.file));
        assert_close(&t.fy_n, &reference.fy_n, &format!("{} fy", v.file));
        assert!((t.sample_rate_hz - 300.0).abs() < 1e-6, "{}", v.file);
        assert_eq!(loaded.contact, reference_loaded.contact, "{}", v.file);
        assert_eq!(loaded.touchdown, reference_loaded.touchdown, "{}", v.file);
    }
}

#[test]
fn every_layout_gives_the_same_fit_and_the_report_reads_it_again() {
    let (csv, reference) = reference();
    let dir = tempfile::tempdir().unwrap();
    let fit = |path: &Path, flags: &[&str]| {
        let mut args = vec![
            "fit",
            path.to_str().unwrap(),
            "--model",
            "spring-mass-lengthening",
            "--bootstrap",
            "0",
            "--json",
        ];
        args.extend_from_slice(flags);
        run_json(dir.path(), &args, 0)
    };
    let base = fit(&csv, &[]);
    assert!(
        base["read_options"].get("text").is_none(),
        "defaults are not recorded"
    );
    for (path, v) in write_variants(dir.path(), &csv, &reference) {
        let got = fit(&path, &v.flags);
        for key in [
            "rmse_N",
            "rmse_fx_N",
            "rmse_fy_N",
            "bic",
            "measured_contact_time_s",
        ] {
            let (a, b) = (got[key].as_f64().unwrap(), base[key].as_f64().unwrap());
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{}: {key} {a} vs {b}",
                v.file
            );
        }
        for name in ["k", "eps", "touchdown_shift_s"] {
            let (a, b) = (param(&got, name), param(&base, name));
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-3),
                "{}: {name} {a} vs {b}",
                v.file
            );
        }
        // The mapping and the rate are recorded, and the report reads the file with them.
        if let Some(columns) = v.flags.get(1) {
            assert_eq!(
                got["read_options"]["text"]["columns"], *columns,
                "{}",
                v.file
            );
        }
        let result = dir.path().join(format!("{}.fit.json", v.file));
        std::fs::write(&result, got.to_string()).unwrap();
        let (code, _, stderr) = run(
            dir.path(),
            &[
                "report",
                result.to_str().unwrap(),
                "--out",
                dir.path()
                    .join(format!("{}-report", v.file))
                    .to_str()
                    .unwrap(),
            ],
        );
        assert_eq!(code, 0, "{}: {stderr}", v.file);
    }
}

#[test]
fn the_raw_fukuchi_layout_needs_the_mapping_and_says_how() {
    let dir = tempfile::tempdir().unwrap();
    let raw = fixture("real/fukuchi2017/RBDS008runT35forces_excerpt.txt");
    let (code, _, stderr) = run(dir.path(), &["fit", raw.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("required column time_s is missing (the header has Time, Fx, Fy, Fz, COPx, COPy, COPz, Ty)"),
        "{stderr}"
    );
    assert!(
        stderr.contains(
            "hint: or read the lab's names as they are: --columns time=NAME,fx=NAME,fy=NAME"
        ),
        "{stderr}"
    );
    let (code, _, stderr) = run(
        dir.path(),
        &[
            "fit",
            raw.to_str().unwrap(),
            "--columns",
            "time=Time:frame,fx=Fx,fy=Fy",
        ],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("time=Time:frame counts frames, but no sampling rate is given"),
        "{stderr}"
    );
    assert!(stderr.contains("hint: pass --rate HZ"), "{stderr}");
    let (code, _, stderr) = run(
        dir.path(),
        &[
            "fit",
            raw.to_str().unwrap(),
            "--columns",
            "time=Time:frame,fx=Fx,fy=Fvert",
            "--rate",
            "300",
        ],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("fy=Fvert names no column of the header (line 1: Time, Fx, Fy, Fz, COPx, COPy, COPz, Ty)"), "{stderr}");
    let (code, _, stderr) = run(
        dir.path(),
        &[
            "fit",
            raw.to_str().unwrap(),
            "--columns",
            "time=Time:frame,fx=Fx",
            "--rate",
            "300",
        ],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--columns time=Time:frame,fx=Fx: fy is missing"),
        "{stderr}"
    );
    // With the mapping, the rate and the contact: stance 3, as the dataset's summary has it
    // (0.85667–1.11 s).
    let v = run_json(
        dir.path(),
        &[
            "fit",
            raw.to_str().unwrap(),
            "--columns",
            "time=Time:frame,fx=Fx,fy=Fy",
            "--rate",
            "300",
            "--contact",
            "3",
            "--bootstrap",
            "0",
            "--json",
        ],
        0,
    );
    let c = &v["contact"];
    let (td, to) = (
        c["touchdown_s"].as_f64().unwrap(),
        c["takeoff_s"].as_f64().unwrap(),
    );
    assert!(
        (td - 0.85667).abs() < 0.005 && (to - 1.11).abs() < 0.005,
        "{c}"
    );
}

/// The shipped copies (`fixtures/formats/`, made by `make_fukuchi_fixtures`) read as the CSV.
#[test]
fn the_shipped_layouts_read_as_the_csv() {
    let (_, reference) = reference();
    for (file, columns) in [
        ("RBDS008_stance001_tabs.tsv", None),
        ("RBDS008_stance001_excel.csv", Some("time=Zeit,fx=Fx,fy=Fy")),
        ("RBDS008_stance001_opensim.mot", None),
    ] {
        let mut options = ReadOptions::default();
        options.text.columns = columns.map(|c| c.parse().unwrap());
        let loaded = read_trial(&fixture(&format!("formats/{file}")), &options).unwrap();
        assert_eq!(loaded.trial.time_s, reference.time_s, "{file}");
        assert_eq!(loaded.trial.fx_n, reference.fx_n, "{file}");
        assert_eq!(loaded.trial.fy_n, reference.fy_n, "{file}");
        assert_eq!(loaded.meta.mass_kg, Some(69.0), "{file}");
    }
}
