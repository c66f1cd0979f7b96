//! Regenerates the synthetic fixtures under `fixtures/` from fixed seeds:
//!
//! * `fixtures/squad/`: 30 two-mass jumps whose parameters are drawn from the
//!   paper's Table 1 model means and SDs (truncated to the typical ranges),
//!   touch-down states spread like the paper's athletes (m = 75.1 ± 5.13 kg,
//!   v0 near 8.2 m/s), simulated at 1 kHz with force-plate noise (0.5% body
//!   weight white noise plus 0.1% body weight of 50 Hz hum), each with its
//!   sidecar, a manifest and `truth.csv` holding every true value.
//! * `fixtures/trials/demo.csv`: one two-mass jump for `takeoff demo`.
//!
//! Run: `cargo run --release --example make_fixtures` (overwrites them).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::path::Path;
use takeoff_fit::synth::{normal, record, Recording};
use takeoff_io::{sidecar_bytes, trial_csv_bytes, write_atomic, Trial, TrialMeta};
use takeoff_model::Model;

/// Draws from N(mean, sd) truncated to [lo, hi] by rejection.
fn draw(rng: &mut ChaCha8Rng, mean: f64, sd: f64, lo: f64, hi: f64) -> f64 {
    loop {
        let v = mean + sd * normal(rng);
        if (lo..=hi).contains(&v) {
            return v;
        }
    }
}

fn write_trial(dir: &Path, name: &str, model: &Model, p: &[f64], rec: &Recording, meta: TrialMeta) {
    let t = record(model, p, rec).expect("valid parameters");
    let trial = Trial {
        path: dir.join(format!("{name}.csv")),
        time_s: t.time_s.iter().map(|x| (x * 1e6).round() / 1e6).collect(),
        fx_n: t.fx_n.iter().map(|x| (x * 1e3).round() / 1e3).collect(),
        fy_n: t.fy_n.iter().map(|x| (x * 1e3).round() / 1e3).collect(),
        extra: Vec::new(),
        sample_rate_hz: rec.rate_hz,
        meta: meta.clone(),
        checksum: String::new(),
        warnings: Vec::new(),
    };
    write_atomic(&trial.path, &trial_csv_bytes(&trial), true).expect("write trial");
    write_atomic(
        &dir.join(format!("{name}.json")),
        &sidecar_bytes(&meta),
        true,
    )
    .expect("write sidecar");
}

fn meta_of(model: &Model, p: &[f64], name: &str, athlete: &str, source: &str) -> TrialMeta {
    let g = |n: &str| p[model.index_of(n).expect("param")];
    TrialMeta {
        mass_kg: Some(g("mass_kg")),
        touchdown_velocity_m_s: Some([g("vx_m_s"), g("vy_m_s")]),
        leg_length_m: Some(g("leg_length_m")),
        angle_of_attack_deg: Some(g("angle_of_attack_deg")),
        athlete: Some(athlete.to_string()),
        trial: Some(name.to_string()),
        jump_distance_m: None,
        source: Some(source.to_string()),
        citation: None,
    }
}

fn main() {
    let model = Model::preset("two-mass").expect("preset");
    let squad = Path::new("fixtures/squad");
    std::fs::create_dir_all(squad).expect("folder");
    let mut rng = ChaCha8Rng::seed_from_u64(1999);
    let names: Vec<&str> = model.params().iter().map(|s| s.name).collect();
    let mut truth = format!("trial,{}\n", names.join(","));
    let mut manifest =
        String::from("trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\n");
    for j in 1..=30 {
        let mut p = model.defaults();
        // Touch-down: Sec. 2.1 (m = 75.1 ± 5.13 kg) and the Fig. 5 means.
        let set = |p: &mut Vec<f64>, n: &str, v: f64| model.set(p, n, v).expect("param");
        set(&mut p, "mass_kg", draw(&mut rng, 75.1, 5.13, 60.0, 95.0));
        set(&mut p, "vx_m_s", draw(&mut rng, 8.2, 0.5, 7.0, 9.5));
        set(&mut p, "vy_m_s", draw(&mut rng, -0.3, 0.2, -0.9, 0.2));
        set(
            &mut p,
            "leg_length_m",
            draw(&mut rng, 1.19, 0.04, 1.08, 1.30),
        );
        set(
            &mut p,
            "angle_of_attack_deg",
            draw(&mut rng, 65.0, 2.5, 58.0, 72.0),
        );
        // Table 1 model means ± SD, truncated to the declared typical ranges.
        for (n, mean, sd) in [
            ("k", 14_600.0, 3_720.0),
            ("eps", 3.36e-3, 1.44e-3),
            ("lambda", 0.252, 0.049),
            ("mu", 0.269, 0.064),
            ("v2", 5.31, 0.59),
            ("v2_angle_deg", 32.7, 4.4),
        ] {
            let spec = &model.params()[model.index_of(n).expect("param")];
            set(
                &mut p,
                n,
                draw(&mut rng, mean, sd, spec.typical.0, spec.typical.1),
            );
        }
        set(
            &mut p,
            "d",
            10f64.powf(draw(&mut rng, 7.45, 0.55, 6.3, 8.6)),
        );
        let name = format!("jump{j:02}");
        let rec = Recording {
            rate_hz: 1000.0,
            before_s: 0.08,
            after_s: 0.08,
            noise_bw: 0.005,
            hum_bw: 0.001,
            seed: 100 + j,
        };
        let athlete = format!("S{:02}", (j - 1) % 18 + 1);
        write_trial(
            squad,
            &name,
            &model,
            &p,
            &rec,
            meta_of(
                &model,
                &p,
                &name,
                &athlete,
                "synthetic: two-mass model, Table 1 draws; see truth.csv",
            ),
        );
        let _ = writeln!(
            truth,
            "{name},{}",
            p.iter()
                .map(|v| format!("{v}"))
                .collect::<Vec<_>>()
                .join(",")
        );
        let _ = writeln!(manifest, "{name},{name}.csv,,,,,");
    }
    write_atomic(&squad.join("truth.csv"), truth.as_bytes(), true).expect("truth");
    write_atomic(&squad.join("manifest.csv"), manifest.as_bytes(), true).expect("manifest");

    // The demo trial: a two-mass jump near the paper's means.
    let trials = Path::new("fixtures/trials");
    std::fs::create_dir_all(trials).expect("folder");
    let mut p = model.defaults();
    for (n, v) in [
        ("k", 16_200.0),
        ("eps", 3.0e-3),
        ("mu", 0.25),
        ("lambda", 0.26),
        ("vy_m_s", -0.25),
        ("mass_kg", 73.5),
    ] {
        model.set(&mut p, n, v).expect("param");
    }
    write_trial(
        trials,
        "demo",
        &model,
        &p,
        &Recording {
            rate_hz: 1000.0,
            before_s: 0.08,
            after_s: 0.08,
            noise_bw: 0.005,
            hum_bw: 0.001,
            seed: 7,
        },
        meta_of(
            &model,
            &p,
            "demo",
            "demo",
            "synthetic: two-mass model near the paper's means; truth in demo.truth.csv",
        ),
    );
    let mut t = format!("{}\n", names.join(","));
    let _ = writeln!(
        t,
        "{}",
        p.iter()
            .map(|v| format!("{v}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    write_atomic(&trials.join("demo.truth.csv"), t.as_bytes(), true).expect("truth");
    hidden();
    println!("wrote fixtures/squad (30 jumps), fixtures/trials/demo.csv and fixtures/hidden/");
}

/// `fixtures/hidden/`: trials with one effect hidden at a realistic size,
/// the model a user would start from, controls without a hidden effect, and
/// the paper's ladder (two-mass data, to be fitted from spring-mass). White
/// noise of 1% body weight, 1 kHz, 80 ms of flight either side.
fn hidden() {
    let dir = Path::new("fixtures/hidden");
    std::fs::create_dir_all(dir).expect("folder");
    let reg = takeoff_model::Registry::builtin();
    let two = ["leg-spring", "leg-lengthening", "swing-mass"];
    let with = |extra: &[&str]| -> Vec<String> {
        two.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    #[allow(clippy::type_complexity)]
    let cases: Vec<(&str, Vec<String>, &str, Option<&str>, Vec<(&str, f64)>)> = vec![
        (
            "cop-shift",
            with(&["cop-shift"]),
            "two-mass",
            Some("cop-shift"),
            vec![("cop_shift_m", 0.05), ("cop_shift_time_s", 0.06)],
        ),
        (
            "leg-damping",
            with(&["leg-damping"]),
            "two-mass",
            Some("leg-damping"),
            vec![("b", 150.0)],
        ),
        (
            "stiffening-spring",
            with(&["stiffening-spring"]),
            "two-mass",
            Some("stiffening-spring"),
            vec![("k2", 30_000.0)],
        ),
        (
            "leg-lengthening",
            vec!["leg-spring".into(), "leg-lengthening".into()],
            "spring-mass",
            Some("leg-lengthening"),
            vec![("eps", 3.0e-3)],
        ),
        (
            "swing-mass",
            with(&[]),
            "spring-mass-lengthening",
            Some("swing-mass"),
            vec![],
        ),
        (
            "control-two-mass",
            with(&[]),
            "two-mass",
            None,
            vec![("k", 15_500.0)],
        ),
        (
            "control-spring-mass",
            vec!["leg-spring".into()],
            "spring-mass",
            None,
            vec![("k", 17_000.0)],
        ),
        (
            "control-lengthening",
            vec!["leg-spring".into(), "leg-lengthening".into()],
            "spring-mass-lengthening",
            None,
            vec![("eps", 2.5e-3)],
        ),
        (
            "paper-ladder",
            with(&[]),
            "spring-mass",
            None,
            vec![("k", 15_000.0), ("mu", 0.26)],
        ),
    ];
    for (i, (name, effects, start, hidden, sets)) in cases.into_iter().enumerate() {
        let model = Model::from_effect_names(&effects, &reg).expect("model");
        let mut p = model.defaults();
        model.set(&mut p, "k", 16_000.0).expect("k");
        for (n, v) in &sets {
            model.set(&mut p, n, *v).expect("param");
        }
        let rec = Recording {
            rate_hz: 1000.0,
            before_s: 0.08,
            after_s: 0.08,
            noise_bw: 0.01,
            hum_bw: 0.0,
            seed: 500 + i as u64,
        };
        let source = format!(
            "synthetic: {} with 1% body-weight white noise; start from {start}; hidden effect: {}; see {name}.truth.json",
            effects.join("+"),
            hidden.unwrap_or("none")
        );
        write_trial(
            dir,
            name,
            &model,
            &p,
            &rec,
            meta_of(&model, &p, name, "hidden", &source),
        );
        let truth = serde_json::json!({
            "start_model": start,
            "hidden_effect": hidden,
            "effects": effects,
            "noise_bw": rec.noise_bw,
            "parameters": model.params().iter().zip(&p).map(|(s, v)| (s.name.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
        });
        let text = serde_json::to_string_pretty(&truth).expect("json") + "\n";
        write_atomic(
            &dir.join(format!("{name}.truth.json")),
            text.as_bytes(),
            true,
        )
        .expect("truth");
    }
}
