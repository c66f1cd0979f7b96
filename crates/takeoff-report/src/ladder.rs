//! The ladder figure: error per rung as a step chart against the noise
//! floor, and one panel per rung with that rung's model Fy over the measurement.

use super::data::{rung_label, LadderData};
use super::force::{fy_pair, fy_panel};
use super::plot::*;
use crate::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Panels per row.
const COLUMNS: usize = 3;

/// The ladder figure.
pub fn ladder(l: &LadderData) -> Result<String, ReportError> {
    let n = l.rungs.len();
    let labels: Vec<String> = l.rungs.iter().map(rung_label).collect();
    let floor = l
        .rungs
        .iter()
        .map(|r| r.noise_floor_n)
        .filter(|v| v.is_finite())
        .fold(f64::NAN, f64::max);
    // A log axis: the rungs' errors span orders of magnitude down to the noise floor.
    let (lo, hi) = extent(
        l.rungs
            .iter()
            .map(|r| r.rmse_n)
            .chain(floor.is_finite().then_some(floor))
            .filter(|v| *v > 0.0),
    );
    let (lo, hi) = if lo.is_finite() {
        (lo, hi)
    } else {
        (1.0, 10.0)
    };
    // Never an absurd log axis (an RMSE of 1e308 or 1e-300): at most
    // ±crate::plot::AXIS_LIMIT, at least a millionth of a newton.
    let (lo, hi) = (
        lo.clamp(1e-6, crate::plot::AXIS_LIMIT),
        hi.clamp(1e-6, crate::plot::AXIS_LIMIT),
    );
    let bottom_ = 10f64.powf((lo * 0.6).log10().floor());
    let top = (hi * 2.5).max(bottom_ * 10.0);
    let with_panels = l.measured.is_some() && l.runs.iter().any(Option::is_some);
    let rows = if with_panels { n.div_ceil(COLUMNS) } else { 0 };
    let (width, chart_h, panel_h) = (1000u32, 400u32, 270u32);
    let height = 44
        + chart_h
        + if rows > 0 {
            34 + rows as u32 * panel_h
        } else {
            0
        };
    svg(width, height, |root| {
        let root = root.titled("Model ladder: error per rung", bold(TITLE))?;
        let (upper, lower) = root.split_vertically(chart_h);
        let xr = -0.5..(n as f64 - 0.5);
        let yf = |v: &f64| {
            // Label the 1-2-5 steps of each decade only.
            let m = v / 10f64.powf(v.log10().floor());
            if [1.0, 2.0, 5.0].iter().any(|k| (m - k).abs() < 1e-6) {
                let decimals = (-v.log10().floor()).max(0.0) as usize;
                format!("{v:.decimals$}")
            } else {
                String::new()
            }
        };
        let xf = |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
                format!("{}: {}", i as usize, labels[i as usize])
            } else {
                String::new()
            }
        };
        let legend = if floor.is_finite() {
            format!("blue: RMSE of each rung's fit; dashed: noise floor of the recording ({floor:.1} N)")
        } else {
            "RMSE of each rung's fit".to_string()
        };
        let mut c = ChartBuilder::on(&upper)
            .caption(legend, font(TICK))
            .margin(10)
            .margin_right(24)
            .x_label_area_size(52)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.clone(), (bottom_..top).log_scale())?;
        c.configure_mesh()
            .x_desc("rung: model (effect added)")
            .y_desc("RMSE (N), log scale")
            .label_style(font(TICK))
            .axis_desc_style(font(LABEL))
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .x_labels(n.max(1))
            .y_labels(8)
            .disable_x_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let mut steps = Vec::new();
        for (i, r) in l.rungs.iter().enumerate() {
            steps.push((i as f64 - 0.5, r.rmse_n));
            steps.push((i as f64 + 0.5, r.rmse_n));
        }
        c.draw_series(LineSeries::new(steps, MODEL.stroke_width(3)))?;
        c.draw_series(
            l.rungs
                .iter()
                .enumerate()
                .map(|(i, r)| Circle::new((i as f64, r.rmse_n), 5, MODEL.filled())),
        )?;
        for (i, r) in l.rungs.iter().enumerate() {
            let tag = if r.residual_white {
                "white"
            } else {
                "structured"
            };
            c.draw_series(std::iter::once(Text::new(
                format!("{:.1} N ({tag})", r.rmse_n),
                (i as f64, r.rmse_n * 1.12),
                font(TICK).pos(Pos::new(HPos::Center, VPos::Bottom)),
            )))?;
        }
        if floor.is_finite() {
            c.draw_series(DashedLineSeries::new(
                [(xr.start, floor), (xr.end, floor)],
                10,
                6,
                MEASURED.stroke_width(2),
            ))?;
        }

        let Some(m) = l.measured.as_ref().filter(|_| with_panels) else {
            return Ok(());
        };
        let pairs: Vec<_> = l.runs.iter().map(|run| fy_pair(m, run.as_ref())).collect();
        let xr = extent(
            pairs
                .iter()
                .flat_map(|(a, b)| a.iter().chain(b).map(|p| p.0)),
        );
        let (_, yhi) = extent(
            pairs
                .iter()
                .flat_map(|(a, b)| a.iter().chain(b).map(|p| p.1)),
        );
        let (ylo, _) = extent(pairs.iter().flat_map(|(a, _)| a.iter().map(|p| p.1)));
        let (strip, grid) = lower.split_vertically(34);
        legend_strip(&strip, "each rung's model Fy")?;
        let panels = grid.split_evenly((rows, COLUMNS));
        for (k, ((r, (meas, model)), area)) in l.rungs.iter().zip(&pairs).zip(&panels).enumerate() {
            let title = format!("{k}: {}: RMSE {:.1} N", rung_label(r), r.rmse_n);
            fy_panel(
                area,
                &title,
                meas,
                model,
                xr.0..xr.1,
                ylo.min(0.0)..yhi * 1.05,
            )?;
        }
        Ok(())
    })
}

/// The legend of small multiples in one line: measured Fy in black, `model` in blue.
pub fn legend_strip(area: &Area<'_>, model: &str) -> Drawn {
    let (_, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    let x = 90;
    area.draw(&PathElement::new(
        vec![(x, y), (x + 30, y)],
        MEASURED.stroke_width(2),
    ))?;
    area.draw(&Text::new(
        "measured Fy",
        (x + 38, y),
        font(TICK).pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    let x = x + 200;
    area.draw(&PathElement::new(
        vec![(x, y), (x + 30, y)],
        MODEL.stroke_width(3),
    ))?;
    area.draw(&Text::new(
        model.to_string(),
        (x + 38, y),
        font(TICK).pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    Ok(())
}
