//! Every shipped trial file read with the default options, pinned whole to
//! its golden copy (`tests/golden/fixtures.json`): the samples' count, rate
//! and checksum, the forces' impulses and extremes, the metadata after validation, the touch-down state and
//! where each value came from, the contact (times, indices, thresholds,
//! baseline and its drift, noise and its source, the zero threshold, the
//! window, the contacts in the record), every warning's words, and for a file
//! that is refused the error's message; and the same for the options that
//! change a reading (the contact chosen, the plate's zero, the thresholds, a
//! column map, overrides, the direction of travel of a C3D file), each on a
//! file where it matters (`tests/golden/fixtures-with-options.json`).
//!
//! These are regression values: the unit tests and tests/io_fixtures.rs hold
//! each rule at its threshold by hand, and the copy holds everything the
//! rules produce together on real-looking files (coloured noise, drift,
//! 300 Hz, zeroed plates, cut stances, the Fukuchi 2017 stances, the
//! formats, a C3D), where a changed window length, guard or threshold moves
//! a number that no verdict sees. Written by this suite on commit c964d47's
//! code (`TAKEOFF_UPDATE_GOLDEN=1 cargo test --release -p takeoff-io --test
//! pinned`) and reviewed; a change that moves them on purpose rewrites them
//! the same way and says why in its commit.

#[path = "../../testing/golden.rs"]
mod golden;

use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};
use takeoff_io::{read_trial, ContactOptions, ReadOptions};

/// The repository's fixtures folder.
fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// The trial files under `dir`, sorted: data files (CSV, TSV, MOT, C3D),
/// not the truth beside them, the manifests or the scripts.
fn trial_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            trial_files(&p, out);
            continue;
        }
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let ext = p.extension().map(|e| e.to_string_lossy().to_lowercase());
        let data = matches!(ext.as_deref(), Some("csv" | "tsv" | "mot" | "c3d"));
        let not_a_trial = name.contains("truth") || name.contains("manifest");
        if data && !not_a_trial {
            out.push(p);
        }
    }
}

/// The least of `v`.
fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The largest of `v`.
fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// What reading `path` with `options` gives, as a JSON document with the
/// fixtures folder removed from every path and message.
fn read(path: &Path, options: &ReadOptions) -> Value {
    let root = fixtures().display().to_string();
    let strip = |s: String| s.replace(&root, "fixtures");
    match read_trial(path, options) {
        Err(e) => json!({ "error": strip(e.to_string()) }),
        Ok(l) => {
            let (t, c) = (&l.trial, &l.contact);
            json!({
                "samples": t.len(),
                "sample_rate_hz": t.sample_rate_hz,
                "first_time_s": t.time_s[0],
                "checksum": t.checksum,
                // The forces as read (calibration, axes, units, sign): the
                // impulses by the rectangle rule and the extremes.
                "impulse_fx_ns": t.fx_n.iter().sum::<f64>() / t.sample_rate_hz,
                "impulse_fy_ns": t.fy_n.iter().sum::<f64>() / t.sample_rate_hz,
                "fx_range_n": [min(&t.fx_n), max(&t.fx_n)],
                "fy_range_n": [min(&t.fy_n), max(&t.fy_n)],
                "extra_channels": t.extra.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
                "meta": l.meta,
                "touchdown": l.touchdown,
                "sources": l.sources,
                "zero_threshold": l.zero_threshold,
                "window": [l.window.start, l.window.end],
                "contact": {
                    "touchdown_s": c.touchdown_s,
                    "takeoff_s": c.takeoff_s,
                    "i_touchdown": c.i_touchdown,
                    "i_takeoff": c.i_takeoff,
                    "threshold_on_n": c.threshold_on_n,
                    "threshold_off_n": c.threshold_off_n,
                    "baseline_n": c.baseline_n,
                    "baseline_drift_n": c.baseline_drift_n,
                    "noise_sd_n": c.noise_sd_n,
                    "noise_source": c.noise_source,
                    "zero_threshold": c.zero_threshold,
                    "cut_at_start": c.cut_at_start,
                    "cut_at_end": c.cut_at_end,
                    "window": [c.window.start, c.window.end],
                    "contacts_in_record": c.contacts_in_record,
                    "words": c.to_string(),
                },
                "warnings": t.warnings.iter().map(|w| strip(w.to_string())).collect::<Vec<_>>(),
            })
        }
    }
}

#[test]
fn every_shipped_trial_reads_as_its_golden_copy() {
    let mut files = Vec::new();
    trial_files(&fixtures(), &mut files);
    // The folders this covers: a file moved out of them would drop out of
    // the pin silently.
    assert!(files.len() >= 60, "{} trial files", files.len());
    let mut doc = Map::new();
    for f in &files {
        let name = f.strip_prefix(fixtures()).unwrap().display().to_string();
        doc.insert(name, read(f, &ReadOptions::default()));
    }
    golden::pin("fixtures", &Value::Object(doc));
}

/// Options that change a reading, each on a file where it does: the key
/// names the option as the CLI spells it.
fn with_options() -> Vec<(&'static str, &'static str, ReadOptions)> {
    let mut v = Vec::new();
    let contact = |f: &dyn Fn(&mut ContactOptions)| {
        let mut o = ReadOptions::default();
        f(&mut o.contact);
        o
    };
    for which in [1, 3, 5] {
        v.push((
            "real/fukuchi2017/RBDS008_rearfoot_multi.csv",
            ["--contact 1", "--contact 3", "--contact 5"][which / 2],
            contact(&|c| c.which = Some(which)),
        ));
    }
    for f in [
        "realistic/stance-cut-start.csv",
        "realistic/stance-only-no-flight-after.csv",
        "realistic/stance-only-no-flight-before.csv",
        "realistic/zero-threshold.csv",
    ] {
        v.push((
            f,
            "--stance-only (baseline 0 N)",
            contact(&|c| c.baseline_n = Some(0.0)),
        ));
    }
    let f = "realistic/leg-damping.csv";
    v.push((
        f,
        "thresholds 8 and 4 SD",
        contact(&|c| {
            c.on_noise_sds = 8.0;
            c.off_noise_sds = 4.0;
        }),
    ));
    v.push((f, "floor 60 N", contact(&|c| c.floor_n = 60.0)));
    v.push((
        f,
        "min contact 0.25 s",
        contact(&|c| c.min_contact_s = 0.25),
    ));
    v.push((f, "min peak 3 BW", contact(&|c| c.min_peak_bw = 3.0)));
    let mut excel = ReadOptions::default();
    excel.text.columns = Some("time=Zeit,fx=Fx,fy=Fy".parse().unwrap());
    v.push((
        "formats/RBDS008_stance001_excel.csv",
        "--columns time=Zeit,fx=Fx,fy=Fy",
        excel,
    ));
    let mut rate = ReadOptions::default();
    rate.overrides.vy_m_s = Some(-0.5);
    rate.overrides.meta.angle_of_attack_deg = Some(61.0);
    v.push(("realistic/rate-300hz.csv", "--vy -0.5 --angle 61", rate));
    for travel in ["+x", "-x", "+y", "-y"] {
        let mut o = ReadOptions::default();
        o.c3d.travel = Some(travel.parse().unwrap());
        v.push((
            "twin/swing-mass.c3d",
            ["--travel +x", "--travel -x", "--travel +y", "--travel -y"][["+x", "-x", "+y", "-y"]
                .iter()
                .position(|t| *t == travel)
                .unwrap()],
            o,
        ));
    }
    v
}

#[test]
fn the_reading_options_move_what_they_should_as_their_golden_copy() {
    let mut doc = Map::new();
    for (file, option, options) in with_options() {
        let got = read(&fixtures().join(file), &options);
        doc.insert(format!("{file} {option}"), got);
    }
    golden::pin("fixtures-with-options", &Value::Object(doc));
}
