//! Simulates the paper's three models with its mean values (m = 75 kg,
//! r0 = 1.19 m, v0 = 8.2 m/s, α0 = 65°, k = 15 kN/m, Table 1 means for the
//! rest) and prints their summaries, the numbers behind Figs. 4, 6 and 8.
//!
//! Run: `cargo run --release -p takeoff-model --example paper_means`

use takeoff_model::{Model, SimSettings, PRESETS};

fn main() {
    for (name, _) in PRESETS {
        let model = Model::preset(name).expect("preset");
        let mut p = model.defaults();
        model.set(&mut p, "k", 15_000.0).expect("k");
        let sim = model
            .simulate(&p, &SimSettings::DEFAULT)
            .expect("valid parameters");
        let s = sim.summary();
        println!("{name}: {}", sim.outcome().describe());
        println!(
            "  contact {:.1} ms, x_jump {:.2} m, take-off v = ({:.2}, {:.2}) m/s at {:.1} deg",
            s.contact_time_s.unwrap_or(f64::NAN) * 1e3,
            s.x_jump_m.unwrap_or(f64::NAN),
            s.takeoff_velocity_m_s.map_or(f64::NAN, |v| v[0]),
            s.takeoff_velocity_m_s.map_or(f64::NAN, |v| v[1]),
            s.takeoff_angle_deg.unwrap_or(f64::NAN)
        );
        println!(
            "  dr_max {:.3} m ({:.1}% of r0) at {:.1} ms, F_max {:.0} N at {:.1} ms, Fy max {:.0} N",
            s.dr_max_m,
            100.0 * s.dr_max_m / 1.19,
            s.dr_max_time_s * 1e3,
            s.f_max_n,
            s.f_max_time_s * 1e3,
            s.fy_max_n
        );
        match (
            s.passive_peak_n,
            s.passive_peak_time_s,
            s.passive_impulse_share,
        ) {
            (Some(f), Some(t), Some(sh)) => println!(
                "  passive peak {:.0} N at {:.1} ms, passive share of vertical impulse {:.1}%",
                f,
                t * 1e3,
                sh * 100.0
            ),
            _ => println!("  no passive peak"),
        }
        println!("  {} steps, {} evaluations", s.steps, s.evaluations);
    }
}
