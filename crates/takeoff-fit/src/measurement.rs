//! The measured ground reaction forces a fit compares the model with.

use crate::error::MeasurementError;
use serde::{Deserialize, Serialize};

/// Measured GRF of one contact, in the model's axes and SI units, on a time
/// base whose zero is the detected touch-down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Sample times relative to touch-down (s), increasing and uniform.
    pub time_s: Vec<f64>,
    /// Horizontal GRF on the jumper (N, + in the running direction).
    pub fx_n: Vec<f64>,
    /// Vertical GRF (N, + up).
    pub fy_n: Vec<f64>,
    /// Detected contact time: take-off relative to touch-down (s).
    pub contact_time_s: f64,
    /// Body mass (kg), for body-weight units.
    pub mass_kg: f64,
    /// A checksum of the input data (recorded in the result).
    pub checksum: String,
}

impl Measurement {
    /// Checks lengths, finiteness, ordering and the contact time.
    pub fn validate(&self) -> Result<(), MeasurementError> {
        let n = self.time_s.len();
        if n < 10 {
            return Err(MeasurementError::TooFewSamples { samples: n });
        }
        if self.fx_n.len() != n || self.fy_n.len() != n {
            return Err(MeasurementError::LengthMismatch {
                time: n,
                fx: self.fx_n.len(),
                fy: self.fy_n.len(),
            });
        }
        if !(self.mass_kg > 0.0 && self.mass_kg.is_finite()) {
            return Err(MeasurementError::Mass {
                mass_kg: self.mass_kg,
            });
        }
        if !(self.contact_time_s > 0.0 && self.contact_time_s.is_finite()) {
            return Err(MeasurementError::ContactTime {
                contact_time_s: self.contact_time_s,
            });
        }
        for (i, w) in self.time_s.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(MeasurementError::TimesNotIncreasing { index: i + 1 });
            }
        }
        if self
            .fx_n
            .iter()
            .chain(&self.fy_n)
            .chain(&self.time_s)
            .any(|v| !v.is_finite())
        {
            return Err(MeasurementError::NotFinite);
        }
        Ok(())
    }

    /// Body weight m g (N).
    pub fn body_weight(&self) -> f64 {
        self.mass_kg * takeoff_model::GRAVITY
    }

    /// Mean sampling interval (s).
    pub fn dt(&self) -> f64 {
        let n = self.time_s.len();
        (self.time_s[n - 1] - self.time_s[0]) / (n - 1) as f64
    }

    /// Indices of the samples from touch-down to take-off plus `margin_s`
    /// (so that a model whose stance lasts too long is penalised).
    pub fn window(&self, margin_s: f64) -> std::ops::Range<usize> {
        let end = self.contact_time_s + margin_s;
        let a = self.time_s.iter().position(|&t| t >= -1e-12).unwrap_or(0);
        let b = self
            .time_s
            .iter()
            .rposition(|&t| t <= end + 1e-12)
            .map_or(a, |i| i + 1);
        a..b.max(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_holds_the_samples_at_touch_down_and_at_its_end_exactly() {
        // Source: the window's definition: from the first sample at t ≥ 0
        // to the last at t ≤ contact + margin, both ends included. Samples
        // every 1 ms from −2 ms: t = 0 is index 2; contact 3 ms + margin
        // 1 ms ends at t = 4 ms, index 6; the window is 2..7.
        let time_s: Vec<f64> = (0..12).map(|i| (i as f64 - 2.0) * 1e-3).collect();
        let m = Measurement {
            fx_n: vec![0.0; 12],
            fy_n: vec![0.0; 12],
            time_s,
            contact_time_s: 3e-3,
            mass_kg: 70.0,
            checksum: String::new(),
        };
        assert_eq!(m.time_s[2], 0.0);
        assert_eq!(m.window(1e-3), 2..7);
        assert_eq!(m.window(0.0), 2..6);
    }
}
