//! `takeoff fit`: fit a model to one trial's ground reaction forces.

use super::fit_args::FitArgs;
use super::fitted::{describe_touchdown, note_warnings, watch};
use super::model_args::ModelArgs;
use super::output::{fmt_sig, ResultOutput};
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_app::{Fitted, Progress};
use takeoff_fit::identifiability::Verdict;
use takeoff_fit::{FitProgress, FitResult, ParamSource};

pub const EXAMPLES: &str = "\
Examples:
  takeoff fit fixtures/squad/jump01.csv --model two-mass
  takeoff fit jump07.csv --model spring-mass-lengthening --free k,eps --json
  takeoff fit jump07.csv --effects leg-spring,leg-lengthening,cop-shift --seed 3 --out fit.json
  takeoff fit fixtures/trials/demo.csv --out fit.json --report fit-report/
  takeoff fit run.csv --model two-mass --set mass_kg=69 --set angle_of_attack_deg=70 --free k,eps,mu,lambda,d,v2,v2_angle_deg,vy_m_s

The touch-down state (mass_kg, vx_m_s, vy_m_s, leg_length_m, angle_of_attack_deg) comes
from the trial's sidecar JSON and can be set or overridden with --set. Exit status: 0 fitted,
3 fitted but the best refinement did not converge, 1 failed, 2 bad input. A best minimum
reached by one start only is a warning (exit 0): `--restarts N` shows the spread over seeds.";

/// Options of `fit`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The trial: a CSV (time_s, fx_N, fy_N) with its sidecar JSON, or a C3D file.
    pub trial: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub fit: FitArgs,
    #[command(flatten)]
    pub output: ResultOutput,
    /// Profile likelihoods of these free parameters, comma-separated (e.g.
    /// `--profile k,mu`): each fixed on a grid out to its bounds, the others
    /// refitted, the 95% interval where the cost crosses χ²₁(0.95) = 3.84
    /// (docs/uncertainty.md). They decide the identifiability verdict.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub profile: Vec<String>,
    /// Grid points of each profile on each side of the optimum.
    #[arg(long, value_name = "N", default_value_t = takeoff_fit::profile::ProfileOptions::DEFAULT.points)]
    pub profile_points: usize,
}

pub fn run(ctx: &Context, a: Args) -> anyhow::Result<Status> {
    a.output.check_report_target()?;
    let mut opts = a.fit.options(a.model.spec())?;
    opts.profile = a.profile.clone();
    opts.profile_points = a.profile_points;
    opts.check_limits()?;
    let settings = a.fit.read_settings(a.model.sets()?);
    let trial = takeoff_app::Trial::read(&a.trial, &settings)?;
    let bar = ctx.progress(a.fit.generations as u64 + 1, "GA");
    let f = takeoff_app::fit(
        trial,
        &opts,
        &watch(|p| match p {
            Progress::Fit(FitProgress::Generation { index, best, .. }) => {
                bar.set_position(index as u64 + 1);
                bar.set_message(format!("GA {best:.3}"));
            }
            Progress::Fit(FitProgress::Refinement {
                index,
                of,
                run,
                runs,
            }) => bar.set_message(if runs > 1 {
                format!("run {run}/{runs}: start {index}/{of}")
            } else {
                format!("start {index}/{of}")
            }),
            Progress::Fit(FitProgress::Bootstrap { .. }) => bar.set_message("bootstrap"),
            Progress::Profile { name, done, of } => {
                bar.set_length(of as u64);
                bar.set_position(done as u64);
                bar.set_message(format!("profile of {name}"));
            }
            _ => {}
        }),
    )?;
    bar.finish_and_clear();
    note_warnings(ctx, &f.trial);
    if let Some(n) = &f.nested_note {
        ctx.note(format!("note: {n}"));
    }
    let doc = f.document();
    a.output.write_json(ctx, &doc)?;
    a.output.write_curves(ctx, || Ok(f.curves()))?;
    if let Some(dir) = &a.output.report {
        let input = super::report::fit_input(&f, &doc);
        super::report::write_noted(ctx, &input, dir, a.output.force)?;
    }
    a.output.print(&doc, || describe(&f))?;
    Ok(super::fitted::status_explained(&f.result))
}

/// The fit for people.
pub fn describe(f: &Fitted) -> String {
    let r = &f.result;
    let c = &f.loaded().contact;
    let mut o = String::new();
    let who = match (&f.loaded().meta.athlete, &f.loaded().meta.trial) {
        (Some(a), Some(t)) => format!(" [{a}, {t}]"),
        (Some(a), None) => format!(" [{a}]"),
        _ => String::new(),
    };
    let _ = writeln!(
        o,
        "fit of {} to {}{who} (contact {:.3}-{:.3} s, {:.1} ms; threshold {:.0} N)",
        r.model,
        f.loaded().trial.path.display(),
        c.touchdown_s,
        c.takeoff_s,
        c.contact_time_s() * 1e3,
        c.threshold_on_n
    );
    let _ = writeln!(
        o,
        "  {}{}; {} simulations, {} failed; seed {}",
        if r.termination.converged() {
            ""
        } else {
            "NOT CONVERGED: "
        },
        r.termination,
        r.n_evaluations,
        r.n_failed_simulations,
        r.seed
    );
    let _ = writeln!(o, "  search: {}", r.status);
    if r.termination.converged() && !r.converged {
        let _ = writeln!(
            o,
            "      a warning: the best minimum is not shown to be reproducible; \
             --restarts 3 reruns the fit with 3 more seeds and reports the spread"
        );
    }
    let _ = writeln!(
        o,
        "  RMSE {:.1} N ({:.3} BW): Fx {:.1} N, Fy {:.1} N; R² {:.4}; BIC {:.1}",
        r.rmse_n, r.rmse_bw, r.rmse_fx_n, r.rmse_fy_n, r.r_squared, r.bic
    );
    o += &describe_minima(r);
    let check = f.touchdown_check();
    o += &describe_touchdown(f, Some(&check));
    let _ = writeln!(
        o,
        "  {:<20} {:>11} {:<14} {:>26} {:>26} source",
        "parameter", "value", "unit", "95% bootstrap", "95% Jacobian (white noise)"
    );
    let verdict = |name: &str| r.identifiability.get(name).map(|v| v.verdict);
    let iv = |c: Option<[f64; 2]>| {
        c.map(|c| format!("[{}, {}]", fmt_sig(c[0]), fmt_sig(c[1])))
            .unwrap_or_else(|| "-".into())
    };
    for (name, p) in &r.parameters.0 {
        let _ = writeln!(
            o,
            "{} {:<20} {:>11} {:<14} {:>26} {:>26} {}",
            verdict(name).map_or(' ', Verdict::marker),
            name,
            fmt_sig(p.value),
            p.unit,
            iv(p.ci95_bootstrap),
            iv(p.ci95),
            p.source.map_or("-", ParamSource::as_str)
        );
        // On a bound, the note below says why.
        if let Some(v) = r.identifiability.get(name).filter(|_| !p.at_bound) {
            if v.verdict != Verdict::Identified {
                let _ = writeln!(o, "      {}: {}", v.verdict.as_str(), v.reason);
            }
        }
        if let Some(note) = &p.note {
            let _ = writeln!(o, "      {note}");
        }
    }
    o += &legend(r);
    for (name, p) in &r.profiles.0 {
        let unit = r.parameters.get(name).map_or("", |p| p.unit.as_str());
        let _ = writeln!(
            o,
            "  profile of {name}: 95% interval {} ({} points, {:.0} effective samples){}",
            p.interval_text(unit),
            p.values.len(),
            p.effective_samples,
            p.below_optimum
                .map(|d| format!("; a lower cost on the grid (Δ(-2 ln L) {d:.1}): the fit's optimum is not the best"))
                .unwrap_or_default()
        );
    }
    if !r.correlation.flagged.is_empty() {
        let pairs: Vec<String> = r
            .correlation
            .flagged
            .iter()
            .map(|p| format!("{}-{} ({:+.2})", p.a, p.b, p.rho))
            .collect();
        let _ = writeln!(
            o,
            "  strongly correlated (|rho| > 0.9): {}",
            pairs.join(", ")
        );
    }
    if let Some(e) = &r.experimental {
        let _ = writeln!(
            o,
            "  from the forces alone (Table 1, experimental): k = {:.1} kN/m, eps = {:.2}e-3 m/deg, dr_max = {:.3} m",
            e.k_n_per_m / 1e3,
            e.eps_m_per_deg * 1e3,
            e.dr_max_m
        );
    }
    let _ = writeln!(
        o,
        "  model: contact {:.1} ms (measured {:.1} ms), x_jump {:.2} m",
        r.model_summary.contact_time_s.unwrap_or(f64::NAN) * 1e3,
        r.measured_contact_time_s * 1e3,
        r.model_summary.x_jump_m.unwrap_or(f64::NAN)
    );
    o
}

/// The distinct minima (when there is more than one) and the spread over
/// the restarts (when asked for), for people.
pub fn describe_minima(r: &takeoff_fit::FitResult) -> String {
    let mut o = String::new();
    if r.minima.len() > 1 {
        let _ = writeln!(
            o,
            "  {} distinct minima (best first; \"=\": cost equal to the best's within the noise):",
            r.minima.len()
        );
        let names: Vec<&str> = r.free.iter().map(String::as_str).collect();
        let mut head = format!("    {:>3} {:>9} {:>6} {:>1}", "#", "RMSE (N)", "starts", "");
        for n in &names {
            let _ = write!(head, " {:>11}", short(n));
        }
        let _ = writeln!(o, "{}", head.trim_end());
        const SHOWN: usize = 6;
        for (i, m) in r.minima.iter().take(SHOWN).enumerate() {
            let mut line = format!(
                "    {:>3} {:>9.1} {:>6} {:>1}",
                i + 1,
                m.rmse_n,
                m.starts,
                if m.equal_to_best { "=" } else { "" }
            );
            for n in &names {
                let v = m.parameters.get(n).map_or("-".into(), fmt_sig);
                let _ = write!(line, " {v:>11}");
            }
            let _ = writeln!(o, "{line}");
        }
        if r.minima.len() > SHOWN {
            let _ = writeln!(
                o,
                "    … and {} more (`minima` in --json)",
                r.minima.len() - SHOWN
            );
        }
    }
    if let Some(x) = &r.restarts {
        let seeds = match (x.seeds.first(), x.seeds.last()) {
            (Some(a), Some(b)) if x.seeds.len() > 1 => format!("seeds {a}-{b}"),
            (Some(a), _) => format!("seed {a}"),
            _ => String::new(),
        };
        let _ = writeln!(
            o,
            "  restarts ({} runs, {seeds}): {} of {} reached the best (seed {}); RMSE {:.1}-{:.1} N",
            x.seeds.len(),
            x.reached_best,
            x.seeds.len(),
            x.best_seed,
            x.rmse_n[0],
            x.rmse_n[1]
        );
        for (name, [lo, hi]) in &x.parameters.0 {
            let _ = writeln!(
                o,
                "    {:<20} {:>11} .. {}",
                name,
                fmt_sig(*lo),
                fmt_sig(*hi)
            );
        }
    }
    o
}

/// A column heading of at most 11 characters.
fn short(name: &str) -> String {
    if name.chars().count() <= 11 {
        name.to_string()
    } else {
        name.chars().take(10).chain(std::iter::once('…')).collect()
    }
}

/// The legend of the verdict markers, with a count, when some free
/// parameter is not identified or only weakly.
fn legend(r: &FitResult) -> String {
    let count = |v: Verdict| {
        r.identifiability
            .0
            .iter()
            .filter(|(_, p)| p.verdict == v)
            .count()
    };
    let (weak, not) = (count(Verdict::Weak), count(Verdict::NotIdentified));
    if weak + not == 0 {
        return String::new();
    }
    format!(
        "  ! not identified ({not}): the record does not determine it, its value is not a finding; ? weakly identified ({weak})\n"
    )
}
