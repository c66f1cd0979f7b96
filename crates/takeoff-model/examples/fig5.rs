//! Regenerates the data of the paper's Fig. 5: jump distance x_JUMP, maximum
//! leg shortening Δr_MAX and maximum active force F_MAX over angle of attack
//! α0 (40–85°) × leg stiffness k (5–50 kN/m), for the three models (panels
//! A–C spring–mass, D–F with leg lengthening, G–I two-mass), with the paper's
//! mean values (m = 75 kg, r0 = 1.19 m, v0 = 8.2 m/s, Table 1 means).
//!
//! Run: `cargo run --release -p takeoff-model --example fig5 [OUT_DIR] [N]`
//! writes `fig5_<model>.csv` (one row per grid cell) into OUT_DIR (default
//! `fig5/`) on an N × N grid (default 46 × 46: 1° by 1 kN/m), and prints the
//! optimum angle of attack for each stiffness.

use std::io::Write;
use takeoff_model::{sweep, Axis, Model, SimSettings, PRESETS};

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let out = std::path::PathBuf::from(args.get(1).map(String::as_str).unwrap_or("fig5"));
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(46);
    std::fs::create_dir_all(&out)?;
    let alpha = Axis::new("angle_of_attack_deg", 40.0, 85.0, n);
    let k = Axis::new("k", 5_000.0, 50_000.0, n);
    for (name, _) in PRESETS {
        let model = Model::preset(name).expect("preset");
        let grid = sweep(
            &model,
            &model.defaults(),
            &alpha,
            &k,
            &SimSettings::DEFAULT,
            &|| {},
        )
        .expect("valid sweep");
        let path = out.join(format!("fig5_{name}.csv"));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path)?);
        writeln!(
            f,
            "angle_of_attack_deg,k_N_per_m,x_jump_m,dr_max_m,f_max_N,contact_time_s"
        )?;
        let cell = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
        for i in 0..alpha.n {
            for j in 0..k.n {
                let c = i * k.n + j;
                writeln!(
                    f,
                    "{},{},{},{},{},{}",
                    grid.x_values[i],
                    grid.y_values[j],
                    cell(grid.x_jump_m[c]),
                    cell(grid.dr_max_m[c]),
                    cell(grid.f_max_n[c]),
                    cell(grid.contact_time_s[c])
                )?;
            }
        }
        println!("{name}: wrote {}", path.display());
        for (j, best) in grid
            .best_along_x()
            .iter()
            .enumerate()
            .step_by((n / 10).max(1))
        {
            if let Some((a, d)) = best {
                println!(
                    "  k = {:5.1} kN/m: best alpha0 = {a:4.1} deg, x_jump = {d:.2} m",
                    grid.y_values[j] / 1e3
                );
            }
        }
    }
    Ok(())
}
