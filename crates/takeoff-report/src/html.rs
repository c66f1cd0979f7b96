//! The report page: one self-contained `index.html` (inline CSS, no
//! scripts, nothing fetched) that shows the figures beside the numbers.

use super::data::{FitData, LadderData, SquadData};
use super::plot::num;
use crate::document::{PhaseRule, Sequence};
use std::fmt::Write as _;
use takeoff_fit::diagnose::Diagnosis;
use takeoff_fit::table1::{MeanSd, Table1};

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// A figure of the page.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File name in the report folder.
    pub file: String,
    /// Short title (the image's alternative text).
    pub title: String,
    /// Caption (plain text).
    pub caption: String,
    /// The SVG.
    pub svg: String,
}

/// A section of the page.
#[derive(Debug, Clone)]
pub struct Section {
    /// Anchor.
    pub id: String,
    /// Heading.
    pub heading: String,
    /// Numbers and tables (HTML).
    pub html: String,
    /// Figures, after the numbers.
    pub figures: Vec<Figure>,
    /// More numbers, after the figures (HTML).
    pub after: String,
}

const STYLE: &str = "
body { font-family: system-ui, -apple-system, 'Segoe UI', Roboto, Helvetica, Arial, sans-serif; margin: 0 auto; max-width: 1100px; padding: 1.5em 2em 4em; color: #222; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { font-size: 1.35em; margin-top: 2.2em; border-bottom: 2px solid #ddd; padding-bottom: 0.2em; }
h3 { font-size: 1.1em; margin-top: 1.6em; }
p.source, footer { color: #666; font-size: 0.92em; }
nav a { margin-right: 1.2em; }
table { border-collapse: collapse; margin: 0.8em 0 1.2em; font-size: 0.93em; }
th, td { padding: 0.28em 0.7em; border-bottom: 1px solid #e3e3e3; text-align: left; vertical-align: top; }
th { background: #f4f4f4; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.sig td { background: #eef5fb; }
figure { margin: 1.5em 0 2em; }
figure img { max-width: 100%; height: auto; border: 1px solid #e6e6e6; }
figcaption { font-size: 0.93em; color: #444; max-width: 60em; margin-top: 0.4em; }
.verdict { font-weight: 600; background: #f7f7f2; border-left: 4px solid #1f77b4; padding: 0.5em 0.9em; }
.note { background: #fff8e5; border-left: 4px solid #d95f02; padding: 0.5em 0.9em; }
.kv td:first-child { color: #555; }
.wide { overflow-x: auto; }
";

/// The whole page.
pub fn page(title: &str, source: &str, notes: &[String], sections: &[Section]) -> String {
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<header>\n<h1>{}</h1>\n<p class=\"source\">{}</p>\n<nav>",
        esc(title),
        esc(title),
        esc(source)
    );
    for s in sections {
        let _ = write!(o, "<a href=\"#{}\">{}</a>", esc(&s.id), esc(&s.heading));
    }
    o.push_str("</nav>\n</header>\n");
    for n in notes {
        let _ = writeln!(o, "<p class=\"note\">{}</p>", esc(n));
    }
    let mut fig = 0;
    for s in sections {
        let _ = writeln!(
            o,
            "<section id=\"{}\">\n<h2>{}</h2>",
            esc(&s.id),
            esc(&s.heading)
        );
        o.push_str(&s.html);
        for f in &s.figures {
            fig += 1;
            let _ = writeln!(
                o,
                "<figure id=\"fig-{}\"><a href=\"{file}\"><img src=\"{file}\" alt=\"{}\"></a>\n<figcaption><b>Figure {fig}.</b> {}</figcaption></figure>",
                esc(f.file.trim_end_matches(".svg")),
                esc(&f.title),
                esc(&f.caption),
                file = esc(&f.file),
            );
        }
        o.push_str(&s.after);
        o.push_str("</section>\n");
    }
    let _ = writeln!(
        o,
        "<footer><p>Written by takeoff {} — the figures are SVG files beside this page; every number comes from the result files named above.</p></footer>\n</body>\n</html>",
        env!("CARGO_PKG_VERSION")
    );
    o
}

/// A table: `header` cells (text) and rows of cells (HTML). Cells that
/// start with `num:` are right-aligned numbers; a row whose first cell
/// starts with `sig:` is highlighted.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut o = String::from("<div class=\"wide\"><table>\n<thead><tr>");
    for h in header {
        let _ = write!(o, "<th>{}</th>", esc(h));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        let sig = r.first().is_some_and(|c| c.starts_with("sig:"));
        o.push_str(if sig { "<tr class=\"sig\">" } else { "<tr>" });
        for (k, c) in r.iter().enumerate() {
            let c = if k == 0 {
                c.strip_prefix("sig:").unwrap_or(c)
            } else {
                c
            };
            match c.strip_prefix("num:") {
                Some(v) => {
                    let _ = write!(o, "<td class=\"num\">{v}</td>");
                }
                None => {
                    let _ = write!(o, "<td>{c}</td>");
                }
            }
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody>\n</table></div>\n");
    o
}

/// A two-column table of names and values (both HTML).
pub fn key_values(rows: &[(&str, String)]) -> String {
    let mut o = String::from("<table class=\"kv\">\n<tbody>\n");
    for (k, v) in rows {
        let _ = writeln!(o, "<tr><td>{}</td><td>{v}</td></tr>", esc(k));
    }
    o.push_str("</tbody>\n</table>\n");
    o
}

/// A signed number with `decimals`, without a minus on a rounded zero.
fn signed(v: f64, decimals: usize) -> String {
    let s = format!("{v:+.decimals$}");
    if s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s.replace('-', "−")
    }
}

fn interval(c: Option<[f64; 2]>) -> String {
    c.map(|c| format!("num:[{}, {}]", num(c[0]), num(c[1])))
        .unwrap_or_else(|| "num:–".into())
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map(f).unwrap_or_else(|| "–".into())
}

/// The fit's numbers: quality, parameters with intervals, the model's take-off.
pub fn fit(f: &FitData) -> String {
    let r = &f.result;
    let m = &f.measured;
    let mut o = String::new();
    let status = if r.converged {
        format!("{} ({})", esc(&r.status), esc(&r.termination.to_string()))
    } else {
        format!(
            "<b>{}</b> ({})",
            esc(&r.status),
            esc(&r.termination.to_string())
        )
    };
    o.push_str(&key_values(&[
        ("trial", format!("<code>{}</code>", esc(&f.trial))),
        (
            "model",
            format!(
                "{} (effects: {})",
                esc(&r.model),
                esc(&r.effects.join(", "))
            ),
        ),
        (
            "measured contact",
            format!("{:.1} ms", m.contact_time_s * 1e3),
        ),
        (
            "RMSE",
            format!(
                "<b>{:.1} N</b> ({:.4} body weights); Fx {:.1} N, Fy {:.1} N; R² {:.4}",
                r.rmse_n, r.rmse_bw, r.rmse_fx_n, r.rmse_fy_n, r.r_squared
            ),
        ),
        (
            "AIC, BIC",
            format!(
                "{:.1}, {:.1} ({} samples per component, {} free parameters)",
                r.aic, r.bic, r.n_samples, r.n_free
            ),
        ),
        (
            "fit",
            format!(
                "{status}; {} simulations, {} failed; seed {}",
                r.n_evaluations, r.n_failed_simulations, r.seed
            ),
        ),
    ]));
    let _ = writeln!(
        o,
        "<h3>Parameters</h3>\n<p>Intervals, {}.</p>",
        esc(&r.uncertainty_shown_first)
    );
    let rows: Vec<Vec<String>> = r
        .parameters
        .0
        .iter()
        .map(|(name, p)| {
            let spec = f.run.as_ref().ok().and_then(|run| run.spec(name));
            let meaning = spec.map(|s| s.description.to_string()).unwrap_or_else(|| {
                if name == takeoff_fit::TOUCHDOWN_SHIFT.name {
                    takeoff_fit::TOUCHDOWN_SHIFT.description.to_string()
                } else {
                    String::new()
                }
            });
            let state = if !p.free {
                "fixed"
            } else if p.at_bound {
                "free, at a bound"
            } else {
                "free"
            };
            vec![
                format!("<code>{}</code>", esc(name)),
                format!(
                    "num:<span data-param=\"{}\" data-value=\"{}\">{}</span>",
                    esc(name),
                    p.value,
                    num(p.value)
                ),
                esc(&p.unit),
                interval(p.ci95_bootstrap),
                interval(p.ci95),
                state.to_string(),
                r.identifiability
                    .get(name)
                    .map(|v| {
                        format!(
                            "{}<br><small>{}</small>",
                            esc(v.verdict.as_str()),
                            esc(&v.reason)
                        )
                    })
                    .unwrap_or_default(),
                format!(
                    "{}{}",
                    esc(&meaning),
                    p.note
                        .as_ref()
                        .map(|n| format!("<br><small>{}</small>", esc(n)))
                        .unwrap_or_default()
                ),
            ]
        })
        .collect();
    o.push_str(&table(
        &[
            "parameter",
            "value",
            "unit",
            "95% bootstrap",
            "95% Jacobian (white noise)",
            "",
            "determined by the record?",
            "meaning",
        ],
        &rows,
    ));
    if !r.correlation.flagged.is_empty() {
        let pairs: Vec<String> = r
            .correlation
            .flagged
            .iter()
            .map(|p| format!("{} – {} (ρ = {:+.2})", esc(&p.a), esc(&p.b), p.rho))
            .collect();
        let _ = writeln!(
            o,
            "<p>Strongly correlated (|ρ| &gt; 0.9): {}.</p>",
            pairs.join(", ")
        );
    }
    let s = &r.model_summary;
    let _ = writeln!(o, "<h3>The fitted model's take-off</h3>");
    let mut rows = vec![
        (
            "contact time",
            format!(
                "{} (measured {:.1} ms)",
                opt(s.contact_time_s, |v| format!("{:.1} ms", v * 1e3)),
                r.measured_contact_time_s * 1e3
            ),
        ),
        (
            "jump distance x_JUMP",
            opt(s.x_jump_m, |v| format!("{v:.2} m")),
        ),
        (
            "take-off velocity",
            opt(s.takeoff_velocity_m_s.map(|v| v[0]), |_| {
                let v = s.takeoff_velocity_m_s.unwrap_or([0.0; 2]);
                format!("vx {:.2} m/s, vy {:.2} m/s", v[0], v[1])
            }),
        ),
        (
            "maximum leg shortening Δr_MAX",
            format!("{:.3} m", s.dr_max_m),
        ),
        ("maximum active force F_MAX", format!("{:.0} N", s.f_max_n)),
        (
            "passive peak",
            opt(s.passive_peak_n, |v| format!("{v:.0} N")),
        ),
    ];
    if let Some(e) = &r.experimental {
        rows.push((
            "from the forces alone (Table 1, experimental)",
            format!(
                "k = {:.1} kN/m, ε = {:.2}·10⁻³ m/deg, Δr_MAX = {:.3} m, x_JUMP = {:.2} m",
                e.k_n_per_m / 1e3,
                e.eps_m_per_deg * 1e3,
                e.dr_max_m,
                e.x_jump_m
            ),
        ));
    }
    o.push_str(&key_values(&rows));
    o
}

/// The diagnosis's numbers: residual by phase, peaks, candidates, verdict.
pub fn diagnosis(d: &Diagnosis, phase_rule: &PhaseRule) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "<p class=\"verdict\">{}</p>", esc(&d.verdict));
    o.push_str(&key_values(&[
        ("RMSE", format!("{:.1} N", d.rmse_n)),
        (
            "noise floor",
            format!("{:.1} N (from {})", d.noise_floor_n, esc(&d.noise_source)),
        ),
        (
            "residual",
            format!(
                "{} (Ljung–Box p: Fx {:.3}, Fy {:.3}; lag-1 autocorrelation Fx {:.2}, Fy {:.2}){}",
                if d.residual_white {
                    "white: noise"
                } else {
                    "<b>structured: not noise</b>"
                },
                d.whiteness.p_fx,
                d.whiteness.p_fy,
                d.whiteness.lag1_fx,
                d.whiteness.lag1_fy,
                if d.fits_to_noise {
                    "; the model fits to the noise"
                } else {
                    ""
                }
            ),
        ),
    ]));
    let _ = writeln!(o, "<h3>Where it fails (model − measured)</h3>");
    let rows: Vec<Vec<String>> = d
        .phases
        .iter()
        .map(|p| {
            vec![
                esc(&phase_rule.label(&p.phase)),
                esc(if p.component == "fx" { "Fx" } else { "Fy" }),
                format!("num:{:.0}–{:.0}", p.from_s.max(0.0) * 1e3, p.to_s * 1e3),
                format!("num:{}", signed(p.bias_n, 1)),
                format!("num:{:.1}", p.rms_n),
                format!("num:{:.0}%", 100.0 * p.share),
                format!("num:{}", signed(p.impulse_error_ns, 3)),
                format!("num:{}", opt(p.direction_error_deg, |a| signed(a, 1))),
            ]
        })
        .collect();
    o.push_str(&table(
        &[
            "phase",
            "component",
            "time (ms)",
            "bias (N)",
            "RMS (N)",
            "share of error",
            "impulse error (N s)",
            "direction error (deg)",
        ],
        &rows,
    ));
    let pk = &d.peaks;
    let peak = |p: Option<[f64; 2]>| {
        opt(p.map(|p| p[0]), |_| {
            let p = p.unwrap_or([0.0; 2]);
            format!("{:.0} N at {:.1} ms", p[0], p[1] * 1e3)
        })
    };
    o.push_str(&key_values(&[
        (
            "passive peak",
            format!(
                "measured {}, model {}",
                peak(pk.measured_passive),
                peak(pk.model_passive)
            ),
        ),
        (
            "active peak",
            format!(
                "measured {}, model {}",
                peak(Some(pk.measured_active)),
                peak(Some(pk.model_active))
            ),
        ),
        (
            "contact time error",
            opt(pk.contact_time_error_s, |e| format!("{:+.1} ms", e * 1e3)),
        ),
    ]));
    let _ = writeln!(o, "<h3>Candidate effects, best first</h3>\n<p>A candidate is significant when its refit lowers BIC by more than 10 counting the effective samples its residual's autocorrelation leaves (the ΔBIC shown), lowers the RMSE by at least 5% of the RMSE (3% of the noise floor when it brings the RMSE within 15% of the floor), its added parameters are identified and off their bounds, and the effect's physical signature is in the record (docs/diagnosis.md). Significant rows are shaded.</p>");
    let rows: Vec<Vec<String>> = d
        .candidates
        .iter()
        .map(|c| {
            let fitted: Vec<String> = c
                .fitted
                .iter()
                .map(|(n, v)| format!("{} = {}", esc(n), num(*v)))
                .collect();
            vec![
                format!(
                    "{}<code>{}</code>",
                    if c.significant { "sig:" } else { "" },
                    esc(&c.effect)
                ),
                if c.significant {
                    "<b>yes</b>".into()
                } else {
                    "no".into()
                },
                format!("num:{:.3}", c.score_p),
                format!("num:{}", opt(c.delta_rmse_n, |v| signed(v, 1))),
                format!("num:{}", opt(c.delta_bic, |v| signed(v, 1))),
                format!("num:{}", opt(c.effective_samples, |v| format!("{v:.0}"))),
                if c.signature_present { "yes" } else { "no" }.to_string(),
                c.residual_white_after
                    .map(|w| if w { "white" } else { "structured" }.to_string())
                    .unwrap_or_else(|| "–".into()),
                fitted.join(", "),
                esc(&c.explanation),
            ]
        })
        .collect();
    o.push_str(&table(
        &[
            "effect",
            "significant",
            "score p",
            "ΔRMSE (N)",
            "ΔBIC",
            "effective samples",
            "signature",
            "residual after",
            "refitted values",
            "why",
        ],
        &rows,
    ));
    if let Some(c) = &d.touchdown_check {
        o.push_str(&touchdown_check(c));
    }
    o
}

/// The touch-down state against the record: the given values, every
/// estimate, the warnings and what a force plate cannot tell.
fn touchdown_check(c: &takeoff_fit::touchdown_check::TouchdownCheck) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<h3>Touch-down state against the record</h3>\n<p>{} (tolerances {} deg and {} m/s). An estimate whose assumptions the recording does not meet is shown, not used.</p>",
        if c.consistent {
            "Consistent"
        } else {
            "<b>Inconsistent</b>"
        },
        c.tolerance.angle_of_attack_deg,
        c.tolerance.vy_m_s
    );
    let rows: Vec<Vec<String>> = c
        .estimates
        .iter()
        .map(|e| {
            let given = if e.quantity == "vy_m_s" {
                c.sidecar.vy_m_s
            } else {
                c.sidecar.angle_of_attack_deg
            };
            vec![
                format!(
                    "{}<code>{}</code>",
                    if e.used && !e.agrees { "sig:" } else { "" },
                    esc(&e.quantity)
                ),
                format!("num:{}", opt(given, num)),
                format!("num:{}", num(e.value)),
                esc(&e.method),
                if !e.used {
                    "not used".into()
                } else if e.agrees {
                    "agrees".into()
                } else {
                    "<b>disagrees</b>".into()
                },
                esc(&e.assumptions),
            ]
        })
        .collect();
    o.push_str(&table(
        &[
            "quantity",
            "given",
            "estimate",
            "method",
            "verdict",
            "assumptions",
        ],
        &rows,
    ));
    for w in &c.warnings {
        let _ = writeln!(o, "<p>Warning: {}</p>", esc(w));
    }
    for t in &c.cannot_tell {
        let _ = writeln!(o, "<p>A force plate alone cannot tell {}.</p>", esc(t));
    }
    o
}

/// The ladder's numbers.
pub fn ladder(l: &LadderData) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<p>{} on <code>{}</code>: each rung {}.</p>",
        if l.sequence == Sequence::Paper {
            "The paper's ladder"
        } else {
            "An automatic ladder"
        },
        esc(&l.trial),
        if l.sequence == Sequence::Paper {
            "is one of the paper's models fitted from scratch (spring-mass → with leg lengthening → two-mass)"
        } else {
            "adds the best significant candidate of the previous rung's diagnosis and refits"
        }
    );
    let rows: Vec<Vec<String>> = l
        .rungs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            vec![
                format!("num:{i}"),
                format!(
                    "<code>{}</code>{}",
                    esc(&r.model),
                    r.added
                        .as_ref()
                        .map(|a| format!(" (+ {})", esc(a)))
                        .unwrap_or_default()
                ),
                format!("num:{:.1}", r.rmse_n),
                format!("num:{:.4}", r.rmse_bw),
                format!("num:{:.1} / {:.1}", r.rmse_fx_n, r.rmse_fy_n),
                format!("num:{:.1}", r.bic),
                if r.residual_white {
                    "white".into()
                } else {
                    "structured".into()
                },
                esc(&r.significant.join(", ")),
                esc(&r.verdict),
            ]
        })
        .collect();
    o.push_str(&table(
        &[
            "rung",
            "model",
            "RMSE (N)",
            "RMSE (BW)",
            "Fx / Fy RMSE (N)",
            "BIC",
            "residual",
            "significant candidates",
            "verdict",
        ],
        &rows,
    ));
    if let Some(last) = l.rungs.last() {
        let _ = writeln!(
            o,
            "<p class=\"verdict\">Final model: {} — {}.</p>",
            esc(&last.model),
            esc(last.verdict.trim_end_matches('.'))
        );
    }
    o
}

fn mean_sd(m: &Option<MeanSd>) -> String {
    match m {
        Some(m) => format!(
            "num:{} ± {} <small>(n = {})</small>",
            num(m.mean),
            num(m.sd),
            m.n
        ),
        None => "num:–".into(),
    }
}

/// Table 1 beside the squad.
pub fn table1(t: &Table1) -> String {
    let rows: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|r| {
            let pe = match (&r.paper_experimental, &r.paper_experimental_note) {
                (Some(m), Some(note)) => {
                    format!("num:{}: {} ± {}", esc(note), num(m.mean), num(m.sd))
                }
                (m, _) => mean_sd(m),
            };
            vec![
                format!("<code>{}</code>", esc(&r.symbol)),
                esc(&r.parameter),
                esc(&r.unit),
                mean_sd(&Some(r.paper_model)),
                pe,
                mean_sd(&r.squad_model),
                mean_sd(&r.squad_experimental),
            ]
        })
        .collect();
    table(
        &[
            "symbol",
            "parameter",
            "unit",
            "paper: model",
            "paper: experiment",
            "squad: model",
            "squad: experiment",
        ],
        &rows,
    )
}

/// The squad's jumps.
pub fn squad(s: &SquadData) -> String {
    let mut names: Vec<String> = Vec::new();
    for j in &s.jumps {
        let r = j.fit.as_ref().map(|f| &f.result).or(j.result.as_ref());
        for n in r.map(|r| r.free.clone()).unwrap_or_default() {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    let mut header: Vec<String> = vec!["jump".into(), "status".into(), "RMSE (N)".into()];
    header.extend(names.iter().cloned());
    header.push("remark".into());
    let rows: Vec<Vec<String>> = s
        .jumps
        .iter()
        .map(|j| {
            let r = j.fit.as_ref().map(|f| &f.result).or(j.result.as_ref());
            let mut row = vec![
                format!("<code>{}</code>", esc(&j.name)),
                esc(&j.status),
                format!("num:{}", opt(r.map(|r| r.rmse_n), |v| format!("{v:.1}"))),
            ];
            for n in &names {
                row.push(format!(
                    "num:{}",
                    opt(r.and_then(|r| r.parameters.value(n)), num)
                ));
            }
            // The message of a jump that fitted is the optimiser's; only the others need one.
            row.push(if j.status == "fitted" {
                String::new()
            } else {
                esc(&j.message)
            });
            row
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    let units: Vec<String> = names
        .iter()
        .map(|n| {
            s.jumps
                .iter()
                .find_map(|j| {
                    j.fit
                        .as_ref()
                        .map(|f| &f.result)
                        .or(j.result.as_ref())
                        .and_then(|r| r.parameters.get(n))
                        .map(|p| p.unit.clone())
                })
                .unwrap_or_default()
        })
        .collect();
    let mut o = format!("<p>Results in <code>{}</code>.</p>\n", esc(&s.dir));
    o.push_str(&table(&h, &rows));
    let legend: Vec<String> = names
        .iter()
        .zip(&units)
        .map(|(n, u)| format!("{} in {}", esc(n), esc(u)))
        .collect();
    let _ = writeln!(o, "<p><small>Units: {}.</small></p>", legend.join(", "));
    o
}
