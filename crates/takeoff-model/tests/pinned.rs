//! Simulations of every preset and of each further effect, pinned whole to
//! their golden copy (`tests/golden/simulations.json`): the outcome, the
//! model's summary (take-off velocity and angle, jump distance, leg
//! shortening, peaks, contact time, Eq. 3 stiffness), the integrator's
//! counts and the GRF at 41 times of the stance, with the default and the
//! precise settings and with the fixed-step methods.
//!
//! Regression values (see `crates/testing/golden.rs`): the physics is held
//! by the invariants, the analytic solutions and the independent polar
//! equations (tests/invariants.rs, tests/polar_reference.rs, tests/paper.rs);
//! the copy holds every number the rest of the code makes of it. Written by
//! this suite on commit c964d47's code (`TAKEOFF_UPDATE_GOLDEN=1 cargo test
//! --release -p takeoff-model --test pinned`) and reviewed.

mod common;
#[path = "../../testing/golden.rs"]
mod golden;

use serde_json::{json, Map, Value};
use takeoff_model::{sweep, Axis, Method, Model, Registry, SimSettings, Vec2};

/// A model's name, the model and the parameters set away from its defaults.
type Case = (String, Model, Vec<(&'static str, f64)>);

/// The models: the presets at their defaults, and each further effect on the
/// lengthening spring–mass at a value where it matters.
fn models() -> Vec<Case> {
    let registry = Registry::builtin();
    let mut v = Vec::new();
    for (name, _) in takeoff_model::PRESETS {
        v.push((name.to_string(), Model::preset(name).unwrap(), vec![]));
    }
    for (extra, overrides) in [
        ("leg-damping", vec![("b", 300.0)]),
        ("stiffening-spring", vec![("k2", 8e4)]),
        (
            "cop-shift",
            vec![("cop_shift_m", 0.06), ("cop_shift_time_s", 0.05)],
        ),
    ] {
        let m =
            Model::from_effect_names(&["leg-spring", "leg-lengthening", extra], &registry).unwrap();
        v.push((format!("spring-mass-lengthening+{extra}"), m, overrides));
    }
    let all = common::all_effects();
    v.push((
        "all six effects".to_string(),
        all,
        vec![("b", 200.0), ("k2", 5e4), ("cop_shift_m", 0.05)],
    ));
    v
}

/// A simulation as a JSON document.
fn simulated(model: &Model, overrides: &[(&str, f64)], settings: &SimSettings) -> Value {
    let mut p = model.defaults();
    for (n, x) in overrides {
        model.set(&mut p, n, *x).unwrap();
    }
    let sim = model.simulate(&p, settings).unwrap();
    let end = sim.takeoff_time().unwrap_or(0.2);
    let times: Vec<f64> = (0..=40).map(|i| end * i as f64 / 40.0).collect();
    let mut grf = vec![Vec2::new(0.0, 0.0); times.len()];
    sim.sample_grf(&times, &mut grf);
    let sol = sim.solution();
    json!({
        "outcome": sim.outcome(),
        "summary": sim.took_off().then(|| sim.summary()),
        "steps": sol.steps(),
        "rejected_steps": sol.rejected_steps(),
        "evaluations": sol.evaluations(),
        "final_cg": { "pos": [sim.final_cg().pos.x, sim.final_cg().pos.y],
                      "vel": [sim.final_cg().vel.x, sim.final_cg().vel.y] },
        "grf_n": grf.iter().map(|f| [f.x, f.y]).collect::<Vec<_>>(),
    })
}

#[test]
fn every_preset_and_effect_simulates_as_its_golden_copy() {
    let mut doc = Map::new();
    let settings = [
        ("default", SimSettings::DEFAULT),
        ("precise", SimSettings::PRECISE),
        (
            "rk4 0.1 ms",
            SimSettings {
                method: Method::Rk4 { dt: 1e-4 },
                ..SimSettings::DEFAULT
            },
        ),
        (
            "fixed dp5 0.5 ms",
            SimSettings {
                method: Method::FixedDormandPrince { dt: 5e-4 },
                ..SimSettings::DEFAULT
            },
        ),
    ];
    for (name, model, overrides) in models() {
        for (label, s) in &settings {
            doc.insert(format!("{name} {label}"), simulated(&model, &overrides, s));
        }
    }
    golden::pin("simulations", &Value::Object(doc));
}

#[test]
fn a_fig_5_sweep_of_each_preset_is_its_golden_copy() {
    // Angle of attack 55–75° × stiffness 10–30 kN/m, 5 × 5 (Fig. 5's axes,
    // coarse), every map of the grid.
    let mut doc = Map::new();
    for (name, _) in takeoff_model::PRESETS {
        let model = Model::preset(name).unwrap();
        let axis = |name: &str, from, to| Axis {
            name: name.to_string(),
            from,
            to,
            n: 5,
        };
        let grid = sweep(
            &model,
            &model.defaults(),
            &axis("angle_of_attack_deg", 55.0, 75.0),
            &axis("k", 10_000.0, 30_000.0),
            &SimSettings::DEFAULT,
            &|| {},
        )
        .unwrap();
        doc.insert(name.to_string(), serde_json::to_value(grid).unwrap());
    }
    golden::pin("sweeps", &Value::Object(doc));
}
