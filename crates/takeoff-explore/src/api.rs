//! The page's JSON API: one trial, any model of the library's (and discovered) effects,
//! parameter values from the sliders.
//!
//! | call | body | answer |
//! |---|---|---|
//! | `GET /api/init` | | the trial (compared samples, body weight), the effects, the start |
//! | `POST /api/simulate` | `{effects, params}` | model forces, RMSE, summary, parameter declarations |
//! | `POST /api/map` | `{effects, params}` | x_JUMP over angle of attack × k |
//! | `POST /api/fit` | `{effects, params}` | a job: Levenberg–Marquardt from `params` |
//! | `POST /api/diagnose` | `{effects, params}` | a job: fit from `params`, then the diagnosis |
//! | `GET /api/job?id=N` | | the job's progress, then its outcome |
//! | `POST /api/curves.csv` | `{effects, params}` | the curves as `takeoff fit --curves` writes them |
//! | `POST /api/document` | `{effects, params}` | the `takeoff simulate --json` document of the values |
//!
//! `params` maps parameter names to values; those not given take the trial's touch-down
//! values, then the declared defaults. Requests with the `X-Client` header are coalesced
//! per client ([`Session::handle`]).

use crate::http::{Request, Response};
use serde_json::{json, Value};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use takeoff_app::{FitOptions, Trial};
use takeoff_fit::{FitProblem, ProblemSettings, TOUCHDOWN_SHIFT};
use takeoff_model::{Model, Registry, SimSettings, TOUCHDOWN_LEN};

/// The most effects a request may name, and parameters it may set.
const MAX_NAMES: usize = 64;
/// The most clients tracked for coalescing.
const MAX_CLIENTS: usize = 64;
/// Cells per axis of the map.
const MAP_CELLS: usize = 25;

/// Where the sliders start.
#[derive(Debug, Clone, Default)]
pub struct Start {
    /// The effects of the model (a preset's, or a result's).
    pub effects: Vec<String>,
    /// Values by name over the trial's touch-down values and the defaults (a result's
    /// fitted values, `touchdown_shift_s` included).
    pub params: Vec<(String, f64)>,
    /// Where the start comes from, for the page (`two-mass`, `fit.json`).
    pub label: String,
}

/// One trial explored: what every request works on.
pub struct Session {
    trial: Trial,
    registry: Registry,
    discovered: Vec<String>,
    start: Start,
    problems: Mutex<HashMap<Vec<String>, Arc<FitProblem>>>,
    clients: Mutex<HashMap<String, Arc<Client>>>,
    jobs: Mutex<Vec<Arc<Job>>>,
}

/// A client's coalescing slot: the newest request's number, and the lock its
/// simulations take in turn.
#[derive(Default)]
struct Client {
    newest: AtomicUsize,
    busy: Mutex<bool>,
    free: Condvar,
}

/// A background fit or diagnosis.
struct Job {
    kind: &'static str,
    problem: Arc<FitProblem>,
    budget: usize,
    stage: Mutex<String>,
    outcome: Mutex<Option<Result<Value, String>>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// An error answered as 4xx with a message.
struct Bad(u16, String);

impl<E: std::fmt::Display> From<E> for Bad {
    fn from(e: E) -> Bad {
        Bad(422, e.to_string())
    }
}

fn bad<T>(msg: impl Into<String>) -> Result<T, Bad> {
    Err(Bad(400, msg.into()))
}

/// The values a request asks for.
struct Asked {
    effects: Vec<String>,
    params: Vec<(String, f64)>,
}

impl Session {
    /// A session on `trial`, starting from `start`; `registry` holds the library's effects
    /// and any discovered ones (named in `discovered`).
    pub fn new(trial: Trial, registry: Registry, discovered: Vec<String>, start: Start) -> Session {
        Session {
            trial,
            registry,
            discovered,
            start,
            problems: Mutex::new(HashMap::new()),
            clients: Mutex::new(HashMap::new()),
            jobs: Mutex::new(Vec::new()),
        }
    }

    /// A session on `trial` with a preset or an effect list (`two-mass`,
    /// `leg-spring,cop-shift`) at the trial's touch-down values and the defaults.
    pub fn with_model(trial: Trial, model: &str) -> anyhow::Result<Session> {
        let spec = if model.contains(',') {
            takeoff_app::ModelSpec {
                model: None,
                effects: Some(model.split(',').map(|s| s.trim().to_string()).collect()),
            }
        } else {
            takeoff_app::ModelSpec::preset(model)
        };
        let m = spec.model(takeoff_app::DEFAULT_MODEL)?;
        let start = Start {
            effects: m.effect_names().iter().map(|s| s.to_string()).collect(),
            params: Vec::new(),
            label: m.name().to_string(),
        };
        Ok(Session::new(trial, Registry::builtin(), Vec::new(), start))
    }

    /// A session on `trial` at a fitted result's model and values (its discovered
    /// effects registered).
    pub fn from_result(
        trial: Trial,
        result: &takeoff_fit::FitResult,
        label: &str,
    ) -> anyhow::Result<Session> {
        let registry = Registry::builtin_with(&result.discovered_effects).map_err(|e| {
            anyhow::anyhow!("the result's discovered effect cannot be rebuilt: {e}")
        })?;
        let builtin = Registry::builtin().names();
        let discovered = registry
            .names()
            .into_iter()
            .filter(|n| !builtin.contains(n))
            .map(str::to_string)
            .collect();
        let model = Model::from_effect_names(&result.effects, &registry)?;
        let mut params = Vec::new();
        for s in model
            .params()
            .iter()
            .chain(std::iter::once(&TOUCHDOWN_SHIFT))
        {
            if let Some(v) = result.parameters.value(s.name) {
                params.push((s.name.to_string(), v));
            }
        }
        let start = Start {
            effects: result.effects.clone(),
            params,
            label: label.to_string(),
        };
        Ok(Session::new(trial, registry, discovered, start))
    }

    /// Answers an `/api/…` request (host and token already checked).
    pub fn handle(&self, req: &Request) -> Response {
        let r = match (req.method.as_str(), req.path.as_str()) {
            ("GET", "/api/init") => self.init(),
            ("POST", "/api/simulate") => self.coalesced(req, |a| self.simulate(a)),
            ("POST", "/api/map") => self.coalesced(req, |a| self.map(a)),
            ("POST", "/api/fit") => self.asked(req).and_then(|a| self.start_job("fit", a)),
            ("POST", "/api/diagnose") => {
                self.asked(req).and_then(|a| self.start_job("diagnose", a))
            }
            ("GET", "/api/job") => self.job(req),
            ("POST", "/api/curves.csv") => {
                return match self.asked(req).and_then(|a| self.curves_csv(a)) {
                    Ok(csv) => Response::of("text/csv; charset=utf-8", csv)
                        .with_header("Content-Disposition", "attachment; filename=\"curves.csv\""),
                    Err(Bad(s, m)) => Response::text(s, m),
                }
            }
            ("POST", "/api/document") => self.asked(req).and_then(|a| self.document(a)),
            (_, "/api/init" | "/api/job") => Err(Bad(405, "use GET".into())),
            (
                _,
                "/api/simulate" | "/api/map" | "/api/fit" | "/api/diagnose" | "/api/curves.csv"
                | "/api/document",
            ) => Err(Bad(405, "use POST".into())),
            _ => Err(Bad(404, "no such call".into())),
        };
        match r {
            Ok(v) => Response::json(200, &v),
            Err(Bad(status, msg)) => Response::json(status, &json!({ "error": msg })),
        }
    }

    /// Runs `work` for the request, at most one at a time per `X-Client`, dropping a
    /// waiting request when a newer one of the same client arrives (answered 409,
    /// `superseded`): a slider storm never queues more than one simulation.
    fn coalesced(
        &self,
        req: &Request,
        work: impl FnOnce(Asked) -> Result<Value, Bad>,
    ) -> Result<Value, Bad> {
        let asked = self.asked(req)?;
        let Some(id) = req.header("x-client") else {
            return work(asked);
        };
        if id.len() > 64 {
            return bad("X-Client is too long");
        }
        let client = {
            let mut clients = lock(&self.clients);
            if !clients.contains_key(id) && clients.len() >= MAX_CLIENTS {
                return Err(Bad(429, "too many clients".into()));
            }
            Arc::clone(clients.entry(id.to_string()).or_default())
        };
        let me = client.newest.fetch_add(1, Ordering::SeqCst) + 1;
        let mut busy = lock(&client.busy);
        while *busy {
            busy = client.free.wait(busy).unwrap_or_else(|e| e.into_inner());
        }
        if client.newest.load(Ordering::SeqCst) != me {
            return Err(Bad(409, "superseded by a newer request".into()));
        }
        *busy = true;
        drop(busy);
        let out = work(asked);
        *lock(&client.busy) = false;
        client.free.notify_all();
        out
    }

    /// Parses `{effects, params}`.
    fn asked(&self, req: &Request) -> Result<Asked, Bad> {
        let v: Value = match serde_json::from_slice(&req.body) {
            Ok(v) => v,
            Err(e) => return bad(format!("the body is not JSON: {e}")),
        };
        let effects = match v.get("effects") {
            None => self.start.effects.clone(),
            Some(Value::Array(list)) if list.len() <= MAX_NAMES => list
                .iter()
                .map(|e| e.as_str().map(str::to_string))
                .collect::<Option<Vec<_>>>()
                .ok_or(Bad(400, "effects: a list of names".into()))?,
            Some(_) => return bad("effects: a list of at most 64 names"),
        };
        let params = match v.get("params") {
            None => Vec::new(),
            Some(Value::Object(map)) if map.len() <= MAX_NAMES => map
                .iter()
                .map(|(k, v)| v.as_f64().filter(|x| x.is_finite()).map(|x| (k.clone(), x)))
                .collect::<Option<Vec<_>>>()
                .ok_or(Bad(400, "params: finite numbers by name".into()))?,
            Some(_) => return bad("params: an object of at most 64 numbers"),
        };
        Ok(Asked { effects, params })
    }

    /// The fitting problem of a list of effects (cached): the trial's compared samples,
    /// the default free list, `takeoff fit`'s weights and margin.
    fn problem(&self, effects: &[String]) -> Result<Arc<FitProblem>, Bad> {
        let mut key = effects.to_vec();
        key.sort();
        key.dedup();
        if let Some(p) = lock(&self.problems).get(&key) {
            return Ok(Arc::clone(p));
        }
        let p = Arc::new(self.new_problem(&key)?);
        let mut cache = lock(&self.problems);
        if cache.len() >= 32 {
            cache.clear();
        }
        cache.insert(key, Arc::clone(&p));
        Ok(p)
    }

    fn new_problem(&self, effects: &[String]) -> Result<FitProblem, Bad> {
        let model = Model::from_effect_names(effects, &self.registry)?;
        let mut base = model.defaults();
        for (name, v) in self.trial.touchdown_params().iter().chain(&self.trial.sets) {
            if let Ok(i) = model.index_of(name) {
                base[i] = *v;
            }
        }
        let opts = FitOptions::default();
        let free = opts.free_names(&model)?;
        let free: Vec<&str> = free.iter().map(String::as_str).collect();
        let settings = ProblemSettings {
            weights: opts.weights()?,
            margin_s: opts.margin_s,
            simulation: SimSettings::DEFAULT,
        };
        let p = FitProblem::new(model, base, &free, self.trial.measurement.clone(), settings)?;
        Ok(p.with_censoring(takeoff_app::trial::censoring(&self.trial.loaded)))
    }

    /// The problem and the full parameter vector (model, then the shift) of a request:
    /// the start's values, then the request's, each clamped to its bounds.
    fn resolve(&self, a: &Asked) -> Result<(Arc<FitProblem>, Vec<f64>), Bad> {
        let problem = self.problem(&a.effects)?;
        let mut p = problem.base().to_vec();
        for (name, v) in self.start.params.iter().chain(&a.params) {
            if let Some(i) = problem.specs().iter().position(|s| s.name == name) {
                let s = &problem.specs()[i];
                p[i] = v.clamp(s.lower, s.upper);
            }
        }
        Ok((problem, p))
    }

    fn init(&self) -> Result<Value, Bad> {
        let problem = self.problem(&self.start.effects)?;
        let (_, params) = self.resolve(&Asked {
            effects: self.start.effects.clone(),
            params: Vec::new(),
        })?;
        let start: serde_json::Map<String, Value> = problem
            .specs()
            .iter()
            .zip(&params)
            .map(|(s, v)| (s.name.to_string(), json!(v)))
            .collect();
        let effects: Vec<Value> = self
            .registry
            .effects()
            .iter()
            .map(|e| {
                json!({
                    "name": e.name(),
                    "description": e.description(),
                    "discovered": self.discovered.iter().any(|d| d == e.name()),
                })
            })
            .collect();
        let m = problem.measurement();
        Ok(json!({
            "trial": self.trial.path.display().to_string(),
            "body_weight_N": problem.body_weight(),
            "mass_kg": m.mass_kg,
            "measured_contact_time_s": m.contact_time_s,
            "margin_s": problem.margin_s(),
            "times": problem.times(),
            "fx": problem.fx(),
            "fy": problem.fy(),
            "effects": effects,
            "start": { "effects": self.start.effects, "params": start, "label": self.start.label },
        }))
    }

    /// The declarations of the problem's parameters, for the sliders.
    fn specs_json(&self, problem: &FitProblem) -> Vec<Value> {
        let model = problem.model();
        let given = problem.base();
        problem
            .specs()
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let group = if i < TOUCHDOWN_LEN || i >= model.len() {
                    "touch-down"
                } else {
                    model.owner_of(i).map_or("", |e| e.name())
                };
                json!({
                    "name": s.name, "unit": s.unit, "description": s.description,
                    "default": s.default, "default_source": s.default_source,
                    "lower": s.lower, "upper": s.upper, "typical": [s.typical.0, s.typical.1],
                    "scale": s.scale, "neutral": s.neutral, "group": group,
                    "given": given[i], "free": problem.free().contains(&i),
                })
            })
            .collect()
    }

    fn simulate(&self, a: Asked) -> Result<Value, Bad> {
        let clock = std::time::Instant::now();
        let (problem, p) = self.resolve(&a)?;
        let model = problem.model();
        let n = model.len();
        let eval = problem.evaluate(&p);
        let ns = problem.n_samples();
        let bw = problem.body_weight();
        let (sx, sy) = eval
            .residuals
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(x, y), (i, r)| {
                let e = r * bw;
                if i < ns {
                    (x + e * e, y)
                } else {
                    (x, y + e * e)
                }
            });
        let (fx, fy): (Vec<f64>, Vec<f64>) = match problem.model_forces(&p) {
            Some((f, _, _)) => f.iter().map(|v| (v.x, v.y)).unzip(),
            None => (vec![0.0; ns], vec![0.0; ns]),
        };
        let summary = match model.simulate(&p[..n], &SimSettings::DEFAULT) {
            Ok(sim) => serde_json::to_value(sim.summary())?,
            Err(e) => json!({ "error": e.to_string() }),
        };
        let params: serde_json::Map<String, Value> = problem
            .specs()
            .iter()
            .zip(&p)
            .map(|(s, v)| (s.name.to_string(), json!(v)))
            .collect();
        Ok(json!({
            "model": model.name(),
            "effects": model.effect_names(),
            "specs": self.specs_json(&problem),
            "params": params,
            "fx_model": fx,
            "fy_model": fy,
            "took_off": eval.took_off,
            "rmse_N": ((sx + sy) / (2 * ns) as f64).sqrt(),
            "rmse_fx_N": (sx / ns as f64).sqrt(),
            "rmse_fy_N": (sy / ns as f64).sqrt(),
            "summary": summary,
            "server_ms": clock.elapsed().as_secs_f64() * 1e3,
        }))
    }

    /// x_JUMP over angle of attack × k at the other values of the request (Fig. 5).
    fn map(&self, a: Asked) -> Result<Value, Bad> {
        let (problem, p) = self.resolve(&a)?;
        let model = problem.model();
        let (ia, ik) = (model.index_of("angle_of_attack_deg")?, model.index_of("k")?);
        let range = |i: usize| {
            let s = &model.params()[i];
            (s.typical.0.min(p[i]), s.typical.1.max(p[i]))
        };
        let (a0, a1) = range(ia);
        let (k0, k1) = range(ik);
        let x = takeoff_model::sweep::Axis::new("angle_of_attack_deg", a0, a1, MAP_CELLS);
        let y = takeoff_model::sweep::Axis::new("k", k0, k1, MAP_CELLS);
        let grid = takeoff_model::sweep::sweep(
            model,
            &p[..model.len()],
            &x,
            &y,
            &SimSettings::DEFAULT,
            &|| {},
        )?;
        Ok(json!({
            "x_name": "angle_of_attack_deg", "y_name": "k",
            "x_values": grid.x_values, "y_values": grid.y_values,
            "x_jump_m": grid.x_jump_m,
            "current": [p[ia], p[ik]],
        }))
    }

    fn start_job(&self, kind: &'static str, a: Asked) -> Result<Value, Bad> {
        {
            let jobs = lock(&self.jobs);
            if jobs.iter().any(|j| lock(&j.outcome).is_none()) {
                return Err(Bad(409, "a fit is running; wait for it".into()));
            }
        }
        let (cached, p) = self.resolve(&a)?;
        let problem = Arc::new(self.new_problem(&a.effects)?);
        drop(cached);
        let opts = FitOptions {
            bootstrap: 0,
            ..FitOptions::default()
        };
        let fo = opts.fit_options()?;
        let job = Arc::new(Job {
            kind,
            budget: fo.lm_patience * (problem.n_free() + 1) * FIT_ROUNDS,
            problem: Arc::clone(&problem),
            stage: Mutex::new("fitting".into()),
            outcome: Mutex::new(None),
        });
        let id = {
            let mut jobs = lock(&self.jobs);
            if jobs.len() >= 1000 {
                jobs.clear();
            }
            jobs.push(Arc::clone(&job));
            jobs.len() - 1
        };
        let trial = self.trial.clone();
        let worker = Arc::clone(&job);
        std::thread::Builder::new()
            .name("explore-fit".into())
            .spawn(move || {
                let work = std::panic::AssertUnwindSafe(|| run_job(&worker, trial, &p, &fo));
                let out = std::panic::catch_unwind(work)
                    .unwrap_or_else(|_| Err("the fit failed (internal error)".into()));
                *lock(&worker.outcome) = Some(out);
            })
            .map_err(|e| Bad(500, e.to_string()))?;
        Ok(json!({ "job": id, "kind": kind }))
    }

    fn job(&self, req: &Request) -> Result<Value, Bad> {
        let id: usize = req
            .param("id")
            .and_then(|s| s.parse().ok())
            .ok_or(Bad(400, "id: a job number".into()))?;
        let job = lock(&self.jobs)
            .get(id)
            .cloned()
            .ok_or(Bad(404, "no such job".into()))?;
        let evaluations = job.problem.evaluations();
        let progress = (evaluations as f64 / job.budget.max(1) as f64).min(0.99);
        let stage = lock(&job.stage).clone();
        let outcome = lock(&job.outcome).clone();
        Ok(match &outcome {
            None => json!({ "kind": job.kind, "done": false, "stage": stage,
                            "evaluations": evaluations, "progress": progress }),
            Some(Ok(v)) => json!({ "kind": job.kind, "done": true, "evaluations": evaluations,
                                   "progress": 1.0, "outcome": v }),
            Some(Err(e)) => json!({ "kind": job.kind, "done": true, "error": e }),
        })
    }

    fn curves_csv(&self, a: Asked) -> Result<String, Bad> {
        let (problem, p) = self.resolve(&a)?;
        let forces = problem.model_forces(&p).map(|f| f.0).unwrap_or_default();
        let rows = problem
            .times()
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let f = forces.get(k).copied().unwrap_or(takeoff_model::Vec2::ZERO);
                takeoff_app::CurveRow {
                    rung: 0,
                    time_s: *t,
                    fx_measured_n: problem.fx()[k],
                    fy_measured_n: problem.fy()[k],
                    fx_model_n: f.x,
                    fy_model_n: f.y,
                }
            })
            .collect();
        let curves = takeoff_app::Curves {
            models: vec![problem.model().name().to_string()],
            rows,
            body_weight_n: problem.body_weight(),
            touchdown_s: self.trial.loaded.contact.touchdown_s,
        };
        Ok(curves.to_csv())
    }

    fn document(&self, a: Asked) -> Result<Value, Bad> {
        let (problem, p) = self.resolve(&a)?;
        let model = problem.model().clone();
        let n = model.len();
        let simulation = model.simulate(&p[..n], &SimSettings::DEFAULT)?;
        let summary = simulation.summary();
        let sim = takeoff_app::Simulated {
            model,
            params: p[..n].to_vec(),
            defaulted: Vec::new(),
            simulation,
            summary,
            from: None,
            takeoff: SimSettings::DEFAULT.takeoff,
        };
        Ok(sim.document())
    }
}

/// Rounds of Levenberg–Marquardt "fit from here" runs at most, each from the last's end,
/// until one converges with the RMSE falling by at most 1e-6 relative (or a round ends
/// worse): one round's budget (`--patience` × (free + 1)) can end short of the optimum
/// from a start far from it.
pub const FIT_ROUNDS: usize = 4;

/// Fits from `p` (and for a diagnosis, diagnoses the fit); the outcome for the page.
fn run_job(
    job: &Job,
    trial: Trial,
    p: &[f64],
    fo: &takeoff_fit::FitOptions,
) -> Result<Value, String> {
    let problem = &job.problem;
    let mut start = p.to_vec();
    let mut outcome = takeoff_fit::refine_from(problem, &start, fo, &|_| {});
    for _ in 1..FIT_ROUNDS {
        let before = outcome.result.rmse_n;
        start = outcome.artefacts.params().to_vec();
        let next = takeoff_fit::refine_from(problem, &start, fo, &|_| {});
        // A round from the last's end that ends no worse (within rounding) is kept: from
        // the optimum it converges at once, and says so.
        if next.result.rmse_n > before * (1.0 + 1e-12) {
            break;
        }
        outcome = next;
        if outcome.result.converged && before - outcome.result.rmse_n <= 1e-6 * before {
            break;
        }
    }
    let mut result = outcome.result;
    result.label_sources(|name| trial.source_of(name));
    takeoff_app::fitting::never_converged_without_a_cost(&mut result);
    let doc = takeoff_report::document::FitDocument::new(
        result.clone(),
        trial.path.display().to_string(),
        trial.read_options_json(),
        trial.contact_record(),
    );
    let params: serde_json::Map<String, Value> = problem
        .specs()
        .iter()
        .zip(outcome.artefacts.params())
        .map(|(s, v)| (s.name.to_string(), json!(v)))
        .collect();
    let mut out = json!({
        "params": params,
        "rmse_N": result.rmse_n,
        "converged": result.converged,
        "document": serde_json::to_value(&doc).map_err(|e| e.to_string())?,
    });
    if job.kind == "diagnose" {
        *lock(&job.stage) = "diagnosing".into();
        let fitted = takeoff_app::Fitted {
            trial,
            problem: rebuild(problem).map_err(|e| e.to_string())?,
            result,
            artefacts: outcome.artefacts,
            touchdown_opts: FitOptions::default()
                .touchdown_check()
                .map_err(|e| e.to_string())?,
            nested_note: None,
        };
        let opts = takeoff_app::DiagnoseOptions {
            fit: FitOptions {
                bootstrap: 0,
                ..FitOptions::default()
            },
            ..takeoff_app::DiagnoseOptions::default()
        };
        let stage = |e: takeoff_app::Progress<'_>| {
            if let takeoff_app::Progress::Fit(takeoff_fit::FitProgress::Candidate {
                name,
                index,
                of,
            }) = e
            {
                *lock(&job.stage) = format!("refitting with {name} ({index} of {of})");
            }
        };
        let monitor = takeoff_app::FnMonitor(stage, || false);
        let d = takeoff_app::fitting::diagnose_fitted(fitted, &opts, &monitor)
            .map_err(|e| e.to_string())?;
        let doc = serde_json::to_value(d.document()).map_err(|e| e.to_string())?;
        out["diagnosis"] = doc;
    }
    Ok(out)
}

/// A problem like `p` (the same model, start, free list, settings and censoring), owned.
fn rebuild(p: &FitProblem) -> anyhow::Result<FitProblem> {
    let free: Vec<&str> = p.free_specs().iter().map(|s| s.name).collect();
    Ok(FitProblem::new(
        p.model().clone(),
        p.base().to_vec(),
        &free,
        p.measurement().clone(),
        p.problem_settings(),
    )?
    .with_censoring(p.censoring()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn session() -> Arc<Session> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/trials/demo.csv"
        );
        let trial = Trial::read(path.as_ref(), &takeoff_app::ReadSettings::default()).unwrap();
        Arc::new(Session::with_model(trial, "two-mass").unwrap())
    }

    fn request(client: &str) -> Request {
        Request {
            method: "POST".into(),
            path: "/api/simulate".into(),
            query: Vec::new(),
            headers: vec![("x-client".into(), client.into())],
            body: b"{}".to_vec(),
        }
    }

    /// Runs a request of `client` whose work takes `ms`, in a thread; its status and value.
    fn spawn(
        s: &Arc<Session>,
        client: &'static str,
        ms: u64,
        tag: i64,
    ) -> std::thread::JoinHandle<(u16, Value)> {
        let s = Arc::clone(s);
        std::thread::spawn(move || {
            let r = s.coalesced(&request(client), |_| {
                std::thread::sleep(Duration::from_millis(ms));
                Ok(json!(tag))
            });
            match r {
                Ok(v) => (200, v),
                Err(Bad(status, _)) => (status, Value::Null),
            }
        })
    }

    #[test]
    fn a_storm_runs_one_request_at_a_time_and_keeps_only_the_newest_waiting() {
        let s = session();
        let first = spawn(&s, "a", 400, 1);
        std::thread::sleep(Duration::from_millis(80));
        let waiting: Vec<_> = (2..6)
            .map(|i| {
                let h = spawn(&s, "a", 0, i);
                std::thread::sleep(Duration::from_millis(30));
                h
            })
            .collect();
        // Another client is not held up by the first's storm.
        let t0 = Instant::now();
        assert_eq!(spawn(&s, "b", 0, 9).join().unwrap(), (200, json!(9)));
        assert!(t0.elapsed() < Duration::from_millis(200));
        assert_eq!(first.join().unwrap(), (200, json!(1)));
        let got: Vec<(u16, Value)> = waiting.into_iter().map(|h| h.join().unwrap()).collect();
        assert_eq!(
            got,
            vec![
                (409, Value::Null),
                (409, Value::Null),
                (409, Value::Null),
                (200, json!(5))
            ]
        );
    }

    #[test]
    fn the_start_and_a_simulation_carry_what_the_page_draws() {
        let s = session();
        let init = s.init().ok().unwrap();
        assert_eq!(
            init["start"]["effects"],
            json!(["leg-spring", "leg-lengthening", "swing-mass"])
        );
        let n = init["times"].as_array().unwrap().len();
        let a = Asked {
            effects: vec!["leg-spring".into()],
            params: vec![("k".into(), 1e9)],
        };
        let v = s.simulate(a).ok().unwrap();
        assert_eq!(v["model"], "spring-mass");
        assert_eq!(v["fx_model"].as_array().unwrap().len(), n);
        // Clamped to the declared upper bound.
        assert_eq!(v["params"]["k"], json!(100000.0));
    }
}
