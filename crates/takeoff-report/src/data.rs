//! What a report shows, in memory: a fit with its measurement and the
//! re-simulated model, a diagnosis, a ladder, a squad, a sweep grid.

use crate::document::{
    DiagnosisDocument, FitDocument, LadderDocument, PhaseRule, Sequence, SweepDocument,
};
use crate::error::ReportError;
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::experimental::{cg_path, PathSample};
use takeoff_fit::ladder::Rung;
use takeoff_fit::{FitResult, Measurement, Table1, TOUCHDOWN_SHIFT};
use takeoff_model::{
    Model, ParamSpec, Registry, SimSettings, Simulation, SweepGrid, TouchDown, Vec2, PRESETS,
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
    pub fn from_result(r: &FitResult, model: Option<Model>) -> Result<ModelRun, ReportError> {
        let model = match model {
            Some(m) => m,
            None => {
                let registry = Registry::builtin_with(&r.discovered_effects).map_err(|e| {
                    ReportError::Discovered {
                        model: r.model.clone(),
                        message: e,
                    }
                })?;
                Model::from_effect_names(&r.effects, &registry).map_err(|e| {
                    ReportError::Rebuild {
                        model: r.model.clone(),
                        source: e,
                    }
                })?
            }
        };
        // By name: a document written before models were put in one
        // canonical order lists its parameters in the order it was spelt.
        let params: Vec<f64> = model
            .params()
            .iter()
            .map(|s| r.parameters.value(s.name).unwrap_or(f64::NAN))
            .collect();
        let held = r.model_values().len();
        if held != model.len() || params.iter().any(|v| v.is_nan()) {
            return Err(ReportError::ParameterCount {
                held,
                model: r.model.clone(),
                wanted: model.len(),
            });
        }
        let shift_s = r.parameters.value(TOUCHDOWN_SHIFT.name).unwrap_or(0.0);
        let sim = model
            .simulate(&params, &r.settings.simulation)
            .or_else(|_| model.simulate(&params, &SimSettings::DEFAULT))
            .map_err(|e| ReportError::Simulate {
                model: r.model.clone(),
                source: e,
            })?;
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

/// A rung's short label ("spring-mass", "+ leg-lengthening").
pub fn rung_label(r: &Rung) -> String {
    match &r.added {
        Some(a) => format!("+ {a}"),
        None => r.model.clone(),
    }
}

/// A ladder of models with each rung's model simulated again.
#[derive(Debug, Clone)]
pub struct LadderData {
    /// Which ladder.
    pub sequence: Sequence,
    /// The trial.
    pub trial: String,
    /// The rungs.
    pub rungs: Vec<Rung>,
    /// Each rung's model simulated again from its fit, when that succeeds.
    pub runs: Vec<Option<ModelRun>>,
    /// The measurement, for the per-rung panels.
    pub measured: Option<Measured>,
}

impl LadderData {
    /// The ladder of a document, its rungs simulated again; `measured`
    /// places the per-rung panels.
    pub fn new(doc: &LadderDocument, measured: Option<Measured>) -> LadderData {
        LadderData {
            sequence: doc.sequence,
            trial: doc.trial.clone(),
            rungs: doc.rungs.clone(),
            runs: doc
                .rungs
                .iter()
                .map(|r| ModelRun::from_result(&r.fit, None).ok())
                .collect(),
            measured,
        }
    }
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

/// Checks that a grid's arrays match its axes.
pub fn validate_grid(g: &SweepGrid) -> Result<(), ReportError> {
    let n = g.x_values.len() * g.y_values.len();
    if g.x_values.len() != g.x.n || g.y_values.len() != g.y.n {
        return Err(ReportError::GridAxes);
    }
    for (name, f) in [
        ("x_jump_m", &g.x_jump_m),
        ("dr_max_m", &g.dr_max_m),
        ("f_max_n", &g.f_max_n),
    ] {
        if f.len() != n {
            return Err(ReportError::GridCells {
                field: name,
                cells: f.len(),
                expected: n,
            });
        }
    }
    Ok(())
}

/// The declaration of an axis's parameter, looked up in the grid's model.
fn grid_spec(g: &SweepGrid, name: &str) -> Option<ParamSpec> {
    let model = model_by_name(&g.model)?;
    model.params().iter().find(|s| s.name == name).cloned()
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
    pub grid: SweepGrid,
    /// The fitted (x, y) values (in the axes' units), if any.
    pub marker: Option<(f64, f64)>,
    /// What the grid was computed around, in words.
    pub about: String,
    /// Units of the two axes' parameters (from their declarations).
    pub units: (String, String),
}

impl SweepData {
    /// A sweep grid read from a file: the axes' units from the grid's model.
    pub fn from_grid(grid: SweepGrid, about: String) -> SweepData {
        let unit = |name: &str| {
            grid_spec(&grid, name)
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
    /// How the phases are bounded: the diagnosis's when there is one.
    pub phase_rule: PhaseRule,
    /// Remarks for the reader (a changed trial file, a missing panel).
    pub notes: Vec<String>,
}

/// The file stem of a path as recorded ("demo" for "fixtures/trials/demo.csv").
pub fn stem(path: &str) -> String {
    std::path::Path::new(path)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "result".into())
}

impl Measured {
    /// The measured forces of a fit document's trial (`m`, on the time base
    /// of the document's touch-down), placed with the fit's touch-down state.
    pub fn of_fit(result: &FitResult, m: &Measurement, noise_sd_n: f64) -> Measured {
        let td = TouchDown::from_slice(&result.model_values());
        Measured::new(m, &td, Some(noise_sd_n), result.settings.margin_s)
    }
}

impl Input {
    /// The report of a fit document: its figures and the Fig. 5 maps around
    /// it. `m` is the document's trial read again (or still in memory);
    /// `model` the fitted model when known (a user effect), else it is
    /// rebuilt from the document's effect names.
    pub fn of_fit(
        doc: &FitDocument,
        m: &Measurement,
        model: Option<Model>,
        source: String,
    ) -> Input {
        let measured = Measured::of_fit(&doc.result, m, doc.contact.noise_sd_n);
        let fit = FitData::new(doc.result.clone(), doc.trial.clone(), measured, model);
        let mut input = Input {
            title: format!("Fit of {} to {}", doc.result.model, stem(&doc.trial)),
            source,
            fit: Some(fit),
            ..Input::default()
        };
        input.add_maps_around_fit();
        input
    }

    /// The report of a diagnosis document: its fit's figures, the maps and
    /// the diagnosis.
    pub fn of_diagnosis(
        doc: &DiagnosisDocument,
        m: &Measurement,
        model: Option<Model>,
        source: String,
    ) -> Input {
        let mut input = Input::of_fit(&doc.fit, m, model, source);
        input.title = format!(
            "Diagnosis of {} on {}",
            doc.diagnosis.model,
            stem(&doc.fit.trial)
        );
        input.diagnosis = Some(doc.diagnosis.clone());
        input.phase_rule = doc.phase_rule;
        input
    }

    /// The report of a ladder document: the rungs with their panels, and
    /// the final rung's fit with its figures and maps. `m` is the
    /// document's trial; without it the ladder is drawn without panels or fit.
    pub fn of_ladder(doc: &LadderDocument, m: Option<&Measurement>, source: String) -> Input {
        let measured = m.and_then(|m| {
            doc.rungs
                .first()
                .map(|r| Measured::of_fit(&r.fit, m, doc.contact.noise_sd_n))
        });
        let mut input = Input {
            title: format!("Model ladder on {}", stem(&doc.trial)),
            source,
            ladder: Some(LadderData::new(doc, measured.clone())),
            ..Input::default()
        };
        if let (Some(last), Some(m)) = (doc.rungs.last(), measured) {
            input.fit = Some(FitData::new(last.fit.clone(), doc.trial.clone(), m, None));
            input.add_maps_around_fit();
        }
        input
    }

    /// The report of a sweep document.
    pub fn of_sweep(doc: &SweepDocument, about: String, source: String) -> Input {
        let data = SweepData::from_grid(doc.grid.clone(), about);
        Input {
            title: format!("Fig. 5 maps of {}", data.grid.model),
            source,
            sweep: Some(data),
            ..Input::default()
        }
    }
}
