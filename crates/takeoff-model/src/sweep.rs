//! Parameter grids: the paper's Fig. 5 maps of jump distance, maximum leg
//! shortening and maximum active force over angle of attack × stiffness (or
//! any two parameters), evaluated in parallel.

use crate::error::{ModelError, SettingsError};
use crate::model::Model;
use crate::simulate::SimSettings;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One axis of a grid: `n` values of parameter `name` from `from` to `to`
/// inclusive, in the parameter's declared unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Parameter name (e.g. `angle_of_attack_deg`, `k`).
    pub name: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub n: usize,
}

impl Axis {
    /// Builds an axis.
    pub fn new(name: impl Into<String>, from: f64, to: f64, n: usize) -> Axis {
        Axis {
            name: name.into(),
            from,
            to,
            n,
        }
    }
    /// The axis values.
    pub fn values(&self) -> Vec<f64> {
        if self.n == 1 {
            return vec![self.from];
        }
        (0..self.n)
            .map(|i| self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64)
            .collect()
    }
}

/// The result of a sweep. Arrays are row-major: index `i * y.n + j` holds
/// x value `i`, y value `j`. Cells where the jumper did not take off hold `None`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepGrid {
    /// Model name.
    pub model: String,
    /// First axis.
    pub x: Axis,
    /// Second axis.
    pub y: Axis,
    /// First axis values.
    pub x_values: Vec<f64>,
    /// Second axis values.
    pub y_values: Vec<f64>,
    /// Jump distance x_JUMP (m).
    pub x_jump_m: Vec<Option<f64>>,
    /// Maximum leg shortening Δr_MAX (m).
    pub dr_max_m: Vec<Option<f64>>,
    /// Active peak of the resultant GRF (N).
    #[serde(rename = "f_max_N")]
    pub f_max_n: Vec<Option<f64>>,
    /// Contact time (s).
    pub contact_time_s: Vec<Option<f64>>,
    /// Outcome of each cell in words (`took-off`, `collapsed`, ...).
    pub outcome: Vec<String>,
}

impl SweepGrid {
    /// Value of a field at grid cell (i, j).
    pub fn at(field: &[Option<f64>], grid_y: usize, i: usize, j: usize) -> Option<f64> {
        field[i * grid_y + j]
    }

    /// For each value of the second axis, the first-axis value with the
    /// longest jump and that jump: the "optimum angle of attack" per stiffness.
    pub fn best_along_x(&self) -> Vec<Option<(f64, f64)>> {
        (0..self.y.n)
            .map(|j| {
                (0..self.x.n)
                    .filter_map(|i| self.x_jump_m[i * self.y.n + j].map(|d| (self.x_values[i], d)))
                    .fold(None, |best: Option<(f64, f64)>, c| match best {
                        Some(b) if b.1 >= c.1 => Some(b),
                        _ => Some(c),
                    })
            })
            .collect()
    }
}

/// Simulates every cell of the grid `x × y` around the base parameters
/// `base`, in parallel. `progress` is called once per finished cell (from
/// worker threads). The result does not depend on the number of threads.
pub fn sweep(
    model: &Model,
    base: &[f64],
    x: &Axis,
    y: &Axis,
    settings: &SimSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<SweepGrid, ModelError> {
    let ix = model.index_of(&x.name)?;
    let iy = model.index_of(&y.name)?;
    for a in [x, y] {
        if a.n == 0 {
            return Err(ModelError::Settings(SettingsError::EmptyAxis {
                axis: a.name.clone(),
            }));
        }
    }
    model.check(base)?;
    let xs = x.values();
    let ys = y.values();
    // Check the corners so that a bad range is an error, not a grid of failures.
    for &xv in [xs[0], xs[xs.len() - 1]].iter() {
        for &yv in [ys[0], ys[ys.len() - 1]].iter() {
            let mut p = base.to_vec();
            p[ix] = xv;
            p[iy] = yv;
            model.check(&p)?;
        }
    }
    // x_JUMP, Δr_MAX, F_MAX, contact time, outcome.
    type Cell = (Option<f64>, Option<f64>, Option<f64>, Option<f64>, String);
    let cells: Vec<Cell> = (0..xs.len() * ys.len())
        .into_par_iter()
        .map(|c| {
            let (i, j) = (c / ys.len(), c % ys.len());
            let mut p = base.to_vec();
            p[ix] = xs[i];
            p[iy] = ys[j];
            let out = match model.simulate(&p, settings) {
                Ok(sim) if sim.took_off() => {
                    // The summary's numbers for the map, without the rest of
                    // the summary (the impulses, the other maxima).
                    let (x_jump, dr_max, f_max, contact) = sim.sweep_numbers();
                    (
                        x_jump,
                        Some(dr_max),
                        Some(f_max),
                        contact,
                        "took-off".to_string(),
                    )
                }
                Ok(sim) => (None, None, None, None, sim.outcome().kind().to_string()),
                Err(e) => (None, None, None, None, format!("error: {e}")),
            };
            progress();
            out
        })
        .collect();
    let mut g = SweepGrid {
        model: model.name().to_string(),
        x: x.clone(),
        y: y.clone(),
        x_values: xs,
        y_values: ys,
        x_jump_m: Vec::with_capacity(cells.len()),
        dr_max_m: Vec::with_capacity(cells.len()),
        f_max_n: Vec::with_capacity(cells.len()),
        contact_time_s: Vec::with_capacity(cells.len()),
        outcome: Vec::with_capacity(cells.len()),
    };
    for (a, b, c, d, e) in cells {
        g.x_jump_m.push(a);
        g.dr_max_m.push(b);
        g.f_max_n.push(c);
        g.contact_time_s.push(d);
        g.outcome.push(e);
    }
    Ok(g)
}
