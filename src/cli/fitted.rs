//! What the commands that fit share for people: the touch-down state in words, the trial's
//! warnings as notes, and the exit status a fit deserves. The work itself is
//! `takeoff_app`'s.

use super::output::fmt_sig;
use super::Status;
use std::fmt::Write as _;
use takeoff_app::{Fitted, Trial, NO_COST};
use takeoff_fit::touchdown_check::TouchdownCheck;
use takeoff_fit::{FitResult, ParamSource};
use takeoff_io::ValueSource;

#[cfg(test)]
use takeoff_app::reads_on_this_thread;

/// Prints the trial's warnings (clipping, a reversed horizontal axis) as notes, and what
/// the recording shows of its plate (zero-thresholding).
pub fn note_warnings(ctx: &super::Context, trial: &Trial) {
    for w in trial.warnings() {
        ctx.note(w);
    }
}

/// A progress bar's monitor: `on` hears each step; the command is never cancelled
/// (Ctrl-C ends the process).
pub struct Bar<F>(pub F);

/// A [`Bar`] of `on` (the function gives the closure its signature for every lifetime).
pub fn watch<F: Fn(takeoff_app::Progress<'_>) + Sync>(on: F) -> Bar<F> {
    Bar(on)
}

impl<F: Fn(takeoff_app::Progress<'_>) + Sync> takeoff_app::Monitor for Bar<F> {
    fn progress(&self, event: takeoff_app::Progress<'_>) {
        (self.0)(event)
    }
}

/// The touch-down state for people: each value with its source, the
/// estimates from the record beside the given angle and vy, the warnings,
/// what the plate cannot tell, and the free parameters.
pub fn describe_touchdown(f: &Fitted, check: Option<&TouchdownCheck>) -> String {
    let mut o = String::new();
    let p = &f.result.parameters;
    let src = |n: &str| {
        p.get(n)
            .and_then(|r| r.source)
            .map_or("-", ParamSource::as_str)
    };
    let val = |n: &str| p.value(n).unwrap_or(f64::NAN);
    let _ = writeln!(
        o,
        "  touch-down state: mass {} kg ({}), vx {:.2} m/s ({}), vy {:+.2} m/s ({}), leg length {:.3} m ({}), angle of attack {:.1} deg ({})",
        fmt_sig(val("mass_kg")),
        src("mass_kg"),
        val("vx_m_s"),
        src("vx_m_s"),
        val("vy_m_s"),
        src("vy_m_s"),
        val("leg_length_m"),
        src("leg_length_m"),
        val("angle_of_attack_deg"),
        src("angle_of_attack_deg"),
    );
    if let Some(c) = check {
        for (q, label, unit, digits) in [
            ("angle_of_attack_deg", "angle of attack", "deg", 1usize),
            ("vy_m_s", "vy", "m/s", 2),
        ] {
            let given = if q == "vy_m_s" {
                c.sidecar.vy_m_s
            } else {
                c.sidecar.angle_of_attack_deg
            };
            let mut line = format!(
                "    {label}: given {:.*} {unit} ({})",
                digits,
                given.unwrap_or(f64::NAN),
                f.loaded().sources.of(q).map_or("-", ValueSource::as_str)
            );
            for e in c.estimates.iter().filter(|e| e.quantity == q) {
                line += &format!(
                    "; {} {:.*} {unit}{}",
                    e.method,
                    digits,
                    e.value,
                    if e.used {
                        if e.agrees {
                            ""
                        } else {
                            " (disagrees)"
                        }
                    } else {
                        " (assumption not met: not used)"
                    }
                );
            }
            let _ = writeln!(o, "{line}");
        }
        let _ = writeln!(
            o,
            "    touch-down check: {} (tolerance {} deg, {} m/s)",
            if c.consistent {
                "consistent"
            } else {
                "INCONSISTENT"
            },
            c.tolerance.angle_of_attack_deg,
            c.tolerance.vy_m_s
        );
        for w in &c.warnings {
            let _ = writeln!(o, "    warning: {w}");
        }
        if !c.cannot_tell.is_empty() {
            let _ = writeln!(
                o,
                "    a force plate alone cannot tell {}",
                c.cannot_tell.join("; nor ")
            );
        }
    }
    let _ = writeln!(o, "  free: {}", f.result.free.join(", "));
    o
}

/// [`status_of`], and the reason on stderr when it is not 0.
pub fn status_explained(r: &FitResult) -> Status {
    let s = status_of(r);
    match s {
        Status::Failed => super::explain(format!(
            "error: the fit produced no result: {NO_COST}; RMSE {}",
            r.rmse_n
        )),
        Status::NotConverged => super::explain(format!(
            "warning: the fit did not converge ({}): its best point is reported; \
             try more --generations, a larger --population or --patience",
            r.termination
        )),
        _ => {}
    }
    s
}

/// The exit status a fit result deserves: not converged (exit 3) when the
/// best refinement did not converge; a best minimum reached by one start
/// only (`converged` false, `status` says so) is a warning, not exit 3.
pub fn status_of(r: &FitResult) -> Status {
    if !r.rmse_n.is_finite() {
        Status::Failed
    } else if r.termination.converged() {
        Status::Ok
    } else {
        Status::NotConverged
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{run, Cli};
    use clap::Parser as _;

    /// Runs `takeoff -q ARGS…` in this thread; returns the trials it read.
    fn reads_of(args: &[&str]) -> usize {
        let before = reads_on_this_thread();
        let cli = Cli::try_parse_from(["takeoff", "-q"].iter().chain(args)).unwrap();
        let status = run(cli).unwrap();
        assert_eq!(status, Status::Ok, "{args:?}");
        reads_on_this_thread() - before
    }

    fn fixture(name: &str) -> String {
        format!("{}/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
    }

    // Before issue 11 the demo read its trial three times (fit, ladder,
    // report) and `ladder --report` twice (ladder, report).
    #[test]
    fn the_demo_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("demo");
        assert_eq!(reads_of(&["demo", "--out", out.to_str().unwrap()]), 1);
    }

    #[test]
    fn ladder_with_a_report_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let report = dir.path().join("R");
        let trial = fixture("hidden/paper-ladder.csv");
        let args = [
            "ladder",
            &trial,
            "--paper",
            "--report",
            report.to_str().unwrap(),
        ];
        assert_eq!(reads_of(&args), 1);
        assert!(report.join("grf.svg").is_file());
    }

    #[test]
    fn diagnose_with_a_report_reads_its_trial_once() {
        let dir = tempfile::tempdir().unwrap();
        let report = dir.path().join("R");
        let trial = fixture("hidden/leg-damping.csv");
        let args = [
            "diagnose",
            &trial,
            "--model",
            "spring-mass",
            "--report",
            report.to_str().unwrap(),
        ];
        assert_eq!(reads_of(&args), 1);
    }
}
