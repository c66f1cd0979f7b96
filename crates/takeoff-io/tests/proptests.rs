//! Property tests: no input makes a reader panic, and valid trials round-trip exactly.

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

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn trial_reader_never_panics_on_bytes(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let _ = parse_trial_csv(p(), &bytes);
    }

    #[test]
    fn trial_reader_never_panics_on_csvish_text(text in csvish()) {
        let _ = parse_trial_csv(p(), text.as_bytes());
    }

    #[test]
    fn manifest_reader_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..1000), text in csvish()) {
        let _ = parse_manifest(Path::new("m.csv"), &bytes);
        let _ = parse_manifest(Path::new("m.csv"), text.replace("time_s", "trial").replace("fx_N", "file").as_bytes());
    }

    #[test]
    fn sidecar_reader_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..500),
                                   key in prop::sample::select(vec!["mass_kg", "touchdown_velocity_m_s", "athlete", "mass", "x"]),
                                   value in prop::sample::select(vec!["1", "\"a\"", "[1, 2]", "[1]", "null", "{}", "1e999", "true", "[\"a\", 1]"])) {
        let _ = parse_sidecar(Path::new("s.json"), &bytes);
        let _ = parse_sidecar(Path::new("s.json"), format!("{{\"{key}\": {value}}}").as_bytes());
    }

    #[test]
    fn text_and_opensim_readers_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2000),
                                            text in csvish(),
                                            columns in prop::sample::select(vec![None, Some("time=time,fx=Fx,fy=Fy"), Some("time=time_s:frame,fx=-fx_N:kN,fy=fy_N*2"), Some("fx=fx_N,fy=Fy"), Some("time=time:ms,fx=fy_N,fy=fy_N")]),
                                            rate in prop::sample::select(vec![None, Some(300.0), Some(0.0)]),
                                            plate in prop::sample::select(vec![None, Some(0), Some(1), Some(2)])) {
        let options = TextOptions {
            columns: columns.map(|c| c.parse().unwrap()),
            rate_hz: rate,
            ..TextOptions::default()
        };
        let _ = parse_trial_text(p(), &bytes, &options);
        let _ = parse_trial_text(p(), text.as_bytes(), &options);
        let _ = parse_trial_mot(Path::new("x.mot"), &bytes, plate, &options);
        let mot = format!("x\nendheader\n{}", text.replace("fx_N", "1_ground_force_vx").replace("fy_N", "1_ground_force_vy").replace("Fy", "2_ground_force_vy").replace("time_s", "time"));
        let _ = parse_trial_mot(Path::new("x.mot"), mot.as_bytes(), plate, &options);
        let _ = parse_trial_mot(Path::new("x.mot"), mot.as_bytes(), plate, &TextOptions::default());
    }

    #[test]
    fn c3d_reader_never_panics_on_bytes(bytes in prop::collection::vec(any::<u8>(), 0..3000)) {
        let _ = parse_trial_c3d(Path::new("x.c3d"), &bytes, &C3dOptions::default());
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
