//! Command-line interface: argument definitions and dispatch.

mod batch;
mod convert;
mod demo;
mod diagnose;
mod explore;
mod fit;
mod fit_args;
mod fitted;
mod hint;
mod ladder;
mod model_args;
mod output;
mod report;
mod report_load;
mod simulate;
mod sweep;
mod table1;
mod take_off;

use clap::{Parser, Subcommand};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

pub use output::{print_err, ClosedPipe, WorkFailed};
use takeoff_app::limits;

/// Set once a command has said on stderr why it ends with a non-zero status.
static EXPLAINED: AtomicBool = AtomicBool::new(false);

/// The lines that report `err` on stderr: `error: …`, then each cause that
/// the message above it does not already say (`because: …`), then the hint.
pub fn error_lines(err: &anyhow::Error) -> Vec<String> {
    let tidy = output::tidy_message;
    let mut lines = vec![format!("error: {}", tidy(&err.to_string()))];
    let mut said = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !said.contains(&text) {
            lines.push(format!("  because: {}", tidy(&text)));
        }
        said += &text;
    }
    if let Some(hint) = hint(err) {
        lines.push(format!("  hint: {}", tidy(&hint)));
    }
    lines
}

/// The exit status of an error: 1 when the work could not be completed for
/// a reason that is not the input's ([`WorkFailed`], an output that cannot
/// be written), 2 (bad input or usage) otherwise.
pub fn status_of_error(err: &anyhow::Error) -> Status {
    let failed = err.chain().any(|c| {
        c.is::<WorkFailed>()
            || matches!(
                c.downcast_ref::<takeoff_io::IoError>(),
                Some(takeoff_io::IoError::Write { .. })
            )
    });
    if failed {
        Status::Failed
    } else {
        Status::BadInput
    }
}

/// Says why on stderr (always, also with `--quiet`), and remembers that the
/// non-zero status of the command is explained.
pub fn explain(why: impl std::fmt::Display) {
    EXPLAINED.store(true, Ordering::SeqCst);
    print_err(why);
}

/// Makes sure a non-zero status is never silent: when the command did not
/// say why ([`explain`]), a line naming the status does.
pub fn explain_status(status: Status) {
    if EXPLAINED.load(Ordering::SeqCst) {
        return;
    }
    match status {
        Status::Ok => {}
        Status::Failed => print_err("error: the work failed (exit 1); see the output above"),
        Status::BadInput => print_err("error: bad input (exit 2)"),
        Status::NotConverged => print_err(
            "warning: the fit did not converge (exit 3): its best point is reported; \
             try more --generations, a larger --population or --patience",
        ),
    }
}

/// Outcome of a command, mapped to the process exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Done (exit 0).
    Ok,
    /// The work failed (exit 1).
    Failed,
    /// Bad input or usage (exit 2).
    BadInput,
    /// Fitted, but the best refinement did not converge (exit 3); a best
    /// minimum reached by one start only is a warning, not this.
    NotConverged,
}

impl From<Status> for ExitCode {
    fn from(s: Status) -> ExitCode {
        ExitCode::from(match s {
            Status::Ok => 0,
            Status::Failed => 1,
            Status::BadInput => 2,
            Status::NotConverged => 3,
        })
    }
}

/// Explain a long-jump take-off from its force-plate record: simulate the
/// take-off models of Seyfarth et al. (1999), map them over angle of attack
/// and stiffness, fit them to measured ground reaction forces, and find the
/// physics a fit is missing.
#[derive(Debug, Parser)]
#[command(name = "takeoff", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Print nothing but results and errors (no progress bars, no notes).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    #[command(subcommand)]
    command: Command,
}

/// Parses the fitting options alone, to get their defaults.
#[derive(Debug, Parser)]
pub struct DefaultFitArgs {
    #[command(flatten)]
    fit: fit_args::FitArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the main job on a shipped trial: fit the two-mass model and write the result.
    #[command(after_help = demo::EXAMPLES)]
    Demo(demo::Args),
    /// Simulate one take-off from touch-down to take-off.
    #[command(after_help = simulate::EXAMPLES)]
    Simulate(simulate::Args),
    /// Map jump distance, leg shortening and peak force over angle of attack × stiffness (Fig. 5).
    #[command(after_help = sweep::EXAMPLES)]
    Sweep(sweep::Args),
    /// Fit a model to one trial's ground reaction forces (GA, then Levenberg-Marquardt).
    #[command(after_help = fit::EXAMPLES)]
    Fit(fit::Args),
    /// Fit every jump of a squad manifest, in parallel, resumable.
    #[command(after_help = batch::EXAMPLES)]
    Batch(batch::Args),
    /// Fit, show where the model fails, and rank the physical effects it is missing.
    #[command(after_help = diagnose::EXAMPLES)]
    Diagnose(diagnose::Args),
    /// Add the missing effect, refit, diagnose again, until nothing significant is left.
    #[command(after_help = ladder::EXAMPLES)]
    Ladder(ladder::Args),
    /// Set a squad's fits beside the paper's Table 1.
    #[command(after_help = table1::EXAMPLES)]
    Table1(table1::Args),
    /// Draw a result as SVG figures and a self-contained index.html.
    #[command(after_help = report::EXAMPLES)]
    Report(report::Args),
    /// List a C3D file's force plates, or write one plate's forces as a CSV.
    #[command(after_help = convert::EXAMPLES)]
    Convert(convert::Args),
    /// Adjust a model by hand over a trial's measured forces, live, in a local browser page.
    #[command(after_help = explore::EXAMPLES)]
    Explore(explore::Args),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> anyhow::Result<Status> {
    limits::threads_from_env()?;
    let ctx = Context { quiet: cli.quiet };
    match cli.command {
        Command::Demo(a) => demo::run(&ctx, a),
        Command::Simulate(a) => simulate::run(&ctx, a),
        Command::Sweep(a) => sweep::run(&ctx, a),
        Command::Fit(a) => fit::run(&ctx, a),
        Command::Batch(a) => batch::run(&ctx, a),
        Command::Table1(a) => table1::run(&ctx, a),
        Command::Diagnose(a) => diagnose::run(&ctx, a),
        Command::Ladder(a) => ladder::run(&ctx, a),
        Command::Report(a) => report::run(&ctx, a),
        Command::Convert(a) => convert::run(&ctx, a),
        Command::Explore(a) => explore::run(&ctx, a),
    }
}

/// The command-line option that does what `err` asks for, if one does: the
/// libraries' errors speak of the data, this names the flag.
pub fn hint(err: &anyhow::Error) -> Option<String> {
    hint::for_error(err)
}

/// Settings every command shares.
#[derive(Debug, Clone, Copy)]
pub struct Context {
    /// No progress bars or notes.
    pub quiet: bool,
}

impl Context {
    /// A progress bar on stderr, hidden when stderr is not a terminal or
    /// `--quiet` was given.
    pub fn progress(&self, len: u64, what: &str) -> indicatif::ProgressBar {
        use std::io::IsTerminal;
        if self.quiet || !std::io::stderr().is_terminal() {
            return indicatif::ProgressBar::hidden();
        }
        let bar = indicatif::ProgressBar::new(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg:>12} [{bar:40}] {pos}/{len} ({eta} left)",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_message(what.to_string());
        bar
    }

    /// A spinner on stderr for work of unknown length (hidden like [`Context::progress`]).
    pub fn spinner(&self, what: &str) -> indicatif::ProgressBar {
        use std::io::IsTerminal;
        if self.quiet || !std::io::stderr().is_terminal() {
            return indicatif::ProgressBar::hidden();
        }
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_message(what.to_string());
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        bar
    }

    /// A note on stderr (suppressed by `--quiet`).
    pub fn note(&self, msg: impl std::fmt::Display) {
        if !self.quiet {
            print_err(output::tidy_message(&msg.to_string()));
        }
    }
}
