//! Every local minimum counted (issue 13, item 2): a cost with two known
//! distinct minima of equal cost, the status of a fit whose best was reached
//! once, and the spread over restarts.
//!
//! The two basins come from an exact symmetry: an effect that stiffens the
//! leg by a² · K0 (a ∈ [−1, 1]) makes the cost of a and −a bit for bit the
//! same, so data made with a = 0.6 have minima at a = +0.6 and a = −0.6 (to
//! within the noise), and nowhere else on [−1, 1].

#[path = "../../testing/golden.rs"]
mod golden;

use std::sync::Arc;
use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, FitOptions, FitProblem, ProblemSettings, StartSource};
use takeoff_model::{Effect, Hooks, Model, Own, ParamSpec, Registry, Scale, Snapshot, Vec2};

/// The extra stiffness at |a| = 1 (N/m).
const K0: f64 = 10_000.0;
/// The true a.
const A_TRUE: f64 = 0.6;

/// Extra leg stiffness a² · K0: symmetric in a.
#[derive(Debug)]
struct SquaredStiffness;

const PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "a",
    unit: "1",
    description: "square root of the extra stiffness in units of 10 kN/m, either sign",
    default: 0.0,
    default_source: "test value",
    lower: -1.0,
    upper: 1.0,
    typical: (-1.0, 1.0),
    scale: Scale::Linear,
    neutral: Some(0.0),
}];

impl Effect for SquaredStiffness {
    fn name(&self) -> &'static str {
        "squared-stiffness"
    }
    fn description(&self) -> &'static str {
        "Extra leg stiffness a^2 K0 along the leg (a test of two symmetric minima)."
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            forces: true,
            ..Hooks::NONE
        }
    }
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        _own: &Own<'_>,
        leg_force: &mut f64,
        _b: &mut [Vec2],
    ) {
        *leg_force += p[0] * p[0] * K0 * snap.shortening();
    }
}

/// The spring–mass model with the symmetric stiffness, fitted in `a` alone
/// to data made with a = 0.6 (1 kHz, 1% body-weight noise).
fn problem() -> FitProblem {
    let mut registry = Registry::builtin();
    registry.register(Arc::new(SquaredStiffness));
    let model =
        Model::from_effect_names(&["leg-spring", "squared-stiffness"], &registry).expect("model");
    let mut truth = model.defaults();
    let ia = model
        .params()
        .iter()
        .position(|s| s.name == "a")
        .expect("a");
    truth[ia] = A_TRUE;
    let trial = record(&model, &truth, &Recording::new(5)).expect("valid");
    let meas = trial.measurement(truth[0], "two symmetric minima");
    FitProblem::new(model.clone(), truth, &["a"], meas, ProblemSettings::DEFAULT).expect("problem")
}

fn options(starts: usize) -> FitOptions {
    let mut o = FitOptions::new(1);
    o.bootstrap = 0;
    o.lm_starts = starts;
    o
}

#[test]
fn two_symmetric_minima_are_both_listed_as_equal_to_the_best() {
    let p = problem();
    let r = fit(&p, &options(4), &|_| {}).result;
    assert!(
        r.minima.len() >= 2,
        "expected the minima at a = ±{A_TRUE}: {:?}",
        r.minima
    );
    let a: Vec<f64> = r.minima[..2]
        .iter()
        .map(|m| m.parameters.get("a").expect("a"))
        .collect();
    // Source: the symmetry a → −a of the cost and the truth a = 0.6 (1%
    // body-weight noise moves the estimate by far less than 0.05).
    assert!(
        a.iter().any(|&x| (x - A_TRUE).abs() < 0.05)
            && a.iter().any(|&x| (x + A_TRUE).abs() < 0.05),
        "the two best minima lie at {a:?}, not at ±{A_TRUE}"
    );
    assert!(
        r.minima[..2].iter().all(|m| m.equal_to_best),
        "the symmetric minima have the same cost: {:?}",
        r.minima
    );
    // The same cost up to the refinement's tolerance (relative 1e-7 per step).
    let (c0, c1) = (r.minima[0].cost, r.minima[1].cost);
    assert!((c0 - c1).abs() < 1e-5 * c0, "costs {c0} and {c1}");
    // Each minimum was reached from a GA cluster of its own.
    for m in &r.minima[..2] {
        assert!(m
            .from
            .iter()
            .all(|s| s.source == StartSource::GaCluster && s.seed == 1));
    }
    let clusters: Vec<usize> = r.minima[..2].iter().map(|m| m.from[0].index).collect();
    assert_ne!(clusters[0], clusters[1], "{:?}", r.minima);
    // Every start is counted once.
    assert_eq!(
        r.minima.iter().map(|m| m.starts).sum::<usize>(),
        r.starts.len()
    );
    // The result is the best minimum.
    assert_eq!(r.parameters.value("a"), Some(a[0]));
    assert_eq!(r.restarts, None);
}

#[test]
fn one_start_is_reached_once_and_not_called_converged() {
    let p = problem();
    let r = fit(&p, &options(1), &|_| {}).result;
    assert_eq!(r.starts.len(), 1);
    assert_eq!(r.minima.len(), 1);
    assert_eq!(r.minima[0].starts, 1);
    assert!(r.termination.converged(), "{}", r.termination);
    assert!(
        !r.converged,
        "a minimum reached once is not shown to be reproducible"
    );
    assert_eq!(
        r.status,
        "best of 1 start, reached once: its refinement converged, but no other start confirmed the minimum"
    );
    // Two starts in the best basin reach the same minimum: converged.
    let r2 = fit(&p, &options(2), &|_| {}).result;
    assert_eq!(r2.starts.len(), 2);
    assert_eq!(r2.minima[0].starts, 2, "{:?}", r2.minima);
    assert!(r2.converged);
    assert_eq!(r2.status, "converged: best of 2 starts, reached by 2");
}

#[test]
fn restarts_report_the_seeds_and_the_spread_of_the_optimum() {
    let p = problem();
    let mut o = options(4);
    o.restarts = 2;
    let r = fit(&p, &o, &|_| {}).result;
    let x = r.restarts.as_ref().expect("restarts asked for");
    assert_eq!(x.seeds, [1, 2, 3]);
    assert!(x.seeds.contains(&x.best_seed));
    assert!((1..=3).contains(&x.reached_best));
    // The result is the best over the runs: the lowest of the runs' RMSEs.
    assert!((x.rmse_n[0] - r.rmse_n).abs() < 1e-9 * r.rmse_n, "{x:?}");
    assert!(x.rmse_n[0] <= x.rmse_n[1]);
    // Every run's best lies at a = ±0.6: the range of |a| is that.
    let [lo, hi] = x.parameters.get("a").expect("a");
    assert!(lo <= hi);
    assert!(
        [lo, hi].iter().all(|v| (v.abs() - A_TRUE).abs() < 0.05),
        "{lo}..{hi}"
    );
    // 3 runs of 4 starts (or fewer where the GA found fewer basins).
    assert!(r.starts.len() >= 3 && r.starts.len() <= 12);
    assert!(r.status.contains("in 3 runs"), "{}", r.status);
    let seeds: std::collections::BTreeSet<u64> = r
        .minima
        .iter()
        .flat_map(|m| m.from.iter().map(|s| s.seed))
        .collect();
    assert_eq!(seeds.into_iter().collect::<Vec<_>>(), [1, 2, 3]);
    // The whole result, the runs' report included, pinned (regression
    // values: see crates/testing/golden.rs).
    golden::pin("minima-restarts", &r);
}

#[test]
fn restarts_and_minima_are_the_same_at_one_and_two_threads() {
    let p = problem();
    let mut o = options(4);
    o.restarts = 1;
    let at = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| fit(&p.with_data(p.fx().to_vec(), p.fy().to_vec()), &o, &|_| {}))
            .result
    };
    let (a, b) = (at(1), at(2));
    assert_eq!(a.minima, b.minima);
    assert_eq!(a.restarts, b.restarts);
    assert_eq!(a.status, b.status);
    assert_eq!(a.parameters, b.parameters);
}

#[test]
fn a_warm_start_is_refined_once_however_many_restarts() {
    let p = problem();
    let mut o = options(2);
    o.restarts = 2;
    // The truth as a warm start (model parameters, then the touch-down shift).
    o.warm_starts = vec![p.base().to_vec()];
    let r = fit(&p, &o, &|_| {}).result;
    let warm_from: Vec<_> = r
        .minima
        .iter()
        .flat_map(|m| m.from.iter())
        .filter(|s| s.source == StartSource::WarmStart)
        .collect();
    assert_eq!(warm_from.len(), 1, "{:?}", r.minima);
    assert_eq!((warm_from[0].seed, warm_from[0].index), (1, 1));
    // 3 runs of 2 GA starts, and the warm start once.
    assert_eq!(r.starts.len(), 7);
}
