//! Writing your own effect: a leg whose stiffness is switched on by muscle
//! activation after touch-down, with its own state variable.
//!
//! The effect adds the force k_a · a(t) · Δr along the leg, where the
//! activation a follows first-order dynamics ȧ = (1 − a)/τ from a(0) = 0.
//! It shows every part of the `Effect` trait a new piece of physics needs:
//! parameters declared as data, an internal state with its own derivative, a
//! force, and its energy bookkeeping (checked below: the energy balance
//! closes, so the physics is consistent). No file of the library is touched.
//!
//! Then the fitter and the diagnosis use it like a built-in: data are made
//! with the effect hidden in them, the two-mass model is fitted and falls
//! short, the diagnosis (offered the built-in effects and this one) ranks it
//! first, and adding it brings the error down to the noise.
//!
//! Run: `cargo run --release --example custom_effect`

use std::sync::Arc;
use takeoff_fit::diagnose::{diagnose, DiagnoseOptions};
use takeoff_fit::synth::{record, Recording};
use takeoff_fit::{fit, FitOptions, FitProblem, ProblemSettings};
use takeoff_model::{
    Effect, EnergyTerms, Hooks, Model, Own, ParamSpec, Registry, Scale, Setup, SimSettings,
    Snapshot, Vec2,
};

/// Activation-driven extra stiffness.
#[derive(Debug)]
struct ActivatedStiffness;

const PARAMS: [ParamSpec; 2] = [
    ParamSpec {
        name: "k_active",
        unit: "N/m",
        description: "extra stiffness at full activation",
        default: 5_000.0,
        default_source: "example value",
        lower: 0.0,
        upper: 50_000.0,
        typical: (0.0, 20_000.0),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
    ParamSpec {
        name: "tau_active",
        unit: "s",
        description: "activation time constant",
        default: 0.03,
        default_source: "example value (excitation-contraction delay of tens of ms)",
        lower: 0.005,
        upper: 0.2,
        typical: (0.01, 0.1),
        scale: Scale::Linear,
        neutral: None,
    },
];

impl Effect for ActivatedStiffness {
    fn name(&self) -> &'static str {
        "activated-stiffness"
    }
    fn description(&self) -> &'static str {
        "Extra leg stiffness k_active a(t), activation a' = (1 - a)/tau from a(0) = 0."
    }
    fn params(&self) -> &[ParamSpec] {
        &PARAMS
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            forces: true,
            states: true,
            ..Hooks::NONE
        }
    }
    fn states(&self) -> usize {
        1
    }
    fn initial_states(&self, _p: &[f64], _setup: &Setup, out: &mut [f64]) {
        out[0] = 0.0; // relaxed at touch-down
    }
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        own: &Own<'_>,
        leg_force: &mut f64,
        _b: &mut [Vec2],
    ) {
        *leg_force += p[0] * own.state[0] * snap.shortening();
    }
    fn state_derivatives(&self, p: &[f64], _snap: &Snapshot<'_>, own: &Own<'_>, d: &mut [f64]) {
        d[0] = (1.0 - own.state[0]) / p[1];
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, own: &Own<'_>) -> EnergyTerms {
        // U = ½ k_a a Δr²; the changing stiffness and rest length feed
        // ½ k_a ȧ Δr² + F dℓ/dt into the system.
        let (a, dr) = (own.state[0], snap.shortening());
        let a_dot = (1.0 - a) / p[1];
        EnergyTerms {
            stored: 0.5 * p[0] * a * dr * dr,
            power: 0.5 * p[0] * a_dot * dr * dr + p[0] * a * dr * snap.rest.rate,
        }
    }
}

fn main() {
    let mut registry = Registry::builtin();
    registry.register(Arc::new(ActivatedStiffness));
    let base = Model::preset("two-mass").expect("preset");
    let model = Model::from_effect_names(
        &[
            "leg-spring",
            "leg-lengthening",
            "swing-mass",
            "activated-stiffness",
        ],
        &registry,
    )
    .expect("model");
    println!("model {} with parameters:", model.name());
    for s in model.params() {
        println!("  {:<20} {:>12} {}", s.name, s.default, s.unit);
    }

    let p0 = base.defaults();
    let p1 = model.defaults();
    let before = base.simulate(&p0, &SimSettings::DEFAULT).expect("valid");
    let after = model.simulate(&p1, &SimSettings::PRECISE).expect("valid");
    let (a, b) = (before.summary(), after.summary());
    println!(
        "two-mass:               contact {:.1} ms, F_MAX {:.0} N, x_jump {:.2} m",
        a.contact_time_s.unwrap_or(f64::NAN) * 1e3,
        a.f_max_n,
        a.x_jump_m.unwrap_or(f64::NAN)
    );
    println!(
        "+ activated-stiffness:  contact {:.1} ms, F_MAX {:.0} N, x_jump {:.2} m",
        b.contact_time_s.unwrap_or(f64::NAN) * 1e3,
        b.f_max_n,
        b.x_jump_m.unwrap_or(f64::NAN)
    );
    let te = after.takeoff_time().expect("took off");
    let (de, w) = after.energy_balance(te).expect("energy tracked");
    println!(
        "energy balance at take-off: dE = {de:.6} J, work = {w:.6} J (difference {:.1e} J)",
        de - w
    );
    assert!(
        (de - w).abs() < 1e-6 * 3000.0,
        "the effect's energy bookkeeping is inconsistent"
    );

    // Data with the effect hidden in them: 1 kHz, 1% body-weight noise.
    let rec = Recording {
        before_s: 0.08,
        after_s: 0.08,
        ..Recording::new(3)
    };
    let trial = record(&model, &p1, &rec).expect("valid");
    let meas = trial.measurement(75.0, "custom-effect example");
    let mut free: Vec<&str> = base.params()[5..].iter().map(|s| s.name).collect();
    free.push("touchdown_shift_s");
    let problem = FitProblem::new(
        base.clone(),
        base.defaults(),
        &free,
        meas,
        ProblemSettings::DEFAULT,
    )
    .expect("problem");
    let mut opts = FitOptions::new(1);
    opts.bootstrap = 0;
    let fitted = fit(&problem, &opts, &|_| {});
    let r0 = &fitted.result;
    // The candidates: every built-in effect the model lacks, and ours.
    let candidates: Vec<_> = registry
        .effects()
        .iter()
        .filter(|e| !base.has_effect(e.name()))
        .cloned()
        .collect();
    let d = diagnose(
        &problem,
        r0,
        &fitted.artefacts,
        &candidates,
        &DiagnoseOptions::new(1),
        &|_| {},
    );
    println!(
        "\nfit of two-mass to data made with activated-stiffness: RMSE {:.1} N (noise floor {:.1} N)",
        r0.rmse_n, d.noise_floor_n
    );
    for c in &d.candidates {
        let mark = if c.significant { "*" } else { " " };
        println!("  {mark} {:<20} {}", c.effect, c.explanation);
    }
    println!("verdict: {}", d.verdict);
    let best = &d.candidates[0];
    assert_eq!(
        best.effect, "activated-stiffness",
        "the diagnosis should find the custom effect"
    );
    println!(
        "error: {:.1} N with two-mass -> {:.1} N with + {}",
        r0.rmse_n,
        best.rmse_after_n.unwrap_or(f64::NAN),
        best.effect
    );
}
