//! One take-off simulated (`takeoff simulate`): from a model and parameter values, or
//! again from a fitted result (`--from`).

use crate::curves::{model_of, params_of};
use crate::model::ModelSpec;
use takeoff_fit::FitResult;
use takeoff_model::{Model, SimSettings, Simulation, Summary, TakeOff};
use takeoff_report::document::Document;

/// What to simulate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulateOptions {
    /// The model; default two-mass.
    pub model: ModelSpec,
    /// Parameter values, in the unit of the name or declaration (`k`, N/m); the others
    /// take their declared defaults (the paper's means).
    pub set: Vec<(String, f64)>,
    /// When the foot leaves the ground (`--take-off`; see [`crate::FitOptions::takeoff`]).
    pub takeoff: TakeOff,
}

/// The default model of `simulate` (and `sweep`).
pub const DEFAULT_SIMULATE_MODEL: &str = "two-mass";

/// A simulated take-off.
pub struct Simulated {
    /// The model.
    pub model: Model,
    /// Its parameter values, in the model's order.
    pub params: Vec<f64>,
    /// The parameters that took their declared default.
    pub defaulted: Vec<&'static str>,
    /// The simulation.
    pub simulation: Simulation,
    /// Its summary (contact time, x_JUMP, Δr_MAX, F_MAX, passive peak).
    pub summary: Summary,
    /// The fitted result it was simulated from, as its document names it (for
    /// `simulate --from`).
    pub from: Option<String>,
    /// The take-off criterion it was simulated with.
    pub takeoff: TakeOff,
}

/// Simulates `opts.model` (default two-mass) with `opts.set` over its defaults.
pub fn simulate(opts: &SimulateOptions) -> anyhow::Result<Simulated> {
    let r = opts.model.resolve(DEFAULT_SIMULATE_MODEL, &[], &opts.set)?;
    let settings = SimSettings {
        takeoff: opts.takeoff,
        ..SimSettings::DEFAULT
    };
    let simulation = r.model.simulate(&r.params, &settings)?;
    let summary = simulation.summary();
    Ok(Simulated {
        model: r.model,
        params: r.params,
        defaulted: r.defaulted,
        simulation,
        summary,
        from: None,
        takeoff: opts.takeoff,
    })
}

/// Simulates the model of a fitted result again at its fitted values, `set` over them
/// (the result's simulation settings; the touch-down shift does not apply).
pub fn simulate_result(
    result: &FitResult,
    set: &[(String, f64)],
    from: &str,
) -> anyhow::Result<Simulated> {
    let model = model_of(result)?;
    let mut params = params_of(&model, result)?;
    for (name, value) in set {
        params[model.index_of(name)?] = *value;
    }
    model.check(&params)?;
    let takeoff = result.settings.simulation.takeoff;
    let simulation = model
        .simulate(&params, &result.settings.simulation)
        .or_else(|_| {
            model.simulate(
                &params,
                &SimSettings {
                    takeoff,
                    ..SimSettings::DEFAULT
                },
            )
        })?;
    let summary = simulation.summary();
    Ok(Simulated {
        model,
        params,
        defaulted: Vec::new(),
        simulation,
        summary,
        from: Some(from.to_string()),
        takeoff,
    })
}

impl Simulated {
    /// Whether the jumper took off.
    pub fn took_off(&self) -> bool {
        self.simulation.took_off()
    }

    /// The parameters as a JSON object: name → {value, unit, defaulted}.
    pub fn params_json(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        for (s, v) in self.model.params().iter().zip(&self.params) {
            map.insert(
                s.name.to_string(),
                serde_json::json!({
                    "value": v,
                    "unit": s.unit,
                    "defaulted": self.defaulted.contains(&s.name),
                }),
            );
        }
        serde_json::Value::Object(map)
    }

    /// The simulation's document (`takeoff simulate --json`): the keys every document
    /// starts with (`kind` `simulation`, `schema_version`, `tool`, `tool_version`,
    /// `trial` null, `model`), the effects, the parameters, which were defaulted, the
    /// result it was simulated from (`from`, null), then the summary.
    pub fn document(&self) -> serde_json::Value {
        use takeoff_report::document::{SCHEMA_VERSION, TOOL, TOOL_VERSION};
        let mut doc = serde_json::Map::new();
        doc.insert("kind".into(), "simulation".into());
        doc.insert("schema_version".into(), SCHEMA_VERSION.into());
        doc.insert("tool".into(), TOOL.into());
        doc.insert("tool_version".into(), TOOL_VERSION.into());
        doc.insert("trial".into(), serde_json::Value::Null);
        doc.insert("model".into(), self.model.name().into());
        doc.insert(
            "effects".into(),
            serde_json::to_value(self.model.effect_names()).expect("names serialise"),
        );
        doc.insert("parameters".into(), self.params_json());
        doc.insert(
            "defaulted".into(),
            serde_json::to_value(&self.defaulted).expect("names serialise"),
        );
        doc.insert(
            "from".into(),
            self.from
                .clone()
                .map_or(serde_json::Value::Null, serde_json::Value::from),
        );
        doc.insert("take_off".into(), self.takeoff.as_str().into());
        let summary = serde_json::to_value(&self.summary).expect("a summary serialises");
        if let serde_json::Value::Object(m) = summary {
            doc.extend(m);
        }
        serde_json::Value::Object(doc)
    }

    /// The time series every `dt` seconds from touch-down to take-off, as CSV
    /// (docs/formats.md).
    pub fn time_series_csv(&self, dt: f64) -> String {
        time_series_csv(&self.simulation, dt)
    }
}

/// The time series every `dt` from touch-down to take-off as CSV.
pub fn time_series_csv(sim: &Simulation, dt: f64) -> String {
    use std::fmt::Write as _;
    let rows = sim.time_series(dt);
    let extra: Vec<&'static str> = rows
        .first()
        .map(|r| r.outputs.iter().map(|o| o.0).collect())
        .unwrap_or_default();
    let mut out = String::from(TIME_SERIES_HEADER);
    for e in &extra {
        out.push(',');
        out.push_str(e);
    }
    out.push('\n');
    for r in rows {
        let k = r
            .k_dyn_n_per_m
            .map(|k| format!("{k:.3}"))
            .unwrap_or_default();
        let _ = write!(
            out,
            "{:.6},{:.4},{:.4},{:.7},{:.7},{:.7},{:.7},{},{:.6},{:.6},{:.7},{:.5},{:.4},{:.7}",
            r.time_s,
            r.fx_n,
            r.fy_n,
            r.cg.pos.x,
            r.cg.pos.y,
            r.leg_length_m,
            r.rest_length_m,
            k,
            r.cg.vel.x,
            r.cg.vel.y,
            r.shortening_m,
            r.leg_angle_deg,
            r.leg_force_n,
            r.cop_x_m
        );
        for (_, v) in &r.outputs {
            let _ = write!(out, ",{v:.7}");
        }
        out.push('\n');
    }
    out
}

/// The header of the time series CSV, before the effects' own outputs.
pub const TIME_SERIES_HEADER: &str = "time_s,fx_N,fy_N,cg_x_m,cg_y_m,body_distance_m,rest_length_m,k_dyn_N_per_m,cg_vx_m_s,cg_vy_m_s,shortening_m,leg_angle_deg,leg_force_N,cop_x_m";

/// The fit a result document holds: a fit's, a diagnosis's fit, a ladder's rung
/// (`rung`, default the last).
pub fn fit_in(doc: Document, rung: Option<usize>) -> anyhow::Result<FitResult> {
    match doc {
        Document::Fit(d) => Ok(d.result),
        Document::Diagnosis(d) => Ok(d.fit.result),
        Document::Ladder(d) => {
            let n = d.rungs.len();
            let i = rung.unwrap_or(n.saturating_sub(1));
            d.rungs.into_iter().nth(i).map(|r| r.fit).ok_or_else(|| {
                anyhow::anyhow!(
                    "--rung {i}: the ladder has rungs 0 to {}",
                    n.saturating_sub(1)
                )
            })
        }
        other => anyhow::bail!(
            "a {} document holds no fit to simulate; give a fit, diagnosis or ladder result",
            other.kind()
        ),
    }
}
