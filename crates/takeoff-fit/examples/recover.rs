//! Recovers known parameters from a synthetic two-mass trial with 1% body
//! weight noise and prints truth, estimate, intervals and timing.
//!
//! Run: `cargo run --release -p takeoff-fit --example recover [SEED [RTOL [BOOTSTRAP]]]`
//!
//! - SEED (default 1): the noise and the fit's seed;
//! - RTOL: simulate with Dormand–Prince at this rtol and atol = rtol/100
//!   instead of the default settings (`SimSettings::DEFAULT`);
//! - BOOTSTRAP (default 40): bootstrap replicates.
//!
//! Environment: `FAR=1` puts the truth far from the typical ranges (k 24
//! kN/m, μ 0.38, …; the GA has to find the basin), `NOC=1` holds c fixed at
//! 0, and `POP`, `GEN`, `STARTS` set the GA's population, generations and the
//! number of refinement starts.

use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, FitOptions, FitProblem, ProblemSettings};
use takeoff_model::{Model, SimSettings};

fn main() {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let model = Model::preset("two-mass").unwrap();
    let mut truth = model.defaults();
    let near = [
        ("k", 16_500.0),
        ("eps", 0.0029),
        ("mu", 0.24),
        ("lambda", 0.27),
        ("d", 10f64.powf(7.6)),
        ("v2", 5.0),
        ("v2_angle_deg", 35.0),
        ("angle_of_attack_deg", 65.0),
    ];
    let far = [
        ("k", 24_000.0),
        ("eps", 0.0013),
        ("mu", 0.38),
        ("lambda", 0.34),
        ("d", 10f64.powf(7.1)),
        ("v2", 6.6),
        ("v2_angle_deg", 26.0),
        ("angle_of_attack_deg", 62.0),
    ];
    for (n, v) in if std::env::var("FAR").is_ok() {
        far
    } else {
        near
    } {
        model.set(&mut truth, n, v).unwrap();
    }
    let trial = record(&model, &truth, &Recording::new(seed)).unwrap();
    let meas = trial.measurement(75.0, "synthetic");
    let free: Vec<&str> = if std::env::var("NOC").is_ok() {
        vec!["k", "eps", "mu", "lambda", "d", "nu", "v2", "v2_angle_deg"]
    } else {
        vec![
            "k",
            "eps",
            "mu",
            "lambda",
            "c",
            "d",
            "nu",
            "v2",
            "v2_angle_deg",
        ]
    };
    let rtol: Option<f64> = std::env::args().nth(2).and_then(|s| s.parse().ok());
    let boot: usize = std::env::args()
        .nth(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let settings = match rtol {
        Some(rtol) => SimSettings {
            method: takeoff_model::Method::DormandPrince {
                rtol,
                atol: rtol * 1e-2,
            },
            ..SimSettings::DEFAULT
        },
        None => SimSettings::DEFAULT,
    };
    let mut base = model.defaults();
    base[..5].copy_from_slice(&truth[..5]);
    let problem = FitProblem::new(
        model.clone(),
        base,
        &free,
        meas,
        ProblemSettings::DEFAULT.with_simulation(settings),
    )
    .unwrap();
    let mut opts = FitOptions::new(seed);
    opts.record_timing = true;
    opts.bootstrap = boot;
    if let Ok(v) = std::env::var("POP") {
        opts.ga.population = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("GEN") {
        opts.ga.generations = v.parse().unwrap();
        opts.ga.stall_generations = 1000;
    }
    if let Ok(v) = std::env::var("STARTS") {
        opts.lm_starts = v.parse().unwrap();
    }
    let t0 = std::time::Instant::now();
    let r = fit(&problem, &opts, &|_| {}).result;
    println!(
        "wall {:.2} s, evaluations {}, failed {}, converged {} ({})",
        t0.elapsed().as_secs_f64(),
        r.n_evaluations,
        r.n_failed_simulations,
        r.converged,
        r.termination
    );
    println!(
        "rmse {:.2} N ({:.4} BW) noise {:.2} N",
        r.rmse_n,
        r.rmse_bw,
        0.01 * 75.0 * 9.80665
    );
    for name in free.iter().copied() {
        let p = r.parameters.get(name).unwrap();
        let t = truth[model.index_of(name).unwrap()];
        println!(
            "{name:>14}: truth {t:12.5e} fit {:12.5e} ({:+6.2}%) ci {:?} boot {:?} {}",
            p.value,
            100.0 * (p.value / t - 1.0),
            p.ci95,
            p.ci95_bootstrap,
            p.note.clone().unwrap_or_default()
        );
    }
    println!("flagged {:?}", r.correlation.flagged);
    println!(
        "GA history {:?}",
        r.ga_history
            .iter()
            .map(|c| format!("{c:.3}"))
            .collect::<Vec<_>>()
    );
    for s in &r.starts {
        println!(
            "start {:.4} -> {:.4} {} ({} evaluations)",
            s.start_cost, s.cost, s.termination, s.evaluations
        );
    }
}
