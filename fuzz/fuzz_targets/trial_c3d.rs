//! The C3D import must return Ok or Err on any bytes: a panic is a finding.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = takeoff_io::parse_trial_c3d(
        Path::new("fuzz.c3d"),
        data,
        &takeoff_io::C3dOptions::default(),
    );
    let _ = takeoff_io::c3d_contents(Path::new("fuzz.c3d"), data);
});
