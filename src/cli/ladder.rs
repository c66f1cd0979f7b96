//! `takeoff ladder`: add the missing effect, refit, diagnose again.

use super::fit_args::FitArgs;
use super::fitted::{ladder_document, problem_for, read_input, TrialInput};
use super::model_args::ModelArgs;
use super::output::ResultOutput;
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_fit::diagnose::{candidates_for, DiagnoseOptions};
use takeoff_fit::ladder::{ladder, paper_ladder, Rung};
use takeoff_fit::FitProgress;
use takeoff_model::Registry;
use takeoff_report::document::Sequence;

pub const EXAMPLES: &str = "\
Examples:
  takeoff ladder fixtures/hidden/paper-ladder.csv --from spring-mass
  takeoff ladder fixtures/hidden/paper-ladder.csv --paper --json
  takeoff ladder jump07.csv --from two-mass --out ladder.json
  takeoff ladder fixtures/hidden/paper-ladder.csv --paper --out ladder.json --report ladder-report/

From the starting model (default spring-mass), each rung adds the best significant
candidate of the diagnosis and refits, until nothing significant is left. --paper fits
the paper's fixed ladder instead: spring-mass -> spring-mass-lengthening -> two-mass.";

/// Options of `ladder`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The trial (CSV with sidecar, or C3D).
    pub trial: PathBuf,
    /// The model to start from (a preset).
    #[arg(long, value_name = "MODEL", default_value = "spring-mass")]
    pub from: String,
    /// Fit the paper's fixed ladder instead.
    #[arg(long)]
    pub paper: bool,
    /// Touch-down and fixed parameters (`--set NAME=VALUE`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    #[command(flatten)]
    pub fit: FitArgs,
    /// Most effects to add.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub max_added: usize,
    #[command(flatten)]
    pub output: ResultOutput,
}

/// Walks a ladder from the preset `from` on a trial read once (the paper's
/// fixed ladder when `paper`); returns the rungs.
pub fn run_ladder(
    ctx: &Context,
    trial: &TrialInput,
    from: &str,
    paper: bool,
    fit: &FitArgs,
    max_added: usize,
) -> anyhow::Result<Vec<Rung>> {
    let model_args = ModelArgs {
        model: Some(from.to_string()),
        effects: None,
        set: Vec::new(),
    };
    let problem = problem_for(trial, &model_args, from, fit)?;
    let mut fo = fit.options()?;
    fo.bootstrap = 0;
    let mut opts = DiagnoseOptions::new(fit.seed);
    opts.fit = fo.clone();
    opts.touchdown = fit.touchdown_check()?;
    let bar = ctx.spinner("ladder");
    let shown = std::sync::Mutex::new(Shown::new(from));
    let report = |p: FitProgress| {
        if let Ok(mut s) = shown.lock() {
            if s.update(p) {
                bar.set_message(s.text());
            }
        }
        bar.tick();
    };
    let rungs = if paper {
        let td = &problem.base()[..takeoff_model::TOUCHDOWN_LEN];
        paper_ladder(&problem, td, &fo, &opts, &report)?
    } else {
        let cands = candidates_for(problem.model(), &Registry::builtin());
        ladder(&problem, &cands, &fo, &opts, max_added, &report)?
    };
    bar.finish_and_clear();
    let mut rungs = rungs;
    for r in rungs.iter_mut() {
        r.fit
            .label_sources(|name| super::fitted::source_of(trial, name));
    }
    Ok(rungs)
}

/// What the ladder's spinner shows: the rung being fitted and the
/// diagnosis refit under way, "rung 2: + swing-mass · refit 2/3: leg-damping".
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    from: String,
    rung: String,
    refit: String,
}

impl Shown {
    /// Before any report, on a ladder from the model `from`.
    pub fn new(from: &str) -> Shown {
        Shown {
            from: from.to_string(),
            rung: String::new(),
            refit: String::new(),
        }
    }

    /// Takes one progress report; true when the text changed.
    pub fn update(&mut self, p: FitProgress) -> bool {
        let before = (self.rung.clone(), self.refit.clone());
        match p {
            FitProgress::Rung { index, added } => {
                self.rung = match added {
                    Some(e) => format!("rung {index}: + {e}"),
                    None => format!("rung {index}: {}", self.from),
                };
                self.refit.clear();
            }
            FitProgress::Candidate { name, index, of } => {
                self.refit = format!("refit {index}/{of}: {name}");
            }
            _ => {}
        }
        before != (self.rung.clone(), self.refit.clone())
    }

    /// The spinner's message.
    pub fn text(&self) -> String {
        match (self.rung.is_empty(), self.refit.is_empty()) {
            (true, true) => "ladder".into(),
            (false, true) => self.rung.clone(),
            (true, false) => self.refit.clone(),
            (false, false) => format!("{} · {}", self.rung, self.refit),
        }
    }
}

/// The ladder `--paper` chooses.
pub fn sequence(paper: bool) -> Sequence {
    if paper {
        Sequence::Paper
    } else {
        Sequence::Automatic
    }
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    a.output.check_report_target()?;
    a.fit.check_limits()?;
    super::limits::count(
        "max-added",
        a.max_added,
        0,
        20,
        "each rung adds one effect; the library has fewer",
    )?;
    let trial = read_input(&a.trial, &a.set, &a.fit, &takeoff_io::TrialMeta::default())?;
    trial.note_warnings(ctx);
    let rungs = run_ladder(ctx, &trial, &a.from, a.paper, &a.fit, a.max_added)?;
    let doc = ladder_document(&trial, sequence(a.paper), rungs);
    a.output.write_json(ctx, &doc)?;
    if let Some(dir) = &a.output.report {
        let input = super::report::ladder_input(&trial, &doc);
        super::report::write_noted(ctx, &input, dir, a.output.force)?;
    }
    a.output.print(&doc, || describe(&doc.rungs))?;
    Ok(Status::Ok)
}

/// The ladder as a table with a step chart in text.
pub fn describe(rungs: &[Rung]) -> String {
    let mut o = String::new();
    let worst = rungs.iter().map(|r| r.rmse_n).fold(0.0, f64::max).max(1e-9);
    let _ = writeln!(
        o,
        "{:<4} {:<44} {:>9} {:>8} {:>10} {:>6}  error",
        "rung", "model (added)", "RMSE N", "RMSE BW", "BIC", "white"
    );
    for (i, r) in rungs.iter().enumerate() {
        let label = match &r.added {
            Some(e) => format!("+ {e}"),
            None => r.model.clone(),
        };
        let bar = "#".repeat(((r.rmse_n / worst) * 30.0).round().max(1.0) as usize);
        let _ = writeln!(
            o,
            "{:<4} {:<44} {:>9.1} {:>8.4} {:>10.1} {:>6}  {}",
            i,
            label,
            r.rmse_n,
            r.rmse_bw,
            r.bic,
            if r.residual_white { "yes" } else { "no" },
            bar
        );
    }
    if let Some(last) = rungs.last() {
        let _ = writeln!(
            o,
            "final: {} ({}); noise floor {:.1} N",
            last.model, last.verdict, last.noise_floor_n
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spinner_names_the_rung_and_the_refit() {
        let mut s = Shown::new("spring-mass");
        assert_eq!(s.text(), "ladder");
        assert!(s.update(FitProgress::Rung {
            index: 0,
            added: None
        }));
        assert_eq!(s.text(), "rung 0: spring-mass");
        assert!(s.update(FitProgress::Candidate {
            name: "leg-damping",
            index: 2,
            of: 3
        }));
        assert_eq!(s.text(), "rung 0: spring-mass · refit 2/3: leg-damping");
        assert!(!s.update(FitProgress::Bootstrap { of: 0 }));
        assert!(s.update(FitProgress::Rung {
            index: 2,
            added: Some("swing-mass")
        }));
        assert_eq!(s.text(), "rung 2: + swing-mass");
    }
}
