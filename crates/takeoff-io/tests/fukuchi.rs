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
const STANCES: [(&str, f64); 13] = [
    ("RBDS008_rearfoot_stance001.csv", 246.7),
    ("RBDS008_rearfoot_stance003.csv", 256.7),
    ("RBDS008_rearfoot_stance005.csv", 250.0),
    ("RBDS008_rearfoot_stance019.csv", 243.3),
    ("RBDS008_rearfoot_stance039.csv", 256.7),
    ("RBDS008_rearfoot_stance059.csv", 253.3),
    ("RBDS008_rearfoot_stance079.csv", 246.7),
    ("RBDS002_forefoot_stance001.csv", 203.3),
    ("RBDS002_forefoot_stance002.csv", 213.3),
    ("RBDS002_forefoot_stance019.csv", 220.0),
    ("RBDS002_forefoot_stance039.csv", 210.0),
    ("RBDS002_forefoot_stance059.csv", 216.7),
    ("RBDS002_forefoot_stance079.csv", 216.7),
];

/// The stance windows (t_start_s, t_end_s) of RBDS008's first 8 stances, from
/// `RBDS008_run3.5ms_rearfoot_stances_summary.csv` (time = (frame − 1)/300).
const EXCERPT_WINDOWS: [(f64, f64); 8] = [
    (0.11333, 0.35667),
    (0.48, 0.74333),
    (0.85667, 1.11),
    (1.22667, 1.48667),
    (1.6, 1.84667),
    (1.97, 2.23667),
    (2.35667, 2.60333),
    (2.71333, 2.97),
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

#[test]
fn every_stance_fixture_is_listed_here() {
    let dir = fixture("");
    let mut csvs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".csv") && n.contains("_stance"))
        .collect();
    csvs.sort();
    let mut listed: Vec<String> = STANCES.iter().map(|s| s.0.to_string()).collect();
    listed.sort();
    // Another part may add RBDS008_rearfoot_multi.*; stance fixtures are all here.
    assert_eq!(csvs, listed);
    let rear = listed.iter().filter(|n| n.contains("rearfoot")).count();
    let fore = listed.iter().filter(|n| n.contains("forefoot")).count();
    assert!(rear >= 7 && fore >= 6, "{rear} rearfoot, {fore} forefoot");
}

/// The raw excerpt, read in its own layout: tab-separated, `Time` in frames at 300 Hz.
#[test]
fn the_raw_excerpt_reads_with_a_column_mapping_and_has_the_summary_stances() {
    let path = fixture("RBDS008runT35forces_excerpt.txt");
    let mut options = ReadOptions::default();
    options.text.columns = Some("time=Time:frame,fx=Fx,fy=Fy".parse().unwrap());
    options.text.rate_hz = Some(300.0);
    // Without --contact the 8 stances are reported; each one chosen matches the summary.
    let err = read_trial(&path, &options).unwrap_err();
    assert!(err.to_string().contains("8 contacts found"), "{err}");
    for (k, (start, end)) in EXCERPT_WINDOWS.iter().enumerate() {
        options.contact.which = Some(k + 1);
        let loaded = read_trial(&path, &options).unwrap();
        let trial = &loaded.trial;
        assert_eq!(trial.len(), 910);
        assert_eq!(trial.sample_rate_hz, 300.0);
        assert_eq!(trial.time_s[0], 0.0, "frame 1 is at 0 s");
        assert_eq!(loaded.meta.mass_kg, Some(69.0));
        let names: Vec<&str> = trial.extra.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["Fz", "COPx", "COPy", "COPz", "Ty"]);
        let c = &loaded.contact;
        assert!(
            (c.touchdown_s - start).abs() <= 0.005 && (c.takeoff_s - end).abs() <= 0.005,
            "stance {}: {c} vs {start}–{end}",
            k + 1
        );
    }
    // The third stance is the fixture RBDS008_rearfoot_stance003.csv: the same samples.
    options.contact.which = Some(3);
    let raw = read_trial(&path, &options).unwrap();
    let cut = read_trial(
        &fixture("RBDS008_rearfoot_stance003.csv"),
        &ReadOptions::default(),
    )
    .unwrap();
    let first = raw
        .trial
        .time_s
        .iter()
        .position(|t| (t - cut.trial.time_s[0]).abs() < 1e-9)
        .unwrap();
    let n = cut.trial.len();
    assert_eq!(&raw.trial.fx_n[first..first + n], &cut.trial.fx_n[..]);
    assert_eq!(&raw.trial.fy_n[first..first + n], &cut.trial.fy_n[..]);
}
