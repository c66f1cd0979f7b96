//! The diagnosis figure: where the fit fails (residual RMS by phase and
//! component against the noise floor) and what each candidate effect's
//! refit would leave.

use super::plot::*;
use crate::document::PhaseRule;
use crate::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use takeoff_fit::diagnose::Diagnosis;

/// The diagnosis figure.
pub fn diagnosis(d: &Diagnosis, phase_rule: &PhaseRule) -> Result<String, ReportError> {
    let mut phases: Vec<String> = Vec::new();
    for p in &d.phases {
        if !phases.contains(&p.phase) {
            phases.push(p.phase.clone());
        }
    }
    let rms = |phase: &str, comp: &str| {
        d.phases
            .iter()
            .find(|p| p.phase == phase && p.component == comp)
            .map(|p| p.rms_n)
            .unwrap_or(0.0)
    };
    let refitted: Vec<_> = d
        .candidates
        .iter()
        .filter(|c| c.rmse_after_n.is_some())
        .collect();
    let (_, hi) = extent(
        d.phases
            .iter()
            .map(|p| p.rms_n)
            .chain([d.noise_floor_n, d.rmse_n]),
    );
    svg(1000, 440, |root| {
        let root = root.titled(
            "Where the fit fails, and what the candidates would leave",
            bold(TITLE),
        )?;
        let (left, right) = root.split_horizontally(470);
        let n = phases.len().max(1);
        let xr = -0.5..(n as f64 - 0.5);
        let yr = 0.0..(hi.max(1.0) * 1.5);
        let yf = |v: &f64| tick(*v);
        let label = |p: &str| phase_rule.label(p);
        let xf = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < phases.len() {
                label(&phases[i as usize])
            } else {
                String::new()
            }
        };
        let caption = Some(("residual by phase", font(LABEL)));
        let mut c = chart(
            &left,
            Frame::new(10, 10, 44, 76),
            caption,
            xr.clone(),
            yr.clone(),
        )?;
        c.configure_mesh()
            .x_desc("phase of the contact")
            .y_desc("RMS of model − measured (N)")
            .label_style(font(TICK))
            .axis_desc_style(font(LABEL))
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .x_labels(n)
            .y_labels(6)
            .disable_x_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (comp, col, dx) in [("fx", MODEL_2, -0.36), ("fy", MODEL, 0.0)] {
            let name = if comp == "fx" { "Fx" } else { "Fy" };
            c.draw_series(phases.iter().enumerate().map(|(i, p)| {
                Rectangle::new(
                    [(i as f64 + dx, 0.0), (i as f64 + dx + 0.34, rms(p, comp))],
                    col.filled(),
                )
            }))?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], col.filled()));
        }
        c.draw_series(DashedLineSeries::new(
            [(xr.start, d.noise_floor_n), (xr.end, d.noise_floor_n)],
            10,
            6,
            MEASURED.stroke_width(2),
        ))?
        .label(format!("noise floor {:.1} N", d.noise_floor_n))
        .legend(legend_dashed!(MEASURED, 2));
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(8)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;

        if refitted.is_empty() {
            return placeholder(&right, "no candidate was refitted");
        }
        let k = refitted.len();
        let (_, top) = extent(
            refitted
                .iter()
                .filter_map(|c| c.rmse_after_n)
                .chain([d.rmse_n, d.noise_floor_n]),
        );
        let xr = 0.0..(top * 1.55);
        let yr = -0.5..(k as f64 - 0.5);
        let xf = |v: &f64| tick(*v);
        let names: Vec<String> = refitted.iter().map(|c| c.effect.clone()).collect();
        let yf = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < k {
                names[k - 1 - i as usize].clone()
            } else {
                String::new()
            }
        };
        let caption = Some(("RMSE after adding each candidate", font(LABEL)));
        let mut c = chart(
            &right,
            Frame::new(10, 24, 44, 140),
            caption,
            xr.clone(),
            yr.clone(),
        )?;
        c.configure_mesh()
            .x_desc("RMSE after the refit (N)")
            .label_style(font(TICK))
            .axis_desc_style(font(LABEL))
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .x_labels(6)
            .y_labels(k)
            .disable_y_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (i, cand) in refitted.iter().enumerate() {
            let y = (k - 1 - i) as f64;
            let v = cand.rmse_after_n.unwrap_or(0.0);
            let col = if cand.significant { MODEL } else { LIGHT };
            c.draw_series(std::iter::once(Rectangle::new(
                [(0.0, y - 0.32), (v, y + 0.32)],
                col.filled(),
            )))?;
            let text = if cand.significant {
                format!("{v:.1} N, significant")
            } else {
                format!("{v:.1} N")
            };
            c.draw_series(std::iter::once(
                // Right of the bar and of the noise floor's line, where nothing else is drawn.
                EmptyElement::at((v.max(d.noise_floor_n), y))
                    + Text::new(
                        text,
                        (8, 0),
                        font(TICK).pos(Pos::new(HPos::Left, VPos::Center)),
                    ),
            ))?;
        }
        c.draw_series(LineSeries::new(
            [(d.rmse_n, yr.start), (d.rmse_n, yr.end)],
            MODEL_2.stroke_width(2),
        ))?
        .label(format!("now {:.1} N", d.rmse_n))
        .legend(legend_line(MODEL_2, 2));
        c.draw_series(DashedLineSeries::new(
            [(d.noise_floor_n, yr.start), (d.noise_floor_n, yr.end)],
            10,
            6,
            MEASURED.stroke_width(2),
        ))?
        .label("noise floor")
        .legend(legend_dashed!(MEASURED, 2));
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .margin(8)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
        Ok(())
    })
}
