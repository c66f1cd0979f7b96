//! What a report shows, in memory: a fit with its measurement and the
//! re-simulated model, a diagnosis, a ladder, a squad, a sweep grid.

use serde::Deserialize;
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::experimental::{cg_path, PathSample};
use takeoff_fit::{FitResult, Measurement, Table1, TOUCHDOWN_SHIFT};
use takeoff_model::{
    Model, ParamSpec, Registry, SimSettings, Simulation, TouchDown, Vec2, PRESETS,
};

/// The measured forces of one trial on the touch-down time base.
#[derive(Debug, Clone)]
pub struct Measured {
    /// Sample times from the detected touch-down (s).
    pub time_s: Vec<f64>,
    /// Horizontal GRF (N).
    pub fx_n: Vec<f64>,
    /// Vertical GRF (N).
    pub fy_n: Vec<f64>,
    /// Measured contact time (s).
    pub contact_time_s: f64,
    /// Standard deviation of the force in flight (N), if known.
    pub noise_sd_n: Option<f64>,
    /// How long after take-off the fit compared the forces (s).
    pub margin_s: f64,
    /// The c.g. path from integrating the measured GRF from the touch-down state.
    pub cg_path: Vec<PathSample>,
}

impl Measured {
    /// From the arrays of a measurement and the touch-down state of the fit.
    pub fn new(
        m: &Measurement,
        td: &TouchDown,
        noise_sd_n: Option<f64>,
        margin_s: f64,
    ) -> Measured {
        Measured {
            time_s: m.time_s.clone(),
            fx_n: m.fx_n.clone(),
            fy_n: m.fy_n.clone(),
            contact_time_s: m.contact_time_s,
            noise_sd_n,
            margin_s,
            cg_path: cg_path(m, td).unwrap_or_default(),
        }
    }

    /// Indices of the samples the fit compared (touch-down to take-off plus the margin).
    pub fn compared(&self) -> impl Iterator<Item = usize> + '_ {
        let end = self.contact_time_s + self.margin_s + 1e-9;
        (0..self.time_s.len()).filter(move |&i| self.time_s[i] >= -1e-9 && self.time_s[i] <= end)
    }
}

/// A fitted model simulated again from its recorded parameters.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// The model.
    pub model: Model,
    /// Its parameter vector.
    pub params: Vec<f64>,
    /// Model touch-down minus the detected touch-down (s): model time =
    /// measured time − shift.
    pub shift_s: f64,
    /// The simulated stance.
    pub sim: Simulation,
}

impl ModelRun {
    /// Re-simulates a fit result. `model` is the fitted model when known (a
    /// user effect); else it is rebuilt from the result's effect names with
    /// the built-in registry.
    pub fn from_result(r: &FitResult, model: Option<Model>) -> anyhow::Result<ModelRun> {
        let model = match model {
            Some(m) => m,
            None => Model::from_effect_names(&r.effects, &Registry::builtin()).map_err(|e| {
                anyhow::anyhow!("cannot rebuild the model {} from its effects: {e}", r.model)
            })?,
        };
        let params = r.model_values();
        if params.len() != model.len() {
            anyhow::bail!(
                "the result holds {} model parameters, the model {} has {}",
                params.len(),
                r.model,
                model.len()
            );
        }
        let shift_s = r.parameters.value(TOUCHDOWN_SHIFT.name).unwrap_or(0.0);
        let sim = model
            .simulate(&params, &r.settings.simulation)
            .or_else(|_| model.simulate(&params, &SimSettings::DEFAULT))
            .map_err(|e| anyhow::anyhow!("cannot simulate the fitted {}: {e}", r.model))?;
        Ok(ModelRun {
            model,
            params,
            shift_s,
            sim,
        })
    }

    /// The model GRF at a measured time (from the detected touch-down).
    pub fn grf(&self, t_measured: f64) -> Vec2 {
        self.sim.grf_at(t_measured - self.shift_s)
    }

    /// The declaration of parameter `name`, if the model has it.
    pub fn spec(&self, name: &str) -> Option<&ParamSpec> {
        self.model.params().iter().find(|s| s.name == name)
    }
}

/// A fit with everything needed to draw it.
#[derive(Debug, Clone)]
pub struct FitData {
    /// The result.
    pub result: FitResult,
    /// The trial file as recorded.
    pub trial: String,
    /// The measured forces.
    pub measured: Measured,
    /// The fitted model simulated again, or why it could not be.
    pub run: Result<ModelRun, String>,
}

impl FitData {
    /// Builds the fit's data, re-simulating the model.
    pub fn new(
        result: FitResult,
        trial: String,
        measured: Measured,
        model: Option<Model>,
    ) -> FitData {
        let run = ModelRun::from_result(&result, model).map_err(|e| format!("{e:#}"));
        FitData {
            result,
            trial,
            measured,
            run,
        }
    }
}

/// One rung of a ladder.
#[derive(Debug, Clone)]
pub struct RungData {
    /// Model name.
    pub model: String,
    /// The effect this rung added.
    pub added: Option<String>,
    /// RMSE (N).
    pub rmse_n: f64,
    /// RMSE (body weights).
    pub rmse_bw: f64,
    /// RMSE of Fx (N).
    pub rmse_fx_n: f64,
    /// RMSE of Fy (N).
    pub rmse_fy_n: f64,
    /// BIC.
    pub bic: f64,
    /// Residual white?
    pub residual_white: bool,
    /// Noise floor (N).
    pub noise_floor_n: f64,
    /// Significant candidates of this rung's diagnosis.
    pub significant: Vec<String>,
    /// The diagnosis's verdict.
    pub verdict: String,
    /// The rung's model simulated again, when its parameters are known.
    pub run: Option<ModelRun>,
}

impl RungData {
    /// The rung's short label ("spring-mass", "+ leg-lengthening").
    pub fn label(&self) -> String {
        match &self.added {
            Some(a) => format!("+ {a}"),
            None => self.model.clone(),
        }
    }
}

/// A ladder as written by `takeoff ladder --out` (the rungs' own fits are
/// not in that file; a rung that carries a `fit` object gets its panel).
#[derive(Debug, Clone, Deserialize)]
pub struct RungDoc {
    model: String,
    #[serde(default)]
    added: Option<String>,
    #[serde(rename = "rmse_N")]
    rmse_n: f64,
    rmse_bw: f64,
    #[serde(rename = "rmse_fx_N")]
    rmse_fx_n: f64,
    #[serde(rename = "rmse_fy_N")]
    rmse_fy_n: f64,
    bic: f64,
    residual_white: bool,
    #[serde(rename = "noise_floor_N")]
    noise_floor_n: f64,
    #[serde(default)]
    significant: Vec<String>,
    #[serde(default)]
    verdict: String,
    #[serde(default)]
    fit: Option<FitResult>,
}

impl RungDoc {
    /// The rung, with its model re-simulated when the file holds its fit.
    pub fn into_rung(self) -> RungData {
        let run = self
            .fit
            .as_ref()
            .and_then(|f| ModelRun::from_result(f, None).ok());
        RungData {
            model: self.model,
            added: self.added,
            rmse_n: self.rmse_n,
            rmse_bw: self.rmse_bw,
            rmse_fx_n: self.rmse_fx_n,
            rmse_fy_n: self.rmse_fy_n,
            bic: self.bic,
            residual_white: self.residual_white,
            noise_floor_n: self.noise_floor_n,
            significant: self.significant,
            verdict: self.verdict,
            run,
        }
    }
}

/// A ladder of models.
#[derive(Debug, Clone)]
pub struct LadderData {
    /// `paper` or `automatic`.
    pub kind: String,
    /// The trial.
    pub trial: String,
    /// The rungs.
    pub rungs: Vec<RungData>,
    /// The measurement, for the per-rung panels.
    pub measured: Option<Measured>,
}

/// One jump of a squad.
#[derive(Debug, Clone)]
pub struct JumpData {
    /// Trial name.
    pub name: String,
    /// `fitted`, `not-converged` or `failed`.
    pub status: String,
    /// Why it ended as it did.
    pub message: String,
    /// The fit with its measurement, when the result and the trial could be read.
    pub fit: Option<FitData>,
    /// The result alone, when the trial could not be read.
    pub result: Option<FitResult>,
}

/// A squad's fits.
#[derive(Debug, Clone)]
pub struct SquadData {
    /// The folder of results.
    pub dir: String,
    /// The jumps in summary order.
    pub jumps: Vec<JumpData>,
    /// Table 1 beside the squad.
    pub table: Table1,
}

/// An axis of a sweep grid as written in `grid.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct AxisDoc {
    /// Parameter name.
    pub name: String,
    /// Number of values.
    pub n: usize,
}

/// A sweep grid as written in `grid.json` (see `takeoff_model::SweepGrid`).
#[derive(Debug, Clone, Deserialize)]
pub struct GridDoc {
    /// Model name.
    pub model: String,
    /// First axis (rows).
    pub x: AxisDoc,
    /// Second axis (columns).
    pub y: AxisDoc,
    /// First axis values.
    pub x_values: Vec<f64>,
    /// Second axis values.
    pub y_values: Vec<f64>,
    /// x_JUMP (m), row-major.
    pub x_jump_m: Vec<Option<f64>>,
    /// Δr_MAX (m).
    pub dr_max_m: Vec<Option<f64>>,
    /// F_MAX (N).
    #[serde(rename = "f_max_N", alias = "f_max_n")]
    pub f_max_n: Vec<Option<f64>>,
}

impl GridDoc {
    /// Checks that the arrays match the axes.
    pub fn validate(&self) -> anyhow::Result<()> {
        let n = self.x_values.len() * self.y_values.len();
        if self.x_values.len() != self.x.n || self.y_values.len() != self.y.n {
            anyhow::bail!("the grid's axis values do not match its axes");
        }
        for (name, f) in [
            ("x_jump_m", &self.x_jump_m),
            ("dr_max_m", &self.dr_max_m),
            ("f_max_n", &self.f_max_n),
        ] {
            if f.len() != n {
                anyhow::bail!("the grid's {name} holds {} cells, its axes {n}", f.len());
            }
        }
        Ok(())
    }

    /// The declaration of an axis's parameter, looked up in the grid's model.
    pub fn spec(&self, name: &str) -> Option<ParamSpec> {
        let model = model_by_name(&self.model)?;
        model.params().iter().find(|s| s.name == name).cloned()
    }
}

/// A model from a name as models are named: a preset, effect names joined by
/// `+`, or a preset followed by `+effect`s.
pub fn model_by_name(name: &str) -> Option<Model> {
    if let Ok(m) = Model::preset(name) {
        return Some(m);
    }
    let mut effects: Vec<String> = Vec::new();
    for token in name.split('+') {
        match PRESETS.iter().find(|(p, _)| *p == token) {
            Some((_, list)) => effects.extend(list.iter().map(|s| s.to_string())),
            None => effects.push(token.to_string()),
        }
    }
    Model::from_effect_names(&effects, &Registry::builtin()).ok()
}

/// A sweep to map, with the athlete's point when the sweep is around a fit.
#[derive(Debug, Clone)]
pub struct SweepData {
    /// The grid.
    pub grid: GridDoc,
    /// The fitted (x, y) values (in the axes' units), if any.
    pub marker: Option<(f64, f64)>,
    /// What the grid was computed around, in words.
    pub about: String,
    /// Units of the two axes' parameters (from their declarations).
    pub units: (String, String),
}

impl SweepData {
    /// A sweep grid read from a file: the axes' units from the grid's model.
    pub fn from_grid(grid: GridDoc, about: String) -> SweepData {
        let unit = |name: &str| {
            grid.spec(name)
                .map(|s| s.unit.to_string())
                .unwrap_or_default()
        };
        let units = (unit(&grid.x.name), unit(&grid.y.name));
        SweepData {
            grid,
            marker: None,
            about,
            units,
        }
    }
}

/// Everything one report shows.
#[derive(Debug, Clone, Default)]
pub struct Input {
    /// Page title.
    pub title: String,
    /// Where the numbers came from, in words.
    pub source: String,
    /// A fit.
    pub fit: Option<FitData>,
    /// Its diagnosis.
    pub diagnosis: Option<Diagnosis>,
    /// A ladder.
    pub ladder: Option<LadderData>,
    /// A squad.
    pub squad: Option<SquadData>,
    /// A sweep.
    pub sweep: Option<SweepData>,
    /// Remarks for the reader (a changed trial file, a missing panel).
    pub notes: Vec<String>,
}
