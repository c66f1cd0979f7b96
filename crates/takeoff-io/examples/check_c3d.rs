//! Compares the C3D import with the hand-made stance CSVs of Dorn et al. (2012).
//!
//! Not a test: the Dorn files have no licence and are never copied into the repository.
//! `scripts/check-realdata-c3d.sh` runs this on `/work/shared/realdata/dorn2012-JA1`.
//!
//! Usage: `check_c3d FILE.c3d STANCE.csv T_START_S PLATE [more STANCE.csv T_START_S PLATE ...]`
//!
//! For each stance, reads plate PLATE of FILE.c3d (direction of travel inferred, as a user
//! would get it), cuts the samples from T_START_S (the stance window's start in the file's
//! time base, index / rate) and compares fx_N, fy_N and fz_N sample by sample with the CSV.
//! Exits 1 if any difference exceeds 1e-3 N.

use std::path::Path;
use std::process::ExitCode;

use takeoff_io::{read_trial_file, C3dOptions};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 || (args.len() - 1) % 3 != 0 {
        eprintln!(
            "usage: check_c3d FILE.c3d STANCE.csv T_START_S PLATE [STANCE.csv T_START_S PLATE ...]"
        );
        return ExitCode::from(2);
    }
    let c3d = Path::new(&args[0]);
    let mut worst: f64 = 0.0;
    for chunk in args[1..].chunks(3) {
        let (csv, t_start, plate) = (&chunk[0], &chunk[1], &chunk[2]);
        let (Ok(t_start), Ok(plate)) = (t_start.parse::<f64>(), plate.parse::<usize>()) else {
            eprintln!("bad T_START_S or PLATE: {t_start} {plate}");
            return ExitCode::from(2);
        };
        let options = C3dOptions {
            plate: Some(plate),
            travel: None,
        };
        let started = std::time::Instant::now();
        let trial = match read_trial_file(c3d, &options) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        };
        let elapsed = started.elapsed();
        let reference = match read_reference(Path::new(csv)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {csv}: {e}");
                return ExitCode::from(1);
            }
        };
        let first = (t_start * trial.sample_rate_hz).round() as usize;
        let fz = trial.channel("fz_N").unwrap_or(&[]);
        let mut max = [0.0f64; 3];
        let mut compared = 0;
        for (j, row) in reference.iter().enumerate() {
            let i = first + j;
            if i >= trial.len() {
                break;
            }
            let got = [
                trial.fx_n[i],
                trial.fy_n[i],
                fz.get(i).copied().unwrap_or(f64::NAN),
            ];
            for k in 0..3 {
                max[k] = max[k].max((got[k] - row[k]).abs());
            }
            compared += 1;
        }
        let m = max.iter().copied().fold(0.0, f64::max);
        worst = worst.max(if compared == reference.len() {
            m
        } else {
            f64::INFINITY
        });
        println!(
            "{csv}: plate {plate}, {compared}/{} samples, max |Δ| fx {:.2e} N, fy {:.2e} N, fz {:.2e} N (read in {:.1} ms)",
            reference.len(),
            max[0],
            max[1],
            max[2],
            elapsed.as_secs_f64() * 1000.0
        );
        println!("  source: {}", trial.meta.source.as_deref().unwrap_or(""));
    }
    if worst <= 1e-3 {
        println!("OK: every stance agrees to within 1e-3 N (worst {worst:.2e} N)");
        ExitCode::SUCCESS
    } else {
        println!("FAILED: worst difference {worst:.2e} N exceeds 1e-3 N");
        ExitCode::from(1)
    }
}

/// Rows of `time_s, fx_N, fy_N, fz_N` (forces only).
fn read_reference(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let v: Result<Vec<f64>, _> = record
            .iter()
            .skip(1)
            .take(3)
            .map(str::parse::<f64>)
            .collect();
        let v = v.map_err(|e| e.to_string())?;
        if v.len() != 3 {
            return Err("expected 4 columns".to_string());
        }
        rows.push([v[0], v[1], v[2]]);
    }
    Ok(rows)
}
