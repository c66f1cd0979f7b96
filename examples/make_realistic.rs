//! Regenerates `fixtures/realistic/` from fixed seeds: synthetic take-offs
//! recorded the way real force plates record (`takeoff_fit::synth::Quirks`),
//! for issue 12. Each trial is a CSV, its sidecar and `NAME.truth.json`:
//! every true parameter, the recording's settings, what the sidecar gets
//! wrong, where the contact and the passive peak truly are, and the verdict
//! a correct tool should reach (`expected`). The magnitudes come from real
//! plates (`fixtures/realistic/README.md`, measured with
//! `fixtures/realistic/measure_realdata.py`):
//!
//! * AR(1) noise of 1.5% body weight on fy and 0.7% on fx, lag-1
//!   autocorrelation 0.2 at 1 kHz (measured 1.3–1.8% and 0.7%, lag-1
//!   0.11–0.23), the same correlation time at other rates (φ = 0.2^(1000/rate));
//! * 50 Hz hum of 0.2% body weight (measured 0.4–1.4 N, 0.06–0.25% BW);
//! * a linear baseline drift of 0.3% body weight per second on fy and
//!   −0.07% on fx (measured 1.8 and −0.5 N/s on a 60 kg unloaded plate);
//! * zero-thresholding below 15 N (Fukuchi 2017: both components written
//!   as zeros below 15.1 N of vertical force).
//!
//! Run: `cargo run --release --example make_realistic` (overwrites them).

use serde_json::{json, Value};
use std::path::Path;
use takeoff_fit::synth::{
    misreported, record_with, Ar1, Drift, Quirks, Recording, SidecarError, SyntheticTrial,
};
use takeoff_io::{sidecar_bytes, trial_csv_bytes, write_atomic, Trial, TrialMeta};
use takeoff_model::{Model, Registry, SimSettings, Vec2, GRAVITY};

/// The folder written.
const DIR: &str = "fixtures/realistic";

/// One fixture.
struct Case {
    name: &'static str,
    /// What the case is for, in words (goes into the truth file).
    purpose: &'static str,
    /// The effects of the true model.
    effects: Vec<&'static str>,
    /// Parameters set away from the defaults.
    sets: Vec<(&'static str, f64)>,
    /// The model a user would start the diagnosis from.
    start: &'static str,
    rate_hz: f64,
    zero_below_n: f64,
    /// The sensor noise as a multiple of the measured one (1: measured).
    noise_scale: f64,
    start_in_contact: Option<usize>,
    end_in_contact: Option<usize>,
    sidecar: SidecarError,
    /// The expected verdict's effects found significant.
    significant: Vec<&'static str>,
    /// The candidate that should come first (None: none should).
    first_candidate: Option<&'static str>,
    /// What a tool needs to know to reach the verdict, in words ("" if
    /// nothing beyond the purpose).
    note: &'static str,
}

const EXACT: SidecarError = SidecarError {
    angle_of_attack_deg: 0.0,
    vy_m_s: 0.0,
};

const TWO_MASS: [&str; 3] = ["leg-spring", "leg-lengthening", "swing-mass"];

fn two_mass(extra: &[&'static str]) -> Vec<&'static str> {
    TWO_MASS.iter().chain(extra).copied().collect()
}

fn cases() -> Vec<Case> {
    let base = |name, purpose| Case {
        name,
        purpose,
        effects: two_mass(&[]),
        sets: vec![],
        start: "two-mass",
        rate_hz: 1000.0,
        zero_below_n: 0.0,
        noise_scale: 1.0,
        start_in_contact: None,
        end_in_contact: None,
        sidecar: EXACT,
        significant: vec![],
        first_candidate: None,
        note: "",
    };
    vec![
        Case {
            effects: vec!["leg-spring", "leg-lengthening"],
            start: "spring-mass-lengthening",
            sets: vec![("eps", 2.5e-3)],
            ..base(
                "control-lengthening",
                "control: spring-mass-lengthening truth, fitted from its own model; nothing is missing",
            )
        },
        base(
            "control-two-mass",
            "control: two-mass truth, fitted from two-mass; nothing is missing",
        ),
        Case {
            effects: two_mass(&["cop-shift"]),
            sets: vec![("cop_shift_m", 0.05), ("cop_shift_time_s", 0.06)],
            significant: vec!["cop-shift"],
            first_candidate: Some("cop-shift"),
            ..base(
                "cop-shift",
                "a hidden centre-of-pressure shift under the same coloured noise and hum",
            )
        },
        Case {
            effects: two_mass(&["leg-damping"]),
            sets: vec![("b", 150.0)],
            significant: vec!["leg-damping"],
            first_candidate: Some("leg-damping"),
            ..base(
                "leg-damping",
                "a hidden leg damping under the same coloured noise and hum",
            )
        },
        Case {
            zero_below_n: 15.0,
            ..base(
                "zero-threshold",
                "two-mass at 1 kHz, zero-thresholded below 15 N: exact zeros in the flight; the noise floor must not be 0",
            )
        },
        Case {
            zero_below_n: 20.0,
            noise_scale: 1.0 / 3.0,
            ..base(
                "zero-threshold-quiet",
                "two-mass at 1 kHz on a quieter plate (0.5% BW) zero-thresholded below 20 N: every flight sample is an exact zero, as in the Dorn and UWA C3D files; the noise floor must not be 0",
            )
        },
        Case {
            rate_hz: 300.0,
            ..base("rate-300hz", "two-mass sampled at 300 Hz (Fukuchi's rate)")
        },
        Case {
            rate_hz: 1500.0,
            ..base("rate-1500hz", "two-mass sampled at 1500 Hz (Dorn's rate)")
        },
        Case {
            sidecar: SidecarError {
                angle_of_attack_deg: 6.0,
                vy_m_s: 0.0,
            },
            significant: vec!["touchdown-state"],
            first_candidate: Some("touchdown-state"),
            ..base(
                "sidecar-angle-plus6",
                "two-mass; the sidecar's angle of attack is 6 degrees above the truth",
            )
        },
        Case {
            sidecar: SidecarError {
                angle_of_attack_deg: 0.0,
                vy_m_s: 0.3,
            },
            significant: vec!["touchdown-state"],
            first_candidate: Some("touchdown-state"),
            note: "the model fitted with the wrong vy reaches the noise floor (the lengthening absorbs it), so the residual alone cannot show the error: the touch-down check (vertical impulse, contact time) has to",
            ..base(
                "sidecar-vy-plus0.3",
                "two-mass; the sidecar's vertical touch-down velocity is 0.3 m/s above the truth",
            )
        },
        Case {
            start_in_contact: Some(0),
            ..base(
                "stance-only-no-flight-before",
                "two-mass; the record starts at the first sample at or after touch-down (no flight before)",
            )
        },
        Case {
            end_in_contact: Some(3),
            ..base(
                "stance-only-no-flight-after",
                "two-mass; the record ends 3 samples before take-off, the plate still loaded (no flight after: the vertical force falls to zero continuously, so a record that ends at take-off would show a sample of flight)",
            )
        },
        Case {
            start_in_contact: Some(3),
            ..base(
                "stance-cut-start",
                "two-mass; the record starts 3 samples after touch-down: the first 3 ms of the contact are missing",
            )
        },
    ]
}

/// The first local maximum of the noise-free vertical force in the first
/// 40% of the contact above 1 BW with a dip of at least 5% after it before
/// the force rises again: the passive (impact) peak. Returns (time after
/// touch-down in s, force in N), sampled every 0.1 ms.
fn passive_peak(model: &Model, p: &[f64], bw: f64) -> Option<(f64, f64)> {
    let sim = model.simulate(p, &SimSettings::PRECISE).expect("valid");
    let tc = sim.end_time();
    let t: Vec<f64> = (0..)
        .map(|i| i as f64 * 1e-4)
        .take_while(|x| *x <= tc)
        .collect();
    let mut f = vec![Vec2::ZERO; t.len()];
    sim.sample_grf(&t, &mut f);
    let fy: Vec<f64> = f.iter().map(|v| v.y).collect();
    let limit = t.iter().filter(|x| **x < 0.4 * tc).count();
    for i in 1..limit {
        if fy[i] > bw && fy[i] >= fy[i - 1] && fy[i] > fy[i + 1] {
            let dip = fy[i..]
                .iter()
                .zip(&fy[i + 1..])
                .take_while(|(a, b)| b <= a)
                .map(|(_, b)| *b)
                .last()
                .unwrap_or(fy[i]);
            if dip < 0.95 * fy[i] {
                return Some((t[i], fy[i]));
            }
        }
    }
    None
}

fn write_case(case: &Case, seed: u64, reg: &Registry) {
    let names: Vec<String> = case.effects.iter().map(|s| s.to_string()).collect();
    let model = Model::from_effect_names(&names, reg).expect("model");
    let mut p = model.defaults();
    // A stiffness near Table 1's and the paper's mean vertical velocity
    // at touch-down (a little downward), as in the squad fixtures.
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
    let mut plate = Quirks::real_plate(case.rate_hz);
    for a in &mut plate.noise {
        a.sd_bw *= case.noise_scale;
    }
    let quirks = Quirks {
        zero_below_n: case.zero_below_n,
        start_in_contact: case.start_in_contact,
        end_in_contact: case.end_in_contact,
        ..plate
    };
    let t: SyntheticTrial = record_with(&model, &p, &rec, &quirks).expect("valid parameters");
    let dir = Path::new(DIR);
    let g = |v: &[f64], n: &str| v[model.index_of(n).expect("param")];
    let told = misreported(&model, &p, &case.sidecar);
    let meta = TrialMeta {
        mass_kg: Some(g(&told, "mass_kg")),
        touchdown_velocity_m_s: Some([g(&told, "vx_m_s"), g(&told, "vy_m_s")]),
        leg_length_m: Some(g(&told, "leg_length_m")),
        angle_of_attack_deg: Some(g(&told, "angle_of_attack_deg")),
        athlete: Some("realistic".to_string()),
        trial: Some(case.name.to_string()),
        jump_distance_m: None,
        source: Some(format!(
            "synthetic: {} recorded like a real plate; see {}.truth.json",
            case.effects.join("+"),
            case.name
        )),
        citation: None,
    };
    // Rounded as a plate's export would be: 1 µs and 1 mN (exact zeros stay 0).
    let fx: Vec<f64> = t.fx_n.iter().map(|x| (x * 1e3).round() / 1e3).collect();
    let fy: Vec<f64> = t.fy_n.iter().map(|x| (x * 1e3).round() / 1e3).collect();
    let zeros = fy.iter().filter(|v| **v == 0.0).count();
    let trial = Trial {
        path: dir.join(format!("{}.csv", case.name)),
        time_s: t.time_s.iter().map(|x| (x * 1e6).round() / 1e6).collect(),
        fx_n: fx,
        fy_n: fy,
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

    let bw = g(&p, "mass_kg") * GRAVITY;
    let peak = passive_peak(&model, &p, bw);
    // The force the stance starts with: a leg damper's step, which the
    // plate's filter spreads over the sample before touch-down too.
    let touchdown_step = model
        .simulate(&p, &SimSettings::PRECISE)
        .expect("valid")
        .grf_at(0.0)
        .norm();
    let ar = |a: &Ar1| json!({"sd_bw": a.sd_bw, "lag1": a.lag1});
    let dr = |d: &Drift| json!({"bw_per_s": d.bw_per_s, "wander_bw": d.wander_bw, "wander_hz": d.wander_hz});
    let params = |v: &[f64]| -> Value {
        Value::Object(
            model
                .params()
                .iter()
                .zip(v)
                .map(|(s, x)| (s.name.to_string(), json!(x)))
                .collect(),
        )
    };
    let flight_before = t.time_s.iter().filter(|x| **x < t.touchdown_s).count();
    let takeoff_s = t.touchdown_s + t.contact_time_s;
    let flight_after = t.time_s.iter().filter(|x| **x > takeoff_s).count();
    let truth = json!({
        "purpose": case.purpose,
        "effects": case.effects,
        "start_model": case.start,
        "parameters": params(&p),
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
            "drift": {"fx": dr(&quirks.drift[0]), "fy": dr(&quirks.drift[1])},
            "zero_below_N": quirks.zero_below_n,
            "start_in_contact": quirks.start_in_contact,
            "end_in_contact": quirks.end_in_contact,
            "rounding": {"time_s": 1e-6, "force_N": 1e-3},
        },
        "file": {
            "n_samples": trial.time_s.len(),
            "exact_zeros_fy": zeros,
            "flight_samples_before": flight_before,
            "flight_samples_after": flight_after,
        },
        "contact": {
            "touchdown_s": t.touchdown_s,
            "takeoff_s": takeoff_s,
            "contact_time_s": t.contact_time_s,
            "touchdown_step_N": touchdown_step,
        },
        "passive_peak": peak.map(|(ts, f)| json!({
            "time_after_touchdown_s": ts,
            "force_N": f,
            "force_bw": f / bw,
        })),
        "sidecar": {
            "error": {
                "angle_of_attack_deg": case.sidecar.angle_of_attack_deg,
                "vy_m_s": case.sidecar.vy_m_s,
            },
            "angle_of_attack_deg": g(&told, "angle_of_attack_deg"),
            "vy_m_s": g(&told, "vy_m_s"),
            "true_angle_of_attack_deg": g(&p, "angle_of_attack_deg"),
            "true_vy_m_s": g(&p, "vy_m_s"),
        },
        "expected": {
            "significant": case.significant,
            "first_candidate": case.first_candidate,
            "touchdown_state_flagged": case.first_candidate == Some("touchdown-state"),
            "passive_peak": peak.is_some(),
            "noise_floor_positive": true,
            "no_flight_warned": flight_before == 0 || flight_after == 0,
            "contact_cut": case.start_in_contact.is_some_and(|k| k > 0),
            "note": case.note,
        },
    });
    let text = serde_json::to_string_pretty(&truth).expect("json") + "\n";
    write_atomic(
        &dir.join(format!("{}.truth.json", case.name)),
        text.as_bytes(),
        true,
    )
    .expect("truth");
}

fn main() {
    std::fs::create_dir_all(DIR).expect("folder");
    let reg = Registry::builtin();
    let cases = cases();
    for (i, case) in cases.iter().enumerate() {
        write_case(case, 1200 + i as u64, &reg);
    }
    println!("wrote {} trials into {DIR}/", cases.len());
}
