//! The native module of the `takeoff` Python package (`takeoff._native`).
//!
//! A thin front-end over `takeoff-app`, as the `takeoff` binary is: it turns
//! Python keyword arguments into the app crate's option structs (the same
//! names as the command line's options, `-` written `_`), makes one call
//! with the GIL released, and returns the result document as JSON text
//! (byte for byte what `--out` writes) with the curves as CSV text (what
//! `--curves` writes). The Python layer (`takeoff/__init__.py`) wraps those
//! in objects with DataFrames.
//!
//! Long calls release the GIL and watch for Ctrl-C: the app crate asks its
//! [`Monitor`] at every step whether to stop, and the monitor checks
//! Python's signals on the thread that made the call. A stopped call raises
//! `KeyboardInterrupt`; a batch keeps the jumps already written.
//!
//! Errors are raised as the classes of `takeoff.errors`: `BadInput` (the
//! command line's exit 2: the message names the file, the line and the
//! fix), `NotConverged` is not an error (the document says so in
//! `status`), `TakeoffError` for work that failed (exit 1).

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::thread::ThreadId;
use takeoff_app::{
    BatchOptions, DiagnoseOptions, FitOptions, LadderOptions, ModelSpec, Monitor, Progress,
    ReadSettings, SimulateOptions, Trial,
};

/// The keyword arguments of one call, taken one by one; what is left at the
/// end was not understood and is refused by name.
struct Kwargs<'py> {
    dict: Bound<'py, PyDict>,
    function: &'static str,
}

impl<'py> Kwargs<'py> {
    fn new(
        dict: Option<&Bound<'py, PyDict>>,
        py: Python<'py>,
        function: &'static str,
    ) -> PyResult<Self> {
        takeoff_app::limits::threads_from_env()
            .map_err(|e| PyValueError::new_err(format!("{function}(): {e}")))?;
        let dict = match dict {
            Some(d) => d.copy()?,
            None => PyDict::new(py),
        };
        Ok(Kwargs { dict, function })
    }

    /// The value of `key` (removed from the arguments), `None` when absent
    /// or given as `None`.
    fn take<T: FromPyObjectOwned<'py>>(&self, key: &str) -> PyResult<Option<T>> {
        let Some(v) = self.dict.get_item(key)? else {
            return Ok(None);
        };
        self.dict.del_item(key)?;
        if v.is_none() {
            return Ok(None);
        }
        v.extract::<T>().map(Some).map_err(|e| {
            let e: PyErr = e.into();
            PyTypeError::new_err(format!(
                "{}(): {key}={}: {}",
                self.function,
                v.repr().map(|r| r.to_string()).unwrap_or_default(),
                e
            ))
        })
    }

    /// A list of names given as a list of strings or one comma-separated
    /// string (as the command line takes it).
    fn names(&self, key: &str) -> PyResult<Option<Vec<String>>> {
        let Some(v) = self.dict.get_item(key)? else {
            return Ok(None);
        };
        self.dict.del_item(key)?;
        if v.is_none() {
            return Ok(None);
        }
        if let Ok(s) = v.cast::<PyString>() {
            return Ok(Some(
                s.to_string()
                    .split(',')
                    .map(|x| x.trim().to_string())
                    .filter(|x| !x.is_empty())
                    .collect(),
            ));
        }
        v.extract::<Vec<String>>().map(Some).map_err(|_| {
            PyTypeError::new_err(format!(
                "{}(): {key} takes a list of names or one comma-separated string",
                self.function
            ))
        })
    }

    /// `set`: a mapping of parameter names to values, in SI units (the unit
    /// the name says), in the order given.
    fn sets(&self) -> PyResult<Vec<(String, f64)>> {
        let Some(v) = self.dict.get_item("set")? else {
            return Ok(Vec::new());
        };
        self.dict.del_item("set")?;
        if v.is_none() {
            return Ok(Vec::new());
        }
        let d = v.cast::<PyDict>().map_err(|_| {
            PyTypeError::new_err(format!(
                "{}(): set takes a dict of parameter values, e.g. set={{\"k\": 15000, \"angle_of_attack_deg\": 62}}",
                self.function
            ))
        })?;
        let mut out = Vec::new();
        for (k, val) in d.iter() {
            let name: String = k.extract()?;
            let value: f64 = val.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{}(): set[{name:?}] is not a number",
                    self.function
                ))
            })?;
            out.push((name, value));
        }
        Ok(out)
    }

    /// Refuses what was not taken, naming it.
    fn finish(self) -> PyResult<()> {
        let left: Vec<String> = self.dict.keys().iter().map(|k| k.to_string()).collect();
        if left.is_empty() {
            return Ok(());
        }
        Err(PyTypeError::new_err(format!(
            "{}() got unexpected keyword argument{} {}; see help(takeoff.{})",
            self.function,
            if left.len() == 1 { "" } else { "s" },
            left.join(", "),
            self.function
        )))
    }
}

/// The reading options of a trial (the command line's `--plate`, `--travel`,
/// `--columns`, `--rate`, `--delimiter`, `--contact`, `--baseline`, `--set`).
fn read_settings(kw: &Kwargs<'_>) -> PyResult<ReadSettings> {
    Ok(ReadSettings {
        plate: kw.take("plate")?,
        travel: kw.take("travel")?,
        columns: kw.take("columns")?,
        rate_hz: kw.take("rate")?,
        delimiter: kw.take("delimiter")?,
        contact: kw.take("contact")?,
        baseline_n: kw.take("baseline")?,
        set: kw.sets()?,
        meta: takeoff_io::TrialMeta::default(),
    })
}

/// The model: `model` (a preset or a comma-separated list of effects) or
/// `effects` (a list).
fn model_spec(kw: &Kwargs<'_>) -> PyResult<ModelSpec> {
    Ok(ModelSpec {
        model: kw.take("model")?,
        effects: kw.names("effects")?,
    })
}

/// The fitting options (`takeoff fit`'s, with its defaults).
fn fit_options(kw: &Kwargs<'_>, model: ModelSpec) -> PyResult<FitOptions> {
    let d = FitOptions::default();
    Ok(FitOptions {
        model,
        free: kw.names("free")?,
        seed: kw.take("seed")?.unwrap_or(d.seed),
        bootstrap: kw.take("bootstrap")?.unwrap_or(d.bootstrap),
        weights: kw
            .take::<(f64, f64)>("weights")?
            .map_or(d.weights, |(a, b)| [a, b]),
        margin_s: kw.take("margin")?.unwrap_or(d.margin_s),
        population: kw.take("population")?.unwrap_or(d.population),
        generations: kw.take("generations")?.unwrap_or(d.generations),
        starts: kw.take("starts")?.unwrap_or(d.starts),
        restarts: kw.take("restarts")?.unwrap_or(d.restarts),
        patience: kw.take("patience")?.unwrap_or(d.patience),
        timing: kw.take("timing")?.unwrap_or(d.timing),
        angle_tolerance_deg: kw.take("angle_tolerance")?.unwrap_or(d.angle_tolerance_deg),
        vy_tolerance_m_s: kw.take("vy_tolerance")?.unwrap_or(d.vy_tolerance_m_s),
        symmetric_stance: kw.take("symmetric_stance")?.unwrap_or(d.symmetric_stance),
        profile: kw.names("profile")?.unwrap_or_default(),
        profile_points: kw.take("profile_points")?.unwrap_or(d.profile_points),
        takeoff: take_off(kw)?.unwrap_or(d.takeoff),
    })
}

/// `take_off="ground-force"` or `"leg-force"` (`--take-off`).
fn take_off(kw: &Kwargs<'_>) -> PyResult<Option<takeoff_app::TakeOff>> {
    match kw.take::<String>("take_off")?.as_deref() {
        None => Ok(None),
        Some("ground-force") => Ok(Some(takeoff_app::TakeOff::GroundForce)),
        Some("leg-force") => Ok(Some(takeoff_app::TakeOff::LegForce)),
        Some(other) => Err(PyValueError::new_err(format!(
            "take_off={other:?}: choose \"ground-force\" (the default) or \"leg-force\" (the paper's)"
        ))),
    }
}

/// Where a trial comes from: `{"path": ...}` or `{"arrays": {...}}` (the
/// Python layer builds it).
fn read_trial(source: &Bound<'_, PyDict>, settings: &ReadSettings) -> anyhow::Result<Trial> {
    if let Some(path) = source.get_item("path").ok().flatten() {
        let path: PathBuf = path
            .extract()
            .map_err(|_| anyhow::anyhow!("the trial's path is not a path"))?;
        return Trial::read(&path, settings);
    }
    let arrays = source
        .get_item("arrays")
        .ok()
        .flatten()
        .ok_or_else(|| anyhow::anyhow!("a trial is a path or arrays"))?;
    let get = |k: &str| -> anyhow::Result<Vec<f64>> {
        arrays
            .get_item(k)
            .and_then(|v| v.extract::<Vec<f64>>())
            .map_err(|_| anyhow::anyhow!("{k}: not a sequence of numbers"))
    };
    let name: String = arrays
        .get_item("name")
        .and_then(|v| v.extract())
        .unwrap_or_else(|_| "arrays".into());
    let sidecar: String = arrays
        .get_item("sidecar")
        .and_then(|v| v.extract())
        .unwrap_or_else(|_| "{}".into());
    let name = PathBuf::from(name);
    let meta = takeoff_io::parse_sidecar(&name.with_extension("json"), sidecar.as_bytes())?;
    let arrays = takeoff_io::TrialArrays {
        name,
        time_s: get("time_s")?,
        fx_n: get("fx_N")?,
        fy_n: get("fy_N")?,
        meta,
    };
    Trial::from_arrays(&arrays, settings)
}

/// The monitor of a call from Python: checks Python's signals (Ctrl-C) on
/// the calling thread and passes progress to an optional callable.
struct PyMonitor {
    caller: ThreadId,
    stop: AtomicBool,
    error: Mutex<Option<PyErr>>,
    callback: Option<Py<PyAny>>,
}

impl PyMonitor {
    fn new(callback: Option<Py<PyAny>>) -> PyMonitor {
        PyMonitor {
            caller: std::thread::current().id(),
            stop: AtomicBool::new(false),
            error: Mutex::new(None),
            callback,
        }
    }

    fn fail(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
        self.stop.store(true, Ordering::SeqCst);
    }

    /// The Python error that stopped the call (KeyboardInterrupt, or an
    /// exception of the progress callable), if one did.
    fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }
}

/// One step of progress, as a dict for the Python callable.
fn progress_dict<'py>(py: Python<'py>, event: &Progress<'_>) -> PyResult<Bound<'py, PyDict>> {
    use takeoff_fit::FitProgress;
    let d = PyDict::new(py);
    match event {
        Progress::Fit(FitProgress::Generation { index, best, .. }) => {
            d.set_item("stage", "ga")?;
            d.set_item("generation", index)?;
            d.set_item("best_cost", best)?;
        }
        Progress::Fit(FitProgress::Refinement {
            index,
            of,
            run,
            runs,
        }) => {
            d.set_item("stage", "refinement")?;
            d.set_item("start", index)?;
            d.set_item("of", of)?;
            d.set_item("run", run)?;
            d.set_item("runs", runs)?;
        }
        Progress::Fit(FitProgress::Bootstrap { .. }) => d.set_item("stage", "bootstrap")?,
        Progress::Fit(_) => d.set_item("stage", "fit")?,
        Progress::Profile { name, done, of } => {
            d.set_item("stage", "profile")?;
            d.set_item("parameter", name)?;
            d.set_item("done", done)?;
            d.set_item("of", of)?;
        }
        Progress::Stage(s) => d.set_item("stage", s)?,
        Progress::Jump {
            trial,
            status,
            message,
            ..
        } => {
            d.set_item("stage", "jump")?;
            d.set_item("trial", trial)?;
            d.set_item("status", status)?;
            d.set_item("message", message)?;
        }
    }
    Ok(d)
}

impl Monitor for PyMonitor {
    fn progress(&self, event: Progress<'_>) {
        let Some(cb) = &self.callback else {
            return;
        };
        Python::attach(|py| {
            let r = progress_dict(py, &event).and_then(|d| cb.call1(py, (d,)).map(|_| ()));
            if let Err(e) = r {
                self.fail(e);
            }
        });
    }

    fn cancelled(&self) -> bool {
        if self.stop.load(Ordering::SeqCst) {
            return true;
        }
        // Python runs signal handlers on its main thread only; the call's
        // own thread is the one that can see a Ctrl-C.
        if std::thread::current().id() == self.caller {
            Python::attach(|py| {
                if let Err(e) = py.check_signals() {
                    self.fail(e);
                }
            });
        }
        self.stop.load(Ordering::SeqCst)
    }
}

/// The message of an error as the command line prints it: the error, then
/// each cause it does not already say ("because: …").
fn message(err: &anyhow::Error) -> String {
    let mut lines = vec![err.to_string()];
    let mut said = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !said.contains(&text) {
            lines.push(format!("because: {text}"));
        }
        said += &text;
    }
    lines.join("\n  ")
}

/// The Python exception for `err`: `KeyboardInterrupt` (or the callable's
/// own error) when the monitor stopped the call, else `BadInput` or
/// `TakeoffError` of `takeoff.errors`.
fn to_py(py: Python<'_>, monitor: &PyMonitor, err: anyhow::Error) -> PyErr {
    if err.is::<takeoff_app::Cancelled>() {
        if let Some(e) = monitor.take_error() {
            return e;
        }
        return pyo3::exceptions::PyKeyboardInterrupt::new_err("interrupted");
    }
    let failed = err.chain().any(|c| {
        matches!(
            c.downcast_ref::<takeoff_io::IoError>(),
            Some(takeoff_io::IoError::Write { .. })
        )
    });
    let class = if failed { "TakeoffError" } else { "BadInput" };
    let text = message(&err);
    match py
        .import("takeoff.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1((text.clone(),)))
    {
        Ok(e) => PyErr::from_value(e),
        Err(_) => PyValueError::new_err(text),
    }
}

fn pretty(doc: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string_pretty(doc).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Reads a trial; returns its summary as JSON text: the contact, the
/// touch-down values with their sources, the warnings, the samples.
#[pyfunction]
#[pyo3(signature = (source, options=None))]
fn read(
    py: Python<'_>,
    source: &Bound<'_, PyDict>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let kw = Kwargs::new(options, py, "read_trial")?;
    let settings = read_settings(&kw)?;
    kw.finish()?;
    let monitor = PyMonitor::new(None);
    let trial = read_trial(source, &settings).map_err(|e| to_py(py, &monitor, e))?;
    let t = &trial.loaded.trial;
    let doc = serde_json::json!({
        "kind": "trial",
        "trial": trial.path.display().to_string(),
        "contact": trial.contact_record(),
        "touchdown": trial
            .touchdown_params()
            .into_iter()
            .map(|(n, v)| (n, serde_json::json!(v)))
            .collect::<serde_json::Map<_, _>>(),
        "sources": trial
            .touchdown_params()
            .iter()
            .map(|(n, _)| (n.clone(), serde_json::json!(trial.source_of(n))))
            .collect::<serde_json::Map<_, _>>(),
        "warnings": trial.warnings(),
        "read_options": trial.read_options_json(),
        "time_s": t.time_s,
        "fx_N": t.fx_n,
        "fy_N": t.fy_n,
    });
    pretty(&doc)
}

/// Fits a model to a trial; returns the fit document (JSON text) and the
/// curves (CSV text).
#[pyfunction]
#[pyo3(signature = (source, options=None, progress=None))]
fn fit(
    py: Python<'_>,
    source: &Bound<'_, PyDict>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<(String, String)> {
    let kw = Kwargs::new(options, py, "fit")?;
    let settings = read_settings(&kw)?;
    let model = model_spec(&kw)?;
    let opts = fit_options(&kw, model)?;
    kw.finish()?;
    let monitor = PyMonitor::new(progress);
    opts.check_limits().map_err(|e| to_py(py, &monitor, e))?;
    let trial = read_trial(source, &settings).map_err(|e| to_py(py, &monitor, e))?;
    let out = py.detach(|| {
        takeoff_app::fit(trial, &opts, &monitor).map(|f| (f.document(), f.curves().to_csv()))
    });
    let (doc, curves) = out.map_err(|e| to_py(py, &monitor, e))?;
    Ok((pretty(&doc)?, curves))
}

/// Fits a model and diagnoses the fit; returns the diagnosis document and
/// the fit's curves.
#[pyfunction]
#[pyo3(signature = (source, options=None, progress=None))]
fn diagnose(
    py: Python<'_>,
    source: &Bound<'_, PyDict>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<(String, String)> {
    let kw = Kwargs::new(options, py, "diagnose")?;
    let settings = read_settings(&kw)?;
    let model = model_spec(&kw)?;
    let fit = fit_options(&kw, model)?;
    let refit = kw
        .take("refit")?
        .unwrap_or(DiagnoseOptions::default().refit);
    kw.finish()?;
    let opts = DiagnoseOptions { fit, refit };
    let monitor = PyMonitor::new(progress);
    opts.check_limits().map_err(|e| to_py(py, &monitor, e))?;
    let trial = read_trial(source, &settings).map_err(|e| to_py(py, &monitor, e))?;
    let out = py.detach(|| {
        takeoff_app::diagnose(trial, &opts, &monitor)
            .map(|d| (d.document(), d.fitted.curves().to_csv()))
    });
    let (doc, curves) = out.map_err(|e| to_py(py, &monitor, e))?;
    Ok((pretty(&doc)?, curves))
}

/// Walks a ladder of effects from a model; returns the ladder document and
/// the curves of every rung.
#[pyfunction]
#[pyo3(signature = (source, options=None, progress=None))]
fn ladder(
    py: Python<'_>,
    source: &Bound<'_, PyDict>,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<(String, String)> {
    let kw = Kwargs::new(options, py, "ladder")?;
    let settings = read_settings(&kw)?;
    let from = ModelSpec {
        model: kw.take("start")?,
        effects: kw.names("start_effects")?,
    };
    let fit = fit_options(&kw, ModelSpec::default())?;
    let d = LadderOptions::default();
    let opts = LadderOptions {
        from,
        paper: kw.take("paper")?.unwrap_or(d.paper),
        max_added: kw.take("max_added")?.unwrap_or(d.max_added),
        fit,
    };
    kw.finish()?;
    let monitor = PyMonitor::new(progress);
    opts.check_limits().map_err(|e| to_py(py, &monitor, e))?;
    let trial = read_trial(source, &settings).map_err(|e| to_py(py, &monitor, e))?;
    let out = py.detach(|| -> anyhow::Result<_> {
        let l = takeoff_app::ladder(trial, &opts, &monitor)?;
        let curves = l.curves()?.to_csv();
        Ok((l.document(), curves))
    });
    let (doc, curves) = out.map_err(|e| to_py(py, &monitor, e))?;
    Ok((pretty(&doc)?, curves))
}

/// Simulates one take-off; returns the simulation's document and its time
/// series as CSV (every `dt` seconds).
#[pyfunction]
#[pyo3(signature = (options=None, from_result=None, dt=0.0005, rung=None))]
fn simulate(
    py: Python<'_>,
    options: Option<&Bound<'_, PyDict>>,
    from_result: Option<String>,
    dt: f64,
    rung: Option<usize>,
) -> PyResult<(String, String)> {
    let kw = Kwargs::new(options, py, "simulate")?;
    let model = model_spec(&kw)?;
    let set = kw.sets()?;
    let takeoff = take_off(&kw)?;
    kw.finish()?;
    let monitor = PyMonitor::new(None);
    if !(dt.is_finite() && (1e-6..=0.01).contains(&dt)) {
        return Err(PyValueError::new_err(format!(
            "simulate(): dt={dt}: give a step from 1e-6 to 0.01 s"
        )));
    }
    let sim = match from_result {
        Some(text) => {
            let mut result = takeoff_report::document::Document::from_json(&text)
                .map_err(anyhow::Error::from)
                .and_then(|doc| takeoff_app::simulate::fit_in(doc, rung))
                .map_err(|e| to_py(py, &monitor, e))?;
            if let Some(t) = takeoff {
                result.settings.simulation.takeoff = t;
            }
            takeoff_app::simulate_result(&result, &set, "a result document")
        }
        None => takeoff_app::simulate(&SimulateOptions {
            model,
            set,
            takeoff: takeoff.unwrap_or_default(),
        }),
    }
    .map_err(|e| to_py(py, &monitor, e))?;
    Ok((pretty(&sim.document())?, sim.time_series_csv(dt)))
}

/// Fits a squad from its manifest into a folder; returns the batch document.
#[pyfunction]
#[pyo3(signature = (manifest, out, options=None, progress=None))]
fn batch(
    py: Python<'_>,
    manifest: PathBuf,
    out: PathBuf,
    options: Option<&Bound<'_, PyDict>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let kw = Kwargs::new(options, py, "batch")?;
    let read = read_settings(&kw)?;
    let model = model_spec(&kw)?;
    let fit = fit_options(&kw, model)?;
    let mut opts = BatchOptions::new(manifest, out);
    opts.fit = fit;
    opts.read = read;
    opts.jobs = kw.take("jobs")?;
    opts.resume = kw.take("resume")?.unwrap_or(false);
    opts.force = kw.take("force")?.unwrap_or(false);
    kw.finish()?;
    let monitor = PyMonitor::new(progress);
    let outcome = py.detach(|| takeoff_app::batch(&opts, &message, &monitor));
    let outcome = outcome.map_err(|e| to_py(py, &monitor, e))?;
    pretty(outcome.document())
}

/// Sets the fits in a folder beside the paper's Table 1; returns the
/// comparison as JSON text.
#[pyfunction]
fn table1(py: Python<'_>, folder: PathBuf) -> PyResult<String> {
    let monitor = PyMonitor::new(None);
    let t = takeoff_app::table1(&folder).map_err(|e| to_py(py, &monitor, e))?;
    pretty(&t.document())
}

/// What a C3D file holds (`takeoff convert FILE --list --json`): its format,
/// rates, frames and every force plate (type, corners, channels, load).
#[pyfunction]
fn c3d_list(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let monitor = PyMonitor::new(None);
    let run = || -> anyhow::Result<String> {
        let bytes = takeoff_io::file::read_input(&path, takeoff_io::file::FileRole::C3dTrial)?;
        Ok(serde_json::to_string_pretty(&takeoff_io::c3d_contents(
            &path, &bytes,
        )?)?)
    };
    run().map_err(|e| to_py(py, &monitor, e))
}

/// Writes one plate of a C3D file as takeoff reads it (`takeoff convert FILE
/// --plate N --out FILE.csv --json`); returns the conversion's summary.
#[pyfunction]
#[pyo3(signature = (path, out, plate=None, travel=None, force=false))]
fn c3d_convert(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    plate: Option<usize>,
    travel: Option<String>,
    force: bool,
) -> PyResult<String> {
    let monitor = PyMonitor::new(None);
    let run = || -> anyhow::Result<String> {
        let settings = ReadSettings {
            plate,
            travel,
            ..ReadSettings::default()
        };
        settings.check_limits()?;
        let done = takeoff_io::convert_c3d_plate(&path, &settings.c3d()?, &out, force)?;
        Ok(serde_json::to_string_pretty(&done)?)
    };
    run().map_err(|e| to_py(py, &monitor, e))
}

/// The version of the takeoff tool this module was built from.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(ladder, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(batch, m)?)?;
    m.add_function(wrap_pyfunction!(table1, m)?)?;
    m.add_function(wrap_pyfunction!(c3d_list, m)?)?;
    m.add_function(wrap_pyfunction!(c3d_convert, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    Ok(())
}
