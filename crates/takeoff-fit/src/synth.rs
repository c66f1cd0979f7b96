//! Synthetic force-plate trials: a model simulated at known parameters,
//! sampled like a force plate, with seeded noise. The first test any fitter
//! gets is to recover what made its data.
//!
//! [`record`] gives the kind recording of the first fixtures (white noise,
//! optional 50 Hz hum, flight on both sides). [`record_with`] adds what real
//! plates do ([`Quirks`]): coloured (AR(1)) noise, mains hum at 50 or 60 Hz,
//! a slow baseline drift, zero-thresholding by the acquisition software,
//! and records that start or stop inside the contact. Each quirk is off in
//! [`Quirks::NONE`], and each draws from its own random stream, so turning
//! one on changes no other sample: `record_with(.., &Quirks::NONE)` is
//! bit-identical to `record`. A wrong sidecar is not a property of the
//! recording: [`misreported`] gives the touch-down state a sidecar would
//! hold when its angle or vertical velocity is off, the truth unchanged.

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

/// AR(1) noise on one force component, in body weights:
/// `x[i] = φ·x[i−1] + √(1 − φ²)·σ·e[i]` with `e` standard normal and
/// `x[0] = σ·e[0]`, so the noise is stationary from the first sample with
/// standard deviation σ and lag-1 autocorrelation φ (at the recording's
/// rate: the same correlation time is φ^(r1/r2) at another rate r2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ar1 {
    /// Standard deviation σ, in body weights (0: none).
    pub sd_bw: f64,
    /// Lag-1 autocorrelation φ, in [0, 1) (0: white).
    pub lag1: f64,
}

impl Ar1 {
    /// No coloured noise.
    pub const NONE: Ar1 = Ar1 {
        sd_bw: 0.0,
        lag1: 0.0,
    };
}

/// A slow baseline drift of one force component, in body weights:
/// `b(t) = r·t + A·sin(2π f t + ψ)` with t from the record's first sample
/// and ψ a seeded random phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drift {
    /// Linear drift rate r, in body weights per second.
    pub bw_per_s: f64,
    /// Amplitude A of the low-frequency wander, in body weights (0: none).
    pub wander_bw: f64,
    /// Frequency f of the wander (Hz), well below the contact's content
    /// (a few tenths of a hertz).
    pub wander_hz: f64,
}

impl Drift {
    /// No drift.
    pub const NONE: Drift = Drift {
        bw_per_s: 0.0,
        wander_bw: 0.0,
        wander_hz: 0.0,
    };
}

/// What a real force plate and its acquisition software add to a
/// [`Recording`]. Each field is off in [`Quirks::NONE`]; components are
/// ordered `[fx, fy]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quirks {
    /// Coloured noise per component, added to the recording's white noise.
    pub noise: [Ar1; 2],
    /// Frequency of the recording's mains hum ([`Recording::hum_bw`]), Hz:
    /// 50 (Europe) or 60 (the Americas).
    pub hum_hz: f64,
    /// Baseline drift per component.
    pub drift: [Drift; 2],
    /// Zero-thresholding (N; 0: none): a sample whose recorded |fy| is
    /// below this is written as exact zeros in both fy and fx, as
    /// acquisition software does outside contact (the Fukuchi 2017 files
    /// zero both components below 15 N of vertical force).
    pub zero_below_n: f64,
    /// `Some(k)`: the record starts at the k-th sample after touch-down
    /// (0: the first sample at or after it) instead of
    /// [`Recording::before_s`] before it; time is then counted from that
    /// first sample, so the trial's `touchdown_s` is ≤ 0.
    pub start_in_contact: Option<usize>,
    /// `Some(k)`: the record ends k samples before the last sample at or
    /// before take-off (0: that sample) instead of [`Recording::after_s`]
    /// after it.
    pub end_in_contact: Option<usize>,
}

impl Quirks {
    /// A kind recording: nothing added ([`record`]).
    pub const NONE: Quirks = Quirks {
        noise: [Ar1::NONE; 2],
        hum_hz: 50.0,
        drift: [Drift::NONE; 2],
        zero_below_n: 0.0,
        start_in_contact: None,
        end_in_contact: None,
    };
}

/// Lag-1 autocorrelation of a real plate's sensor noise at 1 kHz (0.11–0.23
/// measured on the recordings in `fixtures/realistic/README.md`).
pub const REAL_LAG1_AT_1KHZ: f64 = 0.2;

impl Quirks {
    /// The recording quirks of a real plate at `rate_hz`, with the
    /// magnitudes measured on real recordings (`fixtures/realistic/README.md`):
    /// AR(1) noise of 0.7% BW in fx and 1.5% BW in fy, its lag-1
    /// autocorrelation [`REAL_LAG1_AT_1KHZ`] at 1 kHz (scaled to the rate),
    /// 50 Hz hum, a baseline drift of −0.07% and +0.3% BW per second;
    /// zero-thresholding off. The fixture generators start from it.
    pub fn real_plate(rate_hz: f64) -> Quirks {
        let lag1 = REAL_LAG1_AT_1KHZ.powf(1000.0 / rate_hz);
        Quirks {
            noise: [Ar1 { sd_bw: 0.007, lag1 }, Ar1 { sd_bw: 0.015, lag1 }],
            hum_hz: 50.0,
            drift: [
                Drift {
                    bw_per_s: -0.0007,
                    wander_bw: 0.0,
                    wander_hz: 0.0,
                },
                Drift {
                    bw_per_s: 0.003,
                    wander_bw: 0.0,
                    wander_hz: 0.0,
                },
            ],
            ..Quirks::NONE
        }
    }
}

/// What a sidecar gets wrong about the touch-down state, added to the
/// truth (0: nothing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidecarError {
    /// Error of the angle of attack, added to the true angle (degrees).
    pub angle_of_attack_deg: f64,
    /// Error of the touch-down vertical velocity, added to the true one
    /// (m/s).
    pub vy_m_s: f64,
}

/// The parameters a sidecar with `err` would report for a trial recorded
/// at `truth`: the true vector with the angle of attack and the vertical
/// velocity shifted by `err`. The truth itself is not changed.
pub fn misreported(model: &Model, truth: &[f64], err: &SidecarError) -> Vec<f64> {
    let mut p = truth.to_vec();
    for (name, delta) in [
        ("angle_of_attack_deg", err.angle_of_attack_deg),
        ("vy_m_s", err.vy_m_s),
    ] {
        // Both are touch-down parameters, present in every model.
        let i = model
            .index_of(name)
            .expect("touch-down parameters are in every model");
        p[i] += delta;
    }
    p
}

/// Simulates `model` at `params` and records it. Errors if the parameters
/// are invalid; a stance that does not take off is recorded as far as it goes.
pub fn record(
    model: &Model,
    params: &[f64],
    rec: &Recording,
) -> Result<SyntheticTrial, ModelError> {
    record_with(model, params, rec, &Quirks::NONE)
}

/// The random stream of each quirk: one stream per quirk, so that turning
/// one on leaves every other sample as it was (stream 0 is [`record`]'s).
const STREAM_NOISE_FX: u64 = 1;
const STREAM_NOISE_FY: u64 = 2;
const STREAM_WANDER: u64 = 3;

/// [`record`] with the quirks of a real plate. With [`Quirks::NONE`] it
/// gives bit-identical trials to [`record`].
pub fn record_with(
    model: &Model,
    params: &[f64],
    rec: &Recording,
    quirks: &Quirks,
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
    // What the plate records: force steps through its anti-aliasing filter.
    sim.sample_record(&rel, dt, &mut f);
    let bw = params[takeoff_model::TOUCHDOWN_PARAMS
        .iter()
        .position(|p| p.name == "mass_kg")
        .unwrap_or(0)]
        * takeoff_model::GRAVITY;
    let phase: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let mut fx = Vec::with_capacity(n);
    let mut fy = Vec::with_capacity(n);
    for (i, fi) in f.iter().enumerate() {
        let hum =
            rec.hum_bw * bw * (std::f64::consts::TAU * quirks.hum_hz * times[i] + phase).sin();
        fx.push(fi.x + rec.noise_bw * bw * normal(&mut rng) + 0.3 * hum);
        fy.push(fi.y + rec.noise_bw * bw * normal(&mut rng) + hum);
    }
    // The quirks, each from its own stream and added only when on.
    let stream = |k: u64| {
        let mut r = ChaCha8Rng::seed_from_u64(rec.seed);
        r.set_stream(k);
        r
    };
    let mut wander_rng = stream(STREAM_WANDER);
    for (c, (out, s)) in [(&mut fx, STREAM_NOISE_FX), (&mut fy, STREAM_NOISE_FY)]
        .into_iter()
        .enumerate()
    {
        let ar = quirks.noise[c];
        if ar.sd_bw != 0.0 {
            let mut r = stream(s);
            let innovation = (1.0 - ar.lag1 * ar.lag1).sqrt();
            let mut x = ar.sd_bw * bw * normal(&mut r);
            for (i, v) in out.iter_mut().enumerate() {
                if i > 0 {
                    x = ar.lag1 * x + innovation * ar.sd_bw * bw * normal(&mut r);
                }
                *v += x;
            }
        }
        let d = quirks.drift[c];
        // Drawn for both components whether on or not, so that one
        // component's wander phase does not depend on the other's.
        let psi: f64 = wander_rng.random::<f64>() * std::f64::consts::TAU;
        if d.bw_per_s != 0.0 || d.wander_bw != 0.0 {
            for (v, t) in out.iter_mut().zip(&times) {
                *v += bw
                    * (d.bw_per_s * t
                        + d.wander_bw * (std::f64::consts::TAU * d.wander_hz * t + psi).sin());
            }
        }
    }
    if quirks.zero_below_n > 0.0 {
        for (x, y) in fx.iter_mut().zip(fy.iter_mut()) {
            if y.abs() < quirks.zero_below_n {
                *x = 0.0;
                *y = 0.0;
            }
        }
    }
    // A record that starts or stops inside the contact: keep the samples
    // from the k-th at or after touch-down, up to the k-th before the
    // last at or before take-off.
    let first = match quirks.start_in_contact {
        Some(k) => (touchdown / dt).ceil() as usize + k,
        None => 0,
    };
    let last = match quirks.end_in_contact {
        Some(k) => (((touchdown + tc) / dt).floor() as usize).saturating_sub(k),
        None => n - 1,
    }
    .min(n - 1);
    let (time_s, touchdown_s) = if first > 0 {
        let t0 = times[first];
        (
            (first..=last).map(|i| (i - first) as f64 * dt).collect(),
            touchdown - t0,
        )
    } else {
        (times[..=last].to_vec(), touchdown)
    };
    Ok(SyntheticTrial {
        time_s,
        fx_n: fx[first..=last].to_vec(),
        fy_n: fy[first..=last].to_vec(),
        touchdown_s,
        contact_time_s: tc,
        x_jump_m: sim.jump_distance(),
    })
}

/// For the crate's unit tests: the spring–mass model at its defaults
/// recorded at 1 kHz with 1% BW of white noise (seed `seed`), the recording
/// changed by `edit`, as a problem with k free, its artefacts at the truth
/// (no touch-down shift), and the noise SD (N).
#[cfg(test)]
pub(crate) fn spring_mass_at_truth(
    seed: u64,
    edit: impl Fn(&mut crate::Measurement),
) -> (crate::FitProblem, crate::FitArtefacts, f64) {
    let model = Model::preset("spring-mass").unwrap();
    let truth = model.defaults();
    let trial = record(&model, &truth, &Recording::new(seed)).unwrap();
    let mut m = trial.measurement(truth[0], format!("synthetic-{seed}"));
    edit(&mut m);
    spring_mass_problem_at_truth(m)
}

/// For the crate's unit tests: the spring–mass model at its defaults on the
/// measurement `m` (recorded from those defaults), as a problem with k free,
/// its artefacts at the truth (no touch-down shift), and 1% BW (N).
#[cfg(test)]
pub(crate) fn spring_mass_problem_at_truth(
    m: crate::Measurement,
) -> (crate::FitProblem, crate::FitArtefacts, f64) {
    let noise = 0.01 * m.body_weight();
    let model = Model::preset("spring-mass").unwrap();
    let (problem, artefacts) = problem_at_truth(model, &["k"], m, crate::ProblemSettings::DEFAULT);
    (problem, artefacts, noise)
}

/// For the crate's unit tests: the model `preset` at its defaults recorded
/// with `Recording::new(seed)`, as a problem with `free` free under
/// `settings`, and its artefacts at the truth (no touch-down shift).
#[cfg(test)]
pub(crate) fn preset_at_truth(
    preset: &str,
    free: &[&str],
    seed: u64,
    settings: crate::ProblemSettings,
) -> (crate::FitProblem, crate::FitArtefacts) {
    let model = Model::preset(preset).unwrap();
    let truth = model.defaults();
    let trial = record(&model, &truth, &Recording::new(seed)).unwrap();
    let m = trial.measurement(truth[0], format!("synthetic-{preset}-{seed}"));
    problem_at_truth(model, free, m, settings)
}

/// For the crate's unit tests: `model` at its defaults on `m`, as a problem
/// with `free` free under `settings`, and its artefacts at those defaults
/// (no touch-down shift).
#[cfg(test)]
fn problem_at_truth(
    model: Model,
    free: &[&str],
    m: crate::Measurement,
    settings: crate::ProblemSettings,
) -> (crate::FitProblem, crate::FitArtefacts) {
    let truth = model.defaults();
    let problem = crate::FitProblem::new(model, truth.clone(), free, m, settings).unwrap();
    let mut p = truth;
    p.push(0.0);
    let artefacts = crate::FitArtefacts::at(&problem, &problem.search_from_params(&p));
    (problem, artefacts)
}

/// For the crate's unit tests: the problem of [`spring_mass_at_truth`]
/// (seed `seed`, the recording unchanged) fitted with
/// `FitOptions::new(seed)` and no bootstrap.
#[cfg(test)]
pub(crate) fn spring_mass_fitted(seed: u64) -> (crate::FitProblem, crate::FitOutcome) {
    let (problem, _, _) = spring_mass_at_truth(seed, |_| {});
    let opts = crate::FitOptions {
        bootstrap: 0,
        ..crate::FitOptions::new(seed)
    };
    let out = crate::fit(&problem, &opts, &|_| {});
    (problem, out)
}

/// For the crate's unit tests: the two-mass model's problem on its own noisy record (seed 3) with
/// every effect parameter free, and the search coordinates of its truth
/// with the coupling's c (truth: 0, its lower bound) 1e-3 of its range
/// inside; the index of c among the free parameters.
#[cfg(test)]
pub(crate) fn two_mass_near_c_bound() -> (crate::FitProblem, Vec<f64>, usize) {
    let model = Model::preset("two-mass").unwrap();
    let truth = model.defaults();
    let trial = record(&model, &truth, &Recording::new(3)).unwrap();
    let free: Vec<&str> = model.params()[takeoff_model::TOUCHDOWN_LEN..]
        .iter()
        .map(|s| s.name)
        .collect();
    let c = free.iter().position(|n| *n == "c").unwrap();
    let problem = crate::FitProblem::new(
        model.clone(),
        truth.clone(),
        &free,
        trial.measurement(truth[0], "two-mass"),
        crate::ProblemSettings::DEFAULT,
    )
    .unwrap();
    let mut p = truth;
    p.push(0.0);
    p[model.index_of("c").unwrap()] = 2e5;
    let s0 = problem.search_from_params(&p);
    (problem, s0, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spring–mass model at its defaults (m = 75 kg, so BW = 735.5 N).
    fn spring_mass() -> (Model, Vec<f64>, f64) {
        let model = Model::preset("spring-mass").unwrap();
        let p = model.defaults();
        let bw = p[model.index_of("mass_kg").unwrap()] * takeoff_model::GRAVITY;
        (model, p, bw)
    }

    /// A long flight before touch-down with nothing but what `quirks` and
    /// `white_bw` add: `seconds` at `rate_hz`, in body weights.
    fn flight(
        quirks: &Quirks,
        white_bw: f64,
        hum_bw: f64,
        rate_hz: f64,
        seconds: f64,
    ) -> Vec<[f64; 2]> {
        let (model, p, bw) = spring_mass();
        let rec = Recording {
            rate_hz,
            before_s: seconds,
            after_s: 0.0,
            noise_bw: white_bw,
            hum_bw,
            seed: 11,
        };
        let t = record_with(&model, &p, &rec, quirks).unwrap();
        t.time_s
            .iter()
            .zip(t.fx_n.iter().zip(&t.fy_n))
            .take_while(|(ti, _)| **ti < t.touchdown_s)
            .map(|(_, (x, y))| [x / bw, y / bw])
            .collect()
    }

    fn mean(x: &[f64]) -> f64 {
        x.iter().sum::<f64>() / x.len() as f64
    }

    fn sd(x: &[f64]) -> f64 {
        let m = mean(x);
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
    }

    fn lag1(x: &[f64]) -> f64 {
        let m = mean(x);
        let num: f64 = x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum();
        num / x.iter().map(|v| (v - m).powi(2)).sum::<f64>()
    }

    /// Amplitude of the sinusoid at `hz` by least squares on sin and cos
    /// (exact for a whole number of periods).
    fn amplitude(x: &[f64], rate_hz: f64, hz: f64) -> f64 {
        let w = std::f64::consts::TAU * hz / rate_hz;
        let n = x.len() as f64;
        let s: f64 = x
            .iter()
            .enumerate()
            .map(|(i, v)| v * (w * i as f64).sin())
            .sum();
        let c: f64 = x
            .iter()
            .enumerate()
            .map(|(i, v)| v * (w * i as f64).cos())
            .sum();
        2.0 * (s * s + c * c).sqrt() / n
    }

    #[test]
    fn without_quirks_the_recording_is_the_kind_one() {
        let (model, p, _) = spring_mass();
        let rec = Recording::new(5);
        let a = record(&model, &p, &rec).unwrap();
        let b = record_with(&model, &p, &rec, &Quirks::NONE).unwrap();
        assert_eq!(a, b);
        // The new quirks draw from their own streams: coloured noise on fy
        // leaves fx exactly as it was.
        let mut q = Quirks::NONE;
        q.noise[1] = Ar1 {
            sd_bw: 0.01,
            lag1: 0.5,
        };
        let c = record_with(&model, &p, &rec, &q).unwrap();
        assert_eq!(a.fx_n, c.fx_n);
        assert_ne!(a.fy_n, c.fy_n);
    }

    #[test]
    fn ar1_noise_has_the_stated_lag1_and_sd() {
        // 200 s at 1 kHz of flight. For an AR(1) series of n samples the
        // lag-1 estimate has standard error √((1 − φ²)/n) (Bartlett), and
        // the sample SD a relative one of √((1 + φ²)/(2n(1 − φ²))); the
        // tolerances are four of those.
        let (phi_x, phi_y, sd_x, sd_y) = (0.3, 0.8, 0.004, 0.012);
        let mut q = Quirks::NONE;
        q.noise = [
            Ar1 {
                sd_bw: sd_x,
                lag1: phi_x,
            },
            Ar1 {
                sd_bw: sd_y,
                lag1: phi_y,
            },
        ];
        let s = flight(&q, 0.0, 0.0, 1000.0, 200.0);
        let n = s.len() as f64;
        assert!(n > 199_000.0);
        for (c, (phi, sigma)) in [(phi_x, sd_x), (phi_y, sd_y)].into_iter().enumerate() {
            let x: Vec<f64> = s.iter().map(|v| v[c]).collect();
            let se_phi = ((1.0 - phi * phi) / n).sqrt();
            let se_sd = sigma * ((1.0 + phi * phi) / (2.0 * n * (1.0 - phi * phi))).sqrt();
            assert!(
                (lag1(&x) - phi).abs() < 4.0 * se_phi,
                "component {c}: lag-1 {} vs {phi} (SE {se_phi})",
                lag1(&x)
            );
            assert!(
                (sd(&x) - sigma).abs() < 4.0 * se_sd,
                "component {c}: SD {} BW vs {sigma} (SE {se_sd})",
                sd(&x)
            );
        }
    }

    #[test]
    fn the_hum_in_fx_is_three_tenths_of_fy_s_in_phase() {
        // Mains hum couples into both channels from the same source: in a
        // flight with no noise Fx is 0.3 × Fy, sample by sample.
        let mut q = Quirks::NONE;
        q.hum_hz = 50.0;
        let s = flight(&q, 0.0, 0.002, 1000.0, 0.2);
        assert!(s.iter().any(|v| v[1].abs() > 0.0015), "a hum of 0.002 BW");
        for v in &s {
            assert!((v[0] - 0.3 * v[1]).abs() < 1e-15, "{v:?}");
        }
    }

    #[test]
    fn hum_at_60_hz_has_its_amplitude() {
        // 10 s at 1 kHz: 600 whole periods. With white noise σ the
        // projection's amplitude has standard error σ·√(2/n) = 1.4e-4 BW;
        // the tolerance is four of those. fx carries 0.3 of the hum.
        let mut q = Quirks::NONE;
        q.hum_hz = 60.0;
        let s = flight(&q, 0.01, 0.002, 1000.0, 10.0);
        let x: Vec<f64> = s.iter().take(10_000).map(|v| v[1]).collect();
        let fx: Vec<f64> = s.iter().take(10_000).map(|v| v[0]).collect();
        let se = 0.01 * (2.0 / x.len() as f64).sqrt();
        assert!((amplitude(&x, 1000.0, 60.0) - 0.002).abs() < 4.0 * se);
        assert!((amplitude(&fx, 1000.0, 60.0) - 0.0006).abs() < 4.0 * se);
        // Nothing at 50 Hz beyond the noise.
        assert!(amplitude(&x, 1000.0, 50.0) < 4.0 * se);
    }

    #[test]
    fn drift_has_its_slope_and_its_wander() {
        // 20 s at 500 Hz with white noise σ = 0.01 BW: the regression
        // slope's standard error is σ/√(Σ(t − t̄)²) ≈ 0.01/√(10⁴ · 20²/12) = 1.7e-5 BW/s.
        let mut q = Quirks::NONE;
        q.drift[1] = Drift {
            bw_per_s: 0.003,
            wander_bw: 0.0,
            wander_hz: 0.0,
        };
        q.drift[0] = Drift {
            bw_per_s: 0.0,
            wander_bw: 0.004,
            wander_hz: 0.25,
        };
        let rate = 500.0;
        let s = flight(&q, 0.01, 0.0, rate, 20.0);
        let s = &s[..10_000];
        let t: Vec<f64> = (0..s.len()).map(|i| i as f64 / rate).collect();
        let y: Vec<f64> = s.iter().map(|v| v[1]).collect();
        let (mt, my) = (mean(&t), mean(&y));
        let sxx: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
        let slope = t
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - mt) * (b - my))
            .sum::<f64>()
            / sxx;
        let se = 0.01 / sxx.sqrt();
        assert!((slope - 0.003).abs() < 4.0 * se, "slope {slope} BW/s");
        // The wander: 5 whole periods of 0.25 Hz in 20 s.
        let x: Vec<f64> = s.iter().map(|v| v[0]).collect();
        let se = 0.01 * (2.0 / x.len() as f64).sqrt();
        assert!((amplitude(&x, rate, 0.25) - 0.004).abs() < 4.0 * se);
    }

    #[test]
    fn a_real_plate_drifts_by_its_measured_rates() {
        // Source: the real_plate docs (fixtures/realistic/README.md): a
        // baseline drift of −0.07% BW/s in fx and +0.3% BW/s in fy. 20 s at
        // 500 Hz with its AR(1) noise (0.7% and 1.5% BW, lag-1 0.04 at
        // 500 Hz): the regression slope's standard error is σ/√Σ(t − t̄)²,
        // 1.2e-5 and 2.6e-5 BW/s (×1.04 for the correlation); the tolerance
        // is five of those.
        let rate = 500.0;
        let s = flight(&Quirks::real_plate(rate), 0.0, 0.0, rate, 20.0);
        let s = &s[..10_000];
        let t: Vec<f64> = (0..s.len()).map(|i| i as f64 / rate).collect();
        let mt = mean(&t);
        let sxx: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
        for (c, (want, sigma)) in [(-0.0007, 0.007), (0.003, 0.015)].into_iter().enumerate() {
            let y: Vec<f64> = s.iter().map(|v| v[c]).collect();
            let my = mean(&y);
            let slope = t
                .iter()
                .zip(&y)
                .map(|(a, b)| (a - mt) * (b - my))
                .sum::<f64>()
                / sxx;
            let se = 1.04 * sigma / sxx.sqrt();
            assert!(
                (slope - want).abs() < 5.0 * se,
                "component {c}: slope {slope} BW/s vs {want} (SE {se})"
            );
        }
    }

    #[test]
    fn zero_thresholding_writes_zeros_where_the_vertical_force_is_small() {
        let (model, p, bw) = spring_mass();
        let rec = Recording::new(8);
        let thr = 15.0;
        let mut q = Quirks::NONE;
        q.zero_below_n = thr;
        let raw = record(&model, &p, &rec).unwrap();
        let z = record_with(&model, &p, &rec, &q).unwrap();
        let mut zeros = 0;
        for i in 0..raw.fy_n.len() {
            if raw.fy_n[i].abs() < thr {
                assert_eq!((z.fx_n[i], z.fy_n[i]), (0.0, 0.0), "sample {i}");
                zeros += 1;
            } else {
                assert_eq!((z.fx_n[i], z.fy_n[i]), (raw.fx_n[i], raw.fy_n[i]));
            }
        }
        // Noise of 1% BW (7.4 N): |fy| < 15 N for 95.8% of the 50 flight
        // samples on each side (2Φ(15/7.4) − 1); a zero count near that.
        assert!((80..=100).contains(&zeros), "{zeros} zeros");
        // None inside the contact, where the force is far above 15 N
        // (the first and last 5 ms excluded: the force rises from zero).
        for (i, t) in z.time_s.iter().enumerate() {
            let rel = t - z.touchdown_s;
            if rel > 0.005 && rel < z.contact_time_s - 0.005 {
                assert!(z.fy_n[i] > 0.2 * bw, "zero in contact at {rel} s");
            }
        }
    }

    #[test]
    fn any_rate_keeps_the_flight_lengths_and_the_spacing() {
        let (model, p, _) = spring_mass();
        for (rate, seed) in [(300.0, 1), (1500.0, 2)] {
            let rec = Recording {
                rate_hz: rate,
                before_s: 0.05,
                after_s: 0.04,
                ..Recording::new(seed)
            };
            let t = record(&model, &p, &rec).unwrap();
            let dt = 1.0 / rate;
            let expected = ((0.05 + t.contact_time_s + 0.04) * rate).floor() as usize + 1;
            assert_eq!(t.time_s.len(), expected, "{rate} Hz");
            for w in t.time_s.windows(2) {
                assert!((w[1] - w[0] - dt).abs() < 1e-12);
            }
            // Touch-down between the samples around 50 ms.
            assert!(t.touchdown_s >= 0.05 && t.touchdown_s < 0.05 + dt);
            // The flight samples before it hold no model force: at 300 Hz
            // the 15 (or 16) samples in [0, 50 ms].
            let before = t.time_s.iter().filter(|x| **x < t.touchdown_s).count();
            assert!(before == (0.05 * rate) as usize + 1 || before == (0.05 * rate) as usize + 2);
        }
    }

    #[test]
    fn stance_only_records_start_and_end_inside_the_contact() {
        let (model, p, _) = spring_mass();
        let rec = Recording::new(4);
        let dt = 1.0 / rec.rate_hz;
        let full = record(&model, &p, &rec).unwrap();
        let takeoff = full.touchdown_s + full.contact_time_s;
        for k in [0usize, 3] {
            let mut q = Quirks::NONE;
            q.start_in_contact = Some(k);
            let t = record_with(&model, &p, &rec, &q).unwrap();
            // The first sample is the k-th at or after touch-down.
            assert_eq!(t.time_s[0], 0.0);
            assert!(t.touchdown_s <= -(k as f64) * dt && t.touchdown_s > -((k + 1) as f64) * dt);
            // Three samples in, the spring already carries load (at
            // touch-down itself the leg force starts from zero).
            if k == 3 {
                assert!(t.fy_n[0] > 100.0, "first sample {} N", t.fy_n[0]);
            }
            // The same samples as the full record from there on.
            let skip = full.fy_n.len() - t.fy_n.len();
            assert_eq!(t.fy_n[..], full.fy_n[skip..]);
            assert!((t.touchdown_s - (full.touchdown_s - full.time_s[skip])).abs() < 1e-12);
        }
        let mut q = Quirks::NONE;
        q.end_in_contact = Some(0);
        let t = record_with(&model, &p, &rec, &q).unwrap();
        let end = *t.time_s.last().unwrap();
        assert!(end <= takeoff && end > takeoff - dt);
        assert_eq!(t.fy_n[..], full.fy_n[..t.fy_n.len()]);
        // Neither side of the contact with `before_s = after_s = 0` has more
        // than the one sample that falls between touch-down and its grid.
        let rec0 = Recording {
            before_s: 0.0,
            after_s: 0.0,
            ..rec
        };
        let t = record(&model, &p, &rec0).unwrap();
        assert!(t.touchdown_s < dt);
        assert!(*t.time_s.last().unwrap() <= t.touchdown_s + t.contact_time_s + dt);
    }

    #[test]
    fn a_misreported_sidecar_shifts_only_the_angle_and_vy() {
        let (model, p, _) = spring_mass();
        let e = SidecarError {
            angle_of_attack_deg: 6.0,
            vy_m_s: 0.3,
        };
        let q = misreported(&model, &p, &e);
        let a = model.index_of("angle_of_attack_deg").unwrap();
        let v = model.index_of("vy_m_s").unwrap();
        assert_eq!(q[a], p[a] + 6.0);
        assert_eq!(q[v], p[v] + 0.3);
        for i in (0..p.len()).filter(|i| *i != a && *i != v) {
            assert_eq!(q[i], p[i]);
        }
    }
}
