//! Property tests: no input makes a reader panic; whatever it reads is a valid trial
//! (or manifest, or sidecar), whatever it refuses is named in the message; valid trials
//! round-trip exactly.

use std::path::Path;

use proptest::prelude::*;
use takeoff_io::{
    parse_manifest, parse_sidecar, parse_trial_c3d, parse_trial_csv, parse_trial_mot,
    parse_trial_text, trial_csv_bytes, C3dOptions, Channel, TextOptions, Trial, TrialMeta,
};

fn p() -> &'static Path {
    Path::new("fuzz.csv")
}

/// Text that looks like a trial CSV: a header from plausible names, rows of plausible and
/// implausible cells.
fn csvish() -> impl Strategy<Value = String> {
    let name = prop::sample::select(vec![
        "time_s", "fx_N", "fy_N", "fz_N", "Fy", "time", "fy_kN", "", "a b", "\"q\"",
    ]);
    let cell = prop::sample::select(vec![
        "0", "1.5", "-2e3", "NaN", "inf", "12,5", "\"12,5\"", "", " ", "x", "1e400", "-0", "0.001",
        "\"",
    ]);
    (
        prop::collection::vec(name, 0..6),
        prop::collection::vec(prop::collection::vec(cell, 0..6), 0..20),
        prop::sample::select(vec![",", ";", "\t"]),
    )
        .prop_map(|(header, rows, sep)| {
            let mut s = header.join(sep);
            s.push('\n');
            for r in rows {
                s += &r.join(sep);
                s.push('\n');
            }
            s
        })
}

/// What any reader's answer must satisfy, whatever the input: an error names
/// the file it is about (so the user knows which to fix) and quotes no raw
/// control characters (a UTF-16 file once printed its NUL bytes); a trial
/// that reads has equal-length columns, strictly increasing finite times,
/// finite forces and a positive finite sampling rate.
fn check_trial(r: &Result<Trial, takeoff_io::IoError>, file: &str) -> Result<(), TestCaseError> {
    match r {
        Err(e) => check_message(&e.to_string(), file),
        Ok(t) => {
            let n = t.time_s.len();
            prop_assert!(n > 0, "a trial without samples read");
            prop_assert_eq!(t.fx_n.len(), n);
            prop_assert_eq!(t.fy_n.len(), n);
            for c in &t.extra {
                prop_assert_eq!(c.values.len(), n, "channel {}", &c.name);
            }
            prop_assert!(
                t.time_s.windows(2).all(|w| w[1] > w[0]),
                "times not increasing"
            );
            prop_assert!(
                t.time_s
                    .iter()
                    .chain(&t.fx_n)
                    .chain(&t.fy_n)
                    .all(|v| v.is_finite()),
                "a non-finite value read"
            );
            prop_assert!(t.sample_rate_hz > 0.0 && t.sample_rate_hz.is_finite());
            Ok(())
        }
    }
}

/// An error message names `file` and holds no control characters but newlines.
fn check_message(message: &str, file: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        message.contains(file),
        "the message does not name {}: {}",
        file,
        message
    );
    prop_assert!(
        !message.chars().any(|c| c.is_control() && c != '\n'),
        "a control character in: {:?}",
        message
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn any_bytes_read_as_a_trial_or_an_error_that_names_the_file(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        check_trial(&parse_trial_csv(p(), &bytes), "fuzz.csv")?;
    }

    #[test]
    fn csvish_text_reads_as_a_trial_or_an_error_that_names_the_file(text in csvish()) {
        check_trial(&parse_trial_csv(p(), text.as_bytes()), "fuzz.csv")?;
    }

    #[test]
    fn a_manifest_reads_with_plain_unique_names_or_an_error_that_names_it(bytes in prop::collection::vec(any::<u8>(), 0..1000), text in csvish()) {
        let renamed = text.replace("time_s", "trial").replace("fx_N", "file");
        for input in [&bytes[..], renamed.as_bytes()] {
            match parse_manifest(Path::new("m.csv"), input) {
                Err(e) => check_message(&e.to_string(), "m.csv")?,
                Ok(m) => {
                    let mut seen = std::collections::HashSet::new();
                    for row in &m.rows {
                        let t = row.trial.as_str();
                        // A trial name becomes a file name under --out (issue 15).
                        prop_assert!(!t.is_empty() && t != "." && t != "..", "name {:?}", t);
                        prop_assert!(!t.contains('/') && !t.contains('\\'), "name {:?}", t);
                        prop_assert!(seen.insert(t.to_string()), "duplicate {:?}", t);
                        prop_assert!(row.line >= 2, "row line {}", row.line);
                    }
                }
            }
        }
    }

    #[test]
    fn a_sidecar_reads_with_plausible_values_or_an_error_that_names_it(bytes in prop::collection::vec(any::<u8>(), 0..500),
                                   key in prop::sample::select(vec!["mass_kg", "touchdown_velocity_m_s", "athlete", "mass", "x"]),
                                   value in prop::sample::select(vec!["1", "\"a\"", "[1, 2]", "[1]", "null", "{}", "1e999", "true", "[\"a\", 1]"])) {
        let json = format!("{{\"{key}\": {value}}}");
        for input in [&bytes[..], json.as_bytes()] {
            match parse_sidecar(Path::new("s.json"), input) {
                Err(e) => check_message(&e.to_string(), "s.json")?,
                Ok(m) => {
                    // A mass that reads is a body's mass, never 1e999 or negative.
                    if let Some(mass) = m.mass_kg {
                        prop_assert!(mass.is_finite() && mass > 0.0, "mass {}", mass);
                    }
                }
            }
        }
    }

    #[test]
    fn text_and_opensim_files_read_as_trials_or_errors_that_name_them(bytes in prop::collection::vec(any::<u8>(), 0..2000),
                                            text in csvish(),
                                            columns in prop::sample::select(vec![None, Some("time=time,fx=Fx,fy=Fy"), Some("time=time_s:frame,fx=-fx_N:kN,fy=fy_N*2"), Some("fx=fx_N,fy=Fy"), Some("time=time:ms,fx=fy_N,fy=fy_N")]),
                                            rate in prop::sample::select(vec![None, Some(300.0), Some(0.0)]),
                                            plate in prop::sample::select(vec![None, Some(0), Some(1), Some(2)])) {
        let options = TextOptions {
            columns: columns.map(|c| c.parse().unwrap()),
            rate_hz: rate,
            ..TextOptions::default()
        };
        check_trial(&parse_trial_text(p(), &bytes, &options), "fuzz.csv")?;
        check_trial(&parse_trial_text(p(), text.as_bytes(), &options), "fuzz.csv")?;
        check_trial(&parse_trial_mot(Path::new("x.mot"), &bytes, plate, &options), "x.mot")?;
        let mot = format!("x\nendheader\n{}", text.replace("fx_N", "1_ground_force_vx").replace("fy_N", "1_ground_force_vy").replace("Fy", "2_ground_force_vy").replace("time_s", "time"));
        check_trial(&parse_trial_mot(Path::new("x.mot"), mot.as_bytes(), plate, &options), "x.mot")?;
        check_trial(&parse_trial_mot(Path::new("x.mot"), mot.as_bytes(), plate, &TextOptions::default()), "x.mot")?;
    }

    #[test]
    fn any_bytes_read_as_a_c3d_trial_or_an_error_that_names_the_file(bytes in prop::collection::vec(any::<u8>(), 0..3000)) {
        check_trial(&parse_trial_c3d(Path::new("x.c3d"), &bytes, &C3dOptions::default()), "x.c3d")?;
    }
}

/// A valid trial from generated numbers.
fn trial_strategy() -> impl Strategy<Value = Trial> {
    (10usize..150, 0usize..3).prop_flat_map(|(n, extras)| {
        let finite = prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO;
        (
            prop::sample::select(vec![300.0, 500.0, 1000.0, 1500.0, 2000.0, 333.3]),
            -10.0f64..10.0,
            prop::collection::vec(finite, n),
            prop::collection::vec(finite, n),
            prop::collection::vec(prop::collection::vec(finite, n), extras),
        )
            .prop_map(move |(rate, t0, fx, fy, extra)| Trial {
                path: "gen.csv".into(),
                time_s: (0..n).map(|i| t0 + i as f64 / rate).collect(),
                fx_n: fx,
                fy_n: fy,
                extra: extra
                    .into_iter()
                    .enumerate()
                    .map(|(k, values)| Channel {
                        name: format!("ch{k}_N"),
                        values,
                    })
                    .collect(),
                sample_rate_hz: rate,
                meta: TrialMeta::default(),
                checksum: String::new(),
                warnings: Vec::new(),
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn valid_trials_round_trip_exactly(trial in trial_strategy()) {
        let bytes = trial_csv_bytes(&trial);
        let back = parse_trial_csv(Path::new("gen.csv"), &bytes).unwrap();
        prop_assert_eq!(&back.time_s, &trial.time_s);
        prop_assert_eq!(&back.fx_n, &trial.fx_n);
        prop_assert_eq!(&back.fy_n, &trial.fy_n);
        prop_assert_eq!(&back.extra, &trial.extra);
        prop_assert!((back.sample_rate_hz - trial.sample_rate_hz).abs() < 1e-6 * trial.sample_rate_hz);
        // Writing the read trial gives the same bytes.
        prop_assert_eq!(trial_csv_bytes(&back), bytes);
    }
}
