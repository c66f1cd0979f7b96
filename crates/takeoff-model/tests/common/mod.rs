//! Helpers shared by the model's integration tests.
#![allow(dead_code)]

use takeoff_model::{Model, Registry, SimSettings, Simulation};

/// Every built-in effect, in the canonical order.
pub const ALL_EFFECTS: [&str; 6] = [
    "leg-spring",
    "leg-lengthening",
    "leg-damping",
    "stiffening-spring",
    "cop-shift",
    "swing-mass",
];

/// The model of [`ALL_EFFECTS`] at its defaults.
pub fn all_effects() -> Model {
    Model::from_effect_names(&ALL_EFFECTS, &Registry::builtin()).unwrap()
}

/// The paper's mean values with k = 15 kN/m (the plausibility case):
/// m = 75 kg, r0 = 1.19 m, vx = 8.2 m/s, vy = 0, α0 = 65°, Table 1 means.
pub fn paper_params(model: &Model) -> Vec<f64> {
    let mut p = model.defaults();
    model.set(&mut p, "k", 15_000.0).unwrap();
    p
}

/// Simulates a preset at the paper's means, with overrides.
pub fn simulate(preset: &str, overrides: &[(&str, f64)], settings: &SimSettings) -> Simulation {
    let model = Model::preset(preset).unwrap();
    let mut p = paper_params(&model);
    for (n, v) in overrides {
        model.set(&mut p, n, *v).unwrap();
    }
    model.simulate(&p, settings).unwrap()
}

/// Relative difference |a − b| / max(|b|, floor).
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}
