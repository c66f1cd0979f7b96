//! Profile likelihoods and the verdicts they give, on synthetic trials of
//! known truth.

use takeoff_fit::identifiability::Verdict;
use takeoff_fit::profile::{profile_into, ProfileOptions, THRESHOLD_95};
use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, FitOptions, FitOutcome, FitProblem, ProblemSettings};
use takeoff_model::Model;

#[path = "../../testing/golden.rs"]
mod golden;

fn fitted(model: &Model, truth: &[f64], free: &[&str], seed: u64) -> (FitProblem, FitOutcome) {
    let trial = record(model, truth, &Recording::new(seed)).unwrap();
    let meas = trial.measurement(truth[0], "profile-test");
    let problem = FitProblem::new(
        model.clone(),
        truth.to_vec(),
        free,
        meas,
        ProblemSettings::DEFAULT,
    )
    .unwrap();
    let mut opts = FitOptions::new(seed);
    opts.bootstrap = 50;
    let out = fit(&problem, &opts, &|_| {});
    (problem, out)
}

#[test]
fn the_profile_of_a_well_determined_parameter_matches_the_quadratic_interval() {
    // Source: for a cost quadratic in the parameter, the profile interval
    // Δ(−2 ln L) = n_eff ln(SSR/SSR̂) < 3.84 has half-width
    // 1.96 SE √((m − p)/n_eff), SE the Jacobian standard error
    // (σ² = SSR̂/(m − p)): k of a spring-mass-lengthening trial with white
    // noise of 1% BW is that close to linear.
    let model = Model::preset("spring-mass-lengthening").unwrap();
    let mut truth = model.defaults();
    model.set(&mut truth, "k", 18_000.0).unwrap();
    let (problem, mut out) = fitted(&model, &truth, &["k", "eps", "touchdown_shift_s"], 3);
    profile_into(
        &problem,
        &mut out.result,
        &out.artefacts,
        &["k"],
        &ProfileOptions::DEFAULT,
        &|_, _, _| {},
    )
    .unwrap();
    let r = &out.result;
    let p = r.profiles.get("k").unwrap();
    assert_eq!(p.threshold, THRESHOLD_95);
    assert!(p.below_optimum.is_none(), "{:?}", p.below_optimum);
    let [lo, hi] = p.interval().expect("closed on both sides");
    let k = r.parameters.get("k").unwrap();
    let m = (2 * r.n_samples) as f64;
    let half = 1.96 * k.stderr.unwrap() * ((m - 3.0) / p.effective_samples).sqrt();
    for (side, got) in [("lower", k.value - lo), ("upper", hi - k.value)] {
        assert!(
            (got / half - 1.0).abs() < 0.1,
            "{side} half-width {got} against {half} (n_eff {})",
            p.effective_samples
        );
    }
    // The truth lies inside, and the verdict comes from the profile.
    assert!(lo < 18_000.0 && 18_000.0 < hi, "[{lo}, {hi}]");
    let v = r.identifiability.get("k").unwrap();
    assert_eq!(v.verdict, Verdict::Identified, "{}", v.reason);
    assert!(v.reason.contains("profile"), "{}", v.reason);
    // The whole result, the profile and its bootstrap included, pinned
    // (regression values: see crates/testing/golden.rs).
    golden::pin("profile-k-seed-3", r);
}

#[test]
fn a_parameter_without_influence_has_a_flat_profile_and_is_not_identified() {
    // Source: with the swing mass launched at v2 = 0 its direction
    // v2_angle_deg does not enter the equations of motion at all: the cost
    // is the same at every angle (structural non-identifiability).
    let model = Model::preset("two-mass").unwrap();
    let mut truth = model.defaults();
    model.set(&mut truth, "v2", 0.0).unwrap();
    let (problem, mut out) = fitted(&model, &truth, &["k", "v2_angle_deg"], 5);
    profile_into(
        &problem,
        &mut out.result,
        &out.artefacts,
        &["v2_angle_deg"],
        &ProfileOptions::DEFAULT,
        &|_, _, _| {},
    )
    .unwrap();
    let p = out.result.profiles.get("v2_angle_deg").unwrap();
    assert!(p.open_lower() && p.open_upper(), "{p:?}");
    assert!(
        p.delta.iter().flatten().all(|d| d.abs() < 1e-3),
        "{:?}",
        p.delta
    );
    let v = out.result.identifiability.get("v2_angle_deg").unwrap();
    assert_eq!(v.verdict, Verdict::NotIdentified);
    assert!(v.reason.contains("the profile is flat"), "{}", v.reason);
}

#[test]
fn a_profile_of_a_fixed_parameter_is_an_error_that_names_the_fix() {
    let model = Model::preset("spring-mass-lengthening").unwrap();
    let truth = model.defaults();
    let (problem, mut out) = fitted(&model, &truth, &["k"], 1);
    let e = profile_into(
        &problem,
        &mut out.result,
        &out.artefacts,
        &["eps"],
        &ProfileOptions::DEFAULT,
        &|_, _, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("--profile eps: not a free parameter"), "{e}");
    assert!(e.contains("--free +eps"), "{e}");
}
