//! # takeoff-report
//!
//! Reports: SVG figures and one self-contained `index.html` per folder.
//!
//! A report is built in two steps: the numbers are gathered into an
//! [`Input`] (a fit with its measurement and the re-simulated model, a
//! diagnosis, a ladder, a squad, a sweep), and [`render`] draws every figure
//! and the page in memory ([`Rendered`], `index.html` last). This crate reads
//! and writes no files and parses no arguments: the `takeoff` binary reads
//! the result documents and the trials, and writes the rendered files into
//! the folder atomically, the page last, only once everything has rendered,
//! so that a report folder is never half-written.
//!
//! The figures reproduce the paper's Fig. 8 (GRF over time with its residual,
//! the Fx–Fy plane, the mass paths, force over leg length) and Fig. 5 (the
//! maps over angle of attack × stiffness), and add the diagnosis, the ladder
//! and the squad beside Table 1. Measured data are black and grey, the model
//! in colour; every axis has its unit.

mod contour;
mod data;
mod diagnosis;
mod force;
mod html;
mod ladder;
mod maps;
mod missing;
mod plot;
mod profile;
mod squad;

pub mod document;
mod error;

pub use error::ReportError;

pub use data::{
    model_by_name, rung_label, validate_grid, FitData, Input, JumpData, LadderData, Measured,
    ModelRun, SquadData, SweepData,
};

use html::{Figure, Section};
use takeoff_model::{sweep, Axis, SimSettings};

/// The rendered files of a report, `index.html` last.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// (file name, contents).
    pub files: Vec<(String, Vec<u8>)>,
}

/// The Fig. 5 grid around a fit: angle of attack 40–85° and stiffness
/// 5–50 kN/m (the paper's ranges), 31 × 31, widened to hold the fitted point.
pub fn sweep_around(fit: &FitData) -> Result<SweepData, ReportError> {
    let run = fit
        .run
        .as_ref()
        .map_err(|e| ReportError::NotSimulated(e.clone()))?;
    let (xa, ya) = ("angle_of_attack_deg", "k");
    let ix = run.model.index_of(xa)?;
    let iy = run.model.index_of(ya)?;
    let (a, k) = (run.params[ix], run.params[iy]);
    let x = Axis::new(
        xa,
        40f64.min((a / 5.0).floor() * 5.0),
        85f64.max((a / 5.0).ceil() * 5.0),
        31,
    );
    let y = Axis::new(
        ya,
        5000f64.min((k / 5000.0).floor() * 5000.0),
        50000f64.max((k / 5000.0).ceil() * 5000.0),
        31,
    );
    let grid = sweep(
        &run.model,
        &run.params,
        &x,
        &y,
        &SimSettings::DEFAULT,
        &|| {},
    )?;
    let mut grid = grid;
    grid.model = fit.result.model.clone();
    let unit = |i: usize| run.model.params()[i].unit.to_string();
    Ok(SweepData {
        grid,
        units: (unit(ix), unit(iy)),
        marker: Some((a, k)),
        about: format!(
            "around this fit: every other parameter at its fitted value (α0 = {a:.1}°, k = {:.1} kN/m marked)",
            k / 1e3
        ),
    })
}

impl Input {
    /// Adds the Fig. 5 maps around the fit (a note says why when they cannot be computed).
    pub fn add_maps_around_fit(&mut self) {
        if self.sweep.is_some() {
            return;
        }
        if let Some(f) = &self.fit {
            match sweep_around(f) {
                Ok(s) => self.sweep = Some(s),
                Err(e) => self.notes.push(format!("no Fig. 5 maps: {e:#}")),
            }
        }
    }
}

/// Draws every figure and the page.
pub fn render(input: &Input) -> Result<Rendered, ReportError> {
    let mut sections = Vec::new();
    let mut notes = input.notes.clone();
    if let Some(f) = &input.fit {
        let r = &f.result;
        if let Err(e) = &f.run {
            notes.push(format!("the fitted model could not be simulated again, so only the measurement is drawn: {e}"));
        }
        let grf = force::grf(f, &input.phase_rule)?;
        let figures = vec![
            Figure {
                file: "grf.svg".into(),
                title: "ground reaction force over time, measured and model".into(),
                caption: format!(
                    "Ground reaction force over time from the detected touch-down: measured Fy (black) and Fx (grey), the fitted {} model in colour (Fy blue, Fx orange). Shaded: the passive phase (first {:.0} ms), the active phase and the last {:.0} ms before take-off. Beneath: the residual model − measured at the compared samples, with ± the noise SD of the recording in grey. RMSE {:.1} N (Fx {:.1} N, Fy {:.1} N). After the paper's Fig. 8A.",
                    r.model, input.phase_rule.passive_s * 1e3, input.phase_rule.late_s * 1e3, r.rmse_n, r.rmse_fx_n, r.rmse_fy_n
                ),
                svg: grf,
            },
            Figure {
                file: "fx_fy.svg".into(),
                title: "GRF in the Fx–Fy plane".into(),
                caption: "The tip of the GRF vector over the contact, measured (black) and model (blue); dots every 10 ms from touch-down show where the timing differs. After the paper's Fig. 8B, where the measured force points steeper than the model's during heel strike.".into(),
                svg: force::fx_fy(f)?,
            },
            Figure {
                file: "paths.svg".into(),
                title: "paths of the masses".into(),
                caption: "Paths over the contact, to scale, from the ball of the foot at touch-down: the model's body mass, its extra point masses and their c.g. (blue, circles every 5 ms; grey lines join the masses every 20 ms, the thick grey lines are the leg at touch-down and take-off), and the c.g. from integrating the measured GRF twice from the touch-down state (crosses every 5 ms). After the paper's Fig. 8C.".into(),
                svg: force::paths(f)?,
            },
            Figure {
                file: "force_length.svg".into(),
                title: "force over leg length".into(),
                caption: "The resultant GRF |F| over the distance r from the ball of the foot to the c.g., from touch-down (r = r0, no force) to take-off: measured (c.g. from integrating the measured GRF, black) and model (blue). After the paper's Fig. 8D.".into(),
                svg: force::force_length(f)?,
            },
        ];
        let mut figures = figures;
        if let Some(svg) = profile::profiles(r) {
            figures.push(Figure {
                file: "profiles.svg".into(),
                title: "profile likelihoods".into(),
                caption: "Profile likelihood of each parameter asked for (--profile): the parameter fixed on a grid out to its bounds, the other free parameters refitted at each point; Δ(−2 ln L) = n_eff ln(SSR/SSR_min) over the value (blue, cut at three thresholds), the 95% threshold χ²₁(0.95) = 3.84 (red) and the fit's optimum (grey). Where the curve crosses the red line on both sides the parameter is determined; a curve that stays beneath it up to a bound is open on that side; one that never rises is not identified (Raue et al. 2009).".into(),
                svg: svg?,
            });
        }
        sections.push(Section {
            id: "fit".into(),
            heading: format!("Fit of {}", r.model),
            html: html::fit(f),
            figures,
            after: String::new(),
        });
    }
    if let Some(d) = &input.diagnosis {
        let mut figures = vec![Figure {
            file: "diagnosis.svg".into(),
            title: "residual by phase and the candidates' refits".into(),
            caption: format!(
                "Left: RMS of the residual (model − measured) by phase and component against the noise floor of the recording ({:.1} N). Right: the RMSE each refitted candidate effect would leave (blue: significant), against the RMSE now (orange) and the noise floor (dashed).",
                d.noise_floor_n
            ),
            svg: diagnosis::diagnosis(d, &input.phase_rule)?,
        }];
        if let Some(m) = d.missing_force.as_ref().filter(|m| m.present) {
            if let Some(svg) = missing::missing(m) {
                figures.push(Figure {
                    file: "missing_force.svg".into(),
                    title: "the force the model lacks".into(),
                    caption: format!(
                        "Left: the missing force (measured − model) over the model's stance, along the leg (blue, + pushing the body away from the foot) and across it (orange, + forwards), smoothed by a Gaussian kernel of {:.0} ms chosen by cross-validation over 10 ms blocks, with its 95% band from the noise floor (shaded); dashed: the force of the dependence it follows best, once the fitted parameters re-adjust. Right: the missing force along the leg against that variable, with the dependence's shape. {}",
                        m.bandwidth_s * 1e3,
                        m.summary
                    ),
                    svg: svg?,
                });
            }
        }
        sections.push(Section {
            id: "diagnosis".into(),
            heading: "Diagnosis: where the model fails and what it lacks".into(),
            html: html::diagnosis(d, &input.phase_rule),
            figures,
            after: String::new(),
        });
    }
    if let Some(l) = &input.ladder {
        let panels = l.measured.is_some() && l.runs.iter().any(Option::is_some);
        if !panels {
            notes.push("the ladder file holds no fitted parameters per rung, so the per-rung panels are left out; run `takeoff ladder … --report DIR` to get them".into());
        }
        sections.push(Section {
            id: "ladder".into(),
            heading: "Model ladder".into(),
            html: html::ladder(l),
            figures: vec![Figure {
                file: "ladder.svg".into(),
                title: "error per rung of the ladder".into(),
                caption: format!(
                    "RMSE of each rung's fit (step chart) against the noise floor of the recording (dashed): the ladder stops where the error reaches the noise.{}",
                    if panels { " Beneath: each rung's model Fy (blue) over the measured Fy (black), on common axes." } else { "" }
                ),
                svg: ladder::ladder(l)?,
            }],
            after: String::new(),
        });
    }
    if let Some(s) = &input.squad {
        let after = format!("<h3>Every jump</h3>\n{}", html::squad(s));
        sections.push(Section {
            id: "squad".into(),
            heading: format!("Squad: {} jumps beside Table 1", s.jumps.len()),
            html: html::table1(&s.table),
            after,
            figures: vec![
                Figure {
                    file: "table1.svg".into(),
                    title: "Table 1 beside the squad".into(),
                    caption: format!(
                        "Each row of the paper's Table 1: mean ± SD of the paper's 30 jumps (model black, experiment grey) and of this squad's {} fits (model blue, from the forces alone orange).",
                        s.table.n_fits
                    ),
                    svg: squad::table1(&s.table)?,
                },
                Figure {
                    file: "squad_fy.svg".into(),
                    title: "measured and model Fy of every jump".into(),
                    caption: "One panel per jump, on common axes: measured Fy (black) and the fitted model's (blue); the title gives the jump and its RMSE over both components.".into(),
                    svg: squad::jumps(s)?,
                },
            ],
        });
    }
    if let Some(s) = &input.sweep {
        validate_grid(&s.grid)?;
        let figures = maps::QUANTITIES
            .iter()
            .map(|q| {
                Ok(Figure {
                    file: format!("fig5_{}.svg", q.key),
                    title: format!("{} over angle of attack and stiffness", q.title),
                    caption: format!(
                        "{} of the {} model over {} × {} ({} × {} simulations), {}. Contour lines at round values{}.{} After the paper's Fig. 5.",
                        q.title,
                        s.grid.model,
                        plot::param_label(&s.grid.x.name, &s.units.0),
                        plot::param_label(&s.grid.y.name, &s.units.1),
                        s.grid.x.n,
                        s.grid.y.n,
                        s.about,
                        if q.values(&s.grid).iter().any(Option::is_none) { "; grey cells did not take off" } else { "" },
                        if q.optimum { " Dashed red: the first-axis value of the longest jump at each value of the second." } else { "" }
                    ),
                    svg: maps::map(&s.grid, *q, s.marker, (&s.units.0, &s.units.1))?,
                })
            })
            .collect::<Result<Vec<_>, ReportError>>()?;
        sections.push(Section {
            id: "maps".into(),
            heading: "Fig. 5 maps: angle of attack × leg stiffness".into(),
            html: String::new(),
            figures,
            after: String::new(),
        });
    }
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for s in &sections {
        for f in &s.figures {
            files.push((f.file.clone(), f.svg.clone().into_bytes()));
        }
    }
    files.push((
        "index.html".into(),
        html::page(&input.title, &input.source, &notes, &sections).into_bytes(),
    ));
    Ok(Rendered { files })
}
