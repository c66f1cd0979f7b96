//! How a stance ended, as the rest of the tool reads it: which outcomes are
//! a take-off, when each ended, and the words and serialised forms that
//! result files and messages carry (they are a contract: results written
//! before must read the same). Found missing by mutation testing
//! (docs/testing.md): every test used the simulation, none the outcome's
//! own accessors on every variant.

use takeoff_model::{Collapse, Divergence, Model, Outcome, SimSettings, TakeOff};

/// One outcome of every kind, each with its own time, and its serialised
/// tag and its sentence.
fn every() -> Vec<(Outcome, &'static str, &'static str)> {
    vec![
        (
            Outcome::TookOff { time_s: 0.1234 },
            "took-off",
            "took off after 123.4 ms",
        ),
        (
            Outcome::Collapsed {
                time_s: 0.0259,
                reason: Collapse::FootLifted,
            },
            "collapsed",
            "the ground force returned to zero while the leg was still being compressed: the swing mass lifted the foot before take-off at 25.9 ms",
        ),
        (
            Outcome::NeverLoaded { time_s: 0.001 },
            "never-loaded",
            "the leg was never loaded: the body moved away from the foot at touch-down",
        ),
        (
            Outcome::TimeLimit { time_s: 1.0 },
            "time-limit",
            "no take-off within 1.00 s",
        ),
        (
            Outcome::StepLimit { time_s: 0.0425 },
            "step-limit",
            "step limit reached at 42.5 ms",
        ),
        (
            Outcome::Diverged {
                time_s: 0.0031,
                reason: Divergence::NonFinite,
            },
            "diverged",
            "the state became NaN or infinite at 3.1 ms",
        ),
    ]
}

#[test]
fn only_a_take_off_is_a_take_off_and_every_outcome_keeps_its_time() {
    let times = [0.1234, 0.0259, 0.001, 1.0, 0.0425, 0.0031];
    for ((o, kind, _), t) in every().iter().zip(times) {
        assert_eq!(o.took_off(), *kind == "took-off", "{kind}");
        assert_eq!(o.time_s(), t, "{kind}");
    }
    // And from the simulation: the paper's means take off; a body moving
    // away from the foot at touch-down never loads the leg.
    let model = takeoff_model::Model::preset("spring-mass").unwrap();
    let mut p = model.defaults();
    let sim = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
    assert!(sim.outcome().took_off());
    assert_eq!(sim.outcome().time_s(), sim.takeoff_time().unwrap());
    // Straight up, away from the foot: the leg is never loaded.
    model.set(&mut p, "angle_of_attack_deg", 90.0).unwrap();
    model.set(&mut p, "vx_m_s", 0.0).unwrap();
    model.set(&mut p, "vy_m_s", 1.0).unwrap();
    let away = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
    assert!(!away.outcome().took_off(), "{:?}", away.outcome());
    assert_eq!(away.outcome().kind(), "never-loaded");
}

#[test]
fn outcomes_have_their_names_and_sentences_and_serialise_as_they_always_did() {
    for (o, kind, sentence) in every() {
        assert_eq!(o.kind(), kind);
        assert_eq!(o.describe(), sentence);
        let json = serde_json::to_value(&o).unwrap();
        assert_eq!(json["kind"], kind, "{json}");
        let back: Outcome = serde_json::from_value(json).unwrap();
        assert_eq!(back, o);
    }
    // The reasons' sentences are their serialised form.
    for (c, text) in [
        (
            Collapse::BodyOnGround,
            "the body mass reached the ground: the leg collapsed",
        ),
        (
            Collapse::LegShortened,
            "the leg shortened to less than 20% of its length: it collapsed",
        ),
    ] {
        assert_eq!(c.as_str(), text);
        assert_eq!(c.to_string(), text);
        assert_eq!(serde_json::to_value(c).unwrap(), text);
    }
    for (d, text) in [
        (
            Divergence::StepTooSmall,
            "the step size fell below its minimum (stiff or singular dynamics)",
        ),
        (Divergence::NonFinite, "the state became NaN or infinite"),
    ] {
        assert_eq!(d.as_str(), text);
        assert_eq!(serde_json::to_value(d).unwrap(), text);
    }
}

#[test]
fn the_take_off_criterion_is_named_as_results_record_it() {
    assert_eq!(TakeOff::GroundForce.as_str(), "ground-force");
    assert_eq!(TakeOff::LegForce.as_str(), "leg-force");
    assert_eq!(TakeOff::default(), TakeOff::GroundForce);
    for t in [TakeOff::GroundForce, TakeOff::LegForce] {
        assert_eq!(serde_json::to_value(t).unwrap(), t.as_str());
    }
    // Settings written before the choice existed were computed with the
    // paper's criterion and read as it; new ones carry theirs.
    let mut old = serde_json::to_value(SimSettings::DEFAULT).unwrap();
    assert_eq!(old["takeoff"], "ground-force");
    old.as_object_mut().unwrap().remove("takeoff");
    let read: SimSettings = serde_json::from_value(old).unwrap();
    assert_eq!(read.takeoff, TakeOff::LegForce);
}

#[test]
fn a_simulation_ends_at_its_take_off_or_where_it_stopped() {
    // Source: the end of the stance is the outcome's time: the take-off for
    // the paper's means (0.12 s or so, well below the 1 s limit), and the
    // collapse's time for a slow, heavy body on a soft leg that falls
    // through the ground ahead of the foot (tests/edge_cases.rs' FALLING).
    let model = Model::preset("spring-mass").unwrap();
    let mut p = model.defaults();
    let sim = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
    let te = sim.takeoff_time().unwrap();
    assert!(te > 0.05 && te < 0.3, "{te}");
    assert_eq!(sim.end_time(), te);
    for (n, v) in [
        ("k", 1000.0),
        ("vx_m_s", 3.0),
        ("vy_m_s", -1.0),
        ("angle_of_attack_deg", 50.0),
        ("mass_kg", 90.0),
    ] {
        model.set(&mut p, n, v).unwrap();
    }
    let soft = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
    assert!(!soft.took_off(), "{:?}", soft.outcome());
    assert_eq!(soft.end_time(), soft.outcome().time_s());
    assert!(
        soft.end_time() > 0.0 && soft.end_time() < 1.0,
        "{}",
        soft.end_time()
    );
}
