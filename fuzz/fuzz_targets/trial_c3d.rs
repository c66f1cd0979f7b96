//! The C3D import must return Ok or Err on any bytes; a panic inside c3dio that only the
//! reader's catch_unwind stops counts as a finding too (a check is missing).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    match takeoff_io::parse_trial_c3d(
        Path::new("fuzz.c3d"),
        data,
        &takeoff_io::C3dOptions::default(),
    ) {
        Err(takeoff_io::IoError::C3dInvalid { problem, .. })
            if problem == "c3dio failed on this file" =>
        {
            panic!("c3dio panicked on input the raw checks let through");
        }
        _ => {}
    }
});
