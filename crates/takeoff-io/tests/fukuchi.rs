//! The real-data fixtures of Fukuchi et al. (2017) (CC BY 4.0; see
//! fixtures/real/fukuchi2017/README.md) read, and their contact is found.

use std::path::PathBuf;

use takeoff_io::{read_trial, validate_meta, ReadOptions};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/real/fukuchi2017")
        .join(name)
}

/// (fixture, contact_ms from the dataset's `*_stances_summary.csv`: samples above threshold
/// / 300 Hz, window Fy > 50 N extended outward while Fy > 10 N).
const STANCES: [(&str, f64); 5] = [
    ("RBDS008_rearfoot_stance001.csv", 246.7),
    ("RBDS008_rearfoot_stance003.csv", 256.7),
    ("RBDS008_rearfoot_stance005.csv", 250.0),
    ("RBDS002_forefoot_stance001.csv", 203.3),
    ("RBDS002_forefoot_stance002.csv", 213.3),
];

#[test]
fn fixtures_read_with_their_sidecars() {
    for (name, _) in STANCES {
        let loaded = read_trial(&fixture(name), &ReadOptions::default()).unwrap();
        let trial = &loaded.trial;
        assert!((trial.sample_rate_hz - 300.0).abs() < 1e-9, "{name}");
        assert_eq!(trial.extra.len(), 1);
        assert_eq!(trial.extra[0].name, "fz_N");
        let mass = trial.meta.mass_kg.unwrap();
        assert!(mass == 69.0 || mass == 80.0);
        assert!(trial
            .meta
            .citation
            .as_deref()
            .unwrap()
            .contains("CC BY 4.0"));
        assert!(trial
            .meta
            .source
            .as_deref()
            .unwrap()
            .contains("Estimates, not measured"));
        validate_meta(&trial.meta, &trial.path).unwrap();
        assert!(trial.warnings.is_empty(), "{name}: {:?}", trial.warnings);
    }
}

#[test]
fn contact_time_within_5_ms_of_the_dataset_summary() {
    for (name, contact_ms) in STANCES {
        let loaded = read_trial(&fixture(name), &ReadOptions::default()).unwrap();
        let (trial, c) = (&loaded.trial, &loaded.contact);
        let got = c.contact_time_s() * 1000.0;
        println!("{name}: {c}; summary {contact_ms} ms");
        assert!(
            (got - contact_ms).abs() <= 5.0,
            "{name}: {got:.1} ms vs {contact_ms} ms"
        );
        // The window starts 9 samples (30 ms) before the stance.
        assert!(
            (c.touchdown_s - trial.time_s[0] - 0.030).abs() < 0.005,
            "{name}: {c}"
        );
    }
}
