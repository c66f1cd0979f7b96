//! Finding the ground contact (touch-down to take-off) in a vertical force record.
//!
//! # The threshold rule
//!
//! 1. **Baseline and noise.** A first guess takes the stretch of max(5 samples, 10 ms) with
//!    the lowest median force: that is flight (in a record of at least 1 s, the lowest such
//!    stretch of each 0.5 s block, joined by straight lines, so that the guess follows
//!    drift; a block whose lowest stretch is more than `min_peak_bw` body weights, or 10
//!    floors, above the record's lowest has no flight and is skipped). Contacts found with
//!    that guess are cut out
//!    (with a margin of max(3 samples, 10 ms) on each side); what remains is flight. The
//!    baseline and noise below come from it, and the contacts they find replace the first
//!    guess's, as long as their number changes (at most 4 times): excursions of coloured
//!    noise that the first guess, from 10 ms of correlated noise, took for contacts return
//!    to the flight.
//!    * The **baseline follows drift**: each flight stretch of at least 5 samples (cut
//!      into pieces of about 0.5 s when it is longer) gives its median, placed at its
//!      middle, and the baseline is the straight line between neighbouring pieces
//!      (constant before the first and after the last), where drift can be told from
//!      noise: some piece's median lies more than 4 standard errors (1.2533·sd/√n) from
//!      the median of all flight samples. Else the baseline is that median. A plate whose
//!      zero drifts (0.3% BW/s is typical) thus keeps its thresholds at the same height
//!      above the unloaded plate all through a long recording.
//!    * The **noise** `sd` is the standard deviation of the flight samples about the
//!      baseline between their 5th and 95th percentiles, divided by 0.789 so that it equals
//!      σ for Gaussian noise ([`NoiseSource::Flight`]). Trimming keeps rare spikes (handled
//!      by step 3) from raising the thresholds.
//!    * A **zero-thresholded** recording (the acquisition software writes exact zeros
//!      wherever |Fy| is below a threshold: at least 3 and 10% of the flight samples are
//!      exactly 0, [`ZeroThreshold`]) has the baseline 0, and its noise is that of a normal
//!      distribution censored at the threshold `T` (the smallest non-zero |Fy| in flight):
//!      a share `p` of zeros gives `σ = T / z`, `z` the `(1 + p)/2` quantile of the standard
//!      normal ([`NoiseSource::Censored`]). When every flight sample is zero, or all but
//!      one or two (spikes; as on the Dorn and UWA plates, and in noise-free synthetic
//!      records), neither the threshold nor
//!      the noise can be measured: the noise is unknown ([`NoiseSource::Unknown`], reported
//!      as 0). On a zero-thresholded plate the thresholds (step 2) use the spread of the
//!      flight samples as recorded, zeros included (what a contact must rise above), not
//!      the censored estimate of the sensor's noise, which the zeros hide.
//!    * With a **known baseline** ([`ContactOptions::baseline_n`], e.g. 0 N for a plate
//!      zeroed before the trial) the baseline is not estimated; the noise is the flight
//!      samples' if there are at least 10, else unknown ([`NoiseSource::Unknown`], 0).
//! 2. **Thresholds with hysteresis.** A contact starts when the force rises above
//!    `on = b + max(floor, 5·sd)` and its limits are where the force crosses
//!    `off = b + max(floor/2, 3·sd)`, searched outward from there; `on > off` always. The
//!    floor (20 N by default) covers recordings without noise.
//! 3. **Debouncing.** A single sample above the thresholds is a spike and is dropped. Then
//!    contacts separated by less than `min_flight_s` (10 ms) are one contact (a single
//!    dropped sample does not split a stance), and contacts shorter than `min_contact_s`
//!    (30 ms) are noise and are ignored, unless the record's edge cuts them.
//! 4. **A contact carries a load.** When the body weight is known
//!    ([`detect_contact_with_weight`]; [`crate::read_trial`] knows it), a stretch whose
//!    force never rises more than `min_peak_bw` body weights (0.2 by default) above the
//!    baseline is not a contact (drift, coloured noise, a foot brushing the plate): it is
//!    dropped and never counts among the contacts, for [`ContactError::MultipleContacts`]
//!    or for the number `which` chooses; nor is it flight for the baseline and the noise.
//! 5. **Sub-sample times.** Touch-down and take-off are the times where the straight line
//!    between the two samples around each limit crosses `off`.
//!
//! A contact that begins at the first sample or ends at the last is cut off by the
//! recording and is not used; if it is the only one, that is an error
//! ([`ContactError::CutOff`]), unless the baseline is given: then it is used, and
//! [`Contact::cut_at_start`] / [`Contact::cut_at_end`] say that the touch-down or take-off
//! is at or beyond the record's edge, so that the contact may be longer than the record
//! shows.
//!
//! The chosen contact's **neighbourhood** ([`Contact::window`]) runs from the previous
//! contact's take-off to the next contact's touch-down, each less the 10 ms margin (or from
//! the start, to the end, of the record): the samples that belong to this stance and its
//! flight, without the other stances of a multi-contact recording.

use std::fmt;
use std::ops::Range;

use serde::{Deserialize, Serialize};

/// Settings of [`detect_contact`]. `Default` gives the documented values (also for the
/// fields a JSON object leaves out).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ContactOptions {
    /// Which complete contact to use, counted from 1 in time order. `None`: the recording
    /// must hold exactly one.
    pub which: Option<usize>,
    /// Shortest contact, s (default 0.030); shorter excursions are noise spikes.
    pub min_contact_s: f64,
    /// Shortest flight, s (default 0.010); shorter gaps inside a contact are dropouts.
    pub min_flight_s: f64,
    /// Least distance of the on-threshold above the baseline, N (default 20); the
    /// off-threshold's least distance is half of it.
    pub floor_n: f64,
    /// On-threshold in noise standard deviations above the baseline (default 5).
    pub on_noise_sds: f64,
    /// Off-threshold in noise standard deviations above the baseline (default 3; must be
    /// below `on_noise_sds`).
    pub off_noise_sds: f64,
    /// Least peak of a contact above the baseline, in body weights (default 0.2), when the
    /// body weight is known: lower stretches are not contacts.
    #[serde(skip_serializing_if = "is_default_min_peak")]
    pub min_peak_bw: f64,
    /// The unloaded plate's force, N, when it is known (0 for a plate zeroed before the
    /// trial): the baseline is then not estimated from the flight, and a contact cut off
    /// by the start or end of the record is used (see the [module docs](self)).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_n: Option<f64>,
}

/// The default of [`ContactOptions::min_peak_bw`].
pub const MIN_PEAK_BW: f64 = 0.2;

fn is_default_min_peak(v: &f64) -> bool {
    *v == MIN_PEAK_BW
}

impl Default for ContactOptions {
    fn default() -> Self {
        ContactOptions {
            which: None,
            min_contact_s: 0.030,
            min_flight_s: 0.010,
            floor_n: 20.0,
            on_noise_sds: 5.0,
            off_noise_sds: 3.0,
            min_peak_bw: MIN_PEAK_BW,
            baseline_n: None,
        }
    }
}

/// How [`Contact::noise_sd_n`] was obtained (rule 1 of the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseSource {
    /// The trimmed standard deviation of the flight samples about the baseline.
    Flight,
    /// A normal distribution censored at the zero threshold, from the share of zeros.
    Censored,
    /// Unknown (reported as 0): every flight sample is zero, or there are too few flight
    /// samples beside a given baseline.
    Unknown,
}

impl NoiseSource {
    /// The name used in documents and messages (`flight`, `censored`, `unknown`).
    pub fn name(self) -> &'static str {
        match self {
            NoiseSource::Flight => "flight",
            NoiseSource::Censored => "censored",
            NoiseSource::Unknown => "unknown",
        }
    }
}

/// A zero-thresholded recording: the acquisition software wrote exact zeros wherever
/// |Fy| was below a threshold (rule 1 of the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZeroThreshold {
    /// The threshold, N: the smallest non-zero |Fy| among the flight samples; `None` when
    /// fewer than 3 flight samples are non-zero (then it cannot be measured: one or two
    /// are spikes).
    pub threshold_n: Option<f64>,
    /// Share of the flight samples that are exact zeros (0–1).
    pub zero_share: f64,
    /// The flight samples counted.
    pub flight_samples: usize,
}

/// Least share of exact zeros among the flight samples for a zero-thresholded recording.
pub const ZERO_SHARE_MIN: f64 = 0.10;

/// A detected contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Touch-down time, s, interpolated between samples.
    pub touchdown_s: f64,
    /// Take-off time, s, interpolated between samples.
    pub takeoff_s: f64,
    /// Index of the first sample in contact (above `threshold_off_n`).
    pub i_touchdown: usize,
    /// Index of the last sample in contact (above `threshold_off_n`).
    pub i_takeoff: usize,
    /// Threshold that starts a contact, N (at the touch-down, where the baseline drifts).
    pub threshold_on_n: f64,
    /// Threshold that bounds a contact, N (at the touch-down).
    pub threshold_off_n: f64,
    /// Force of the unloaded plate at the touch-down, N.
    pub baseline_n: f64,
    /// How far the baseline moves over the record (largest less smallest), N.
    pub baseline_drift_n: f64,
    /// Standard deviation of the force during flight, N (see `noise_source`).
    pub noise_sd_n: f64,
    /// How `noise_sd_n` was obtained.
    pub noise_source: NoiseSource,
    /// The zero threshold, if the recording is zero-thresholded.
    pub zero_threshold: Option<ZeroThreshold>,
    /// The contact begins at the first sample: the touch-down is at or before it (only with
    /// a given baseline).
    pub cut_at_start: bool,
    /// The contact ends at the last sample: the take-off is at or after it (only with a
    /// given baseline).
    pub cut_at_end: bool,
    /// The samples of this contact's neighbourhood: from the previous contact's take-off to
    /// the next one's touch-down, less the margins (the whole record when it holds one
    /// contact).
    pub window: Range<usize>,
    /// Contacts found in the whole record (complete or cut), this one included.
    pub contacts_in_record: usize,
}

impl Contact {
    /// Contact time, s.
    pub fn contact_time_s(&self) -> f64 {
        self.takeoff_s - self.touchdown_s
    }
}

/// Why no contact could be chosen.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// The arrays cannot be analysed.
    #[error("cannot detect a contact: {problem}")]
    InvalidInput {
        /// What is wrong.
        problem: String,
    },
    /// The options are inconsistent.
    #[error("invalid contact options: {problem}")]
    InvalidOptions {
        /// What is wrong.
        problem: String,
    },
    /// The force never stays above the threshold for a minimum contact time.
    #[error("no contact found: the vertical force peaks at {peak_n:.1} N and never stays above the threshold {threshold_on_n:.1} N (baseline {baseline_n:.1} N, noise sd {noise_sd_n:.1} N) for {min_contact_ms:.0} ms; check that fy_N is the vertical force and that the file covers the contact")]
    NoContact {
        /// Largest vertical force, N.
        peak_n: f64,
        /// The on-threshold, N.
        threshold_on_n: f64,
        /// The baseline, N.
        baseline_n: f64,
        /// The noise, N.
        noise_sd_n: f64,
        /// Minimum contact time, ms.
        min_contact_ms: f64,
    },
    /// The force is carried downwards: the record is the force on the plate.
    #[error("the vertical force falls to {lowest_n:.1} N and rises to at most {peak_n:.1} N: a contact carried downwards is the force on the plate, not on the athlete; negate fy_N (multiply it by -1)")]
    Downwards {
        /// Smallest vertical force, N.
        lowest_n: f64,
        /// Largest vertical force, N.
        peak_n: f64,
    },
    /// There is more than one complete contact and none was chosen.
    #[error("{} contacts found, at {}; cut the file to one contact or choose one by its number (1 to {})", contacts.len(), list(contacts), contacts.len())]
    MultipleContacts {
        /// (touch-down, take-off) of each, s.
        contacts: Vec<(f64, f64)>,
    },
    /// The chosen contact does not exist.
    #[error("contact {which} was asked for but {} found{}; {}", plural(contacts.len()), if contacts.is_empty() { String::new() } else { format!(", at {}", list(contacts)) }, choose(contacts.len()))]
    NoSuchContact {
        /// The contact asked for (1-based).
        which: usize,
        /// The complete contacts found.
        contacts: Vec<(f64, f64)>,
    },
    /// The only contact is cut off by the start or the end of the recording.
    #[error("the contact is cut off by the {} of the recording (the force is above {threshold_off_n:.1} N at {time_s} s); record or export from before touch-down to after take-off, or, if the plate was zeroed unloaded before the trial, give its baseline (0 N) so that the contact is used as recorded", if *at_start { "start" } else { "end" })]
    CutOff {
        /// Whether the start (else the end) cuts it.
        at_start: bool,
        /// Time of the first or last sample, s.
        time_s: f64,
        /// The off-threshold, N.
        threshold_off_n: f64,
    },
}

fn plural(n: usize) -> String {
    match n {
        0 => "no complete contact was".to_string(),
        1 => "only 1 contact was".to_string(),
        n => format!("only {n} contacts were"),
    }
}

/// What to do when the contact asked for does not exist.
fn choose(n: usize) -> String {
    match n {
        0 => "check that the recording holds a complete contact".to_string(),
        1 => "choose contact 1".to_string(),
        n => format!("choose a contact from 1 to {n}"),
    }
}

fn list(contacts: &[(f64, f64)]) -> String {
    let items: Vec<String> = contacts
        .iter()
        .map(|(a, b)| format!("{a:.3}–{b:.3} s"))
        .collect();
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n => format!("{} and {}", items[..n - 1].join(", "), items[n - 1]),
    }
}

/// Finds the contact in a vertical ground-reaction force `fy` (N) sampled at `time` (s,
/// increasing), without knowing the body weight. See the [module docs](self) for the rule.
///
/// ```
/// use takeoff_io::{detect_contact, ContactOptions};
/// // 1 kHz: 50 ms flight, a 150 ms half-sine contact peaking at 2000 N, 50 ms flight.
/// let time: Vec<f64> = (0..250).map(|i| i as f64 / 1000.0).collect();
/// let fy: Vec<f64> = time
///     .iter()
///     .map(|&t| if (0.05..=0.2).contains(&t) { 2000.0 * (std::f64::consts::PI * (t - 0.05) / 0.15).sin() } else { 0.0 })
///     .collect();
/// let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
/// assert!((c.contact_time_s() - 0.15).abs() < 0.001);
/// ```
pub fn detect_contact(
    time: &[f64],
    fy: &[f64],
    options: &ContactOptions,
) -> Result<Contact, ContactError> {
    detect_contact_with_weight(time, fy, options, None)
}

/// [`detect_contact`] knowing the body weight `body_weight_n` (N): stretches that never
/// carry [`ContactOptions::min_peak_bw`] body weights are not contacts (rule 4). `None`, or
/// a weight that is not a positive number, applies no such rule.
pub fn detect_contact_with_weight(
    time: &[f64],
    fy: &[f64],
    options: &ContactOptions,
    body_weight_n: Option<f64>,
) -> Result<Contact, ContactError> {
    check_input(time, fy)?;
    check_options(options)?;
    let n = fy.len();
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    let min_peak = body_weight_n
        .filter(|w| w.is_finite() && *w > 0.0)
        .map(|w| options.min_peak_bw * w);

    // A record carried downwards (the force on the plate) has no contact upwards: say so.
    let mut sorted = fy.to_vec();
    let med = median(&mut sorted);
    let (lowest, peak) = (sorted[0], sorted[n - 1]);
    let load = min_peak.unwrap_or(10.0 * options.floor_n);
    if med - lowest >= load && peak - med < (med - lowest) / 5.0 {
        return Err(ContactError::Downwards {
            lowest_n: lowest,
            peak_n: peak,
        });
    }

    // Pass 1: the quietest, lowest stretch gives a first baseline and noise.
    let w = ((0.010 / dt).round() as usize).clamp(5, n);
    let (b1, sd1) = lowest_window(fy, w);
    let b1 = options.baseline_n.unwrap_or(b1);
    let base1 = match options.baseline_n {
        Some(b) => vec![b; n],
        None => block_baseline(time, fy, w, b1, min_peak.unwrap_or(10.0 * options.floor_n)),
    };
    let (on1, off1) = thresholds(sd1, options);
    let first = contacts(time, fy, &base1, on1, off1, options, min_peak);

    // Pass 2: all flight samples, away from the contacts; repeated with the contacts the
    // new thresholds find until they no longer change (at most MAX_PASSES times), so that
    // excursions of coloured noise the first guess called contacts return to the flight.
    let margin = ((0.010 / dt).round() as usize).max(3);
    let mut previous = first;
    let mut pass = 0;
    let (baseline, spread, zero, enough, found) = loop {
        pass += 1;
        let stretches = flight_stretches(n, &previous.all, margin);
        let flight_idx: Vec<usize> = stretches.iter().flat_map(|r| r.clone()).collect();
        let zero = zero_threshold(fy, &flight_idx);
        let enough = flight_idx.len() >= 10;
        let baseline: Vec<f64> = match (options.baseline_n, zero) {
            (Some(b), _) => vec![b; n],
            (None, Some(_)) => vec![0.0; n],
            (None, None) if enough => drifting_baseline(time, fy, &stretches),
            (None, None) => base1.clone(),
        };
        // The spread of the recorded flight samples about the baseline: what a contact
        // must rise above. Without zero-thresholding it is the sensor's noise too.
        let constant = baseline.iter().all(|b| *b == baseline[0]);
        let spread = if enough {
            // About a constant baseline the samples themselves (the same SD, without the
            // rounding of a subtraction).
            let mut dev: Vec<f64> = flight_idx
                .iter()
                .map(|&i| if constant { fy[i] } else { fy[i] - baseline[i] })
                .collect();
            dev.sort_by(f64::total_cmp);
            trimmed_sd(&mut dev)
        } else if options.baseline_n.is_some() {
            0.0
        } else {
            sd1
        };
        let (on, off) = thresholds(spread, options);
        let found = contacts(time, fy, &baseline, on, off, options, min_peak);
        // Refined again only while stretches come or go (excursions of coloured noise that
        // the guess took for contacts); moved limits alone do not call for another pass.
        if found.all.len() == previous.all.len() || pass == MAX_PASSES {
            break (baseline, spread, zero, enough, found.loaded);
        }
        previous = found;
    };
    let (sd, noise_source) = match zero {
        Some(z) => censored_sd(&z),
        None if !enough && options.baseline_n.is_some() => (0.0, NoiseSource::Unknown),
        None => (spread, NoiseSource::Flight),
    };
    let (on, off) = thresholds(spread, options);

    let mut complete: Vec<(usize, usize)> = found
        .iter()
        .copied()
        .filter(|&(s, e)| s > 0 && e < n - 1)
        .collect();
    if complete.is_empty() && options.baseline_n.is_some() {
        // The baseline is known: a contact cut by the record's edge is used as recorded.
        complete = found.clone();
    }
    let cross = |(s, e): (usize, usize)| {
        (
            crossing_up(time, fy, &baseline, s, off),
            crossing_down(time, fy, &baseline, e, off),
        )
    };
    let times: Vec<(f64, f64)> = complete.iter().map(|&c| cross(c)).collect();
    let chosen = match options.which {
        Some(k) => match k.checked_sub(1).and_then(|i| complete.get(i)) {
            Some(&c) => c,
            None => {
                return Err(ContactError::NoSuchContact {
                    which: k,
                    contacts: times,
                })
            }
        },
        None => match complete.len() {
            1 => complete[0],
            0 => {
                if let Some(&(s, e)) = found.first() {
                    let at_start = s == 0;
                    let i = if at_start { 0 } else { e };
                    return Err(ContactError::CutOff {
                        at_start,
                        time_s: time[i],
                        threshold_off_n: baseline[i] + off,
                    });
                }
                let i_peak = (0..n).max_by(|&a, &b| fy[a].total_cmp(&fy[b])).unwrap_or(0);
                return Err(ContactError::NoContact {
                    peak_n: fy[i_peak],
                    threshold_on_n: baseline[i_peak] + on,
                    baseline_n: baseline[i_peak] + 0.0,
                    noise_sd_n: sd,
                    min_contact_ms: options.min_contact_s * 1000.0,
                });
            }
            _ => return Err(ContactError::MultipleContacts { contacts: times }),
        },
    };
    let (s, e) = chosen;
    let (touchdown_s, takeoff_s) = cross(chosen);
    let before = found.iter().filter(|c| c.1 < s).map(|c| c.1).max();
    let after = found.iter().filter(|c| c.0 > e).map(|c| c.0).min();
    let window = before.map_or(0, |p| (p + 1 + margin).min(s))
        ..after.map_or(n, |q| q.saturating_sub(margin).max(e + 1));
    let (lo, hi) = baseline
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    Ok(Contact {
        touchdown_s,
        takeoff_s,
        i_touchdown: s,
        i_takeoff: e,
        threshold_on_n: baseline[s] + on,
        threshold_off_n: baseline[s] + off,
        // + 0.0 turns a median of −0.0 samples into 0.0 for display.
        baseline_n: baseline[s] + 0.0,
        baseline_drift_n: hi - lo,
        noise_sd_n: sd,
        noise_source,
        zero_threshold: zero,
        cut_at_start: s == 0,
        cut_at_end: e == n - 1,
        window,
        contacts_in_record: found.len(),
    })
}

/// The flight samples: every sample at least `margin` samples from a contact, as runs.
fn flight_stretches(n: usize, contacts: &[(usize, usize)], margin: usize) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut next = 0;
    for &(s, e) in contacts {
        let until = s.saturating_sub(margin);
        if until > next {
            out.push(next..until);
        }
        next = next.max((e + margin + 1).min(n));
    }
    if next < n {
        out.push(next..n);
    }
    out
}

/// The zero threshold among the flight samples `idx` of `fy`, if at least 3 of them and
/// [`ZERO_SHARE_MIN`] of them are exact zeros.
fn zero_threshold(fy: &[f64], idx: &[usize]) -> Option<ZeroThreshold> {
    let zeros = idx.iter().filter(|&&i| fy[i] == 0.0).count();
    if zeros < 3 || (zeros as f64) < ZERO_SHARE_MIN * idx.len() as f64 {
        return None;
    }
    let nonzero: Vec<f64> = idx
        .iter()
        .map(|&i| fy[i].abs())
        .filter(|v| *v > 0.0)
        .collect();
    // One or two non-zero samples are spikes, not the noise above a threshold.
    let threshold_n = if nonzero.len() >= 3 {
        nonzero.into_iter().min_by(f64::total_cmp)
    } else {
        None
    };
    Some(ZeroThreshold {
        threshold_n,
        zero_share: zeros as f64 / idx.len() as f64,
        flight_samples: idx.len(),
    })
}

/// The noise SD of a normal distribution censored at the zero threshold (rule 1), or
/// unknown when every flight sample is zero.
fn censored_sd(z: &ZeroThreshold) -> (f64, NoiseSource) {
    match z.threshold_n {
        Some(t) => (
            t / normal_quantile(0.5 * (1.0 + z.zero_share)),
            NoiseSource::Censored,
        ),
        None => (0.0, NoiseSource::Unknown),
    }
}

/// The standard normal quantile Φ⁻¹(p) for 0.5 < p < 1, by Abramowitz & Stegun 26.2.23
/// (absolute error below 4.5e-4).
fn normal_quantile(p: f64) -> f64 {
    let t = (-2.0 * (1.0 - p).ln()).sqrt();
    t - (2.515517 + 0.802853 * t + 0.010328 * t * t)
        / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t)
}

/// Most refinements of the flight, baseline and thresholds (rule 1).
const MAX_PASSES: usize = 4;

/// Length of the blocks of the first guess of a drifting baseline, s.
const BLOCK_S: f64 = 0.5;

/// The first guess of the baseline: in each block of [`BLOCK_S`] (the whole record when it
/// is shorter than two blocks), the lowest median of a window of `w` samples, at the
/// block's middle, straight lines between blocks. A block whose lowest window lies more
/// than `cap` N above the record's lowest `lowest` holds no flight (a long stance, standing)
/// and is skipped.
fn block_baseline(time: &[f64], fy: &[f64], w: usize, lowest: f64, cap: f64) -> Vec<f64> {
    let n = fy.len();
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    let block = ((BLOCK_S / dt).round() as usize).max(w);
    if n < 2 * block {
        return vec![lowest; n];
    }
    let stretches: Vec<Range<usize>> = (0..n)
        .step_by(block)
        .map(|a| a..(a + block).min(n))
        .filter(|r| r.len() >= w)
        .collect();
    let anchors: Vec<(f64, f64)> = stretches
        .iter()
        .map(|r| {
            (
                0.5 * (time[r.start] + time[r.end - 1]),
                lowest_window(&fy[r.clone()], w).0,
            )
        })
        .filter(|&(_, b)| b - lowest <= cap)
        .collect();
    interpolate(time, &anchors, lowest)
}

/// Straight lines between `anchors` (time, value), constant beyond; `fallback` without any.
fn interpolate(time: &[f64], anchors: &[(f64, f64)], fallback: f64) -> Vec<f64> {
    if anchors.is_empty() {
        return vec![fallback; time.len()];
    }
    let mut k = 0;
    time.iter()
        .map(|&t| {
            while k + 1 < anchors.len() && anchors[k + 1].0 <= t {
                k += 1;
            }
            let (t0, b0) = anchors[k];
            match anchors.get(k + 1) {
                Some(&(t1, b1)) if t > t0 => b0 + (b1 - b0) * (t - t0) / (t1 - t0),
                _ => b0,
            }
        })
        .collect()
}

/// A baseline that follows drift: the median of each flight stretch of at least 5 samples
/// at the stretch's middle time, straight lines between them, constant beyond.
fn drifting_baseline(time: &[f64], fy: &[f64], stretches: &[Range<usize>]) -> Vec<f64> {
    let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    let piece = ((BLOCK_S / dt).round() as usize).max(5);
    let mut counts: Vec<usize> = Vec::new();
    let mut anchors: Vec<(f64, f64)> = stretches
        .iter()
        .flat_map(|r| {
            // A long stretch is cut into pieces of about BLOCK_S, each its own anchor.
            let parts = r.len().div_ceil(piece).max(1);
            let len = r.len().div_ceil(parts);
            (0..parts).map(move |p| r.start + p * len..(r.start + (p + 1) * len).min(r.end))
        })
        .filter(|r| r.len() >= 5)
        .map(|r| {
            let mut v = fy[r.clone()].to_vec();
            counts.push(r.len());
            (0.5 * (time[r.start] + time[r.end - 1]), median(&mut v))
        })
        .collect();
    let mut all: Vec<f64> = stretches
        .iter()
        .flat_map(|r| fy[r.clone()].to_vec())
        .collect();
    let pooled = median(&mut all);
    let sd = trimmed_sd(&mut all);
    // Drift is followed only where it can be told from noise: some anchor lies more than
    // DRIFT_SES standard errors of a median (1.2533·sd/√n) from the pooled median.
    let drifts = anchors
        .iter()
        .zip(&counts)
        .any(|(&(_, b), &k)| (b - pooled).abs() > DRIFT_SES * 1.2533 * sd / (k as f64).sqrt());
    if anchors.is_empty() || !drifts {
        anchors = vec![(time[0], pooled)];
    }
    interpolate(time, &anchors, pooled)
}

/// Standard errors by which a flight stretch's median must differ from the pooled one
/// before the baseline follows drift.
const DRIFT_SES: f64 = 4.0;

fn check_input(time: &[f64], fy: &[f64]) -> Result<(), ContactError> {
    let invalid = |problem: String| Err(ContactError::InvalidInput { problem });
    if time.len() != fy.len() {
        return invalid(format!("{} times but {} forces", time.len(), fy.len()));
    }
    if time.len() < 10 {
        return invalid(format!("only {} samples (at least 10 needed)", time.len()));
    }
    if let Some(i) = time.iter().chain(fy).position(|v| !v.is_finite()) {
        return invalid(format!("value {i} is not finite"));
    }
    if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
        return invalid(format!("time does not increase after sample {i}"));
    }
    Ok(())
}

fn check_options(o: &ContactOptions) -> Result<(), ContactError> {
    let invalid = |problem: &str| {
        Err(ContactError::InvalidOptions {
            problem: problem.to_string(),
        })
    };
    if !(o.min_contact_s >= 0.0 && o.min_contact_s.is_finite()) {
        return invalid("min_contact_s must be a finite number ≥ 0");
    }
    if !(o.min_flight_s >= 0.0 && o.min_flight_s.is_finite()) {
        return invalid("min_flight_s must be a finite number ≥ 0");
    }
    if !(o.floor_n > 0.0 && o.floor_n.is_finite()) {
        return invalid("floor_n must be a finite number > 0");
    }
    if !(o.off_noise_sds >= 0.0 && o.on_noise_sds > o.off_noise_sds && o.on_noise_sds.is_finite()) {
        return invalid("need 0 ≤ off_noise_sds < on_noise_sds");
    }
    if o.which == Some(0) {
        return invalid("contacts are counted from 1");
    }
    if !(o.min_peak_bw >= 0.0 && o.min_peak_bw.is_finite()) {
        return invalid("min_peak_bw must be a finite number ≥ 0");
    }
    if o.baseline_n.is_some_and(|b| !b.is_finite()) {
        return invalid("baseline_n must be a finite number");
    }
    Ok(())
}

/// (on, off) thresholds above the baseline, N.
fn thresholds(sd: f64, o: &ContactOptions) -> (f64, f64) {
    (
        o.floor_n.max(o.on_noise_sds * sd),
        (o.floor_n / 2.0).max(o.off_noise_sds * sd),
    )
}

/// Median and standard deviation of the window of `w` samples with the lowest median.
fn lowest_window(fy: &[f64], w: usize) -> (f64, f64) {
    let step = (w / 2).max(1);
    let mut best: Option<(f64, usize)> = None;
    let mut buf = Vec::with_capacity(w);
    let mut start = 0;
    loop {
        let start_here = start.min(fy.len() - w);
        buf.clear();
        buf.extend_from_slice(&fy[start_here..start_here + w]);
        let m = median(&mut buf);
        if best.is_none_or(|(bm, _)| m < bm) {
            best = Some((m, start_here));
        }
        if start_here + w >= fy.len() {
            break;
        }
        start += step;
    }
    let (m, s) = best.unwrap_or((0.0, 0));
    (m, std_dev(&fy[s..s + w]))
}

/// Median (sorts `v`); `v` is not empty.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Standard deviation of the sorted samples between the 5th and 95th percentiles, scaled
/// to σ for Gaussian noise.
fn trimmed_sd(sorted: &mut [f64]) -> f64 {
    let n = sorted.len();
    if n < 20 {
        return std_dev(sorted);
    }
    let k = n / 20;
    // Variance of a standard normal truncated to ±1.645 (its 5th/95th percentiles):
    // 1 − 2·1.645·φ(1.645)/0.90 = 0.6230, so its sd is 0.7893.
    std_dev(&sorted[k..n - k]) / 0.7893
}

fn std_dev(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// Contacts as inclusive sample ranges (above `off` over `baseline`), after debouncing,
/// without those whose peak stays below `min_peak` N above the baseline.
fn contacts(
    time: &[f64],
    fy: &[f64],
    baseline: &[f64],
    on: f64,
    off: f64,
    o: &ContactOptions,
    min_peak: Option<f64>,
) -> Candidates {
    let n = fy.len();
    let y = |i: usize| fy[i] - baseline[i];
    let mut raw: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if y(i) > on {
            let mut s = i;
            while s > 0 && y(s - 1) > off {
                s -= 1;
            }
            let mut e = i;
            while e + 1 < n && y(e + 1) > off {
                e += 1;
            }
            raw.push((s, e));
            i = e + 1;
        } else {
            i += 1;
        }
    }
    // A single sample above the thresholds is a spike, not part of a contact; then merge
    // across gaps shorter than a flight.
    let mut merged: Vec<(usize, usize)> = Vec::with_capacity(raw.len());
    for (s, e) in raw.into_iter().filter(|(s, e)| e > s) {
        match merged.last_mut() {
            Some(last) if time[s] - time[last.1] < o.min_flight_s => last.1 = e,
            _ => merged.push((s, e)),
        }
    }
    // A contact cut by the record's edge may be short only because it is cut: it stays,
    // so that it bounds its neighbour's window.
    merged.retain(|&(s, e)| s == 0 || e == n - 1 || time[e] - time[s] >= o.min_contact_s);
    let loaded = match min_peak {
        Some(least) => merged
            .iter()
            .copied()
            .filter(|&(s, e)| (s..=e).any(|i| y(i) >= least))
            .collect(),
        None => merged.clone(),
    };
    Candidates {
        all: merged,
        loaded,
    }
}

/// What [`contacts`] finds: every stretch above the thresholds, and those that carry the
/// least load (the contacts). The others are neither contact nor flight.
#[derive(Debug, Clone, PartialEq)]
struct Candidates {
    all: Vec<(usize, usize)>,
    loaded: Vec<(usize, usize)>,
}

/// Time where the force rises through `level` above the baseline between samples s−1 and s.
fn crossing_up(time: &[f64], fy: &[f64], baseline: &[f64], s: usize, level: f64) -> f64 {
    if s == 0 {
        return time[0];
    }
    let (f0, f1) = (fy[s - 1] - baseline[s - 1], fy[s] - baseline[s]);
    let frac = if f1 > f0 {
        ((level - f0) / (f1 - f0)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    time[s - 1] + frac * (time[s] - time[s - 1])
}

/// Time where the force falls through `level` above the baseline between samples e and e+1.
fn crossing_down(time: &[f64], fy: &[f64], baseline: &[f64], e: usize, level: f64) -> f64 {
    if e + 1 >= fy.len() {
        return time[e];
    }
    let (f0, f1) = (fy[e] - baseline[e], fy[e + 1] - baseline[e + 1]);
    let frac = if f0 > f1 {
        ((f0 - level) / (f0 - f1)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    time[e] + frac * (time[e + 1] - time[e])
}

impl fmt::Display for Contact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "contact {:.4}–{:.4} s ({:.1} ms), thresholds {:.1}/{:.1} N over a baseline of {:.1} N (noise sd {:.1} N)",
            self.touchdown_s,
            self.takeoff_s,
            self.contact_time_s() * 1000.0,
            self.threshold_on_n,
            self.threshold_off_n,
            self.baseline_n,
            self.noise_sd_n
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names documents and messages print for each noise source (module docs, rule 1).
    /// Rule 5 by hand, about a baseline that differs from sample to sample (a drifting
    /// plate): each sample is measured from its own baseline. Touch-down between samples 1
    /// and 2: 40 − 20 = 20 N and 100 − 10 = 90 N, so 55 N is crossed halfway, at 1.5 ms
    /// (from sample 2's baseline at sample 1 it would be (55 − 30)/(90 − 30) of the way).
    /// Take-off between samples 2 and 3: 90 N and 40 − 20 = 20 N, halfway again, 2.5 ms.
    #[test]
    fn crossings_measure_each_sample_from_its_own_baseline() {
        let time = [0.0, 0.001, 0.002, 0.003];
        let up_fy = [0.0, 40.0, 100.0, 100.0];
        let up_base = [0.0, 20.0, 10.0, 10.0];
        let t_up = crossing_up(&time, &up_fy, &up_base, 2, 55.0);
        assert!((t_up - 0.0015).abs() < 1e-15, "{t_up}");
        let down_fy = [0.0, 0.0, 100.0, 40.0];
        let down_base = [0.0, 0.0, 10.0, 20.0];
        let t_down = crossing_down(&time, &down_fy, &down_base, 2, 55.0);
        assert!((t_down - 0.0025).abs() < 1e-15, "{t_down}");
        // A force that does not fall (or rise) across the pair: the sample itself.
        assert_eq!(
            crossing_down(&time, &[0.0, 0.0, 50.0, 60.0], &[0.0; 4], 2, 55.0),
            0.002
        );
        assert_eq!(
            crossing_up(&time, &[0.0, 60.0, 50.0, 0.0], &[0.0; 4], 2, 55.0),
            0.002
        );
        // At the record's edges: the first and the last sample's times.
        assert_eq!(crossing_down(&time, &down_fy, &down_base, 3, 55.0), 0.003);
        assert_eq!(crossing_up(&time, &up_fy, &up_base, 0, 55.0), 0.0);
    }

    /// Rule 3 by hand, at 1 s per sample so that every time difference is exact (on 50 N,
    /// off 30 N above a zero baseline; contacts of at least 5 s, flights of at least 3 s):
    /// the spike at 2 is dropped; 7–15 (40 N reaches below on but above off; 30 N at 6 is
    /// not above off); 19–24 lasts exactly 5 s and stays; 28–30 is too short; 32–33 sits
    /// exactly at on and starts nothing; 35–39 is cut by the end and stays. With flights
    /// of at least 5 s, 19–24 and 28–30 join 7–15 (gaps of 4 s) but 35–39 (a gap of
    /// exactly 5 s) does not. A least peak of exactly 100 N keeps the 100 N contacts.
    #[test]
    fn debouncing_by_hand() {
        let mut fy = vec![0.0; 40];
        fy[2] = 100.0;
        fy[6] = 30.0;
        fy[7] = 40.0;
        fy[8..=14].fill(100.0);
        fy[15] = 40.0;
        fy[19..=24].fill(60.0);
        fy[28..=30].fill(100.0);
        fy[32..=33].fill(50.0);
        fy[35..=39].fill(100.0);
        let time: Vec<f64> = (0..40).map(f64::from).collect();
        let base = vec![0.0; 40];
        let mut o = ContactOptions {
            min_contact_s: 5.0,
            min_flight_s: 3.0,
            ..ContactOptions::default()
        };
        let c = contacts(&time, &fy, &base, 50.0, 30.0, &o, Some(100.0));
        assert_eq!(c.all, vec![(7, 15), (19, 24), (35, 39)]);
        assert_eq!(c.loaded, vec![(7, 15), (35, 39)]);
        let c = contacts(&time, &fy, &base, 50.0, 30.0, &o, None);
        assert_eq!(c.loaded, c.all);
        o.min_flight_s = 5.0;
        let c = contacts(&time, &fy, &base, 50.0, 30.0, &o, None);
        assert_eq!(c.all, vec![(7, 30), (35, 39)]);
    }

    /// Rule 1's flight: every sample at least `margin` from a contact. Contacts 5–8 and
    /// 12–13 of 20 samples, margin 2: 0..3 and 16..20 (the gap 11..10 between them is
    /// empty). A contact from the first sample leaves 7..10; one to the last, 0..4.
    #[test]
    fn flight_stretches_by_hand() {
        assert_eq!(
            flight_stretches(20, &[(5, 8), (12, 13)], 2),
            vec![0..3, 16..20]
        );
        assert_eq!(flight_stretches(10, &[(0, 4)], 2), vec![7..10]);
        assert_eq!(flight_stretches(10, &[(6, 9)], 2), vec![0..4]);
        assert_eq!(flight_stretches(10, &[], 2), vec![0..10]);
    }

    /// Straight lines between anchors at 1 s (10 N) and 3 s (30 N), constant beyond them:
    /// 10, 10, 20, 30, 30 at 0–4 s; no anchor gives the fallback.
    #[test]
    fn interpolation_by_hand() {
        let time = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(
            interpolate(&time, &[(1.0, 10.0), (3.0, 30.0)], -1.0),
            vec![10.0, 10.0, 20.0, 30.0, 30.0]
        );
        assert_eq!(interpolate(&time, &[], -1.0), vec![-1.0; 5]);
    }

    /// The first guess's window: windows of 4 every 2 samples of 5 5 5 1 1 1 1 1 9 9 have
    /// medians 5, 1, 1, 5; the first lowest (from sample 2: 5 1 1 1, mean 2, squares
    /// 9 + 1 + 1 + 1 = 12, 12/3 = 4) gives median 1 and sd 2, not the later, quieter tie.
    #[test]
    fn the_lowest_window_is_the_first_of_equal_medians() {
        let fy = [5.0, 5.0, 5.0, 1.0, 1.0, 1.0, 1.0, 1.0, 9.0, 9.0];
        assert_eq!(lowest_window(&fy, 4), (1.0, 2.0));
    }

    /// The trimmed sd of 0, 1, …, 19: one sample cut at each end (n/20), the sd of the 18
    /// consecutive integers 1–18 (variance 18·19/12 = 28.5) over 0.7893; below 20 samples
    /// the plain sd (0–9: variance 10·11/12 = 9.1667).
    #[test]
    fn the_trimmed_sd_by_hand() {
        let mut v: Vec<f64> = (0..20).map(f64::from).collect();
        assert!((trimmed_sd(&mut v) - 28.5f64.sqrt() / 0.7893).abs() < 1e-12);
        let mut w: Vec<f64> = (0..10).map(f64::from).collect();
        assert!((trimmed_sd(&mut w) - (110.0f64 / 12.0).sqrt()).abs() < 1e-12);
    }

    /// A normal censored at T = 1 N with half the samples zero: σ = T / Φ⁻¹(0.75) =
    /// 1 / 0.674 490 = 1.482 602 (A&S 26.2.23 within 4.5e-4 of the quantile); no threshold
    /// (every flight sample zero) is unknown.
    #[test]
    fn the_censored_sd_by_hand() {
        let z = |threshold_n| ZeroThreshold {
            threshold_n,
            zero_share: 0.5,
            flight_samples: 100,
        };
        let (sd, source) = censored_sd(&z(Some(1.0)));
        assert_eq!(source, NoiseSource::Censored);
        assert!((1.0 / sd - 0.674_490).abs() < 4.5e-4, "{sd}");
        assert_eq!(censored_sd(&z(None)), (0.0, NoiseSource::Unknown));
    }

    /// Each input check and its words: unequal lengths, fewer than 10 samples, the first
    /// value that is not finite (counted through the times, then the forces), time that
    /// does not increase.
    #[test]
    fn each_input_check_by_hand() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let f = vec![0.0; 10];
        let problem = |time: &[f64], fy: &[f64]| match check_input(time, fy) {
            Err(ContactError::InvalidInput { problem }) => problem,
            other => panic!("{other:?}"),
        };
        assert_eq!(problem(&t[..3], &f[..2]), "3 times but 2 forces");
        assert_eq!(
            problem(&t[..9], &f[..9]),
            "only 9 samples (at least 10 needed)"
        );
        let mut bad = f.clone();
        bad[2] = f64::NAN;
        assert_eq!(problem(&t, &bad), "value 12 is not finite");
        let mut back = t.clone();
        back[5] = 4.0;
        assert_eq!(problem(&back, &f), "time does not increase after sample 4");
        assert_eq!(check_input(&t, &f), Ok(()));
    }

    /// Each option's range at its edges: 0 is allowed where the docs say ≥ 0, refused
    /// where they say > 0; on must exceed off; contacts count from 1; the baseline must
    /// be finite.
    #[test]
    fn each_option_check_at_its_edges() {
        let ok = ContactOptions::default();
        let refused = |o: ContactOptions| match check_options(&o) {
            Err(ContactError::InvalidOptions { problem }) => problem,
            other => panic!("{o:?}: {other:?}"),
        };
        let with = |f: &dyn Fn(&mut ContactOptions)| {
            let mut o = ok.clone();
            f(&mut o);
            o
        };
        for edge in [
            with(&|o| o.min_contact_s = 0.0),
            with(&|o| o.min_flight_s = 0.0),
            with(&|o| o.off_noise_sds = 0.0),
            with(&|o| o.min_peak_bw = 0.0),
            with(&|o| o.baseline_n = Some(-5.0)),
            with(&|o| o.which = Some(1)),
        ] {
            assert_eq!(check_options(&edge), Ok(()), "{edge:?}");
        }
        type Change<'a> = &'a dyn Fn(&mut ContactOptions);
        let cases: [(Change, &str); 11] = [
            (&|o| o.min_contact_s = -1e-9, "min_contact_s"),
            (&|o| o.min_contact_s = f64::INFINITY, "min_contact_s"),
            (&|o| o.min_flight_s = -1e-9, "min_flight_s"),
            (&|o| o.min_flight_s = f64::NAN, "min_flight_s"),
            (&|o| o.floor_n = 0.0, "floor_n"),
            (&|o| o.floor_n = f64::INFINITY, "floor_n"),
            (&|o| o.off_noise_sds = -1e-9, "off_noise_sds"),
            (
                &|o| o.on_noise_sds = o.off_noise_sds,
                "off_noise_sds < on_noise_sds",
            ),
            (
                &|o| o.on_noise_sds = f64::INFINITY,
                "off_noise_sds < on_noise_sds",
            ),
            (&|o| o.min_peak_bw = -1e-9, "min_peak_bw"),
            (&|o| o.baseline_n = Some(f64::NAN), "baseline_n"),
        ];
        for (change, words) in cases {
            let problem = refused(with(change));
            assert!(problem.contains(words), "{problem}");
        }
        assert_eq!(
            refused(with(&|o| o.which = Some(0))),
            "contacts are counted from 1"
        );
        assert!(refused(with(&|o| o.min_peak_bw = f64::INFINITY)).contains("min_peak_bw"));
    }

    #[test]
    fn each_noise_source_has_its_own_name() {
        assert_eq!(NoiseSource::Flight.name(), "flight");
        assert_eq!(NoiseSource::Censored.name(), "censored");
        assert_eq!(NoiseSource::Unknown.name(), "unknown");
    }

    #[test]
    fn the_standard_deviation_has_n_minus_1_by_hand() {
        // 1, 2, 3, 4: mean 2.5, squares 2.25 + 0.25 + 0.25 + 2.25 = 5,
        // 5 / 3 = 1.666 667, √ = 1.290 994; shifted by 100, the same.
        assert!((std_dev(&[1.0, 2.0, 3.0, 4.0]) - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!((std_dev(&[101.0, 102.0, 103.0, 104.0]) - 1.290_994).abs() < 1e-6);
        // Two samples are enough: 1 and 3, squares 1 + 1 = 2, 2 / 1, √2; one is not.
        assert!((std_dev(&[1.0, 3.0]) - 2.0f64.sqrt()).abs() < 1e-15);
        assert_eq!(std_dev(&[7.0]), 0.0);
    }
    use std::f64::consts::PI;

    /// SplitMix64 (Steele, Lea & Flood 2014), a small seeded generator for test noise.
    struct Rng(u64);
    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn uniform(&mut self) -> f64 {
            ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        /// Standard normal by Box–Muller.
        fn normal(&mut self) -> f64 {
            (-2.0 * self.uniform().ln()).sqrt() * (2.0 * PI * self.uniform()).cos()
        }
    }

    /// Half-sine contacts (touch-down, duration, peak) at `rate`, over `total` seconds.
    fn signal(rate: f64, total: f64, contacts: &[(f64, f64, f64)]) -> (Vec<f64>, Vec<f64>) {
        let n = (total * rate).round() as usize;
        let time: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
        let fy = time
            .iter()
            .map(|&t| {
                contacts
                    .iter()
                    .map(|&(td, tc, peak)| {
                        if t >= td && t <= td + tc {
                            peak * (PI * (t - td) / tc).sin()
                        } else {
                            0.0
                        }
                    })
                    .sum()
            })
            .collect();
        (time, fy)
    }

    fn add_noise(fy: &mut [f64], sd: f64, offset: f64, seed: u64) {
        let mut rng = Rng(seed);
        for f in fy {
            *f += offset + sd * rng.normal();
        }
    }

    /// Where a half sine (td, tc, peak) rises through / falls through `level` (analytic).
    fn sine_crossings(td: f64, tc: f64, peak: f64, level: f64) -> (f64, f64) {
        let tau = tc / PI * (level / peak).asin();
        (td + tau, td + tc - tau)
    }

    #[test]
    fn noise_free_contact_matches_the_analytic_crossing() {
        let (td, tc, peak) = (0.1, 0.15, 2000.0);
        let (time, fy) = signal(1000.0, 0.4, &[(td, tc, peak)]);
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert_eq!(c.baseline_n, 0.0);
        assert_eq!(c.noise_sd_n, 0.0);
        assert_eq!((c.threshold_on_n, c.threshold_off_n), (20.0, 10.0));
        let (a, b) = sine_crossings(td, tc, peak, 10.0);
        // Linear interpolation of a sine near its zero: error ≪ 1 µs.
        assert!((c.touchdown_s - a).abs() < 1e-6, "{} vs {a}", c.touchdown_s);
        assert!((c.takeoff_s - b).abs() < 1e-6, "{} vs {b}", c.takeoff_s);
        assert_eq!(c.i_touchdown, 101);
        assert_eq!(c.i_takeoff, 249);
    }

    #[test]
    fn noisy_contact_with_offset_baseline() {
        let (td, tc, peak) = (0.2, 0.12, 2500.0);
        for (seed, rate) in [(1u64, 300.0), (2, 1000.0), (3, 2000.0)] {
            let (time, mut fy) = signal(rate, 0.5, &[(td, tc, peak)]);
            add_noise(&mut fy, 5.0, 23.5, seed);
            let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
            assert!((c.baseline_n - 23.5).abs() < 1.5, "{c}");
            assert!((c.noise_sd_n - 5.0).abs() < 1.0, "{c}");
            assert!((c.threshold_on_n - (c.baseline_n + 5.0 * c.noise_sd_n)).abs() < 1e-9);
            let (a, b) = sine_crossings(td, tc, peak, c.threshold_off_n - 23.5);
            // Noise of 5 N on a slope of 2500π/0.12 N/s ≈ 65 N/ms moves a crossing by
            // about 0.1 ms; allow 0.5 ms.
            assert!((c.touchdown_s - a).abs() < 5e-4, "rate {rate}: {c} vs {a}");
            assert!((c.takeoff_s - b).abs() < 5e-4, "rate {rate}: {c} vs {b}");
        }
    }

    #[test]
    fn zero_thresholded_recording_uses_the_floor() {
        // As in the Dorn et al. (2012) C3D files: exactly 0 N outside contact, and a step
        // to 165 N at touch-down.
        let mut fy = vec![0.0; 400];
        for (i, f) in fy.iter_mut().enumerate().take(300).skip(120) {
            *f = 165.0 + 2000.0 * (PI * (i - 120) as f64 / 180.0).sin();
        }
        let time: Vec<f64> = (0..400).map(|i| i as f64 / 1500.0).collect();
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert_eq!(c.noise_sd_n, 0.0);
        // Every flight sample is zero: the threshold and the noise cannot be measured.
        assert_eq!(c.noise_source, NoiseSource::Unknown);
        let z = c.zero_threshold.unwrap();
        assert_eq!((z.threshold_n, z.zero_share), (None, 1.0));
        assert_eq!(c.threshold_on_n, 20.0);
        assert_eq!(c.i_touchdown, 120);
        assert_eq!(c.i_takeoff, 299);
        // The step is crossed at 10/165 of the interval before sample 120.
        assert!((c.touchdown_s - (119.0 + 10.0 / 165.0) / 1500.0).abs() < 1e-12);
    }

    #[test]
    fn a_dropped_sample_does_not_split_a_contact_and_spikes_are_ignored() {
        let (time, mut fy) = signal(300.0, 0.6, &[(0.15, 0.25, 1800.0)]);
        fy[60] = 0.0; // a dropout inside the stance
        fy[10] = 300.0; // a one-sample spike in flight
        fy[170] = 250.0;
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert!((c.contact_time_s() - 0.25).abs() < 0.004, "{c}");
    }

    #[test]
    fn two_contacts_need_a_choice() {
        let (time, mut fy) = signal(1000.0, 1.4, &[(0.412, 0.133, 2000.0), (1.02, 0.13, 2100.0)]);
        add_noise(&mut fy, 3.0, 0.0, 7);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            matches!(err, ContactError::MultipleContacts { ref contacts } if contacts.len() == 2)
        );
        assert_eq!(
            err.to_string(),
            "2 contacts found, at 0.412–0.545 s and 1.020–1.150 s; cut the file to one contact or choose one by its number (1 to 2)"
        );
        let second = ContactOptions {
            which: Some(2),
            ..Default::default()
        };
        let c = detect_contact(&time, &fy, &second).unwrap();
        assert!((c.touchdown_s - 1.02).abs() < 1e-3, "{c}");
        let third = ContactOptions {
            which: Some(3),
            ..Default::default()
        };
        let err = detect_contact(&time, &fy, &third).unwrap_err();
        assert_eq!(
            err.to_string(),
            "contact 3 was asked for but only 2 contacts were found, at 0.412–0.545 s and 1.020–1.150 s; choose a contact from 1 to 2"
        );
    }

    #[test]
    fn contact_cut_by_the_recording() {
        let (time, fy) = signal(1000.0, 0.3, &[(-0.05, 0.2, 2000.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            matches!(err, ContactError::CutOff { at_start: true, .. }),
            "{err}"
        );
        assert!(err
            .to_string()
            .starts_with("the contact is cut off by the start of the recording"));
        let (time, fy) = signal(1000.0, 0.3, &[(0.2, 0.2, 2000.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            matches!(
                err,
                ContactError::CutOff {
                    at_start: false,
                    ..
                }
            ),
            "{err}"
        );
        // A complete contact next to a cut one is used.
        let (time, fy) = signal(1000.0, 0.6, &[(-0.05, 0.15, 2000.0), (0.3, 0.15, 2000.0)]);
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert!((c.touchdown_s - 0.3).abs() < 1e-3);
    }

    /// A contact cut by the end of a record whose unloaded plate reads 300 N (no noise):
    /// the error gives the off-threshold as the baseline plus the floor's half, 310 N, at
    /// the last sample's time.
    #[test]
    fn a_cut_contact_names_its_threshold_above_the_baseline() {
        let (time, mut fy) = signal(1000.0, 0.3, &[(0.2, 0.2, 2000.0)]);
        fy.iter_mut().for_each(|f| *f += 300.0);
        match detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err() {
            ContactError::CutOff {
                at_start: false,
                time_s,
                threshold_off_n,
            } => {
                assert_eq!(time_s, time[time.len() - 1]);
                assert!((threshold_off_n - 310.0).abs() < 1e-9, "{threshold_off_n}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// The first guess of a drifting baseline by hand: 2 s at 100 Hz of 500 + 10 t N, in
    /// blocks of 50 samples, each anchored at its middle time by its lowest 5-sample
    /// median (the block's first, at sample start + 2): (0.245 s, 500.2 N), (0.745 s,
    /// 505.2 N), … At 0.99 s, 505.2 + 10 × 0.245 = 507.65 N. A block of 2000 N (a stance,
    /// more than 200 N above the lowest 500 N) is no anchor: the line runs from the
    /// block before it to the one after.
    #[test]
    fn the_block_baseline_by_hand() {
        let time: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
        let mut fy: Vec<f64> = time.iter().map(|t| 500.0 + 10.0 * t).collect();
        let b = block_baseline(&time, &fy, 5, 500.0, 200.0);
        assert!((b[99] - 507.65).abs() < 1e-9, "{}", b[99]);
        assert!((b[0] - 500.2).abs() < 1e-9, "{}", b[0]);
        fy[100..150].fill(2000.0);
        let b = block_baseline(&time, &fy, 5, 500.0, 200.0);
        // From (0.745, 505.2) to (1.745, 515.2): at 1.25 s, 505.2 + 10 × 0.505.
        assert!((b[125] - 510.25).abs() < 1e-9, "{}", b[125]);
    }

    #[test]
    fn flight_only_has_no_contact() {
        let (time, mut fy) = signal(1000.0, 0.5, &[]);
        add_noise(&mut fy, 4.0, 0.0, 11);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(matches!(err, ContactError::NoContact { .. }), "{err}");
        assert!(
            err.to_string()
                .starts_with("no contact found: the vertical force peaks at"),
            "{err}"
        );
    }

    #[test]
    fn invalid_input_and_options() {
        let t: Vec<f64> = (0..20).map(|i| i as f64).collect();
        assert!(matches!(
            detect_contact(&t, &t[..19], &ContactOptions::default()),
            Err(ContactError::InvalidInput { .. })
        ));
        assert!(matches!(
            detect_contact(&t[..5], &t[..5], &ContactOptions::default()),
            Err(ContactError::InvalidInput { .. })
        ));
        let mut f = t.clone();
        f[3] = f64::NAN;
        assert!(matches!(
            detect_contact(&t, &f, &ContactOptions::default()),
            Err(ContactError::InvalidInput { .. })
        ));
        let bad = ContactOptions {
            on_noise_sds: 2.0,
            ..Default::default()
        };
        assert!(matches!(
            detect_contact(&t, &t, &bad),
            Err(ContactError::InvalidOptions { .. })
        ));
        let bad = ContactOptions {
            which: Some(0),
            ..Default::default()
        };
        assert!(matches!(
            detect_contact(&t, &t, &bad),
            Err(ContactError::InvalidOptions { .. })
        ));
    }

    /// AR(1) noise of standard deviation `sd` and lag-1 autocorrelation `phi`, seeded.
    fn ar1(n: usize, sd: f64, phi: f64, seed: u64) -> Vec<f64> {
        let mut rng = Rng(seed);
        let innovation = sd * (1.0 - phi * phi).sqrt();
        let mut x = sd * rng.normal();
        (0..n)
            .map(|_| {
                let v = x;
                x = phi * x + innovation * rng.normal();
                v
            })
            .collect()
    }

    /// 75 kg: the body weight of the realistic fixtures, N.
    const BW: f64 = 75.0 * 9.80665;

    #[test]
    fn the_baseline_follows_drift_under_coloured_noise() {
        // 1 kHz, 3 s; a contact near the end, so a constant baseline (the median of the
        // flight, at about 1.3 s) would sit 2% BW/s × 1.3 s = 19 N below the plate there.
        // AR(1) noise of 1.5% BW (11.0 N) with lag-1 0.9, ten times the fixtures'
        // correlation time.
        let (td, tc, peak) = (2.6, 0.15, 2000.0);
        for (seed, drift_bw_s) in [(21u64, 0.003), (22, 0.02), (23, -0.02)] {
            let (time, mut fy) = signal(1000.0, 3.0, &[(td, tc, peak)]);
            let noise = ar1(fy.len(), 0.015 * BW, 0.9, seed);
            for (i, f) in fy.iter_mut().enumerate() {
                *f += 5.0 + drift_bw_s * BW * time[i] + noise[i];
            }
            let c = detect_contact(&time, &fy, &ContactOptions::default())
                .unwrap_or_else(|e| panic!("{drift_bw_s}: {e}"));
            let truth = 5.0 + drift_bw_s * BW * td;
            // The flight stretch before the contact is 2.6 s long: its median sits at its
            // middle (1.3 s); the straight line to the 0.24 s after it passes within a few
            // newtons of the plate at 2.6 s. The drift over the record is
            // |drift| × BW × 3 s less the margins.
            assert!(
                (c.baseline_n - truth).abs() < 4.0,
                "{drift_bw_s}: {c} vs {truth}"
            );
            let drift = drift_bw_s.abs() * BW * 3.0;
            // The anchors are medians of 0.5 s of noise with lag-1 0.9 (about 26
            // independent samples each: ±2.7 N), so their range exceeds the drift by up to
            // twice that: allow 8 N.
            assert!(
                (c.baseline_drift_n - drift).abs() < 0.15 * drift + 8.0,
                "{drift_bw_s}: drift {} vs {drift}",
                c.baseline_drift_n
            );
            // The noise about the moving baseline: 11.0 N within 15%, not inflated by the
            // drift (a constant baseline would add 44/√12 = 13 N in quadrature at 2% BW/s).
            assert!(
                (c.noise_sd_n / (0.015 * BW) - 1.0).abs() < 0.15,
                "{drift_bw_s}: {c}"
            );
            assert_eq!(c.noise_source, NoiseSource::Flight);
            assert!(c.zero_threshold.is_none());
            // The crossings where the half sine crosses the off-threshold above the plate.
            let (a, b) = sine_crossings(td, tc, peak, c.threshold_off_n - c.baseline_n);
            assert!((c.touchdown_s - a).abs() < 1e-3, "{drift_bw_s}: {c} vs {a}");
            assert!((c.takeoff_s - b).abs() < 1e-3, "{drift_bw_s}: {c} vs {b}");
        }
    }

    #[test]
    fn a_stretch_below_a_fifth_of_body_weight_is_not_a_contact() {
        // A real stance and, 0.5 s before it, an 80 ms bump of 0.15 BW (110 N: a foot
        // brushing the plate, or a slow excursion of the drift): above the thresholds, so
        // without the body weight it is a second contact.
        let (time, mut fy) = signal(
            1000.0,
            1.2,
            &[(0.15, 0.08, 0.15 * BW), (0.65, 0.15, 2000.0)],
        );
        let noise = ar1(fy.len(), 0.015 * BW, 0.2, 31);
        for (f, n) in fy.iter_mut().zip(&noise) {
            *f += n;
        }
        let o = ContactOptions::default();
        let err = detect_contact(&time, &fy, &o).unwrap_err();
        assert!(
            matches!(err, ContactError::MultipleContacts { ref contacts } if contacts.len() == 2),
            "{err}"
        );
        // With the body weight, the bump is dropped: one contact, which is contact 1.
        let c = detect_contact_with_weight(&time, &fy, &o, Some(BW)).unwrap();
        assert!((c.touchdown_s - 0.65).abs() < 2e-3, "{c}");
        assert_eq!(c.contacts_in_record, 1);
        let first = ContactOptions {
            which: Some(1),
            ..Default::default()
        };
        let c1 = detect_contact_with_weight(&time, &fy, &first, Some(BW)).unwrap();
        assert_eq!(c1, c);
        // At the rule's edge: a bump of 0.21 BW is a contact.
        let (time, fy) = signal(
            1000.0,
            1.2,
            &[(0.15, 0.08, 0.21 * BW), (0.65, 0.15, 2000.0)],
        );
        assert!(matches!(
            detect_contact_with_weight(&time, &fy, &o, Some(BW)),
            Err(ContactError::MultipleContacts { .. })
        ));
        // An unusable weight (not a number, infinite, not positive) applies
        // no rule: both stretches stay contacts.
        for w in [f64::NAN, f64::INFINITY, 0.0, -BW] {
            assert!(
                matches!(
                    detect_contact_with_weight(&time, &fy, &o, Some(w)),
                    Err(ContactError::MultipleContacts { ref contacts }) if contacts.len() == 2
                ),
                "{w}"
            );
        }
    }

    #[test]
    fn a_zero_thresholded_plate_gets_the_noise_of_a_censored_normal() {
        // White noise of 10 N zeroed below 15 N, as the Fukuchi files are: the share of
        // zeros is 2Φ(1.5) − 1 = 0.866, and σ = 15 / Φ⁻¹((1 + 0.866)/2) = 10 N.
        let (td, tc, peak) = (0.4, 0.2, 1800.0);
        let (time, mut fy) = signal(1000.0, 1.0, &[(td, tc, peak)]);
        add_noise(&mut fy, 10.0, 0.0, 41);
        for f in &mut fy {
            if f.abs() < 15.0 {
                *f = -0.0;
            }
        }
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        let z = c.zero_threshold.expect("zero-thresholded");
        let t = z.threshold_n.unwrap();
        assert!((15.0..15.5).contains(&t), "threshold {t}");
        // About 780 flight samples: the share within 3 binomial SDs (0.012 each).
        assert!((z.zero_share - 0.866).abs() < 0.04, "{z:?}");
        assert_eq!(c.noise_source, NoiseSource::Censored);
        assert!((c.noise_sd_n / 10.0 - 1.0).abs() < 0.12, "{c}");
        assert_eq!(c.baseline_n, 0.0);
        // The quantile itself: Φ⁻¹(0.975) = 1.95996 (A&S 26.2.23 within 4.5e-4).
        assert!((normal_quantile(0.975) - 1.959964).abs() < 4.5e-4);
        assert!((normal_quantile(0.933) - 1.4985).abs() < 1e-3);
    }

    #[test]
    fn a_given_baseline_uses_a_contact_cut_by_the_record() {
        // The record starts 10 ms after touch-down and the plate reads 0 N unloaded.
        let (time, fy) = signal(1000.0, 0.3, &[(-0.01, 0.15, 2000.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            matches!(err, ContactError::CutOff { at_start: true, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("give its baseline (0 N)"), "{err}");
        let zeroed = ContactOptions {
            baseline_n: Some(0.0),
            ..Default::default()
        };
        let c = detect_contact(&time, &fy, &zeroed).unwrap();
        assert!(c.cut_at_start && !c.cut_at_end, "{c}");
        assert_eq!((c.i_touchdown, c.touchdown_s), (0, 0.0));
        // The take-off where the half sine falls through 10 N: 0.14 − 0.15·asin(10/2000)/π.
        let (_, b) = sine_crossings(-0.01, 0.15, 2000.0, 10.0);
        assert!((c.takeoff_s - b).abs() < 1e-6, "{c} vs {b}");
        assert_eq!(c.baseline_n, 0.0);
        // Cut at the end, and a baseline other than 0.
        let (time, mut fy) = signal(1000.0, 0.3, &[(0.2, 0.15, 2000.0)]);
        for f in &mut fy {
            *f += 40.0;
        }
        let c = detect_contact(
            &time,
            &fy,
            &ContactOptions {
                baseline_n: Some(40.0),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(c.cut_at_end && !c.cut_at_start, "{c}");
        assert_eq!(c.takeoff_s, time[time.len() - 1]);
        assert_eq!((c.baseline_n, c.threshold_off_n), (40.0, 50.0));
        // A complete contact beside a cut one is still the one used.
        let (time, fy) = signal(1000.0, 0.6, &[(-0.05, 0.15, 2000.0), (0.3, 0.15, 2000.0)]);
        let c = detect_contact(&time, &fy, &zeroed).unwrap();
        assert!(!c.cut_at_start && (c.touchdown_s - 0.3).abs() < 1e-3, "{c}");
    }

    #[test]
    fn the_window_is_the_neighbourhood_of_the_chosen_contact() {
        // Three stances at 300 Hz (margin 3 samples); the second is chosen.
        let contacts = [
            (0.1, 0.25, 1800.0),
            (0.6, 0.25, 1800.0),
            (1.1, 0.25, 1800.0),
        ];
        let (time, mut fy) = signal(300.0, 1.5, &contacts);
        add_noise(&mut fy, 3.0, 0.0, 51);
        let all = |which| {
            detect_contact(
                &time,
                &fy,
                &ContactOptions {
                    which: Some(which),
                    ..Default::default()
                },
            )
            .unwrap()
        };
        let (c1, c2, c3) = (all(1), all(2), all(3));
        assert_eq!(c2.window, c1.i_takeoff + 4..c3.i_touchdown - 3);
        assert_eq!(c1.window, 0..c2.i_touchdown - 3);
        assert_eq!(c3.window, c2.i_takeoff + 4..time.len());
        assert_eq!(c2.contacts_in_record, 3);
        // One contact: the whole record.
        let (time, fy) = signal(300.0, 0.5, &[(0.1, 0.25, 1800.0)]);
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert_eq!(c.window, 0..time.len());
    }

    #[test]
    fn a_negative_force_without_a_contact_is_named_the_force_on_the_plate() {
        let (time, fy) = signal(1000.0, 0.4, &[(0.1, 0.15, -2000.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        let text = err.to_string();
        assert!(
            matches!(err, ContactError::Downwards { lowest_n, .. } if lowest_n == -2000.0),
            "{text}"
        );
        assert!(text.contains("falls to -2000.0 N"), "{text}");
        assert!(text.contains("negate fy_N (multiply it by -1)"), "{text}");
        assert!(!text.contains("newtons"), "{text}");
        // With the body weight the rule's least fall is 0.2 BW: a -100 N contact of a 75 kg
        // athlete (0.14 BW) is not called downwards.
        let (time, fy) = signal(1000.0, 0.4, &[(0.1, 0.15, -100.0)]);
        let o = ContactOptions::default();
        let err = detect_contact_with_weight(&time, &fy, &o, Some(BW)).unwrap_err();
        assert!(!matches!(err, ContactError::Downwards { .. }), "{err}");
        // Noise alone: no such clause.
        let (time, mut fy) = signal(1000.0, 0.4, &[]);
        add_noise(&mut fy, 4.0, 0.0, 61);
        let text = detect_contact(&time, &fy, &ContactOptions::default())
            .unwrap_err()
            .to_string();
        assert!(!text.contains("falls to"), "{text}");
    }

    #[test]
    fn a_record_that_starts_late_gives_the_same_contact_shifted() {
        // Recordings rarely start at t = 0 (a C3D's first frame, a cut
        // export). Moving the time axis by 3.7 s must move touch-down and
        // take-off by 3.7 s and change nothing else: the sample interval is
        // the span over the count, not the last time over it.
        let (time, mut fy) = signal(1000.0, 0.4, &[(0.1, 0.15, 2000.0)]);
        add_noise(&mut fy, 3.0, 12.0, 7);
        let late: Vec<f64> = time.iter().map(|t| t + 3.7).collect();
        let opts = ContactOptions::default();
        let a = detect_contact(&time, &fy, &opts).unwrap();
        let b = detect_contact(&late, &fy, &opts).unwrap();
        assert!((b.touchdown_s - a.touchdown_s - 3.7).abs() < 1e-9);
        assert!((b.takeoff_s - a.takeoff_s - 3.7).abs() < 1e-9);
        assert_eq!((a.i_touchdown, a.i_takeoff), (b.i_touchdown, b.i_takeoff));
        assert_eq!(a.noise_sd_n, b.noise_sd_n);
        assert!((a.baseline_n - b.baseline_n).abs() < 1e-9);
        assert!((b.contact_time_s() - a.contact_time_s()).abs() < 1e-9);
    }

    #[test]
    fn a_plate_is_zero_thresholded_from_three_zeros_and_a_tenth_of_the_flight() {
        // The rule (zero_threshold): at least 3 exact zeros among the flight
        // samples and at least ZERO_SHARE_MIN (10%) of them.
        let flight = |zeros: usize, n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| if i < zeros { 0.0 } else { 4.0 + (i % 5) as f64 })
                .collect()
        };
        let idx = |n: usize| (0..n).collect::<Vec<_>>();
        // 3 of 30: exactly 10%, zeroed; the threshold is the least non-zero.
        let z = zero_threshold(&flight(3, 30), &idx(30)).unwrap();
        assert_eq!(z.zero_share, 0.1);
        assert_eq!(z.threshold_n, Some(4.0));
        assert_eq!(z.flight_samples, 30);
        // 3 of 31: below 10%; 2 of 10: too few zeros, whatever their share.
        assert!(zero_threshold(&flight(3, 31), &idx(31)).is_none());
        assert!(zero_threshold(&flight(2, 10), &idx(10)).is_none());
        // 4 of 40: 10% again, zeroed; 4 of 41 not.
        assert!(zero_threshold(&flight(4, 40), &idx(40)).is_some());
        assert!(zero_threshold(&flight(4, 41), &idx(41)).is_none());
        // Only the flight samples named count.
        let fy = flight(3, 30);
        assert!(zero_threshold(&fy, &(3..30).collect::<Vec<_>>()).is_none());
    }

    #[test]
    fn with_too_little_flight_the_noise_comes_from_the_quietest_window_unless_the_baseline_is_given(
    ) {
        // Fewer than 10 flight samples beyond the 10 ms margins: the noise is
        // the quietest window's (pass 1), still a flight estimate; with a
        // given baseline there is no flight to measure it: unknown.
        let (time, mut fy) = signal(1000.0, 0.175, &[(0.012, 0.15, 2000.0)]);
        add_noise(&mut fy, 2.0, 0.0, 11);
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert_eq!(c.noise_source, NoiseSource::Flight, "{c:?}");
        assert!(c.noise_sd_n > 0.5 && c.noise_sd_n < 5.0, "{}", c.noise_sd_n);
        let given = ContactOptions {
            baseline_n: Some(0.0),
            ..ContactOptions::default()
        };
        let c = detect_contact(&time, &fy, &given).unwrap();
        assert_eq!(c.noise_source, NoiseSource::Unknown, "{c:?}");
        assert_eq!(c.noise_sd_n, 0.0);
    }

    #[test]
    fn the_median_of_an_even_count_is_the_mean_of_the_middle_two() {
        // By hand: sorted 1, 2, 4, 9, 10, 30 → (4 + 9)/2; odd counts the middle one.
        assert_eq!(median(&mut [30.0, 1.0, 9.0, 4.0, 10.0, 2.0]), 6.5);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [5.0, 1.0]), 3.0);
    }

    /// A trapezoid at 1 kHz over 0.5 s on a constant offset: 3 N/ms up
    /// from 0.1 s to 300 N at 0.2 s, flat to 0.3 s, down to 0 by 0.4 s.
    fn trapezoid(offset: f64) -> (Vec<f64>, Vec<f64>) {
        let time: Vec<f64> = (0..500).map(|i| i as f64 / 1000.0).collect();
        let fy = time
            .iter()
            .map(|&t| {
                let f = if t < 0.1 {
                    0.0
                } else if t < 0.2 {
                    3000.0 * (t - 0.1)
                } else if t < 0.3 {
                    300.0
                } else if t < 0.4 {
                    300.0 - 3000.0 * (t - 0.3)
                } else {
                    0.0
                };
                offset + f
            })
            .collect();
        (time, fy)
    }

    #[test]
    fn the_crossings_of_a_linear_ramp_are_exact() {
        // Source: analytic. Noise-free flight: the thresholds are the floor,
        // 20 N on and 10 N off above the baseline (here the 7 N offset); a
        // contact found by the first is timed where the force crosses the
        // second. A straight line is its own interpolant, so touch-down is
        // where 3000 (t − 0.1) = 10, t = 0.103 333 s, and take-off where
        // 300 − 3000 (t − 0.3) = 10, t = 0.396 667 s; the samples either
        // side are not on the baseline (9 and 12 N, 12 and 9 N above it).
        let (time, fy) = trapezoid(7.0);
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert!((c.baseline_n - 7.0).abs() < 1e-9, "{}", c.baseline_n);
        // (The thresholds are reported as forces: baseline + floor.)
        assert_eq!((c.threshold_on_n, c.threshold_off_n), (27.0, 17.0));
        assert!(
            (c.touchdown_s - (0.1 + 10.0 / 3000.0)).abs() < 1e-9,
            "{}",
            c.touchdown_s
        );
        assert!(
            (c.takeoff_s - (0.3 + 290.0 / 3000.0)).abs() < 1e-9,
            "{}",
            c.takeoff_s
        );
    }

    #[test]
    fn a_loaded_stretch_shorter_than_the_minimum_contact_is_not_a_contact() {
        // A 20 ms bump of 1500 N in the flight before a stance (a foot
        // brushing the plate): shorter than min_contact_s (30 ms), so the
        // record has one contact; 40 ms would be a second.
        let bump = |tc: f64| {
            let (time, fy) = signal(1000.0, 0.6, &[(0.05, tc, 1500.0), (0.3, 0.15, 2000.0)]);
            detect_contact(&time, &fy, &ContactOptions::default())
        };
        let c = bump(0.020).unwrap();
        assert_eq!(c.contacts_in_record, 1);
        assert!((c.touchdown_s - 0.3).abs() < 1e-3, "{}", c.touchdown_s);
        let two = bump(0.040);
        assert!(
            two.is_err() || two.as_ref().unwrap().contacts_in_record == 2,
            "{two:?}"
        );
    }

    #[test]
    fn with_too_little_flight_the_noise_is_the_sd_of_the_quietest_10_ms() {
        // 1 kHz: 12 flight samples, a 150-sample half-sine stance, 13 flight samples at
        // 1 N. Beyond the 10-sample margins only 5 flight samples remain (fewer than 10),
        // so the noise is pass 1's: the SD of the 10 ms window (10 samples) with the lowest
        // median, samples 0..10 = 0, 0, 0, 0, 0, 2, −2, 2, −2, 2 (median 0).
        // By hand: mean 0.2, Σx² = 20, Σ(x − 0.2)² = 20 − 10 × 0.04 = 19.6, SD
        // √(19.6 / 9) = 1.4757 N. (A 5-sample window would be samples 0..5, SD 0.)
        let mut fy = vec![
            0.0, 0.0, 0.0, 0.0, 0.0, 2.0, -2.0, 2.0, -2.0, 2.0, -2.0, 2.0,
        ];
        fy.extend((0..150).map(|k| 2000.0 * (PI * (k as f64 + 0.5) / 150.0).sin()));
        fy.extend([1.0; 13]);
        let time: Vec<f64> = (0..fy.len()).map(|i| i as f64 / 1000.0).collect();
        let c = detect_contact(&time, &fy, &ContactOptions::default()).unwrap();
        assert_eq!((c.i_touchdown, c.i_takeoff), (12, 161));
        assert_eq!(c.noise_source, NoiseSource::Flight, "{c:?}");
        let by_hand = (19.6f64 / 9.0).sqrt();
        assert!(
            (c.noise_sd_n - by_hand).abs() < 1e-9,
            "noise {} N, expected the 10-sample window's SD {by_hand} N",
            c.noise_sd_n
        );
    }

    #[test]
    fn no_contact_reports_the_on_threshold_as_baseline_plus_floor() {
        // By hand: a noise-free plate at 5 N with a single-sample spike of 50 N (dropped as
        // a spike): baseline 5 N, noise 0, so the on-threshold is 5 + max(20, 5 × 0) = 25 N.
        let time: Vec<f64> = (0..100).map(|i| i as f64 / 1000.0).collect();
        let mut fy = vec![5.0; 100];
        fy[40] = 50.0;
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        let ContactError::NoContact {
            peak_n,
            threshold_on_n,
            baseline_n,
            noise_sd_n,
            ..
        } = err
        else {
            panic!("expected NoContact, got {err}")
        };
        assert_eq!((peak_n, baseline_n, noise_sd_n), (50.0, 5.0, 0.0));
        assert_eq!(
            threshold_on_n, 25.0,
            "the on-threshold is the baseline (5 N) plus the floor (20 N)"
        );
        assert!(
            err.to_string()
                .contains("never stays above the threshold 25.0 N (baseline 5.0 N"),
            "{err}"
        );
    }

    #[test]
    fn a_record_shorter_than_two_blocks_has_the_lowest_window_as_its_first_baseline() {
        // 0.6 s at 1 kHz: blocks of 0.5 s = 500 samples, and 600 < 2 × 500, so the first
        // guess is constant, `lowest` (here 0 N), though the last 100 samples read 30 N
        // (in blocks they would give a second anchor at 30 N).
        let time: Vec<f64> = (0..600).map(|i| i as f64 / 1000.0).collect();
        let fy: Vec<f64> = (0..600).map(|i| if i < 500 { 0.0 } else { 30.0 }).collect();
        let b = block_baseline(&time, &fy, 10, 0.0, 200.0);
        assert_eq!(b.len(), 600);
        assert!(
            b.iter().all(|&v| v == 0.0),
            "a record shorter than two blocks has a constant first baseline: {:?} at the end",
            &b[590..]
        );
    }

    #[test]
    fn a_block_far_above_the_lowest_is_skipped_in_the_first_baseline() {
        // 1.5 s at 1 kHz, three blocks of 500 samples: flight at 10 N, standing at 700 N,
        // flight at 20 N. Lowest 10 N, cap 200 N: the standing block lies 690 N above the
        // lowest and is skipped, so the guess runs straight from (0.2495 s, 10 N) to
        // (1.2495 s, 20 N). By hand, at sample 749 (0.749 s):
        // 10 + (20 − 10) × (0.749 − 0.2495) / (1.2495 − 0.2495) = 14.995 N; at 0.1 s 10 N.
        let time: Vec<f64> = (0..1500).map(|i| i as f64 / 1000.0).collect();
        let fy: Vec<f64> = (0..1500)
            .map(|i| match i {
                0..=499 => 10.0,
                500..=999 => 700.0,
                _ => 20.0,
            })
            .collect();
        let b = block_baseline(&time, &fy, 10, 10.0, 200.0);
        assert!(
            (b[749] - 14.995).abs() < 1e-9,
            "the baseline under the standing block should be 14.995 N, between the flights: {}",
            b[749]
        );
        assert_eq!(b[100], 10.0, "before the first anchor: its value");
        assert_eq!(b[1400], 20.0, "after the last anchor: its value");
        assert!(
            b.iter().all(|&v| (10.0..=20.0).contains(&v)),
            "no sample of the baseline follows the standing block"
        );
    }

    #[test]
    fn without_a_body_weight_a_fall_of_less_than_ten_floors_is_not_called_downwards() {
        // Rule: without the body weight, a record is called carried downwards only when its
        // median less its lowest sample is at least 10 floors (10 × 20 N = 200 N) and
        // nothing rises a fifth of that fall above the median.
        // Source: by hand: 1 kHz, 0.4 s, one 150 ms half-sine contact of −100 N: 250 of
        // the 400 samples are 0, so the median is 0 N, the lowest −100 N and the peak
        // 0 N; a fall of 100 N < 200 N is no downward contact (a fall of 10 / 20 = 0.5 N
        // would call it one). The same contact at −250 N falls 250 N ≥ 200 N: downwards.
        let (time, fy) = signal(1000.0, 0.4, &[(0.1, 0.15, -100.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            !matches!(err, ContactError::Downwards { .. }),
            "a fall of 100 N is below 10 floors (200 N) and must not be called downwards: {err}"
        );
        let (time, fy) = signal(1000.0, 0.4, &[(0.1, 0.15, -250.0)]);
        let err = detect_contact(&time, &fy, &ContactOptions::default()).unwrap_err();
        assert!(
            matches!(err, ContactError::Downwards { lowest_n, .. } if lowest_n == -250.0),
            "a fall of 250 N is at least 10 floors (200 N): downwards, lowest -250 N: {err}"
        );
    }

    #[test]
    fn a_baseline_of_minus_0_is_reported_as_0() {
        // Rule: the contact's baseline is reported as 0 N, never −0 N ("-0.0 N" in the
        // summary), whatever sign the zero had (a baseline of -0 given as an option, as
        // JSON's -0.0 is read).
        // Source: by hand: −0.0 + 0.0 = +0.0 in IEEE 754 (round to nearest); −0.0 − 0.0
        // would stay −0.0.
        let (time, fy) = signal(1000.0, 0.4, &[(0.1, 0.15, 2000.0)]);
        let given = ContactOptions {
            baseline_n: Some(-0.0),
            ..Default::default()
        };
        let c = detect_contact(&time, &fy, &given).unwrap();
        assert!(
            c.baseline_n == 0.0 && c.baseline_n.is_sign_positive(),
            "the baseline must be reported as +0 N, not {:?}",
            c.baseline_n
        );
        let text = c.to_string();
        assert!(
            text.contains("over a baseline of 0.0 N"),
            "the summary must show a baseline of 0.0 N, not -0.0 N: {text}"
        );
    }

    #[test]
    fn a_flight_stretch_one_sample_longer_than_half_a_second_is_cut_in_two_pieces() {
        // Rule: a flight stretch longer than a piece of round(0.5 s / dt) samples, dt the
        // mean interval span / (n − 1), is cut into pieces, each its own anchor.
        // Source: by hand: 501 samples at 1 kHz span 0.5 s: dt = 0.5 / 500 = 1 ms, a piece
        // is 500 samples, so the stretch 0..501 is cut into ceil(501 / 500) = 2 pieces of
        // ceil(501 / 2) = 251: samples 0..251 and 251..501. The flight drifts 10 N/s
        // (fy = 0.01·i N): medians 1.25 N (sample 125) at 0.125 s and 3.755 N (samples 375,
        // 376) at 0.3755 s, pooled median 2.5 N. The trimmed SD is about 1.65 N, so 4
        // standard errors of a 251-sample median are 4 × 1.2533 × 1.65 / √251 = 0.52 N <
        // 1.25 N: the drift is followed, from 1.25 N before the first anchor to 3.755 N
        // after the last. (A piece of round(0.5 / (0.5 / 502)) = 502 samples would leave
        // the stretch whole: one anchor at the pooled median, a constant 2.5 N.)
        let time: Vec<f64> = (0..501).map(|i| i as f64 / 1000.0).collect();
        let fy: Vec<f64> = (0..501).map(|i| i as f64 * 0.01).collect();
        let whole: Range<usize> = 0..501;
        let b = drifting_baseline(&time, &fy, std::slice::from_ref(&whole));
        assert!(
            (b[0] - 1.25).abs() < 1e-9,
            "before the first piece's middle the baseline is its median 1.25 N, not {}",
            b[0]
        );
        assert!(
            (b[500] - 3.755).abs() < 1e-9,
            "after the second piece's middle the baseline is its median 3.755 N, not {}",
            b[500]
        );
        assert!(
            (b[250] - 2.5).abs() < 1e-9,
            "at 0.25 s the line from (0.125 s, 1.25 N) to (0.3755 s, 3.755 N) gives 2.5 N, not {}",
            b[250]
        );
    }

    #[test]
    fn a_steady_offset_is_not_drift() {
        // Rule: the baseline follows drift only when some piece's median lies more than 4
        // standard errors from the pooled median of the flight: the distance from the
        // pooled median, not from 0 N.
        // Source: by hand: a plate reading 40 N unloaded; flight samples 0..11 are
        // 34..44 N (median 39 N) and 20..31 are 36..46 N (median 41 N); between them a
        // stance. The 22 flight samples have pooled median 40 N (the 11th and 12th are
        // both 40) and a trimmed SD of about 3.6 N: 4 standard errors of an 11-sample
        // median are 4 × 1.2533 × 3.6 / √11 = 5.4 N > |39 − 40| = |41 − 40| = 1 N. No
        // drift: the baseline is 40 N throughout. (Measured from 0 N, |39 + 40| = 79 N,
        // every offset plate would seem to drift, its baseline going 39 to 41 N.)
        let time: Vec<f64> = (0..32).map(|i| i as f64 / 1000.0).collect();
        let fy: Vec<f64> = (0..32)
            .map(|i| match i {
                0..=10 => 34.0 + i as f64,
                11..=19 => 1000.0,
                _ => 36.0 + (i - 20) as f64,
            })
            .collect();
        let b = drifting_baseline(&time, &fy, &[0..11, 20..31]);
        assert!(
            b.iter().all(|&v| v == 40.0),
            "a steady 40 N offset, pieces within noise of it: the baseline must be 40 N throughout, not {b:?}"
        );
    }
}
