//! The paper's Table 1 and the comparison of a squad's fits with it.

use crate::identifiability::Verdict;
use crate::result::FitResult;
use serde::{Deserialize, Serialize};

/// Mean ± standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub sd: f64,
    /// Number of values.
    pub n: usize,
}

impl MeanSd {
    /// Of a list of values (`None` when empty).
    pub fn of(v: &[f64]) -> Option<MeanSd> {
        let v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Some(MeanSd { mean, sd, n })
    }
}

/// One row of Table 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Symbol as printed.
    pub symbol: String,
    /// Parameter as printed.
    pub parameter: String,
    /// Unit of the row (as printed: kN/m, 10^-3 m/deg, ...).
    pub unit: String,
    /// The paper's model value.
    pub paper_model: MeanSd,
    /// The paper's experimental value, where it has one.
    pub paper_experimental: Option<MeanSd>,
    /// What the experimental value is (e.g. "foot").
    pub paper_experimental_note: Option<String>,
    /// This squad's fitted values.
    pub squad_model: Option<MeanSd>,
    /// Fits whose value of this parameter was not identified
    /// (`identifiability`), left out of `squad_model`.
    #[serde(default)]
    pub squad_not_identified: usize,
    /// This squad's values derived from the forces alone.
    pub squad_experimental: Option<MeanSd>,
}

/// A Table 1 row definition: how to read it from a fit.
struct Def {
    symbol: &'static str,
    parameter: &'static str,
    unit: &'static str,
    name: &'static str,
    to_row: fn(f64) -> f64,
    model: (f64, f64),
    experimental: Option<(f64, f64, Option<&'static str>)>,
}

/// Table 1 of the paper (30 trials; model and experimental means ± SD).
const TABLE1: [Def; 7] = [
    Def {
        symbol: "k",
        parameter: "Leg stiffness",
        unit: "kN/m",
        name: "k",
        to_row: |v| v / 1e3,
        model: (14.6, 3.72),
        experimental: Some((16.2, 3.80, None)),
    },
    Def {
        symbol: "eps",
        parameter: "Leg lengthening constant",
        unit: "10^-3 m/deg",
        name: "eps",
        to_row: |v| v * 1e3,
        model: (3.36, 1.44),
        experimental: Some((3.07, 1.28, None)),
    },
    Def {
        symbol: "lambda",
        parameter: "Positional relation",
        unit: "1",
        name: "lambda",
        to_row: |v| v,
        model: (0.252, 0.049),
        experimental: None,
    },
    Def {
        symbol: "mu",
        parameter: "Mass relation",
        unit: "1",
        name: "mu",
        to_row: |v| v,
        model: (0.269, 0.064),
        experimental: None,
    },
    Def {
        symbol: "log d",
        parameter: "Non-linear spring-damper constant",
        unit: "1",
        name: "d",
        to_row: |v| v.log10(),
        model: (7.45, 0.55),
        experimental: None,
    },
    Def {
        symbol: "v2",
        parameter: "Initial velocity of swing mass",
        unit: "m/s",
        name: "v2",
        to_row: |v| v,
        model: (5.31, 0.59),
        experimental: Some((3.96, 1.40, Some("foot"))),
    },
    Def {
        symbol: "alpha_v2",
        parameter: "Initial direction of v2 (downwards)",
        unit: "deg",
        name: "v2_angle_deg",
        to_row: |v| v,
        model: (32.7, 4.4),
        experimental: Some((30.05, 11.45, Some("foot"))),
    },
];

/// The comparison: Table 1 beside this squad.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table1 {
    /// Number of fits the squad values come from.
    pub n_fits: usize,
    /// The rows.
    pub rows: Vec<Row>,
}

/// Builds the comparison from a squad's fits (failed fits left out by the caller).
pub fn compare(fits: &[FitResult]) -> Table1 {
    let rows = TABLE1
        .iter()
        .map(|d| {
            // A value the record does not determine is not a finding: it is
            // left out of the squad's mean, and counted.
            let not_identified = |f: &FitResult| {
                f.identifiability
                    .get(d.name)
                    .is_some_and(|v| v.verdict == Verdict::NotIdentified)
            };
            let model_vals: Vec<f64> = fits
                .iter()
                .filter(|f| !not_identified(f))
                .filter_map(|f| f.parameters.value(d.name))
                .map(d.to_row)
                .collect();
            let left_out = fits
                .iter()
                .filter(|f| f.parameters.value(d.name).is_some() && not_identified(f))
                .count();
            let exp_vals: Vec<f64> = fits
                .iter()
                .filter_map(|f| f.experimental.as_ref())
                .filter_map(|e| match d.name {
                    "k" => Some(e.k_n_per_m),
                    "eps" => Some(e.eps_m_per_deg),
                    _ => None,
                })
                .map(d.to_row)
                .collect();
            Row {
                symbol: d.symbol.into(),
                parameter: d.parameter.into(),
                unit: d.unit.into(),
                paper_model: MeanSd {
                    mean: d.model.0,
                    sd: d.model.1,
                    n: 30,
                },
                paper_experimental: d.experimental.map(|e| MeanSd {
                    mean: e.0,
                    sd: e.1,
                    n: 30,
                }),
                paper_experimental_note: d.experimental.and_then(|e| e.2.map(String::from)),
                squad_model: MeanSd::of(&model_vals),
                squad_not_identified: left_out,
                squad_experimental: MeanSd::of(&exp_vals),
            }
        })
        .collect();
    Table1 {
        n_fits: fits.len(),
        rows,
    }
}

impl Table1 {
    /// As aligned text.
    pub fn to_text(&self) -> String {
        let f = |m: &Option<MeanSd>| match m {
            Some(m) => format!("{:.3} ± {:.3}", m.mean, m.sd),
            None => "no data".to_string(),
        };
        let mut out = format!(
            "{:<10} {:<38} {:<13} {:>18} {:>18} {:>18} {:>18}\n",
            "symbol",
            "parameter",
            "unit",
            "paper model",
            "paper experiment",
            "squad model",
            "squad experiment"
        );
        for r in &self.rows {
            let pe = match (&r.paper_experimental, &r.paper_experimental_note) {
                (Some(m), Some(note)) => format!("{note}: {:.2} ± {:.2}", m.mean, m.sd),
                (Some(m), None) => format!("{:.3} ± {:.3}", m.mean, m.sd),
                _ => "no data".into(),
            };
            out += &format!(
                "{:<10} {:<38} {:<13} {:>18} {:>18} {:>18} {:>18}\n",
                r.symbol,
                r.parameter,
                r.unit,
                format!("{:.3} ± {:.3}", r.paper_model.mean, r.paper_model.sd),
                pe,
                f(&r.squad_model),
                f(&r.squad_experimental)
            );
        }
        out += &format!("squad: {} fits\n", self.n_fits);
        let left: Vec<String> = self
            .rows
            .iter()
            .filter(|r| r.squad_not_identified > 0)
            .map(|r| {
                format!(
                    "{} of {} ({})",
                    r.squad_not_identified, self.n_fits, r.symbol
                )
            })
            .collect();
        if !left.is_empty() {
            out += &format!(
                "left out of the squad model (not identified by the record): {}\n",
                left.join(", ")
            );
        }
        out
    }

    /// As CSV.
    pub fn to_csv(&self) -> String {
        let c = |m: &Option<MeanSd>| match m {
            Some(m) => format!("{},{},{}", m.mean, m.sd, m.n),
            None => ",,".into(),
        };
        let mut out = String::from("symbol,parameter,unit,paper_model_mean,paper_model_sd,paper_model_n,paper_experimental_mean,paper_experimental_sd,paper_experimental_n,squad_model_mean,squad_model_sd,squad_model_n,squad_experimental_mean,squad_experimental_sd,squad_experimental_n,squad_not_identified\n");
        for r in &self.rows {
            out += &format!(
                "{},{},{},{},{},{},{},{}\n",
                r.symbol,
                r.parameter,
                r.unit,
                c(&Some(r.paper_model)),
                c(&r.paper_experimental),
                c(&r.squad_model),
                c(&r.squad_experimental),
                r.squad_not_identified
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_sd() {
        // Source: by hand, values 1..5: mean 3, sample SD sqrt(2.5).
        let m = MeanSd::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(m.mean, 3.0);
        assert!((m.sd - 2.5f64.sqrt()).abs() < 1e-15);
        assert!(MeanSd::of(&[]).is_none());
    }

    #[test]
    fn table_has_the_papers_seven_rows() {
        let t = compare(&[]);
        assert_eq!(t.rows.len(), 7);
        assert_eq!(t.rows[0].paper_model.mean, 14.6);
        assert_eq!(t.rows[4].symbol, "log d");
        assert!(t.to_text().contains("Leg stiffness"));
        assert_eq!(t.to_csv().lines().count(), 8);
    }

    #[test]
    fn the_squads_experimental_values_are_the_mean_of_its_fits_derived_k_and_eps() {
        // Source: by hand: two fits whose forces give k = 14 000 and 18 000
        // N/m and ε = 2e-3 and 4e-3 m/deg: the rows' squad experimental
        // values are 16 ± 2.83 kN/m and 3 ± 1.41 × 10⁻³ m/deg (the sample
        // SD of two values is |a − b|/√2); a row without an experimental
        // value (λ) has none.
        let (_, out) = crate::synth::spring_mass_fitted(6);
        let with = |k: f64, eps: f64| {
            let mut f = out.result.clone();
            f.experimental = Some(crate::experimental::Experimental {
                k_n_per_m: k,
                eps_m_per_deg: eps,
                dr_max_m: 0.05,
                takeoff_leg_length_m: 1.2,
                takeoff_leg_angle_deg: 110.0,
                takeoff_velocity_m_s: [7.0, 3.0],
                x_jump_m: 5.0,
                passive_phase_impulse_share: None,
            });
            f
        };
        let t = compare(&[with(14_000.0, 2e-3), with(18_000.0, 4e-3)]);
        let row = |symbol: &str| t.rows.iter().find(|r| r.symbol == symbol).unwrap();
        let k = row("k").squad_experimental.unwrap();
        assert_eq!(k.n, 2);
        assert!((k.mean - 16.0).abs() < 1e-12, "{k:?}");
        assert!((k.sd - 4.0 / 2f64.sqrt()).abs() < 1e-12, "{k:?}");
        let eps = row("eps").squad_experimental.expect("ε from the forces");
        assert_eq!(eps.n, 2);
        assert!((eps.mean - 3.0).abs() < 1e-12, "{eps:?}");
        assert!((eps.sd - 2.0 / 2f64.sqrt()).abs() < 1e-12, "{eps:?}");
        assert!(row("lambda").squad_experimental.is_none());
    }
}
