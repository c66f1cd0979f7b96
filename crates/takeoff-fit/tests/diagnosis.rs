//! The diagnosis at the library's level, on the shipped hidden-effect
//! fixtures (`fixtures/hidden/`, truth beside each): it names the effect the
//! record holds and the fit was not told about, with the numbers that make
//! it significant, and names none on a control. The binary's tests
//! (tests/hidden.rs) hold the same through the command line; these hold it
//! in this crate's own suite, which is what its mutation runs use
//! (docs/testing.md). Five of the seven fixtures (the two-mass controls and
//! the stiffening spring are left to the binary's tests): 3 s in all.
//!
//! Each diagnosis is also pinned whole to its golden copy
//! (`tests/golden/`): the verdict tests below hold what the diagnosis must
//! conclude, the copies hold every number and sentence on the way (the
//! noise statistics, the phases, each candidate's refit, score, ΔBIC and
//! words, the missing force's terms), which the verdicts alone let move
//! (docs/testing.md, "takeoff-fit: a second fresh sample"). They are
//! regression values: written by this suite on commit 0ae5e6d's code
//! (TAKEOFF_UPDATE_GOLDEN=1) after the verdict tests had passed, and
//! reviewed; a change that moves them on purpose rewrites them the same way
//! and says why in its commit.

#[path = "fixture/mod.rs"]
mod fixture;
#[path = "../../testing/golden.rs"]
mod golden;

use takeoff_fit::diagnose::{candidates_for, diagnose, DiagnoseOptions, Diagnosis};
use takeoff_fit::{fit, FitProgress};
use takeoff_model::{Model, Registry};

/// The diagnosis of `fixtures/hidden/NAME.csv` fitted with `start` (every
/// effect parameter free), seed 1, pinned: the start's fit and the whole
/// diagnosis (every number, phase, candidate and sentence) must match their
/// golden copy in `tests/golden/NAME--START.json`.
fn diagnosis(name: &str, start: &str) -> Diagnosis {
    let (fitted, d) = run(name, start, &|_| {});
    let doc = serde_json::json!({ "fit": fitted, "diagnosis": d });
    golden::pin(&format!("{name}--{start}"), &doc);
    d
}

/// The diagnosis of [`diagnosis`], reporting its progress (not pinned).
fn diagnosis_with(name: &str, start: &str, progress: &(dyn Fn(FitProgress) + Sync)) -> Diagnosis {
    run(name, start, progress).1
}

/// The start's fit and its diagnosis.
fn run(
    name: &str,
    start: &str,
    progress: &(dyn Fn(FitProgress) + Sync),
) -> (takeoff_fit::FitResult, Diagnosis) {
    let path = fixture::root().join(format!("fixtures/hidden/{name}.csv"));
    let model = Model::preset(start).expect("preset");
    let problem = fixture::problem_of(&path, model).expect("fixture");
    let opts = DiagnoseOptions::new(1);
    let out = fit(&problem, &opts.fit, &|_| {});
    let cands = candidates_for(problem.model(), &Registry::builtin());
    let d = diagnose(
        &problem,
        &out.result,
        &out.artefacts,
        &cands,
        &opts,
        progress,
    );
    (out.result, d)
}

/// The hidden effect ranks first, significant by each criterion, and takes
/// the fit to the noise floor.
fn found(name: &str, start: &str, hidden: &str) -> Diagnosis {
    let d = diagnosis(name, start);
    let c = &d.candidates[0];
    let ranking: Vec<&str> = d.candidates.iter().map(|c| c.effect.as_str()).collect();
    assert_eq!(c.effect, hidden, "{name}: {ranking:?}");
    assert!(c.significant, "{name}: {}", c.explanation);
    assert!(c.signature_present, "{name}: {}", c.judgement);
    assert!(
        c.delta_bic.unwrap() < -10.0,
        "{name}: ΔBIC {:?}",
        c.delta_bic
    );
    let gain = -c.delta_rmse_n.unwrap();
    assert!(gain >= c.min_gain_n.unwrap(), "{name}: gain {gain} N");
    let after = c.rmse_after_n.unwrap();
    assert!(
        after <= 1.15 * d.noise_floor_n,
        "{name}: {after} N vs {} N",
        d.noise_floor_n
    );
    assert!(d.rmse_n > 1.5 * d.noise_floor_n, "{name}: {} N", d.rmse_n);
    assert!(!d.fits_to_noise, "{name}");
    assert!(
        d.verdict.starts_with(&format!(
            "{hidden} is missing: adding it lowers the RMSE from"
        )),
        "{name}: {}",
        d.verdict
    );
    assert!(
        c.explanation.starts_with("significant: RMSE"),
        "{name}: {}",
        c.explanation
    );
    // No other effect is significant: one is missing. The touch-down state
    // may be, where it trades off against a lengthening leg, and it then
    // says so.
    for o in d.candidates[1..].iter().filter(|o| o.significant) {
        assert_eq!(o.effect, "touchdown-state", "{name}: {}", o.explanation);
        assert!(
            o.explanation
                .contains("trades off against the leg lengthening"),
            "{name}: {}",
            o.explanation
        );
    }
    d
}

#[test]
fn a_hidden_leg_lengthening_is_found_in_the_late_phase() {
    // Source: fixtures/hidden/leg-lengthening.truth.json.
    let d = found("leg-lengthening", "spring-mass", "leg-lengthening");
    let c = &d.candidates[0];
    // The touch-down state's explanation quotes the contact time's angle.
    let td = d.touchdown_check.as_ref().expect("a touch-down check");
    let angle = td
        .estimates
        .iter()
        .find(|e| e.method == takeoff_fit::touchdown_check::CONTACT_TIME)
        .expect("the contact time's estimate")
        .value;
    let state = d
        .candidates
        .iter()
        .find(|c| c.effect == "touchdown-state")
        .unwrap();
    let words =
        format!("the record's contact time implies {angle:.1} deg, the sidecar says 65.0 deg");
    assert!(state.explanation.contains(&words), "{}", state.explanation);
    assert!(
        c.judgement.contains("of its gain is in the late phase"),
        "{}",
        c.judgement
    );
}

#[test]
fn a_hidden_swing_mass_is_found_by_its_impact_peak() {
    // Source: fixtures/hidden/swing-mass.truth.json.
    let d = found("swing-mass", "spring-mass-lengthening", "swing-mass");
    let c = &d.candidates[0];
    assert!(
        d.peaks.measured_passive.is_some(),
        "the record has an impact"
    );
    assert!(
        c.judgement.contains("is reproduced by the refit"),
        "{}",
        c.judgement
    );
}

#[test]
fn the_progress_names_each_refitted_candidate_in_turn() {
    // What a user watches during the refits: each refitted candidate's name,
    // counted 1..of, the touch-down state's among them.
    let seen = std::sync::Mutex::new(Vec::new());
    let d = diagnosis_with("swing-mass", "spring-mass-lengthening", &|p| {
        if let FitProgress::Candidate { name, index, of } = p {
            seen.lock().unwrap().push((name.to_string(), index, of));
        }
    });
    // (The search for a missing force reports its terms' refits first.)
    let seen: Vec<_> = seen
        .into_inner()
        .unwrap()
        .into_iter()
        .filter(|s| !s.0.starts_with("discovered-"))
        .collect();
    let mut named: Vec<&str> = seen.iter().map(|s| s.0.as_str()).collect();
    let mut refitted: Vec<&str> = d
        .candidates
        .iter()
        .filter(|c| c.delta_bic.is_some())
        .map(|c| c.effect.as_str())
        .collect();
    named.sort();
    refitted.sort();
    assert_eq!(named, refitted, "{seen:?}");
    let of = seen[0].2;
    assert_eq!(of, seen.len(), "{seen:?}");
    let mut index: Vec<usize> = seen.iter().map(|s| s.1).collect();
    index.sort();
    assert_eq!(index, (1..=of).collect::<Vec<_>>(), "{seen:?}");
}

#[test]
fn controls_fit_to_the_noise_and_name_no_effect() {
    // Source: fixtures/hidden/control-*.truth.json: made by the start model.
    for (name, start) in [
        ("control-spring-mass", "spring-mass"),
        ("control-lengthening", "spring-mass-lengthening"),
    ] {
        let d = diagnosis(name, start);
        let sig: Vec<&str> = d
            .candidates
            .iter()
            .filter(|c| c.significant)
            .map(|c| c.effect.as_str())
            .collect();
        assert!(sig.is_empty(), "{name}: invented {sig:?}");
        assert!(
            d.residual_white && d.fits_to_noise,
            "{name}: {} N vs {} N",
            d.rmse_n,
            d.noise_floor_n
        );
        assert!(
            d.verdict.starts_with("no effect is missing"),
            "{name}: {}",
            d.verdict
        );
        assert_eq!(d.phases.len(), 6, "{name}");
        for c in d.candidates.iter().filter(|c| c.delta_bic.is_some()) {
            assert!(
                c.explanation.starts_with("not significant: RMSE"),
                "{name}: {}",
                c.explanation
            );
        }
    }
}

#[test]
fn a_swing_mass_without_an_impact_peak_quotes_the_rmse_change_it_reports() {
    // Source: signature.rs's words for a swing mass on a record with no
    // impact peak ("improves the shape (RMSE −x N; …)"): the change they
    // quote is the candidate's `delta_rmse_N`, to the printed 0.1 N.
    let d = diagnosis("leg-lengthening", "spring-mass");
    let c = d
        .candidates
        .iter()
        .find(|c| c.effect == "swing-mass")
        .expect("a swing-mass candidate");
    let delta = c.delta_rmse_n.expect("the swing mass is refitted");
    let words = format!("improves the shape (RMSE {delta:+.1} N; ");
    assert!(c.judgement.contains(&words), "{words} in {}", c.judgement);
    assert!(!c.signature_present, "{}", c.judgement);
}

#[test]
fn a_hidden_centre_of_pressure_shift_is_found_in_the_force_direction() {
    // Source: fixtures/hidden/cop-shift.truth.json (a two-mass start).
    let d = found("cop-shift", "two-mass", "cop-shift");
    let c = &d.candidates[0];
    assert!(
        c.judgement
            .contains("of its gain is in Fx, the force direction"),
        "{}",
        c.judgement
    );
}

#[test]
fn a_hidden_leg_damper_is_found_in_both_halves_of_the_stance() {
    // Source: fixtures/hidden/leg-damping.truth.json (a two-mass start).
    let d = found("leg-damping", "two-mass", "leg-damping");
    let c = &d.candidates[0];
    assert!(
        c.judgement.contains("in compression and"),
        "{}",
        c.judgement
    );
}
