//! The fitting options that change a result, each at a non-default value
//! with a consequence computed by hand: the residual weights and the margin
//! after take-off. (Every test elsewhere fits with equal weights and the
//! default margin, so a swapped weight or an ignored margin would pass them.)

use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{FitProblem, ProblemSettings, Weights};
use takeoff_model::Model;

fn problem(settings: ProblemSettings) -> (FitProblem, Vec<f64>) {
    let model = Model::preset("spring-mass").unwrap();
    let truth = model.defaults();
    let trial = record(&model, &truth, &Recording::new(7)).unwrap();
    let meas = trial.measurement(truth[0], "synthetic-7".to_string());
    // Evaluated away from the truth, so that both residual components are
    // large and distinct.
    let mut p = truth.clone();
    model.set(&mut p, "k", 9000.0).unwrap();
    let fp = FitProblem::new(model, truth, &["k"], meas, settings).unwrap();
    (fp, p)
}

#[test]
fn the_fx_weight_scales_the_fx_residuals_and_the_fy_weight_the_fy_residuals() {
    // Source: the residual definition (problem.rs): r_i = w_x (F_model,x −
    // F_x) / BW for the Fx samples, then w_y (…)_y / BW for the Fy samples.
    // With w = (3, 0.25) each component is its equal-weight residual times
    // its own weight: 3 for Fx, 0.25 for Fy.
    let (even, p) = problem(ProblemSettings::DEFAULT);
    let (weighted, _) =
        problem(ProblemSettings::DEFAULT.with_weights(Weights { fx: 3.0, fy: 0.25 }));
    let n = even.n_samples();
    assert_eq!(weighted.n_samples(), n);
    let (r1, r3) = (even.evaluate(&p).residuals, weighted.evaluate(&p).residuals);
    assert_eq!(r1.len(), 2 * n);
    let fx_scale: Vec<f64> = (0..n)
        .filter(|&i| r1[i].abs() > 1e-3)
        .map(|i| r3[i] / r1[i])
        .collect();
    let fy_scale: Vec<f64> = (n..2 * n)
        .filter(|&i| r1[i].abs() > 1e-3)
        .map(|i| r3[i] / r1[i])
        .collect();
    assert!(fx_scale.len() > n / 2 && fy_scale.len() > n / 2);
    for s in &fx_scale {
        assert!(
            (s - 3.0).abs() < 1e-9,
            "an Fx residual scaled by {s}, not by the Fx weight 3"
        );
    }
    for s in &fy_scale {
        assert!(
            (s - 0.25).abs() < 1e-9,
            "an Fy residual scaled by {s}, not by the Fy weight 0.25"
        );
    }
}

#[test]
fn the_margin_adds_the_samples_after_the_measured_take_off() {
    // Source: the recording's rate, 1 kHz (Recording::new): a margin of
    // 50 ms instead of 30 ms compares 20 more samples of each component.
    let (short, _) = problem(ProblemSettings::DEFAULT.with_margin_s(0.03));
    let (long, _) = problem(ProblemSettings::DEFAULT.with_margin_s(0.05));
    let dt = short.times()[1] - short.times()[0];
    assert!((dt - 0.001).abs() < 1e-12, "dt {dt}");
    assert_eq!(long.n_samples() - short.n_samples(), 20);
}
