//! Baseline probe (not committed).
use std::path::Path;
use takeoff_io::{parse_trial_c3d, C3dOptions, ContactOptions};
fn main() {
    for f in std::env::args().skip(1) {
        let bytes = std::fs::read(&f).unwrap();
        let p = Path::new(&f);
        let one = |plate: Option<usize>| {
            parse_trial_c3d(
                p,
                &bytes,
                &C3dOptions {
                    plate,
                    travel: None,
                },
            )
        };
        match one(None) {
            Ok(t) => {
                let peak = t.fy_n.iter().cloned().fold(0.0, f64::max);
                let c = t.detect_contact(&ContactOptions::default());
                println!(
                    "{f}\tOK\t{peak:.1}\t{}",
                    match c {
                        Ok(c) => format!("contact {:.3}s", c.contact_time_s()),
                        Err(e) => format!("no contact: {e}"),
                    }
                );
            }
            Err(e) => println!("{f}\tERR\t{:?}\t{e}", std::mem::discriminant(&e)),
        }
    }
}
