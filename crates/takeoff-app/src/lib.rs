//! What the `takeoff` commands do, as a library: read a trial (from a file or from arrays
//! in memory), fit a model to it, diagnose the fit, walk a ladder, simulate a take-off,
//! fit a squad, set it beside the paper's Table 1, and the result documents of each
//! ([`takeoff_report::document`]). The `takeoff` binary parses its arguments into the
//! option structs of this crate, makes one call and prints; a binding for another
//! language (Python) calls the same functions and gets the same documents, byte for byte
//! for the same seed.
//!
//! This crate parses no arguments (no clap): its options are plain structs with the
//! commands' defaults ([`FitOptions::default`] is `takeoff fit`'s). Progress and
//! interruption are injected through a [`Monitor`]: every long call takes one, reports
//! its steps to [`Monitor::progress`], and stops with [`Cancelled`] soon after
//! [`Monitor::cancelled`] says so (checked at each report: every GA generation, LM start,
//! bootstrap replicate, diagnosis refit and ladder rung). A caller that holds a lock
//! (Python's GIL) can release it for the call and answer `cancelled` from its own signal
//! check.
//!
//! ```no_run
//! use takeoff_app::{fit, FitOptions, ReadSettings, Trial, Silent};
//! let trial = Trial::read("fixtures/trials/demo.csv".as_ref(), &ReadSettings::default())?;
//! let fitted = fit(trial, &FitOptions::default(), &Silent)?;
//! println!("{}", serde_json::to_string_pretty(&fitted.document())?);
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! Errors are [`anyhow::Error`]s whose chain holds the libraries' typed errors
//! ([`takeoff_io::IoError`], [`takeoff_fit::FitError`], …) and whose messages name the
//! option to change as the command line spells it (`--free`, `--weights`); a binding
//! shows them as they are, or swaps `--name` for its keyword.

pub mod batch;
pub mod curves;
pub mod fitting;
pub mod limits;
pub mod model;
pub mod options;
pub mod simulate;
pub mod table1;
pub mod trial;

pub use batch::{batch, BatchOptions, BatchOutcome, JumpOutcome};
pub use curves::{curves_csv, CurveRow, Curves};
pub use fitting::{diagnose, fit, fit_trial, ladder, Diagnosed, Fitted, Laddered, NO_COST};
pub use model::{parse_sets, ModelSpec, Resolved};
pub use options::{DiagnoseOptions, FitOptions, LadderOptions, ReadSettings};
pub use options::{DEFAULT_LADDER_FROM, DEFAULT_MODEL};
pub use simulate::{simulate, simulate_result, SimulateOptions, Simulated};
pub use table1::{table1, Table1Outcome};
pub use takeoff_io::TrialArrays;
pub use takeoff_model::TakeOff;
pub use trial::{reads_on_this_thread, Trial};

use std::sync::atomic::{AtomicBool, Ordering};
use takeoff_fit::FitProgress;

/// One step of a long call, as a [`Monitor`] hears of it.
#[derive(Debug, Clone, Copy)]
pub enum Progress<'a> {
    /// A step of a fit, a diagnosis or a ladder (the fit crate's report).
    Fit(FitProgress),
    /// A point of a profile likelihood: of parameter `name`, `done` of `of`.
    Profile {
        /// The parameter profiled.
        name: &'a str,
        /// Grid points done.
        done: usize,
        /// Grid points in all.
        of: usize,
    },
    /// A stage of a command begins: `"diagnosis"`, `"ladder"`.
    Stage(&'static str),
    /// A jump of a batch is done.
    Jump {
        /// The jump's name in the manifest.
        trial: &'a str,
        /// `fitted`, `not-converged`, `failed` or `kept` (from an earlier run).
        status: &'a str,
        /// Why it ended so (for a failed jump, the error).
        message: &'a str,
        /// Why an earlier result was not kept (`resume`).
        refit: Option<&'a str>,
    },
}

/// Hears of the progress of long calls, and may stop them.
///
/// Called from the threads that do the work (a batch fits jumps in parallel), hence
/// `Sync`. Both methods have defaults: a monitor that hears nothing and never stops.
pub trait Monitor: Sync {
    /// One step done.
    fn progress(&self, _event: Progress<'_>) {}

    /// Whether the call should stop: asked at each step; when true the call returns
    /// [`Cancelled`] (a batch keeps the jumps already written).
    fn cancelled(&self) -> bool {
        false
    }
}

/// The monitor that hears nothing and never stops.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Monitor for Silent {}

/// A cancel flag: a monitor that hears nothing and stops once [`CancelFlag::cancel`] was
/// called (from any thread, or a signal handler's flag).
#[derive(Debug, Default)]
pub struct CancelFlag(pub AtomicBool);

impl CancelFlag {
    /// Asks the calls that watch this flag to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
}

impl Monitor for CancelFlag {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// A monitor made of two closures: `progress` and `cancelled`.
pub struct FnMonitor<P, C>(pub P, pub C);

impl<P, C> Monitor for FnMonitor<P, C>
where
    P: Fn(Progress<'_>) + Sync,
    C: Fn() -> bool + Sync,
{
    fn progress(&self, event: Progress<'_>) {
        (self.0)(event)
    }
    fn cancelled(&self) -> bool {
        (self.1)()
    }
}

/// The call was stopped by its [`Monitor`] before it finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("interrupted before the work was done")
    }
}

impl std::error::Error for Cancelled {}

/// Reports `event` to `monitor`, and stops the work (by unwinding to the enclosing
/// [`watched`]) when the monitor asks to.
pub(crate) fn report(monitor: &dyn Monitor, event: Progress<'_>) {
    monitor.progress(event);
    stop_if_cancelled(monitor);
}

/// Unwinds to the enclosing [`watched`] when `monitor` asks to stop.
pub(crate) fn stop_if_cancelled(monitor: &dyn Monitor) {
    if monitor.cancelled() {
        // No panic message: the payload is caught by `watched` and becomes `Cancelled`.
        std::panic::resume_unwind(Box::new(Cancelled));
    }
}

/// Runs `work`, turning a stop asked by the monitor (from inside the fit crate's loops,
/// through its progress reports) into [`Cancelled`]. Other panics go on unwinding.
pub(crate) fn watched<T>(
    monitor: &dyn Monitor,
    work: impl FnOnce() -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    if monitor.cancelled() {
        return Err(Cancelled.into());
    }
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)) {
        Ok(r) => r,
        Err(payload) if payload.is::<Cancelled>() => Err(Cancelled.into()),
        Err(payload) => std::panic::resume_unwind(payload),
    }
}

/// The fit crate's progress callback for `monitor`.
pub(crate) fn fit_progress(monitor: &dyn Monitor) -> impl Fn(FitProgress) + Sync + '_ {
    move |p| report(monitor, Progress::Fit(p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cancelled_monitor_stops_the_work_with_cancelled() {
        let flag = CancelFlag::default();
        let r: anyhow::Result<()> = watched(&flag, || {
            flag.cancel();
            report(&flag, Progress::Stage("diagnosis"));
            unreachable!("stopped at the report")
        });
        assert!(r.unwrap_err().is::<Cancelled>());
        // Also from a rayon worker.
        let flag = CancelFlag::default();
        let r: anyhow::Result<Vec<()>> = watched(&flag, || {
            use rayon::prelude::*;
            flag.cancel();
            Ok((0..4)
                .into_par_iter()
                .map(|_| report(&flag, Progress::Stage("ladder")))
                .collect())
        });
        assert!(r.unwrap_err().is::<Cancelled>());
    }
}
