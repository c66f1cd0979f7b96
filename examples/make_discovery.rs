//! Regenerates `fixtures/discovery/` from fixed seeds: synthetic take-offs
//! with a force hidden in them that none of the library's effects explains
//! (issue 14), recorded like a real plate, with the truth beside each.
//!
//! Each hidden force is a **user-defined effect written in this file**: a
//! type that implements the public [`takeoff_model::Effect`] trait (its
//! parameters declared as data, a `forces` hook that adds a force along the
//! leg, its energy bookkeeping, and an output that reports the force), put
//! into a [`Registry`] beside the built-ins and added to the two-mass model
//! by name. Nothing in the library or the fitter is touched: a user adds
//! physics in Rust the same way, and the simulator, fitter and diagnosis
//! take it like a built-in.
//!
//! The hidden effects follow three different state variables:
//!
//! * `active-push` (`ActivePush`): a Gaussian bump in **time** since
//!   touch-down, F = A · exp(−(t − t0)² / (2σ²)), as from an arm swing;
//! * `bottoming` (`Bottoming`): a stop on **leg compression**,
//!   F = k_b · max(0, Δr − r_b), engaging only near the peak compression
//!   (the library's stiffening k2 · Δr² acts over the whole stance);
//! * `quadratic-damping` (`QuadraticDamping`): a drag on the **compression
//!   rate**, F = c2 · v · |v| with v = d(ℓ − r)/dt (the library's damping
//!   is linear in v).
//!
//! Controls: the two-mass model with nothing hidden, and the two-mass model
//! with a library effect hidden (leg-damping; stiffening-spring), which a
//! discovery must leave to the library. Every recording has the quirks of
//! `examples/make_realistic.rs`'s real plate: AR(1) noise of 0.7% / 1.5% body
//! weight on fx / fy (lag-1 0.2 at 1 kHz), 50 Hz hum of 0.2% BW, drift.
//!
//! Each case writes `NAME.csv`, its sidecar `NAME.json` and
//! `NAME.truth.json` (the true parameters, the recording, the contact's true
//! times, the hidden force's formula, parameters, peak and a noise-free
//! trace, and the verdict a correct discovery reaches). The bytes are the
//! same on every run: `tests/discovery_fixtures.rs` regenerates them into a
//! temporary folder through [`write_all`] and compares.
//!
//! Run: `cargo run --release --example make_discovery` (overwrites
//! `fixtures/discovery/`; a folder given as the first argument instead).

use serde_json::{json, Value};
use std::path::Path;
use std::sync::Arc;
use takeoff_fit::synth::{record_with, Ar1, Drift, Quirks, Recording, SyntheticTrial};
use takeoff_io::{sidecar_bytes, trial_csv_bytes, write_atomic, Trial, TrialMeta};
use takeoff_model::{
    Effect, EnergyTerms, Hooks, Model, Own, ParamSpec, Registry, Scale, SimSettings, Snapshot,
    Vec2, GRAVITY,
};

/// The folder written by default.
pub const DIR: &str = "fixtures/discovery";

/// The first seed; case `i` (in [`cases`]' order) is recorded with `SEED0 + i`.
pub const SEED0: u64 = 1400;

/// The name of the output through which every hidden effect reports its
/// force along the leg (N).
pub const FORCE_OUTPUT: &str = "hidden_force_N";

// ---------------------------------------------------------------------------
// The hidden effects: user-defined, through the public `Effect` trait.
// ---------------------------------------------------------------------------

/// An active push along the leg that follows time since touch-down: a
/// Gaussian bump F = A · exp(−(t − t0)² / (2σ²)), as from an arm swing.
#[derive(Debug, Clone, Copy)]
pub struct ActivePush;

const PUSH_PARAMS: [ParamSpec; 3] = [
    ParamSpec {
        name: "push_n",
        unit: "N",
        description: "peak force of the active push along the leg",
        default: 450.0,
        default_source: "issue 14 fixtures: about 0.6 body weight of a 75 kg jumper",
        lower: 0.0,
        upper: 3_000.0,
        typical: (0.0, 1_000.0),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
    ParamSpec {
        name: "push_time_s",
        unit: "s",
        description: "time of the push's peak after touch-down",
        default: 0.08,
        default_source: "issue 14 fixtures: late stance, after the passive peak",
        lower: 0.0,
        upper: 0.3,
        typical: (0.02, 0.15),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "push_sd_s",
        unit: "s",
        description: "standard deviation of the push's Gaussian in time",
        default: 0.02,
        default_source: "issue 14 fixtures: 47 ms full width at half maximum",
        lower: 0.002,
        upper: 0.2,
        typical: (0.005, 0.05),
        scale: Scale::Linear,
        neutral: None,
    },
];

impl ActivePush {
    /// The push's force (N) at `t` s after touch-down, for `p` = [A, t0, σ].
    pub fn force(p: &[f64], t: f64) -> f64 {
        let z = (t - p[1]) / p[2];
        p[0] * (-0.5 * z * z).exp()
    }
}

impl Effect for ActivePush {
    fn name(&self) -> &'static str {
        "active-push"
    }
    fn description(&self) -> &'static str {
        "An active push along the leg following time since touch-down: \
         F = push_n exp(-(t - push_time_s)^2 / (2 push_sd_s^2)) (issue 14 fixture)."
    }
    fn params(&self) -> &[ParamSpec] {
        &PUSH_PARAMS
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
        *leg_force += Self::force(p, snap.t);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        // An actuator: it stores nothing and does work F ṙ on the body.
        EnergyTerms {
            stored: 0.0,
            power: Self::force(p, snap.t) * snap.leg.rate,
        }
    }
    fn outputs(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> Vec<(&'static str, f64)> {
        vec![(FORCE_OUTPUT, Self::force(p, snap.t))]
    }
    fn output_names(&self) -> &[&'static str] {
        &[FORCE_OUTPUT]
    }
}

/// A stop that engages beyond a threshold compression of the leg:
/// F = k_b · max(0, Δr − r_b), a knee in the force–length curve that the
/// library's smooth stiffening k2 · Δr² cannot reproduce.
#[derive(Debug, Clone, Copy)]
pub struct Bottoming;

const BOTTOMING_PARAMS: [ParamSpec; 2] = [
    ParamSpec {
        name: "k_stop",
        unit: "N/m",
        description: "stiffness of the stop beyond the threshold compression",
        default: 40_000.0,
        default_source: "issue 14 fixtures: a few hundred newtons at the peak compression",
        lower: 0.0,
        upper: 500_000.0,
        typical: (0.0, 100_000.0),
        scale: Scale::Linear,
        neutral: Some(0.0),
    },
    ParamSpec {
        name: "stop_compression_m",
        unit: "m",
        description: "leg compression at which the stop engages",
        default: 0.1,
        default_source: "issue 14 fixtures: a little below the peak compression",
        lower: 0.0,
        upper: 0.5,
        typical: (0.02, 0.3),
        scale: Scale::Linear,
        neutral: None,
    },
];

impl Bottoming {
    /// The stop's force (N) at the leg compression `dr` (m), for `p` =
    /// [k_b, r_b].
    pub fn force(p: &[f64], dr: f64) -> f64 {
        p[0] * (dr - p[1]).max(0.0)
    }
}

impl Effect for Bottoming {
    fn name(&self) -> &'static str {
        "bottoming"
    }
    fn description(&self) -> &'static str {
        "A stop along the leg beyond a threshold compression: \
         F = k_stop max(0, (l - r) - stop_compression_m) (issue 14 fixture)."
    }
    fn params(&self) -> &[ParamSpec] {
        &BOTTOMING_PARAMS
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
        *leg_force += Self::force(p, snap.shortening());
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        // U = ½ k_b e², e = max(0, Δr − r_b); the changing rest length
        // feeds F dℓ/dt into the system (as the leg spring's does).
        let e = (snap.shortening() - p[1]).max(0.0);
        EnergyTerms {
            stored: 0.5 * p[0] * e * e,
            power: p[0] * e * snap.rest.rate,
        }
    }
    fn outputs(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> Vec<(&'static str, f64)> {
        vec![(FORCE_OUTPUT, Self::force(p, snap.shortening()))]
    }
    fn output_names(&self) -> &[&'static str] {
        &[FORCE_OUTPUT]
    }
}

/// A drag-like damping quadratic in the compression rate:
/// F = c2 · v · |v|, v = d(ℓ − r)/dt, resisting compression and extension.
#[derive(Debug, Clone, Copy)]
pub struct QuadraticDamping;

const QUADRATIC_PARAMS: [ParamSpec; 1] = [ParamSpec {
    name: "c2",
    unit: "N s^2/m^2",
    description: "coefficient of the damping quadratic in the compression rate",
    default: 25.0,
    default_source: "issue 14 fixtures: a few hundred newtons at touch-down",
    lower: 0.0,
    upper: 1_000.0,
    typical: (0.0, 100.0),
    scale: Scale::Linear,
    neutral: Some(0.0),
}];

impl QuadraticDamping {
    /// The damper's force (N) at the compression rate `v` (m/s), for `p` = [c2].
    pub fn force(p: &[f64], v: f64) -> f64 {
        p[0] * v * v.abs()
    }
}

impl Effect for QuadraticDamping {
    fn name(&self) -> &'static str {
        "quadratic-damping"
    }
    fn description(&self) -> &'static str {
        "Damping along the leg quadratic in the compression rate: \
         F = c2 v |v|, v = d(l - r)/dt (issue 14 fixture)."
    }
    fn params(&self) -> &[ParamSpec] {
        &QUADRATIC_PARAMS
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
        *leg_force += Self::force(p, snap.shortening_rate());
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        // Dissipative: no storage, power F ṙ (≤ 0 while ℓ is constant).
        EnergyTerms {
            stored: 0.0,
            power: Self::force(p, snap.shortening_rate()) * snap.leg.rate,
        }
    }
    fn outputs(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> Vec<(&'static str, f64)> {
        vec![(FORCE_OUTPUT, Self::force(p, snap.shortening_rate()))]
    }
    fn output_names(&self) -> &[&'static str] {
        &[FORCE_OUTPUT]
    }
}

/// The built-in effects and the three hidden ones.
pub fn registry() -> Registry {
    let mut reg = Registry::builtin();
    reg.register(Arc::new(ActivePush));
    reg.register(Arc::new(Bottoming));
    reg.register(Arc::new(QuadraticDamping));
    reg
}

// ---------------------------------------------------------------------------
// The cases.
// ---------------------------------------------------------------------------

/// What was hidden in a case, for the truth file.
struct Hidden {
    /// The effect's name (a registry name).
    effect: &'static str,
    /// The state variable the force follows (`time`, `leg_compression`,
    /// `leg_compression_rate`).
    variable: &'static str,
    /// The force as a formula of the variable and the parameters.
    formula: &'static str,
    /// True when the effect is one of the library's.
    library: bool,
}

/// One fixture.
struct Case {
    name: &'static str,
    /// What the case is for, in words (goes into the truth file).
    purpose: &'static str,
    /// The hidden force, or `None` for the two-mass control.
    hidden: Option<Hidden>,
    /// The hidden effect's parameters (all of them, SI).
    sets: Vec<(&'static str, f64)>,
    rate_hz: f64,
}

const TWO_MASS: [&str; 3] = ["leg-spring", "leg-lengthening", "swing-mass"];

fn cases() -> Vec<Case> {
    let push = || Hidden {
        effect: "active-push",
        variable: "time",
        formula: "F = push_n * exp(-(t - push_time_s)^2 / (2 * push_sd_s^2)), t since touch-down",
        library: false,
    };
    let push_sets = || {
        vec![
            ("push_n", 450.0),
            ("push_time_s", 0.08),
            ("push_sd_s", 0.02),
        ]
    };
    vec![
        Case {
            name: "active-push",
            purpose: "two-mass + an active push following time (Gaussian, 450 N at 80 ms, 47 ms FWHM)",
            hidden: Some(push()),
            sets: push_sets(),
            rate_hz: 1000.0,
        },
        Case {
            name: "bottoming",
            purpose: "two-mass + a stop following leg compression that engages a little below the peak compression",
            hidden: Some(Hidden {
                effect: "bottoming",
                variable: "leg_compression",
                formula: "F = k_stop * max(0, dr - stop_compression_m), dr = l - r",
                library: false,
            }),
            sets: vec![("k_stop", 20_000.0), ("stop_compression_m", 0.14)],
            rate_hz: 1000.0,
        },
        Case {
            name: "quadratic-damping",
            purpose: "two-mass + a damping quadratic in the compression rate (drag-like)",
            hidden: Some(Hidden {
                effect: "quadratic-damping",
                variable: "leg_compression_rate",
                formula: "F = c2 * v * |v|, v = d(l - r)/dt",
                library: false,
            }),
            sets: vec![("c2", 30.0)],
            rate_hz: 1000.0,
        },
        Case {
            name: "active-push-300hz",
            purpose: "active-push sampled at 300 Hz (Fukuchi's rate)",
            hidden: Some(push()),
            sets: push_sets(),
            rate_hz: 300.0,
        },
        Case {
            name: "control-two-mass",
            purpose: "control: two-mass truth, nothing hidden; nothing is missing",
            hidden: None,
            sets: vec![],
            rate_hz: 1000.0,
        },
        Case {
            name: "control-library",
            purpose: "control: two-mass + the library's leg-damping; the missing force is the library's, not a new effect",
            hidden: Some(Hidden {
                effect: "leg-damping",
                variable: "leg_compression_rate",
                formula: "F = b * v, v = d(l - r)/dt",
                library: true,
            }),
            sets: vec![("b", 100.0)],
            rate_hz: 1000.0,
        },
        Case {
            name: "control-library-stiffening",
            purpose: "control: two-mass + the library's stiffening-spring; the missing force is the library's, not a new effect",
            hidden: Some(Hidden {
                effect: "stiffening-spring",
                variable: "leg_compression",
                formula: "F = k2 * max(0, dr)^2, dr = l - r",
                library: true,
            }),
            sets: vec![("k2", 15_000.0)],
            rate_hz: 1000.0,
        },
    ]
}

/// The hidden force from its formula, given the state (t, Δr, d(ℓ − r)/dt).
fn formula_force(effect: &str, p: &[f64], t: f64, dr: f64, v: f64) -> f64 {
    match effect {
        "active-push" => ActivePush::force(p, t),
        "bottoming" => Bottoming::force(p, dr),
        "quadratic-damping" => QuadraticDamping::force(p, v),
        "leg-damping" => p[0] * v,
        "stiffening-spring" => p[0] * dr.max(0.0) * dr.max(0.0),
        other => unreachable!("no formula for {other}"),
    }
}

/// Rounds `x` to a multiple of 1 / `scale` (the CSV's and the trace's resolution).
fn round(x: f64, scale: f64) -> f64 {
    (x * scale).round() / scale
}

fn write_case(dir: &Path, case: &Case, seed: u64, reg: &Registry) {
    let mut names: Vec<&str> = TWO_MASS.to_vec();
    if let Some(h) = &case.hidden {
        names.push(h.effect);
    }
    let model = Model::from_effect_names(&names, reg).expect("model");
    let mut p = model.defaults();
    // As in fixtures/realistic: a stiffness near Table 1's and the paper's
    // mean vertical velocity at touch-down (a little downward).
    model.set(&mut p, "k", 16_000.0).expect("k");
    model.set(&mut p, "vy_m_s", -0.3).expect("vy");
    for (n, v) in &case.sets {
        model.set(&mut p, n, *v).expect("param");
    }
    let rec = Recording {
        rate_hz: case.rate_hz,
        before_s: 0.08,
        after_s: 0.08,
        noise_bw: 0.0,
        hum_bw: 0.002,
        seed,
    };
    let quirks = Quirks::real_plate(case.rate_hz);
    let t: SyntheticTrial = record_with(&model, &p, &rec, &quirks).expect("valid parameters");
    let g = |v: &[f64], n: &str| v[model.index_of(n).expect("param")];
    let meta = TrialMeta {
        mass_kg: Some(g(&p, "mass_kg")),
        touchdown_velocity_m_s: Some([g(&p, "vx_m_s"), g(&p, "vy_m_s")]),
        leg_length_m: Some(g(&p, "leg_length_m")),
        angle_of_attack_deg: Some(g(&p, "angle_of_attack_deg")),
        athlete: Some("discovery".to_string()),
        trial: Some(case.name.to_string()),
        jump_distance_m: None,
        source: Some(format!(
            "synthetic: {} recorded like a real plate; see {}.truth.json",
            names.join("+"),
            case.name
        )),
        citation: None,
    };
    // Rounded as a plate's export would be: 1 µs and 1 mN.
    let trial = Trial {
        path: dir.join(format!("{}.csv", case.name)),
        time_s: t.time_s.iter().map(|x| round(*x, 1e6)).collect(),
        fx_n: t.fx_n.iter().map(|x| round(*x, 1e3)).collect(),
        fy_n: t.fy_n.iter().map(|x| round(*x, 1e3)).collect(),
        extra: Vec::new(),
        sample_rate_hz: case.rate_hz,
        meta: meta.clone(),
        checksum: String::new(),
        warnings: Vec::new(),
    };
    write_atomic(&trial.path, &trial_csv_bytes(&trial), true).expect("write trial");
    write_atomic(
        &dir.join(format!("{}.json", case.name)),
        &sidecar_bytes(&meta),
        true,
    )
    .expect("write sidecar");

    // The hidden force along the noise-free stance, every 0.1 ms for the
    // peak and every 1 ms for the trace.
    let sim = model.simulate(&p, &SimSettings::PRECISE).expect("valid");
    let hidden = case.hidden.as_ref().map(|h| {
        let own = model
            .effects()
            .iter()
            .position(|e| e.name() == h.effect)
            .expect("hidden effect in the model");
        let start: usize = model.effects()[..own].iter().map(|e| e.params().len()).sum();
        let start = start + takeoff_model::TOUCHDOWN_LEN;
        let hp = &p[start..start + model.effects()[own].params().len()];
        let series = sim.time_series(1e-4);
        // Δr and its rate, the rate by central differences 1 µs wide
        // (one-sided at the stance's ends).
        let dr: Vec<f64> = series.iter().map(|s| s.shortening_m).collect();
        let end = sim.end_time();
        let rate: Vec<f64> = series
            .iter()
            .map(|s| {
                let (a, b) = ((s.time_s - 1e-6).max(0.0), (s.time_s + 1e-6).min(end));
                (sim.instant(b).shortening_m - sim.instant(a).shortening_m) / (b - a)
            })
            .collect();
        let force: Vec<f64> = series
            .iter()
            .enumerate()
            .map(|(i, s)| match s.outputs.iter().find(|(n, _)| *n == FORCE_OUTPUT) {
                Some((_, f)) => *f,
                None => formula_force(h.effect, hp, s.time_s, dr[i], rate[i]),
            })
            .collect();
        let (ipk, fpk) = force
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, f)| (i, *f))
            .expect("samples");
        let every = 10;
        let idx: Vec<usize> = (0..series.len()).step_by(every).collect();
        let params: Value = Value::Object(
            model.effects()[own]
                .params()
                .iter()
                .zip(hp)
                .map(|(s, x)| (s.name.to_string(), json!(x)))
                .collect(),
        );
        json!({
            "effect": h.effect,
            "variable": h.variable,
            "along_leg": true,
            "in_library": h.library,
            "formula": h.formula,
            "parameters": params,
            "peak_N": fpk,
            "peak_time_s": series[ipk].time_s,
            "at_peak": {
                "leg_compression_m": dr[ipk],
                "leg_compression_rate_m_s": rate[ipk],
            },
            "peak_leg_compression_m": dr.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            "trace": {
                "note": "noise-free stance every 1 ms from touch-down: the hidden force along the leg (N, + pushes the body away from the foot), the leg compression dr = l - r (m) and its rate (m/s, central differences 1 us wide)",
                "time_after_touchdown_s": idx.iter().map(|&i| round(series[i].time_s, 1e9)).collect::<Vec<_>>(),
                "force_N": idx.iter().map(|&i| round(force[i], 1e6)).collect::<Vec<_>>(),
                "leg_compression_m": idx.iter().map(|&i| round(dr[i], 1e9)).collect::<Vec<_>>(),
                "leg_compression_rate_m_s": idx.iter().map(|&i| round(rate[i], 1e9)).collect::<Vec<_>>(),
            },
        })
    });

    let bw = g(&p, "mass_kg") * GRAVITY;
    let ar = |a: &Ar1| json!({"sd_bw": a.sd_bw, "lag1": a.lag1});
    let drift = |d: &Drift| json!({"bw_per_s": d.bw_per_s, "wander_bw": d.wander_bw, "wander_hz": d.wander_hz});
    let params = Value::Object(
        model
            .params()
            .iter()
            .zip(&p)
            .map(|(s, x)| (s.name.to_string(), json!(x)))
            .collect(),
    );
    let flight_before = t.time_s.iter().filter(|x| **x < t.touchdown_s).count();
    let takeoff_s = t.touchdown_s + t.contact_time_s;
    let flight_after = t.time_s.iter().filter(|x| **x > takeoff_s).count();
    let expected = match &case.hidden {
        None => json!({
            "missing_force_present": false,
            "depends_on_variable": null,
            "library_effect": null,
        }),
        Some(h) if h.library => json!({
            "missing_force_present": true,
            "depends_on_variable": null,
            "library_effect": h.effect,
        }),
        Some(h) => json!({
            "missing_force_present": true,
            "depends_on_variable": h.variable,
            "library_effect": null,
        }),
    };
    let truth = json!({
        "purpose": case.purpose,
        "effects": names,
        "start_model": "two-mass",
        "parameters": params,
        "body_weight_N": bw,
        "recording": {
            "rate_hz": case.rate_hz,
            "before_s": rec.before_s,
            "after_s": rec.after_s,
            "seed": seed,
            "white_noise_bw": rec.noise_bw,
            "hum_bw": rec.hum_bw,
            "hum_hz": quirks.hum_hz,
            "hum_on_fx": 0.3,
            "ar1_noise": {"fx": ar(&quirks.noise[0]), "fy": ar(&quirks.noise[1])},
            "drift": {"fx": drift(&quirks.drift[0]), "fy": drift(&quirks.drift[1])},
            "zero_below_N": quirks.zero_below_n,
            "rounding": {"time_s": 1e-6, "force_N": 1e-3},
        },
        "file": {
            "n_samples": trial.time_s.len(),
            "flight_samples_before": flight_before,
            "flight_samples_after": flight_after,
        },
        "contact": {
            "touchdown_s": t.touchdown_s,
            "takeoff_s": takeoff_s,
            "contact_time_s": t.contact_time_s,
        },
        // The sidecar is exact (the shape of fixtures/realistic's truth).
        "sidecar": {
            "error": {"angle_of_attack_deg": 0.0, "vy_m_s": 0.0},
            "angle_of_attack_deg": g(&p, "angle_of_attack_deg"),
            "vy_m_s": g(&p, "vy_m_s"),
            "true_angle_of_attack_deg": g(&p, "angle_of_attack_deg"),
            "true_vy_m_s": g(&p, "vy_m_s"),
        },
        "hidden": hidden,
        "expected": expected,
    });
    let text = serde_json::to_string_pretty(&truth).expect("json") + "\n";
    write_atomic(
        &dir.join(format!("{}.truth.json", case.name)),
        text.as_bytes(),
        true,
    )
    .expect("truth");
}

/// Writes every case into `dir` (created if missing) and returns the cases'
/// names in order.
pub fn write_all(dir: &Path) -> Vec<&'static str> {
    std::fs::create_dir_all(dir).expect("folder");
    let reg = registry();
    let cases = cases();
    for (i, case) in cases.iter().enumerate() {
        write_case(dir, case, SEED0 + i as u64, &reg);
    }
    cases.iter().map(|c| c.name).collect()
}

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| DIR.to_string());
    let names = write_all(Path::new(&dir));
    println!("wrote {} trials into {dir}/", names.len());
}
