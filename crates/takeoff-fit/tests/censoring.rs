//! Clipped (saturated) samples: fitted as if real they pull the model's peak down to the clip
//! level; censored ([`takeoff_fit::Censoring`]: a residual only where the model is below the
//! level) the fit recovers the true stiffness and peak.

use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, Censoring, FitOptions, FitProblem, ProblemSettings};
use takeoff_model::Model;

/// (fitted k, fitted peak fy) of a spring-mass fit of k to `meas`.
fn fit_k(
    model: &Model,
    base: &[f64],
    meas: takeoff_fit::Measurement,
    censor: Option<Censoring>,
) -> (f64, f64, Option<Censoring>) {
    let mut problem = FitProblem::new(
        model.clone(),
        base.to_vec(),
        &["k"],
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    if let Some(c) = censor {
        problem = problem.with_censoring(c);
    }
    let mut opts = FitOptions::new(3);
    opts.ga.population = 16;
    opts.ga.generations = 8;
    opts.bootstrap = 0;
    let out = fit(&problem, &opts, &|_| {});
    let mut values = out.result.values();
    values.truncate(model.len());
    let clean = Recording {
        noise_bw: 0.0,
        ..Recording::new(0)
    };
    let peak = record(model, &values, &clean)
        .unwrap()
        .fy_n
        .iter()
        .copied()
        .fold(f64::MIN, f64::max);
    (
        values[model.index_of("k").unwrap()],
        peak,
        out.result.censored,
    )
}

#[test]
fn censoring_the_clipped_samples_recovers_the_peak_and_the_stiffness() {
    // Source: by construction: a synthetic take-off of known k, clipped at 80 % of its peak.
    let model = Model::preset("spring-mass").unwrap();
    let truth = model.defaults();
    let k_true = truth[model.index_of("k").unwrap()];
    let trial = record(&model, &truth, &Recording::new(11)).unwrap();
    let true_peak = record(
        &model,
        &truth,
        &Recording {
            noise_bw: 0.0,
            ..Recording::new(0)
        },
    )
    .unwrap()
    .fy_n
    .iter()
    .copied()
    .fold(f64::MIN, f64::max);
    let level = 0.8 * true_peak;
    let mut meas = trial.measurement(truth[0], "clipped");
    let mut clipped = 0;
    for f in meas.fy_n.iter_mut() {
        if *f > level {
            *f = level;
            clipped += 1;
        }
    }
    assert!(clipped >= 3, "{clipped}");
    // The fit starts away from the truth.
    let mut base = truth.clone();
    base[model.index_of("k").unwrap()] = 0.6 * k_true;

    let (k_plain, peak_plain, none) = fit_k(&model, &base, meas.clone(), None);
    let censoring = Censoring {
        fy_max_n: Some(level),
        ..Censoring::default()
    };
    let (k_cens, peak_cens, recorded) = fit_k(&model, &base, meas, Some(censoring));
    let err = |k: f64| (k / k_true - 1.0).abs();
    eprintln!(
        "clipped {clipped} samples at {level:.0} N (true peak {true_peak:.0} N, k {k_true:.0} N/m): \
         plain k {k_plain:.0} ({:.1} %), peak {peak_plain:.0} N; censored k {k_cens:.0} ({:.1} %), peak {peak_cens:.0} N",
        100.0 * err(k_plain),
        100.0 * err(k_cens)
    );
    assert!(none.is_none());
    let recorded = recorded.unwrap();
    assert_eq!(recorded.fy_max_n, Some(level));
    assert_eq!(recorded.samples, clipped);
    assert!(err(k_cens) < err(k_plain) / 3.0, "{k_cens} vs {k_plain}");
    assert!(err(k_cens) < 0.02, "{k_cens} vs {k_true}");
    assert!(
        (peak_cens / true_peak - 1.0).abs() < (peak_plain / true_peak - 1.0).abs(),
        "{peak_cens} {peak_plain} {true_peak}"
    );
}
