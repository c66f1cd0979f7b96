//! Every bad input in fixtures/io (made by examples/make_io_fixtures.rs) gives the message
//! that docs/reliability.md shows, and the good ones read.

use std::path::PathBuf;

use takeoff_io::{
    read_manifest, read_trial, read_trial_file, read_trial_file_as, validate_meta, C3dOptions,
    Delimiter, IoError, ReadOptions, TextOptions,
};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/io")
        .join(name)
}

/// The message for a file, with the fixture folder removed from the path.
fn message(err: &IoError) -> String {
    let dir = fixture("").display().to_string();
    err.to_string().replace(&dir, "")
}

#[test]
fn good_trial_and_manifest_read() {
    let loaded = read_trial(&fixture("takeoff_synthetic.csv"), &ReadOptions::default()).unwrap();
    let trial = &loaded.trial;
    assert_eq!(trial.len(), 560);
    assert!((trial.sample_rate_hz - 2000.0).abs() < 1e-6);
    validate_meta(&trial.meta, &trial.path).unwrap();
    let c = &loaded.contact;
    // Synthetic truth: touch-down at 0.050 s, take-off at 0.230 s (180 ms).
    assert!((c.touchdown_s - 0.050).abs() < 5e-4, "{c}");
    assert!((c.takeoff_s - 0.230).abs() < 5e-4, "{c}");
    let manifest = read_manifest(&fixture("manifest.csv")).unwrap();
    assert_eq!(manifest.rows.len(), 2);
    let second = manifest.rows[1].read(&ReadOptions::default()).unwrap();
    assert_eq!(second.meta.mass_kg, Some(75.5));
    assert_eq!(second.meta.leg_length_m, Some(1.04));
    assert_eq!(second.meta.trial.as_deref(), Some("synthetic-2"));
    let first = manifest.rows[0].read(&ReadOptions::default()).unwrap();
    assert_eq!(
        first.meta.mass_kg,
        Some(72.0),
        "an empty cell falls back to the sidecar"
    );
}

#[test]
fn bad_inputs_give_the_documented_messages() {
    let cases = [
        ("bad_empty.csv", "bad_empty.csv is empty; export the trial again: a header line time_s,fx_N,fy_N and one row per sample"),
        ("bad_header_misnamed.csv", "bad_header_misnamed.csv: required column time_s is missing (the header has time, fx_N, Fy, fz_N); rename column \"time\" to time_s"),
        ("bad_decimal_comma.csv", "bad_decimal_comma.csv line 214, column fy_N: \"2486,31\" is not a number; use a dot as the decimal separator"),
        ("bad_nan.csv", "bad_nan.csv line 101, column fx_N: \"NaN\" is not a finite number; fill the gap (for example by interpolating) or cut the file before it"),
        ("bad_time_duplicated.csv", "bad_time_duplicated.csv line 52, column time_s: time goes from 0.0245 s to 0.0245 s (duplicated); remove the repeated row, or write times with more decimals"),
        ("bad_time_gap.csv", "bad_time_gap.csv line 302, column time_s: irregular sampling: the interval before this line is 0.001000 s but the file's mean interval is 0.000501 s (1996.4 Hz); resample the trial to a uniform rate, or cut out the gap"),
        ("bad_too_short.csv", "bad_too_short.csv: only 5 data rows; a trial needs at least 10 samples (a take-off at 300 Hz has about 40)"),
        ("bad_kilonewtons.csv", "bad_kilonewtons.csv, column fy_N: the peak is 3.18156, only 0.0045 body weights for 72 kg, so the forces do not look like newtons; they look like kilonewtons (× 1000 gives a peak of 3182 N = 4.5 body weights) or body weights (× m·g = 706.1 N gives a peak of 2246 N); convert the force columns to newtons"),
        ("bad_sidecar_key.csv", "bad_sidecar_key.json: unknown key \"mass\"; did you mean mass_kg? (known keys: mass_kg, touchdown_velocity_m_s, leg_length_m, angle_of_attack_deg, athlete, trial, jump_distance_m, source, citation)"),
        ("bad_sidecar_type.csv", "bad_sidecar_type.json, key mass_kg: expected a number in kg, found the text \"72 kg\"; write the number alone, in kg, without quotes or units"),
        ("bad_sidecar_syntax.csv", "bad_sidecar_syntax.json line 3: the sidecar is not valid JSON (expected `,` or `}` at line 3 column 3); fix the syntax, e.g. quote the keys and separate entries with commas"),
    ];
    let mut failures = Vec::new();
    for (file, expected) in cases {
        let err = read_trial(&fixture(file), &ReadOptions::default()).unwrap_err();
        let got = message(&err);
        if got != expected {
            failures.push(format!("{file}:\n  got      {got}\n  expected {expected}"));
        }
    }
    let err = read_manifest(&fixture("bad_manifest.csv")).unwrap_err();
    let got = message(&err);
    let expected = "bad_manifest.csv: unknown column mass; did you mean mass_kg? (a manifest may have trial, file, mass_kg, vx_m_s, vy_m_s, leg_length_m, angle_of_attack_deg, athlete, jump_distance_m)";
    if got != expected {
        failures.push(format!(
            "bad_manifest.csv:\n  got      {got}\n  expected {expected}"
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `bad_semicolons.csv` is `takeoff_synthetic.csv` with every comma replaced by a semicolon:
/// read with the separator detected, it gives the same samples; with the comma chosen, the
/// message that docs/reliability.md shows.
#[test]
fn a_semicolon_separated_csv_reads_like_the_comma_one_unless_commas_are_chosen() {
    let comma = read_trial_file(&fixture("takeoff_synthetic.csv"), &C3dOptions::default()).unwrap();
    let semi = read_trial_file(&fixture("bad_semicolons.csv"), &C3dOptions::default()).unwrap();
    assert_eq!(semi.time_s, comma.time_s);
    assert_eq!(semi.fx_n, comma.fx_n);
    assert_eq!(semi.fy_n, comma.fy_n);
    assert_eq!(semi.extra, comma.extra);
    let chosen = TextOptions {
        delimiter: Some(Delimiter::Comma),
        ..Default::default()
    };
    let err = read_trial_file_as(
        &fixture("bad_semicolons.csv"),
        &C3dOptions::default(),
        &chosen,
    )
    .unwrap_err();
    assert_eq!(
        message(&err),
        "bad_semicolons.csv: the header is separated by \";\", not by commas; save the file as comma-separated values (and with a dot as the decimal separator)"
    );
}
