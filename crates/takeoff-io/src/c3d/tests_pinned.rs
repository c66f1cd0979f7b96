//! A matrix of synthetic C3D layouts (every processor format, integer and
//! floating point, signed and unsigned samples, plate types 1 to 4, both
//! sign conventions, short CHANNEL tables, counts as bytes, analog-only
//! files, one or four analog samples a frame), each read with the default
//! options, with the loaded plate and a travel direction chosen (+Y, the
//! braking one, and +X) and with the idle plate chosen, pinned whole to
//! a golden copy (`crates/takeoff-io/tests/golden/c3d-layouts.json`): the
//! samples, the rate, the forces' sums and extremes, every extra channel's
//! sums and extremes, the metadata's source sentence and mass, the warnings,
//! or the error's message.
//!
//! Regression values (see `crates/testing/golden.rs`): the round-trip tests
//! (tests_roundtrip.rs) hold the forces and COP against the known truth to
//! 1e-3 N and 1e-4 m; the copy holds everything else a reading reports on
//! each layout. Written by this suite on commit 5caa183's code
//! (`TAKEOFF_UPDATE_GOLDEN=1 cargo test --release -p takeoff-io --lib
//! c3d::tests_pinned`) and reviewed.

#[path = "../../../testing/golden.rs"]
mod golden;

use super::raw::Processor;
use super::testfile::{file_bytes, two_plates, FileLayout};
use super::{C3dOptions, TravelDirection};
use crate::read::read_trial_file;
use serde_json::{json, Map, Value};

const RATE: f64 = 1000.0;

/// Sum, least and largest of `v`.
fn summary(v: &[f64]) -> Value {
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    json!([v.iter().sum::<f64>(), min, max])
}

/// What reading `bytes` (written to a temporary file) with `options` gives.
fn read(bytes: &[u8], options: &C3dOptions) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("layout.c3d");
    std::fs::write(&path, bytes).unwrap();
    let strip = |s: String| s.replace(&dir.path().display().to_string(), "DIR");
    match read_trial_file(&path, options) {
        Err(e) => json!({ "error": strip(e.to_string()) }),
        Ok(t) => {
            let extra: Map<String, Value> = t
                .extra
                .iter()
                .map(|c| (c.name.clone(), summary(&c.values)))
                .collect();
            json!({
                "samples": t.len(),
                "sample_rate_hz": t.sample_rate_hz,
                "first_time_s": t.time_s[0],
                "fx_n": summary(&t.fx_n),
                "fy_n": summary(&t.fy_n),
                "extra": extra,
                "mass_kg": t.meta.mass_kg,
                "source": t.meta.source.as_deref().map(|s| strip(s.to_string())),
                "warnings": t.warnings.iter().map(|w| strip(w.to_string())).collect::<Vec<_>>(),
            })
        }
    }
}

/// The layouts: a name, the layout, the plate type, the sign convention
/// and the analog samples per frame.
fn layouts() -> Vec<(String, FileLayout, u8, f64, usize)> {
    let mut v = Vec::new();
    for (pname, processor) in [
        ("intel", Processor::Intel),
        ("dec", Processor::Dec),
        ("mips", Processor::Mips),
    ] {
        for float in [true, false] {
            for plate_type in [1u8, 2, 3, 4] {
                let layout = FileLayout {
                    processor,
                    float,
                    // Integer files need scales that keep the counts in
                    // range (a type-4 plate's raw channels are larger).
                    force_scale: match (float, plate_type) {
                        (true, _) => 1.0,
                        (false, 4) => 0.01,
                        (false, _) => 0.25,
                    },
                    other_scale: if float { 1.0 } else { 0.05 },
                    ..FileLayout::default()
                };
                let kind = if float { "float" } else { "int" };
                v.push((
                    format!("{pname} {kind} type {plate_type}"),
                    layout,
                    plate_type,
                    1.0,
                    4,
                ));
            }
        }
    }
    let base = FileLayout {
        force_scale: 0.25,
        other_scale: 0.05,
        float: false,
        ..FileLayout::default()
    };
    let variants: [(&str, FileLayout, u8, f64, usize); 7] = [
        (
            "unsigned int type 2",
            FileLayout {
                unsigned: true,
                ..base.clone()
            },
            2,
            1.0,
            4,
        ),
        (
            "force on the plate type 2",
            FileLayout::default(),
            2,
            -1.0,
            4,
        ),
        (
            "force on the plate type 4",
            FileLayout::default(),
            4,
            -1.0,
            4,
        ),
        (
            "counts as bytes type 2",
            FileLayout {
                counts_as_bytes: true,
                ..FileLayout::default()
            },
            2,
            1.0,
            4,
        ),
        (
            "channel table of 6 rows type 2",
            FileLayout {
                channel_rows: 6,
                ..FileLayout::default()
            },
            2,
            1.0,
            4,
        ),
        (
            "parameters at block 5 type 3",
            FileLayout {
                param_block: 5,
                ..FileLayout::default()
            },
            3,
            1.0,
            4,
        ),
        (
            "analog only type 2",
            FileLayout {
                no_frame_rate: true,
                ..FileLayout::default()
            },
            2,
            1.0,
            1,
        ),
    ];
    v.extend(
        variants
            .into_iter()
            .map(|(n, l, t, s, f)| (n.to_string(), l, t, s, f)),
    );
    v
}

#[test]
fn every_layout_reads_as_its_golden_copy() {
    let mut doc = Map::new();
    let chosen = |travel| C3dOptions {
        plate: Some(2),
        travel: Some(travel),
    };
    for (name, layout, plate_type, sign, per_frame) in layouts() {
        let bytes = file_bytes(
            &layout,
            RATE,
            &two_plates(RATE, sign, plate_type),
            Some(72.5),
            true,
            per_frame,
        );
        doc.insert(name.clone(), read(&bytes, &C3dOptions::default()));
        for (t, travel) in [
            ("+y", TravelDirection::PlusY),
            ("+x", TravelDirection::PlusX),
        ] {
            doc.insert(
                format!("{name}, plate 2, travel {t}"),
                read(&bytes, &chosen(travel)),
            );
        }
        let idle = C3dOptions {
            plate: Some(1),
            travel: None,
        };
        doc.insert(format!("{name}, plate 1"), read(&bytes, &idle));
    }
    golden::pin("c3d-layouts", &Value::Object(doc));
}
