//! Hides an effect in synthetic data, fits the model a user would start
//! from, and prints the diagnosis.
//!
//! Run: `cargo run --release -p takeoff-fit --example diagnose_hidden [CASE] [SEED]`
//! with CASE one of cop-shift, leg-damping, stiffening-spring,
//! leg-lengthening, swing-mass, control.

use takeoff_fit::diagnose::{candidates_for, diagnose, DiagnoseOptions};
use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, FitOptions, FitProblem, ProblemSettings};
use takeoff_model::{Model, Registry};

fn main() {
    let case = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "cop-shift".into());
    let seed: u64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let reg = Registry::builtin();
    let names = |v: &[&str]| Model::from_effect_names(v, &reg).unwrap();
    let two = ["leg-spring", "leg-lengthening", "swing-mass"];
    let (truth_model, start_model, sets): (Model, Model, Vec<(&str, f64)>) = match case.as_str() {
        "cop-shift" => (
            names(&[&two[..], &["cop-shift"]].concat()),
            names(&two),
            vec![("cop_shift_m", 0.05), ("cop_shift_time_s", 0.06)],
        ),
        "leg-damping" => (
            names(&[&two[..], &["leg-damping"]].concat()),
            names(&two),
            vec![("b", 150.0)],
        ),
        "stiffening-spring" => (
            names(&[&two[..], &["stiffening-spring"]].concat()),
            names(&two),
            vec![("k2", 30_000.0)],
        ),
        "leg-lengthening" => (
            names(&["leg-spring", "leg-lengthening"]),
            names(&["leg-spring"]),
            vec![("eps", 3.0e-3)],
        ),
        "swing-mass" => (
            names(&two),
            names(&["leg-spring", "leg-lengthening"]),
            vec![],
        ),
        _ => (names(&two), names(&two), vec![]),
    };
    let mut p = truth_model.defaults();
    for (n, v) in &sets {
        truth_model.set(&mut p, n, *v).unwrap();
    }
    truth_model.set(&mut p, "k", 16_000.0).unwrap();
    let mut rec = Recording::new(seed);
    rec.before_s = 0.08;
    rec.after_s = 0.08;
    let t = record(&truth_model, &p, &rec).unwrap();
    let meas = t.measurement(75.0, case.as_str());
    let start_model = if std::env::var("FITTRUE").is_ok() {
        truth_model.clone()
    } else {
        start_model
    };
    let mut free: Vec<&str> = start_model.params()[5..].iter().map(|s| s.name).collect();
    free.push("touchdown_shift_s");
    let problem = FitProblem::new(
        start_model.clone(),
        start_model.defaults(),
        &free,
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    let mut o = FitOptions::new(seed);
    o.bootstrap = 0;
    let t0 = std::time::Instant::now();
    let r = fit(&problem, &o, &|_| {});
    let t1 = t0.elapsed();
    let d = diagnose(
        &problem,
        &r.result,
        &r.artefacts,
        &candidates_for(&start_model, &reg),
        &DiagnoseOptions::new(seed),
        &|_| {},
    );
    println!("{case}: fit {:.2} s, diagnosis {:.2} s; rmse {:.2} N, noise {:.2} N, white {} (p {:.3}/{:.3}), fits_to_noise {}", t1.as_secs_f64(), (t0.elapsed() - t1).as_secs_f64(), d.rmse_n, d.noise_floor_n, d.residual_white, d.whiteness.p_fx, d.whiteness.p_fy, d.fits_to_noise);
    for c in &d.candidates {
        println!(
            "  {:<18} score {:9.1} dRMSE {:>7} dBIC {:>8} p {:>9} white {:?} sig {} | {}",
            c.effect,
            c.score,
            c.delta_rmse_n
                .map(|v| format!("{v:.2}"))
                .unwrap_or_default(),
            c.delta_bic.map(|v| format!("{v:.0}")).unwrap_or_default(),
            c.f_test_p.map(|v| format!("{v:.1e}")).unwrap_or_default(),
            c.residual_white_after,
            c.significant,
            c.explanation
        );
    }
    println!("  verdict: {}", d.verdict);
}
