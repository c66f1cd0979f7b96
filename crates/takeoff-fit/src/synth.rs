//! Synthetic force-plate trials: a model simulated at known parameters,
//! sampled like a force plate, with seeded noise. The first test any fitter
//! gets is to recover what made its data.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use takeoff_model::{Model, ModelError, SimSettings, Vec2};

/// How to record a synthetic trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recording {
    /// Sampling rate (Hz).
    pub rate_hz: f64,
    /// Flight recorded before touch-down (s).
    pub before_s: f64,
    /// Flight recorded after take-off (s).
    pub after_s: f64,
    /// Standard deviation of white force noise, in body weights.
    pub noise_bw: f64,
    /// Amplitude of mains hum (50 Hz) in body weights (0: none).
    pub hum_bw: f64,
    /// Noise seed.
    pub seed: u64,
}

impl Recording {
    /// 1 kHz, 50 ms of flight either side, noise of 1% body weight.
    pub fn new(seed: u64) -> Recording {
        Recording {
            rate_hz: 1000.0,
            before_s: 0.05,
            after_s: 0.05,
            noise_bw: 0.01,
            hum_bw: 0.0,
            seed,
        }
    }
}

/// A synthetic trial: time from the first sample (touch-down at `before_s`).
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticTrial {
    /// Sample times (s), touch-down at `touchdown_s`.
    pub time_s: Vec<f64>,
    /// Horizontal GRF (N).
    pub fx_n: Vec<f64>,
    /// Vertical GRF (N).
    pub fy_n: Vec<f64>,
    /// Touch-down time on this time base (s).
    pub touchdown_s: f64,
    /// Model contact time (s).
    pub contact_time_s: f64,
    /// Model jump distance (m).
    pub x_jump_m: Option<f64>,
}

impl SyntheticTrial {
    /// The trial as a [`crate::Measurement`] on the touch-down time base
    /// (the exact touch-down is known here, so no detection is needed).
    pub fn measurement(&self, mass_kg: f64, checksum: impl Into<String>) -> crate::Measurement {
        crate::Measurement {
            time_s: self.time_s.iter().map(|t| t - self.touchdown_s).collect(),
            fx_n: self.fx_n.clone(),
            fy_n: self.fy_n.clone(),
            contact_time_s: self.contact_time_s,
            mass_kg,
            checksum: checksum.into(),
        }
    }
}

/// One standard normal deviate (Box–Muller).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Simulates `model` at `params` and records it. Errors if the parameters
/// are invalid; a stance that does not take off is recorded as far as it goes.
pub fn record(
    model: &Model,
    params: &[f64],
    rec: &Recording,
) -> Result<SyntheticTrial, ModelError> {
    let sim = model.simulate(params, &SimSettings::PRECISE)?;
    let tc = sim.end_time();
    let dt = 1.0 / rec.rate_hz;
    let n = ((rec.before_s + tc + rec.after_s) / dt).floor() as usize + 1;
    // Touch-down falls between samples, as it does on a real plate.
    let mut rng = ChaCha8Rng::seed_from_u64(rec.seed);
    let offset: f64 = rng.random::<f64>() * dt;
    let touchdown = rec.before_s + offset;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let rel: Vec<f64> = times.iter().map(|t| t - touchdown).collect();
    let mut f = vec![Vec2::ZERO; n];
    sim.sample_grf(&rel, &mut f);
    let bw = params[takeoff_model::TOUCHDOWN_PARAMS
        .iter()
        .position(|p| p.name == "mass_kg")
        .unwrap_or(0)]
        * takeoff_model::GRAVITY;
    let phase: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let mut fx = Vec::with_capacity(n);
    let mut fy = Vec::with_capacity(n);
    for (i, fi) in f.iter().enumerate() {
        let hum = rec.hum_bw * bw * (std::f64::consts::TAU * 50.0 * times[i] + phase).sin();
        fx.push(fi.x + rec.noise_bw * bw * normal(&mut rng) + 0.3 * hum);
        fy.push(fi.y + rec.noise_bw * bw * normal(&mut rng) + hum);
    }
    Ok(SyntheticTrial {
        time_s: times,
        fx_n: fx,
        fy_n: fy,
        touchdown_s: touchdown,
        contact_time_s: tc,
        x_jump_m: sim.jump_distance(),
    })
}
