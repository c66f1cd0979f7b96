//! `takeoff explore`: adjust a model by hand over a trial's measured forces, live, in a
//! browser (the server and the page are the `takeoff-explore` crate).

use super::{Context, Status};
use std::path::PathBuf;
use takeoff_report::document::Document;

pub const EXAMPLES: &str = "\
Examples:
  takeoff explore fixtures/trials/demo.csv
  takeoff explore fixtures/trials/demo.csv --model spring-mass --open
  takeoff explore fixtures/trials/demo.csv --from fit.json --port 8765

The server listens on 127.0.0.1 only; the address it prints holds a random token that
every request must carry. Stop it with Ctrl-C.";

/// Options of `explore`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The trial (any format `takeoff fit` reads).
    #[arg(value_name = "TRIAL")]
    trial: PathBuf,
    /// The model to start from: a preset or a comma-separated list of effects (default
    /// two-mass).
    #[arg(long, value_name = "MODEL", conflicts_with = "from")]
    model: Option<String>,
    /// Start from a result's model and fitted values (a fit, diagnosis or ladder
    /// document; a ladder's last rung).
    #[arg(long, value_name = "RESULT.json")]
    from: Option<PathBuf>,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
    /// Listen on this port (default: a free one).
    #[arg(long, value_name = "N", default_value_t = 0)]
    port: u16,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    let trial = takeoff_app::Trial::read(&a.trial, &takeoff_app::ReadSettings::default())?;
    for w in trial.warnings() {
        ctx.note(format!("warning: {w}"));
    }
    let session = match &a.from {
        Some(path) => {
            let doc = super::report_load::read_document(path)?;
            let result = match doc {
                Document::Fit(d) => d.result,
                Document::Diagnosis(d) => d.fit.result,
                Document::Ladder(d) => {
                    d.rungs.into_iter().last().map(|r| r.fit).ok_or_else(|| {
                        anyhow::anyhow!("{}: the ladder has no rung", path.display())
                    })?
                }
                other => anyhow::bail!(
                    "{}: a {} document holds no fit; give a fit, diagnosis or ladder result",
                    path.display(),
                    other.kind()
                ),
            };
            takeoff_explore::Session::from_result(trial, &result, &path.display().to_string())?
        }
        None => takeoff_explore::Session::with_model(
            trial,
            a.model.as_deref().unwrap_or(takeoff_app::DEFAULT_MODEL),
        )?,
    };
    let server = takeoff_explore::Server::bind(session, a.port)?;
    let url = server.url();
    // The address on stdout (scripts and tests read it), at once.
    {
        use std::io::Write as _;
        let mut out = std::io::stdout();
        writeln!(out, "{url}")?;
        out.flush()?;
    }
    ctx.note("serving on 127.0.0.1 only; stop with Ctrl-C");
    if a.open {
        let opened = std::process::Command::new("xdg-open")
            .arg(&url)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn();
        if opened.is_err() {
            ctx.note("could not start a browser (xdg-open); open the address above");
        }
    }
    server.run()?;
    Ok(Status::Ok)
}
