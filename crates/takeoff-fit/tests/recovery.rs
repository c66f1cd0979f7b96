//! Parameter recovery from synthetic trials of known truth (diffsol's first
//! test for any fitter), far starts, determinism across thread counts, and
//! the reporting of failures.

use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{
    fit, FitOptions, FitProblem, FitResult, Measurement, ProblemSettings, Termination,
};
use takeoff_model::{Model, SimSettings};

#[path = "../../testing/golden.rs"]
mod golden;

/// Pins a whole fit result (every parameter, interval, correlation, minimum,
/// count and word) to its golden copy `tests/golden/recovery-NAME.json`:
/// regression values written by this suite (TAKEOFF_UPDATE_GOLDEN=1) once
/// the recovery checks beside it had passed; the recovery checks hold what
/// must be true, the copy holds everything else the result reports.
fn pinned(name: &str, r: &FitResult) {
    golden::pin(&format!("recovery-{name}"), r);
}

const ALL_NINE: [&str; 9] = [
    "k",
    "eps",
    "mu",
    "lambda",
    "c",
    "d",
    "nu",
    "v2",
    "v2_angle_deg",
];

fn measurement(model: &Model, truth: &[f64], seed: u64) -> Measurement {
    let trial = record(model, truth, &Recording::new(seed)).unwrap();
    trial.measurement(truth[0], format!("synthetic-{seed}"))
}

fn truth(model: &Model, values: &[(&str, f64)]) -> Vec<f64> {
    let mut p = model.defaults();
    for (n, v) in values {
        model.set(&mut p, n, *v).unwrap();
    }
    p
}

fn fit_all_nine(model: &Model, truth: &[f64], seed: u64) -> FitResult {
    let meas = measurement(model, truth, seed);
    // The fit starts from the model's defaults (the paper's means), not the truth.
    let mut base = model.defaults();
    base[..5].copy_from_slice(&truth[..5]); // touch-down state is measured
    let problem = FitProblem::new(
        model.clone(),
        base,
        &ALL_NINE,
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    fit(&problem, &FitOptions::new(seed), &|_| {}).result
}

fn check_recovery(model: &Model, truth: &[f64], r: &FitResult) {
    // Source: recovery of known truth; noise 1% body weight.
    let noise = 0.01 * truth[0] * takeoff_model::GRAVITY;
    assert!(r.converged, "{}", r.termination);
    assert!(
        (r.rmse_n / noise - 1.0).abs() < 0.10,
        "rmse {} N vs noise {noise} N",
        r.rmse_n
    );
    for name in ["k", "eps", "mu", "lambda"] {
        let t = truth[model.index_of(name).unwrap()];
        let p = r.parameters.get(name).unwrap();
        assert!(
            (p.value / t - 1.0).abs() < 0.05,
            "{name}: {} vs truth {t}",
            p.value
        );
        let ci = p.ci95_bootstrap.expect("bootstrap interval");
        assert!(
            ci[0] <= t && t <= ci[1],
            "{name}: truth {t} outside bootstrap interval {ci:?}"
        );
        let cj = p.ci95.expect("jacobian interval");
        assert!(
            cj[0] <= t && t <= cj[1],
            "{name}: truth {t} outside jacobian interval {cj:?}"
        );
    }
}

#[test]
fn two_mass_parameters_are_recovered_from_noisy_forces() {
    let model = Model::preset("two-mass").unwrap();
    let t = truth(
        &model,
        &[
            ("k", 16_500.0),
            ("eps", 0.0029),
            ("mu", 0.24),
            ("lambda", 0.27),
            ("d", 10f64.powf(7.6)),
            ("v2", 5.0),
            ("v2_angle_deg", 35.0),
        ],
    );
    let r = fit_all_nine(&model, &t, 1);
    check_recovery(&model, &t, &r);
    pinned("two-mass-seed-1", &r);
    // c's truth is 0, on its bound: reported as such, without an error bar.
    let c = r.parameters.get("c").unwrap();
    assert!(c.at_bound && c.stderr.is_none() && c.note.is_some());
}

#[test]
fn the_ga_finds_the_basin_from_far_away() {
    // Truth far from the defaults the fit starts from (k 14.6 → 24 kN/m, ε
    // 3.4e-3 → 1.3e-3, μ 0.27 → 0.38, λ 0.25 → 0.34, v2 5.3 → 6.6 m/s).
    let model = Model::preset("two-mass").unwrap();
    let t = truth(
        &model,
        &[
            ("k", 24_000.0),
            ("eps", 0.0013),
            ("mu", 0.38),
            ("lambda", 0.34),
            ("d", 10f64.powf(7.1)),
            ("v2", 6.6),
            ("v2_angle_deg", 26.0),
            ("angle_of_attack_deg", 62.0),
        ],
    );
    let r = fit_all_nine(&model, &t, 5);
    check_recovery(&model, &t, &r);
    pinned("two-mass-far-seed-5", &r);
}

#[test]
fn same_seed_same_result_at_one_and_two_threads() {
    let model = Model::preset("two-mass").unwrap();
    let t = truth(&model, &[("k", 15_500.0), ("mu", 0.3)]);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let meas = measurement(&model, &t, 3);
            let problem = FitProblem::new(
                model.clone(),
                model.defaults(),
                &["k", "eps", "mu", "lambda", "v2"],
                meas,
                ProblemSettings::DEFAULT,
            )
            .unwrap();
            let mut o = FitOptions::new(42);
            o.bootstrap = 30;
            serde_json::to_string(&fit(&problem, &o, &|_| {}).result).unwrap()
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b, "results differ between 1 and 2 threads");
}

#[test]
fn a_fit_that_runs_out_of_budget_says_it_did_not_converge() {
    let model = Model::preset("two-mass").unwrap();
    let t = truth(&model, &[("k", 18_000.0)]);
    let meas = measurement(&model, &t, 2);
    let problem = FitProblem::new(
        model.clone(),
        model.defaults(),
        &ALL_NINE,
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    let mut o = FitOptions::new(1);
    o.ga.generations = 1;
    o.ga.population = 8;
    o.lm_starts = 1;
    o.lm_patience = 1;
    o.polish_rounds = 0;
    o.bootstrap = 0;
    let r = fit(&problem, &o, &|_| {}).result;
    assert!(!r.converged);
    assert_eq!(
        r.termination,
        Termination::EvaluationLimit,
        "{}",
        r.termination
    );
    // The best point found is still reported, with its error.
    assert!(r.rmse_n.is_finite() && r.parameters.value("k").is_some());
}

#[test]
fn failed_simulations_are_counted_not_hidden() {
    let model = Model::preset("spring-mass").unwrap();
    let t = truth(&model, &[]);
    let meas = measurement(&model, &t, 4);
    let problem = FitProblem::new(
        model.clone(),
        model.defaults(),
        &["k"],
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    // Landing vertically while moving up: the leg is never loaded.
    let mut p = model.defaults();
    model.set(&mut p, "angle_of_attack_deg", 90.0).unwrap();
    model.set(&mut p, "vx_m_s", 0.0).unwrap();
    model.set(&mut p, "vy_m_s", 2.0).unwrap();
    let e = problem.evaluate(&p);
    assert!(!e.took_off);
    assert_eq!(problem.failures(), 1);
    assert_eq!(problem.evaluations(), 1);
}

#[test]
fn spring_mass_stiffness_is_recovered_and_the_experimental_value_is_close() {
    // Source: recovery of known truth; the Eq. 3 value from the double
    // integral of the noisy forces must agree with the model's own Eq. 3
    // stiffness within 3% (integration of 1% noise over 0.12 s).
    let model = Model::preset("spring-mass-lengthening").unwrap();
    let t = truth(&model, &[("k", 18_000.0), ("eps", 0.002)]);
    let meas = measurement(&model, &t, 6);
    let problem = FitProblem::new(
        model.clone(),
        model.defaults(),
        &["k", "eps"],
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    let r = fit(&problem, &FitOptions::new(6), &|_| {}).result;
    let k = r.parameters.value("k").unwrap();
    assert!((k / 18_000.0 - 1.0).abs() < 0.005, "k {k}");
    let exp = r.experimental.as_ref().unwrap();
    let sim = model.simulate(&t, &SimSettings::PRECISE).unwrap().summary();
    assert!(
        (exp.k_n_per_m / sim.stiffness_eq3_n_per_m - 1.0).abs() < 0.03,
        "{} vs {}",
        exp.k_n_per_m,
        sim.stiffness_eq3_n_per_m
    );
    assert!(
        (exp.eps_m_per_deg / 0.002 - 1.0).abs() < 0.05,
        "eps {}",
        exp.eps_m_per_deg
    );
    pinned("spring-mass-lengthening-seed-6", &r);
}
