//! `takeoff ladder`: add the missing effect, refit, diagnose again.

use super::fit_args::FitArgs;
use super::fitted::{note_warnings, watch};
use super::model_args::parse_sets;
use super::output::ResultOutput;
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_app::{LadderOptions, ModelSpec, Progress};
use takeoff_fit::ladder::Rung;
use takeoff_fit::FitProgress;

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
    /// The model to start from: a preset or a comma-separated list of effects, as
    /// --model takes (default: spring-mass).
    #[arg(long, value_name = "MODEL")]
    pub from: Option<String>,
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

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    a.output.check_report_target()?;
    let opts = LadderOptions {
        from: from_spec(a.from.as_deref()),
        paper: a.paper,
        max_added: a.max_added,
        fit: a.fit.options(ModelSpec::default())?,
    };
    opts.check_limits()?;
    let trial = takeoff_app::Trial::read(&a.trial, &a.fit.read_settings(parse_sets(&a.set)?))?;
    note_warnings(ctx, &trial);
    let l = walk(ctx, trial, &opts)?;
    let doc = l.document();
    a.output.write_json(ctx, &doc)?;
    a.output.write_curves(ctx, || l.curves())?;
    if let Some(dir) = &a.output.report {
        let input = super::report::ladder_input(&l.trial, &doc);
        super::report::write_noted(ctx, &input, dir, a.output.force)?;
    }
    a.output.print(&doc, || describe(&doc.rungs))?;
    Ok(Status::Ok)
}

/// The model spec of `--from`: a preset or a list of effects.
pub fn from_spec(from: Option<&str>) -> ModelSpec {
    ModelSpec {
        model: from.map(str::to_string),
        effects: None,
    }
}

/// Walks the ladder of `opts` on `trial` with a spinner naming the rung and the refit.
pub fn walk(
    ctx: &Context,
    trial: takeoff_app::Trial,
    opts: &LadderOptions,
) -> anyhow::Result<takeoff_app::Laddered> {
    let first = opts
        .from
        .model(takeoff_app::DEFAULT_LADDER_FROM)
        .map(|m| m.name().to_string())
        .unwrap_or_default();
    let bar = ctx.spinner("ladder");
    let shown = std::sync::Mutex::new(Shown::new(&first));
    let l = takeoff_app::ladder(
        trial,
        opts,
        &watch(|p| {
            if let Progress::Fit(p) = p {
                if let Ok(mut s) = shown.lock() {
                    if s.update(p) {
                        bar.set_message(s.text());
                    }
                }
            }
            bar.tick();
        }),
    );
    bar.finish_and_clear();
    l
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
