//! The measured and model forces of a fit, sample by sample (`--curves FILE.csv`): what a
//! figure of the fit draws, for one's own plots.
//!
//! One row per compared sample (the contact and the margin after it, as the fit compared
//! them) and per rung: a fit or a diagnosis has one rung (0), a ladder one per rung, the
//! rungs one after the other, told apart by the `rung` column. Residuals are model −
//! measured; BW columns are the N columns divided by the body weight. See
//! `docs/formats.md`.

use takeoff_fit::ladder::Rung;
use takeoff_fit::{FitArtefacts, FitProblem, FitResult, TOUCHDOWN_SHIFT};
use takeoff_model::{Model, Registry, Vec2};

/// The columns of [`Curves::to_csv`], in order.
pub const COLUMNS: [&str; 16] = [
    "rung",
    "model",
    "time_s",
    "trial_time_s",
    "fx_measured_N",
    "fy_measured_N",
    "fx_model_N",
    "fy_model_N",
    "fx_residual_N",
    "fy_residual_N",
    "fx_measured_bw",
    "fy_measured_bw",
    "fx_model_bw",
    "fy_model_bw",
    "fx_residual_bw",
    "fy_residual_bw",
];

/// One sample of one rung.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveRow {
    /// The rung (0 for a fit).
    pub rung: usize,
    /// Time from the detected touch-down, s (the fit's time base).
    pub time_s: f64,
    /// Measured Fx, N.
    pub fx_measured_n: f64,
    /// Measured Fy, N.
    pub fy_measured_n: f64,
    /// Model Fx, N (the fitted touch-down shift applied).
    pub fx_model_n: f64,
    /// Model Fy, N.
    pub fy_model_n: f64,
}

/// The curves of a fit or of a ladder's rungs.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Each rung's model name, by rung.
    pub models: Vec<String>,
    /// The rows, rung by rung, in time order.
    pub rows: Vec<CurveRow>,
    /// The body weight the BW columns divide by, N.
    pub body_weight_n: f64,
    /// The detected touch-down on the recording's clock, s (`trial_time_s` =
    /// `time_s` + this).
    pub touchdown_s: f64,
}

impl Curves {
    /// The curves of a fit at its optimum (the forces its artefacts hold).
    pub fn of_fit(problem: &FitProblem, result: &FitResult, artefacts: &FitArtefacts) -> Curves {
        let mut c = Curves::empty(problem);
        c.push(0, &result.model, problem, artefacts.forces());
        c
    }

    /// The curves of every rung of a ladder fitted to `problem`'s measurement, each
    /// rung's model simulated again from its fitted parameters.
    pub fn of_ladder(problem: &FitProblem, rungs: &[Rung]) -> anyhow::Result<Curves> {
        let mut c = Curves::empty(problem);
        for (i, r) in rungs.iter().enumerate() {
            let forces = forces_of(problem, &r.fit)?;
            c.push(i, &r.model, problem, &forces);
        }
        Ok(c)
    }

    fn empty(problem: &FitProblem) -> Curves {
        Curves {
            models: Vec::new(),
            rows: Vec::new(),
            body_weight_n: problem.body_weight(),
            touchdown_s: 0.0,
        }
    }

    fn push(&mut self, rung: usize, model: &str, problem: &FitProblem, forces: &[Vec2]) {
        self.models.push(model.to_string());
        for (k, t) in problem.times().iter().enumerate() {
            let f = forces.get(k).copied().unwrap_or(Vec2::ZERO);
            self.rows.push(CurveRow {
                rung,
                time_s: *t,
                fx_measured_n: problem.fx()[k],
                fy_measured_n: problem.fy()[k],
                fx_model_n: f.x,
                fy_model_n: f.y,
            });
        }
    }

    /// Places the curves on the recording's clock too (`trial_time_s`).
    pub fn at_touchdown(mut self, touchdown_s: f64) -> Curves {
        self.touchdown_s = touchdown_s;
        self
    }

    /// The numeric columns of [`Curves::to_csv`] by name (all but `model`; `rung` as a
    /// number), in [`COLUMNS`]'s order: what a data frame is built from.
    pub fn columns(&self) -> Vec<(&'static str, Vec<f64>)> {
        let bw = self.body_weight_n;
        let col = |f: &dyn Fn(&CurveRow) -> f64| self.rows.iter().map(f).collect::<Vec<f64>>();
        let rx = |r: &CurveRow| r.fx_model_n - r.fx_measured_n;
        let ry = |r: &CurveRow| r.fy_model_n - r.fy_measured_n;
        vec![
            ("rung", col(&|r| r.rung as f64)),
            ("time_s", col(&|r| r.time_s)),
            ("trial_time_s", col(&|r| r.time_s + self.touchdown_s)),
            ("fx_measured_N", col(&|r| r.fx_measured_n)),
            ("fy_measured_N", col(&|r| r.fy_measured_n)),
            ("fx_model_N", col(&|r| r.fx_model_n)),
            ("fy_model_N", col(&|r| r.fy_model_n)),
            ("fx_residual_N", col(&rx)),
            ("fy_residual_N", col(&ry)),
            ("fx_measured_bw", col(&|r| r.fx_measured_n / bw)),
            ("fy_measured_bw", col(&|r| r.fy_measured_n / bw)),
            ("fx_model_bw", col(&|r| r.fx_model_n / bw)),
            ("fy_model_bw", col(&|r| r.fy_model_n / bw)),
            ("fx_residual_bw", col(&|r| rx(r) / bw)),
            ("fy_residual_bw", col(&|r| ry(r) / bw)),
        ]
    }

    /// Each row's model name (the `model` column).
    pub fn model_column(&self) -> Vec<&str> {
        self.rows
            .iter()
            .map(|r| self.models.get(r.rung).map_or("", String::as_str))
            .collect()
    }

    /// The curves as CSV ([`COLUMNS`]); every number as the shortest text that reads back
    /// to the same double.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut out = COLUMNS.join(",");
        out.push('\n');
        let bw = self.body_weight_n;
        for r in &self.rows {
            let (rx, ry) = (
                r.fx_model_n - r.fx_measured_n,
                r.fy_model_n - r.fy_measured_n,
            );
            let model = self.models.get(r.rung).map_or("", String::as_str);
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.rung,
                csv_cell(model),
                r.time_s,
                r.time_s + self.touchdown_s,
                r.fx_measured_n,
                r.fy_measured_n,
                r.fx_model_n,
                r.fy_model_n,
                rx,
                ry,
                r.fx_measured_n / bw,
                r.fy_measured_n / bw,
                r.fx_model_n / bw,
                r.fy_model_n / bw,
                rx / bw,
                ry / bw,
            );
        }
        out
    }
}

/// The curves of `curves` as CSV ([`Curves::to_csv`]).
pub fn curves_csv(curves: &Curves) -> String {
    curves.to_csv()
}

/// A cell quoted when it holds a separator or a quote.
fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The model of a fit result, rebuilt from its effects (with its discovered effects).
pub fn model_of(r: &FitResult) -> anyhow::Result<Model> {
    let registry = Registry::builtin_with(&r.discovered_effects)
        .map_err(|e| anyhow::anyhow!("the result's discovered effect cannot be rebuilt: {e}"))?;
    Ok(Model::from_effect_names(&r.effects, &registry)?)
}

/// The values of `model`'s parameters in the fit result `r`, by name.
pub fn params_of(model: &Model, r: &FitResult) -> anyhow::Result<Vec<f64>> {
    model
        .params()
        .iter()
        .map(|s| {
            r.parameters.value(s.name).ok_or_else(|| {
                anyhow::anyhow!(
                    "the result of the {} model holds no value of {}",
                    r.model,
                    s.name
                )
            })
        })
        .collect()
}

/// The model forces of the result `r` at `problem`'s compared samples.
fn forces_of(problem: &FitProblem, r: &FitResult) -> anyhow::Result<Vec<Vec2>> {
    let model = model_of(r)?;
    let params = params_of(&model, r)?;
    let shift = r.parameters.value(TOUCHDOWN_SHIFT.name).unwrap_or(0.0);
    let mut f = vec![Vec2::ZERO; problem.n_samples()];
    if let Ok(sim) = model.simulate(&params, problem.settings()) {
        let times: Vec<f64> = problem.times().iter().map(|t| t - shift).collect();
        sim.sample_record(&times, problem.period(), &mut f);
    }
    Ok(f)
}
