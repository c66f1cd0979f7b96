//! The profile likelihoods of a fit (`--profile`): one small plot per
//! parameter, Δ(−2 ln L) over its value, with the 95% threshold χ²₁(0.95)
//! and the fit's optimum.

use super::plot::*;
use crate::error::ReportError;
use plotters::prelude::*;
use takeoff_fit::FitResult;

/// The figure of `r`'s profiles (`None` without any).
pub fn profiles(r: &FitResult) -> Option<Result<String, ReportError>> {
    let list = &r.profiles.0;
    if list.is_empty() {
        return None;
    }
    let cols = list.len().min(3);
    let rows = list.len().div_ceil(cols);
    let (w, h) = (360 * cols as u32, 300 * rows as u32 + 40);
    Some(svg(w, h, |root| {
        let root = root.titled("Profile likelihoods", bold(TITLE))?;
        let panels = root.split_evenly((rows, cols));
        for ((name, p), area) in list.iter().zip(panels.iter()) {
            let unit = r.parameters.get(name).map_or("", |p| p.unit.as_str());
            let (f, _) = display_unit(unit);
            let pts: Vec<(f64, f64)> = p
                .values
                .iter()
                .zip(&p.delta)
                .filter_map(|(&v, d)| d.map(|d| (v * f, d)))
                .collect();
            if pts.is_empty() {
                placeholder(area, "no profile: every refit failed")?;
                continue;
            }
            // The interesting part: up to 3 thresholds, not the far tail.
            let top = 3.0 * p.threshold;
            let (xlo, xhi) = extent(pts.iter().map(|q| q.0));
            let mut c = chart(
                area,
                Frame::new(8, 16, 40, 50),
                None,
                padded(xlo, xhi, 0.03),
                -0.05 * top..top,
            )?;
            axes(
                &mut c,
                &param_label(name, unit),
                "Δ(−2 ln L)",
                5,
                5,
                RGBColor(235, 235, 235),
            )?;
            let clipped: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x, y.min(top))).collect();
            c.draw_series(LineSeries::new(
                clipped.iter().copied(),
                MODEL.stroke_width(2),
            ))?;
            c.draw_series(clipped.iter().map(|&q| Circle::new(q, 3, MODEL.filled())))?;
            c.draw_series(LineSeries::new(
                [(xlo, p.threshold), (xhi, p.threshold)],
                HIGHLIGHT.stroke_width(1),
            ))?
            .label("95% threshold 3.84")
            .legend(legend_line(HIGHLIGHT, 1));
            let opt = p.optimum * f;
            c.draw_series(LineSeries::new(
                [(opt, -0.05 * top), (opt, top)],
                MEASURED_2.stroke_width(1),
            ))?
            .label("the fit's optimum")
            .legend(legend_line(MEASURED_2, 1));
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperMiddle)
                .margin(6)
                .label_font(font(SMALL))
                .background_style(WHITE.mix(0.9))
                .border_style(LIGHT)
                .draw()?;
        }
        Ok(())
    }))
}
