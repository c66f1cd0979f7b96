//! The touch-down state checked against the record: what the forces alone say
//! about the angle of attack α0 and the vertical velocity vy that the sidecar
//! (or `--set`) gives, model-free (derivation in docs/physics.md, "The
//! touch-down state from the record").
//!
//! * **α0 from the contact time.** During a stance the centre of gravity
//!   travels D = vx·tc + ∫₀^tc Δvx(t) dt horizontally (Δvx(t) the fore-aft
//!   impulse per unit mass so far). A symmetric stance on a leg of length L0
//!   at touch-down and take-off spans D = 2 L0 cos α0, so
//!   cos α0 = D / (2 L0). On a long-jump take-off the leg leaves longer and
//!   steeper than it landed; on the synthetic fixtures (truth 65°) this still
//!   lands within +1.7° (two-mass) and −2.6° (spring-mass-lengthening).
//! * **vy from the vertical impulse**, for a symmetric stance only (running,
//!   hopping: the c.g. leaves as fast upwards as it arrived downwards):
//!   vy = −Δvy/2 with Δvy = ∫(Fy − mg) dt / m. A long-jump take-off is not
//!   symmetric (it leaves at +2 to +3 m/s after landing at −0.3), and nothing
//!   on a force plate tells its absolute vy: this estimate is printed, and it
//!   enters the verdict only when [`CheckOptions::symmetric_stance`] says the
//!   stance is symmetric.
//!
//! The diagnosis adds a third, model-based estimate of both (the refit of the
//! touch-down state, [`TouchdownCheck::add_refit`]), which is how a wrong vy
//! on a take-off is found, if at all: vy trades off against the leg
//! lengthening ε, so the residual alone may not show it.
//!
//! What a force plate cannot tell, and the check says so: the absolute vy of
//! a take-off that is not symmetric; L0 and α0 apart (only L0·cos α0 enters
//! the contact-time estimate: a leg 5 cm longer moves the implied angle by
//! about 2°).

use crate::measurement::Measurement;
use serde::{Deserialize, Serialize};

/// Largest disagreement between an estimate and the given angle of attack
/// before the check warns (deg): about the contact-time estimate's error on
/// the synthetic fixtures of known truth (+1.7°, −2.6°; docs/physics.md).
pub const ANGLE_TOLERANCE_DEG: f64 = 3.0;
/// Largest disagreement in vy before the check warns (m/s): half the error
/// of the realistic fixture `sidecar-vy-plus0.3`, twice the largest shift of
/// the refit's vy on the controls (0.02 m/s).
pub const VY_TOLERANCE_M_S: f64 = 0.15;

/// The refit's estimates are used when its RMSE is within this many noise
/// floors: a model that misses the forces by more cannot vouch for the
/// touch-down state it needs (the refits of the realistic fixtures with the
/// true model reach 1.0–1.02 floors; spring-mass on a two-mass record 128,
/// spring-mass with a swing mass but no lengthening 1.99, whose vy then
/// stands in for the missing lengthening).
pub const REFIT_RMSE_FACTOR: f64 = 1.5;

/// `method` of the contact-time estimate of α0.
pub const CONTACT_TIME: &str = "contact-time";
/// `method` of the symmetric-stance estimate of vy.
pub const VERTICAL_IMPULSE: &str = "vertical-impulse";
/// `method` of the estimates of the touch-down-state refit.
pub const REFIT: &str = "refit";

/// How to check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckOptions {
    /// Largest disagreement in α0 that is consistent (deg).
    pub angle_of_attack_deg: f64,
    /// Largest disagreement in vy that is consistent (m/s).
    pub vy_m_s: f64,
    /// The stance is symmetric (running, hopping), so that the vertical
    /// impulse gives vy; false for a take-off.
    pub symmetric_stance: bool,
}

impl Default for CheckOptions {
    /// 3° and 0.15 m/s ([`ANGLE_TOLERANCE_DEG`], [`VY_TOLERANCE_M_S`]), a take-off.
    fn default() -> CheckOptions {
        CheckOptions {
            angle_of_attack_deg: ANGLE_TOLERANCE_DEG,
            vy_m_s: VY_TOLERANCE_M_S,
            symmetric_stance: false,
        }
    }
}

/// The touch-down values the fit was given (the sidecar's, or `--set`'s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Given {
    /// Horizontal c.g. velocity vx (m/s).
    pub vx_m_s: f64,
    /// Vertical c.g. velocity vy (m/s, + up).
    pub vy_m_s: f64,
    /// Leg length L0 (m).
    pub leg_length_m: f64,
    /// Angle of attack α0 (deg).
    pub angle_of_attack_deg: f64,
}

/// α0 and vy, as given or as estimated (`null` where nothing estimates it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AngleAndVy {
    /// Angle of attack (deg).
    pub angle_of_attack_deg: Option<f64>,
    /// Vertical velocity (m/s, + up).
    pub vy_m_s: Option<f64>,
}

/// What the estimates are made from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckInputs {
    /// Measured contact time tc (s).
    pub contact_time_s: f64,
    /// The given horizontal velocity at touch-down (m/s).
    pub vx_m_s: f64,
    /// Mean horizontal velocity over the stance, vx corrected by the
    /// fore-aft impulse: D / tc (m/s).
    pub mean_vx_m_s: f64,
    /// Horizontal distance the c.g. travels during the stance, D (m).
    pub distance_m: f64,
    /// The given leg length (m).
    pub leg_length_m: f64,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Fore-aft impulse ∫Fx dt over the stance (N·s).
    #[serde(rename = "impulse_x_N_s")]
    pub impulse_x_n_s: f64,
    /// Vertical impulse net of body weight ∫(Fy − mg) dt (N·s).
    #[serde(rename = "impulse_y_net_N_s")]
    pub impulse_y_net_n_s: f64,
    /// Change of vx over the stance (m/s).
    pub delta_vx_m_s: f64,
    /// Change of vy over the stance (m/s).
    pub delta_vy_m_s: f64,
}

/// One estimate of α0 or vy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// `angle_of_attack_deg` or `vy_m_s`.
    pub quantity: String,
    /// The estimate (deg or m/s).
    pub value: f64,
    /// How it was obtained: `contact-time`, `vertical-impulse` or `refit`.
    pub method: String,
    /// What it assumes, in words.
    pub assumptions: String,
    /// Whether it enters `consistent` (an estimate whose assumptions the
    /// recording does not meet is shown, not used).
    pub used: bool,
    /// Estimate minus the given value.
    pub difference: f64,
    /// Within the tolerance of the given value.
    pub agrees: bool,
}

/// The touch-down state checked against the record (`touchdown_check` of
/// `diagnose --json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TouchdownCheck {
    /// The values the fit was given (sidecar, C3D or `--set`).
    pub sidecar: AngleAndVy,
    /// The estimate of each that decides: the first used one (model-free
    /// before the refit's), `null` when none is used.
    pub estimated: AngleAndVy,
    /// No used estimate disagrees with the given value beyond its tolerance.
    pub consistent: bool,
    /// The tolerances and the kind of stance.
    pub tolerance: CheckOptions,
    /// The numbers the estimates come from.
    pub inputs: CheckInputs,
    /// Every estimate, used or not.
    pub estimates: Vec<Estimate>,
    /// What the force plate alone cannot tell on this record, in words.
    pub cannot_tell: Vec<String>,
    /// One line per disagreement, with the numbers (empty when consistent).
    pub warnings: Vec<String>,
}

/// Integrals of the stance from the measured forces: (impulse x, net impulse
/// y, ∫Δvx dt) in N·s, N·s and m, with the forces taken piecewise linear
/// between the samples and cut at touch-down (t = 0) and take-off (t = tc).
fn stance_integrals(m: &Measurement) -> (f64, f64, f64) {
    let tc = m.contact_time_s;
    let mass = m.mass_kg;
    let bw = m.body_weight();
    let t = &m.time_s;
    let at = |f: &[f64], i: usize, s: f64| -> f64 {
        // Linear interpolation between samples i and i+1 at time s.
        let w = (s - t[i]) / (t[i + 1] - t[i]);
        f[i] + w * (f[i + 1] - f[i])
    };
    let (mut ix, mut iy, mut vxint) = (0.0, 0.0, 0.0);
    let mut dvx = 0.0;
    for i in 0..t.len().saturating_sub(1) {
        let (a, b) = (t[i].max(0.0), t[i + 1].min(tc));
        if b <= a {
            continue;
        }
        let (fxa, fxb) = (at(&m.fx_n, i, a), at(&m.fx_n, i, b));
        let (fya, fyb) = (at(&m.fy_n, i, a), at(&m.fy_n, i, b));
        let h = b - a;
        let dix = 0.5 * (fxa + fxb) * h;
        // Δvx over the piece is quadratic in time; its integral is exact for
        // a linear force: h·Δvx(a) + h²(2 fa + fb)/6 / m.
        vxint += h * dvx + h * h * (2.0 * fxa + fxb) / (6.0 * mass);
        dvx += dix / mass;
        ix += dix;
        iy += 0.5 * (fya + fyb) * h - bw * h;
    }
    (ix, iy, vxint)
}

/// Checks `given` against the record `m` (forces on the touch-down time
/// base, its contact time and mass): the model-free estimates of the module
/// docs.
pub fn check(m: &Measurement, given: &Given, opts: &CheckOptions) -> TouchdownCheck {
    let tc = m.contact_time_s;
    let (ix, iy, vxint) = stance_integrals(m);
    let distance = given.vx_m_s * tc + vxint;
    let inputs = CheckInputs {
        contact_time_s: tc,
        vx_m_s: given.vx_m_s,
        mean_vx_m_s: distance / tc,
        distance_m: distance,
        leg_length_m: given.leg_length_m,
        mass_kg: m.mass_kg,
        impulse_x_n_s: ix,
        impulse_y_net_n_s: iy,
        delta_vx_m_s: ix / m.mass_kg,
        delta_vy_m_s: iy / m.mass_kg,
    };
    let mut estimates = Vec::new();
    let mut cannot_tell = Vec::new();
    let c = distance / (2.0 * given.leg_length_m);
    if c > 0.0 && c < 1.0 {
        estimates.push(Estimate {
            quantity: "angle_of_attack_deg".into(),
            value: c.acos().to_degrees(),
            method: CONTACT_TIME.into(),
            assumptions: format!(
                "a symmetric stance on a leg of {:.2} m at touch-down and take-off: cos a0 = D / 2 L0 with D = {:.3} m travelled in {:.1} ms at a mean {:.2} m/s",
                given.leg_length_m,
                distance,
                tc * 1e3,
                distance / tc
            ),
            used: true,
            difference: 0.0,
            agrees: true,
        });
    } else {
        cannot_tell.push(format!(
            "the angle of attack: the c.g. travels {distance:.3} m in the contact, more than two leg lengths ({:.3} m) or backwards, so the contact time implies no angle (check vx_m_s and leg_length_m)",
            2.0 * given.leg_length_m
        ));
    }
    estimates.push(Estimate {
        quantity: "vy_m_s".into(),
        value: -0.5 * inputs.delta_vy_m_s,
        method: VERTICAL_IMPULSE.into(),
        assumptions: format!(
            "a symmetric stance (running, hopping): the c.g. leaves as fast upwards as it arrived downwards, vy = -dvy/2 with dvy = {:+.3} m/s from the vertical impulse",
            inputs.delta_vy_m_s
        ),
        used: opts.symmetric_stance,
        difference: 0.0,
        agrees: true,
    });
    if !opts.symmetric_stance {
        cannot_tell.push(format!(
            "the absolute vertical velocity of a take-off (the plate gives its change, {:+.2} m/s; -dvy/2 = {:+.2} m/s holds for a symmetric stance only)",
            inputs.delta_vy_m_s,
            -0.5 * inputs.delta_vy_m_s
        ));
    }
    cannot_tell.push(
        "the leg length and the angle of attack apart (the contact time fixes L0 cos a0; 5 cm of leg is about 2 deg)".into(),
    );
    let mut out = TouchdownCheck {
        sidecar: AngleAndVy {
            angle_of_attack_deg: Some(given.angle_of_attack_deg),
            vy_m_s: Some(given.vy_m_s),
        },
        estimated: AngleAndVy::default(),
        consistent: true,
        tolerance: *opts,
        inputs,
        estimates,
        cannot_tell,
        warnings: Vec::new(),
    };
    out.judge();
    out
}

impl TouchdownCheck {
    /// Adds the refit's α0 and vy (the diagnosis's `touchdown-state`
    /// candidate) and judges again. They assume that the model describes the
    /// stance, which the refit shows by its RMSE: they are used only when
    /// `rmse_after_n` is within [`REFIT_RMSE_FACTOR`] times the noise floor
    /// `noise_n`.
    pub fn add_refit(
        &mut self,
        angle_of_attack_deg: f64,
        vy_m_s: f64,
        model: &str,
        rmse_after_n: f64,
        noise_n: f64,
    ) {
        let close = rmse_after_n <= REFIT_RMSE_FACTOR * noise_n;
        for (q, v) in [
            ("angle_of_attack_deg", angle_of_attack_deg),
            ("vy_m_s", vy_m_s),
        ] {
            // A value outside the declared typical range of a touch-down
            // (vy −1.5 to +0.5 m/s, α0 50–80°) is the refit standing in for
            // something else, not an estimate (a Fukuchi forefoot stance,
            // whose in-contact noise floor is 83 N, refitted vy to +3 m/s).
            let typical = takeoff_model::TOUCHDOWN_PARAMS
                .iter()
                .find(|s| s.name == q)
                .is_none_or(|s| v >= s.typical.0 && v <= s.typical.1);
            self.estimates.push(Estimate {
                quantity: q.into(),
                value: v,
                method: REFIT.into(),
                assumptions: format!(
                    "the {model} model describes the stance (used when the refit's RMSE, {rmse_after_n:.1} N, is within {REFIT_RMSE_FACTOR} times the noise floor, {noise_n:.1} N, and the value within the typical range of a touch-down): the values that fit the forces best with the angle of attack and vy freed"
                ),
                used: close && typical,
                difference: 0.0,
                agrees: true,
            });
        }
        self.judge();
    }

    /// The first used estimate of `quantity`.
    pub fn used(&self, quantity: &str) -> Option<&Estimate> {
        self.estimates
            .iter()
            .find(|e| e.used && e.quantity == quantity)
    }

    /// The model-free estimates agree with the given values (the refit's left out).
    pub fn consistent_model_free(&self) -> bool {
        self.estimates
            .iter()
            .filter(|e| e.used && e.method != REFIT)
            .all(|e| e.agrees)
    }

    /// Differences, agreement, `estimated`, `consistent` and the warnings
    /// from the estimates and the given values.
    fn judge(&mut self) {
        let given = self.sidecar;
        let tol = self.tolerance;
        self.warnings.clear();
        for e in self.estimates.iter_mut() {
            let (g, t, unit) = if e.quantity == "angle_of_attack_deg" {
                (given.angle_of_attack_deg, tol.angle_of_attack_deg, "deg")
            } else {
                (given.vy_m_s, tol.vy_m_s, "m/s")
            };
            let g = g.unwrap_or(f64::NAN);
            e.difference = e.value - g;
            e.agrees = e.difference.abs() <= t;
            if e.used && !e.agrees {
                let what = if e.quantity == "angle_of_attack_deg" {
                    "angle of attack"
                } else {
                    "vertical velocity"
                };
                let by = match e.method.as_str() {
                    CONTACT_TIME => "the record's contact time implies",
                    VERTICAL_IMPULSE => "the vertical impulse implies",
                    _ => "the refit of the touch-down state finds",
                };
                let digits = if unit == "deg" { 1 } else { 2 };
                self.warnings.push(format!(
                    "{what}: {by} {:.*} {unit}, the sidecar says {:.*} {unit} (differs by {:+.*} {unit}, more than {} {unit})",
                    digits, e.value, digits, g, digits, e.difference, t
                ));
            }
        }
        self.consistent = self.estimates.iter().filter(|e| e.used).all(|e| e.agrees);
        let first = |q: &str| {
            self.estimates
                .iter()
                .find(|e| e.used && e.quantity == q)
                .map(|e| e.value)
        };
        self.estimated = AngleAndVy {
            angle_of_attack_deg: first("angle_of_attack_deg"),
            vy_m_s: first("vy_m_s"),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use takeoff_model::GRAVITY;

    /// A stance of `tc` s whose forces are constant: fx = `fx` N, fy = m g +
    /// `fy_net` N, sampled at 1 kHz with 20 ms of zero force on either side.
    fn stance(tc: f64, fx: f64, fy_net: f64, mass: f64) -> Measurement {
        let dt = 1e-3;
        let mut time_s = Vec::new();
        let (mut fxs, mut fys) = (Vec::new(), Vec::new());
        let n = ((tc + 0.04) / dt).round() as usize;
        for i in 0..=n {
            let t = -0.02 + i as f64 * dt;
            time_s.push(t);
            let on = t > -1e-9 && t < tc + 1e-9;
            fxs.push(if on { fx } else { 0.0 });
            fys.push(if on { mass * GRAVITY + fy_net } else { 0.0 });
        }
        Measurement {
            time_s,
            fx_n: fxs,
            fy_n: fys,
            contact_time_s: tc,
            mass_kg: mass,
            checksum: String::new(),
        }
    }

    // Analytic: with no horizontal force the c.g. travels vx·tc, so
    // cos α0 = vx tc / 2 L0 = 8 × 0.12 / 2.4 = 0.4, α0 = 66.42°.
    #[test]
    fn the_angle_follows_from_speed_contact_time_and_leg_length() {
        let m = stance(0.12, 0.0, 0.0, 70.0);
        let given = Given {
            vx_m_s: 8.0,
            vy_m_s: -0.3,
            leg_length_m: 1.2,
            angle_of_attack_deg: 66.0,
        };
        let c = check(&m, &given, &CheckOptions::default());
        let a = c.used("angle_of_attack_deg").unwrap().value;
        assert!((a - 0.4f64.acos().to_degrees()).abs() < 0.05, "{a}");
        assert!(c.consistent, "{:?}", c.warnings);
        // vy is shown but not used on a take-off.
        assert_eq!(c.estimated.vy_m_s, None);
        assert!(c.cannot_tell.iter().any(|s| s.contains("take-off")));
    }

    // Analytic: a constant fx = −700 N on 70 kg for 0.1 s takes 1 m/s off vx
    // linearly, so the mean speed is vx − 0.5 m/s and D = (10 − 0.5)·0.1 m.
    #[test]
    fn the_fore_aft_impulse_corrects_the_mean_speed() {
        let m = stance(0.1, -700.0, 0.0, 70.0);
        let given = Given {
            vx_m_s: 10.0,
            vy_m_s: 0.0,
            leg_length_m: 1.0,
            angle_of_attack_deg: 60.0,
        };
        let c = check(&m, &given, &CheckOptions::default());
        assert!((c.inputs.delta_vx_m_s + 1.0).abs() < 1e-9);
        assert!((c.inputs.mean_vx_m_s - 9.5).abs() < 1e-9, "{:?}", c.inputs);
        let a = c.used("angle_of_attack_deg").unwrap().value;
        assert!((a - (0.95f64 / 2.0).acos().to_degrees()).abs() < 1e-6);
        // 61.64° against 60°: within 3°.
        assert!(c.consistent);
    }

    // Analytic: a net vertical force of 1400 N on 70 kg for 0.1 s gives
    // Δvy = 2 m/s; a symmetric stance then lands at −1 m/s.
    #[test]
    fn a_symmetric_stance_gives_vy_from_the_vertical_impulse() {
        let m = stance(0.1, 0.0, 1400.0, 70.0);
        let given = Given {
            vx_m_s: 10.0,
            vy_m_s: -0.4,
            leg_length_m: 1.0,
            angle_of_attack_deg: 60.0,
        };
        let opts = CheckOptions {
            symmetric_stance: true,
            ..CheckOptions::default()
        };
        let c = check(&m, &given, &opts);
        assert!((c.inputs.delta_vy_m_s - 2.0).abs() < 1e-9);
        assert!((c.estimated.vy_m_s.unwrap() + 1.0).abs() < 1e-9);
        assert!(!c.consistent);
        assert!(
            c.warnings[0].contains("-1.00 m/s, the sidecar says -0.40 m/s"),
            "{:?}",
            c.warnings
        );
    }

    #[test]
    fn a_refit_that_moves_vy_beyond_the_tolerance_is_inconsistent() {
        let m = stance(0.12, 0.0, 0.0, 70.0);
        let given = Given {
            vx_m_s: 8.0,
            vy_m_s: 0.0,
            leg_length_m: 1.2,
            angle_of_attack_deg: 66.4,
        };
        let mut c = check(&m, &given, &CheckOptions::default());
        assert!(c.consistent);
        c.add_refit(66.3, -0.10, "two-mass", 8.0, 7.9);
        assert!(c.consistent, "0.10 m/s is within 0.15");
        assert!(c.consistent_model_free());
        c.estimates.clear();
        c.add_refit(66.3, -0.2, "two-mass", 30.0, 7.9);
        assert!(
            c.consistent,
            "a refit far above the noise floor is not used"
        );
        c.estimates.clear();
        c.add_refit(66.3, -0.2, "two-mass", 8.0, 7.9);
        assert!(!c.consistent);
        assert_eq!(c.estimated.vy_m_s, Some(-0.2));
        assert!(c.warnings[0].contains("refit"), "{:?}", c.warnings);
    }

    #[test]
    fn an_impossible_distance_implies_no_angle() {
        let m = stance(0.3, 0.0, 0.0, 70.0);
        let given = Given {
            vx_m_s: 9.0,
            vy_m_s: 0.0,
            leg_length_m: 1.0,
            angle_of_attack_deg: 60.0,
        };
        let c = check(&m, &given, &CheckOptions::default());
        assert_eq!(c.estimated.angle_of_attack_deg, None);
        assert!(c.cannot_tell[0].contains("more than two leg lengths"));
    }
}
