//! The trial CSV reader (and contact detection on what it accepts) must return Ok or Err,
//! never panic, on any bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(trial) = takeoff_io::parse_trial_csv(Path::new("fuzz.csv"), data) {
        let _ = trial.detect_contact(&takeoff_io::ContactOptions::default());
        let _ = takeoff_io::check_force_units(&trial);
        // What was read writes back to a file that reads the same.
        let again = takeoff_io::parse_trial_csv(
            Path::new("fuzz.csv"),
            &takeoff_io::trial_csv_bytes(&trial),
        )
        .expect("a trial that was read must read again after writing");
        assert_eq!(again.fy_n, trial.fy_n);
    }
    let _ = takeoff_io::parse_sidecar(Path::new("fuzz.json"), data);
    let _ = takeoff_io::parse_manifest(Path::new("fuzz/manifest.csv"), data);
});
