//! The squad figures: Table 1 as mean ± SD beside the paper's, and one
//! small panel per jump with measured and model Fy.

use super::data::SquadData;
use super::force::{fy_pair, fy_panel};
use super::ladder::legend_strip;
use super::plot::*;
use crate::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use takeoff_fit::table1::{MeanSd, Table1};

/// Table 1 as a forest plot: per row, the paper's model (and experimental)
/// mean ± SD in black and grey, the squad's in colour.
pub fn table1(t: &Table1) -> Result<String, ReportError> {
    let rows: Vec<_> = t.rows.iter().collect();
    let panel_h = 150u32;
    let height = 44 + 34 + panel_h * rows.len() as u32;
    svg(1000, height, |root| {
        let root = root.titled(
            &format!(
                "Table 1: the paper's 30 jumps beside this squad ({} fits), mean ± SD",
                t.n_fits
            ),
            bold(TITLE),
        )?;
        let (strip, rest) = root.split_vertically(34);
        // Legend.
        let y = 17;
        let entries: [(RGBColor, &str); 4] = [
            (MEASURED, "paper, model"),
            (MEASURED_2, "paper, experiment"),
            (MODEL, "squad, model"),
            (MODEL_2, "squad, experiment"),
        ];
        for (k, (col, name)) in entries.iter().enumerate() {
            let x = 120 + 210 * k as i32;
            strip.draw(&Circle::new((x, y), 5, col.filled()))?;
            strip.draw(&PathElement::new(
                vec![(x - 14, y), (x + 14, y)],
                col.stroke_width(2),
            ))?;
            strip.draw(&Text::new(
                name.to_string(),
                (x + 22, y),
                font(TICK).pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        let panels = rest.split_evenly((rows.len(), 1));
        for (row, area) in rows.iter().zip(&panels) {
            let entries: Vec<(&str, RGBColor, Option<MeanSd>)> = vec![
                ("paper model", MEASURED, Some(row.paper_model)),
                ("squad model", MODEL, row.squad_model),
                ("paper exp.", MEASURED_2, row.paper_experimental),
                ("squad exp.", MODEL_2, row.squad_experimental),
            ]
            .into_iter()
            .filter(|(_, _, m)| m.is_some())
            .collect();
            let (lo, hi) = extent(
                entries
                    .iter()
                    .filter_map(|e| e.2)
                    .flat_map(|m| [m.mean - m.sd, m.mean + m.sd]),
            );
            let xr = padded(lo, hi, 0.08);
            let k = entries.len();
            let yr = -0.5..(k as f64 - 0.5);
            let names: Vec<String> = entries
                .iter()
                .map(|(name, _, m)| match m {
                    Some(m) => format!("{name}: {} ± {}", sig3(m.mean), sig3(m.sd)),
                    None => name.to_string(),
                })
                .collect();
            let yf = |v: &f64| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < k {
                    names[k - 1 - i as usize].clone()
                } else {
                    String::new()
                }
            };
            let xf = |v: &f64| tick(*v);
            let unit = if row.unit == "1" {
                "dimensionless".to_string()
            } else {
                row.unit.clone()
            };
            let caption = format!("{} — {} ({unit})", row.symbol, row.parameter);
            let frame = Frame::new(4, 30, 28, 230);
            let mut c = chart(
                area,
                frame,
                Some((&caption, font(LABEL))),
                xr.clone(),
                yr.clone(),
            )?;
            c.configure_mesh()
                .label_style(font(TICK))
                .x_label_formatter(&xf)
                .y_label_formatter(&yf)
                .x_labels(8)
                .y_labels(k.max(1))
                .disable_y_mesh()
                .light_line_style(RGBColor(235, 235, 235))
                .draw()?;
            for (i, (_, col, m)) in entries.iter().enumerate() {
                let Some(m) = m else { continue };
                let y = (k - 1 - i) as f64;
                c.draw_series(LineSeries::new(
                    [(m.mean - m.sd, y), (m.mean + m.sd, y)],
                    col.stroke_width(2),
                ))?;
                c.draw_series([m.mean - m.sd, m.mean + m.sd].map(|x| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, -6), (0, 6)], col.stroke_width(2))
                }))?;
                c.draw_series(std::iter::once(Circle::new((m.mean, y), 5, col.filled())))?;
            }
        }
        Ok(())
    })
}

/// Three significant digits.
fn sig3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return tick(v);
    }
    let d = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    format!("{v:.d$}")
}

/// Panels per row of the small multiples.
const COLUMNS: usize = 5;

/// One panel per jump: measured and model Fy on common axes.
pub fn jumps(s: &SquadData) -> Result<String, ReportError> {
    let pairs: Vec<(String, Curve, Curve)> = s
        .jumps
        .iter()
        .map(|j| match &j.fit {
            Some(f) => {
                let (a, b) = fy_pair(&f.measured, f.run.as_ref().ok());
                (format!("{}: RMSE {:.0} N", j.name, f.result.rmse_n), a, b)
            }
            None => (format!("{}: {}", j.name, j.status), Vec::new(), Vec::new()),
        })
        .collect();
    let n = pairs.len().max(1);
    let cols = COLUMNS.min(n);
    let rows = n.div_ceil(cols);
    let panel_h = 210u32;
    let height = 44 + 34 + panel_h * rows as u32;
    let (x0, x1) = extent(
        pairs
            .iter()
            .flat_map(|p| p.1.iter().chain(&p.2).map(|q| q.0)),
    );
    let (ylo, yhi) = extent(
        pairs
            .iter()
            .flat_map(|p| p.1.iter().chain(&p.2).map(|q| q.1)),
    );
    svg(1000.max(200 * cols as u32), height, |root| {
        let root = root.titled(
            "Every jump: measured and model Fy (titles: jump and RMSE)",
            bold(TITLE),
        )?;
        let (strip, grid) = root.split_vertically(34);
        legend_strip(&strip, "model Fy")?;
        let panels = grid.split_evenly((rows, cols));
        for ((title, meas, model), area) in pairs.iter().zip(&panels) {
            if meas.is_empty() {
                area.draw(&Text::new(title.clone(), (10, 20), font(SMALL)))?;
                placeholder(area, "no data")?;
                continue;
            }
            fy_panel(area, title, meas, model, x0..x1, ylo.min(0.0)..yhi * 1.05)?;
        }
        Ok(())
    })
}
