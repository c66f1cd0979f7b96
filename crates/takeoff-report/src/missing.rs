//! The force a fitted model lacks (`missing_force` of a diagnosis): over
//! time along and across the leg with its 95% band, and along the leg
//! against the variable it follows best, with that dependence's fit.

use super::plot::*;
use crate::error::ReportError;
use plotters::prelude::*;
use takeoff_fit::discover::MissingForce;

/// The variable's axis label and the factor from its SI unit to the shown one.
fn variable_axis(variable: &str) -> (String, f64) {
    match variable {
        "time" => ("time since touch-down (ms)".into(), 1e3),
        "leg_compression" => ("leg compression Δr (cm)".into(), 1e2),
        "leg_compression_rate" => ("compression rate d(ℓ − r)/dt (m/s)".into(), 1.0),
        "leg_angle" => ("leg angle α (deg)".into(), 180.0 / std::f64::consts::PI),
        "swing_displacement" => ("swing mass displacement (cm)".into(), 1e2),
        "swing_velocity" => ("swing mass velocity (m/s)".into(), 1.0),
        other => (format!("{other} (SI)"), 1.0),
    }
}

/// The figure of `m`; `None` when it has no samples.
pub fn missing(m: &MissingForce) -> Option<Result<String, ReportError>> {
    let s = &m.series;
    let n = s.time_s.len();
    if n < 2 || s.along_n.len() != n || s.across_n.len() != n || s.se_n.len() != n {
        return None;
    }
    Some(svg(1100, 420, |root| {
        let root = root.titled("The force the model lacks", bold(TITLE))?;
        let (left, right) = root.split_horizontally(560);
        // Left: over time.
        let t: Vec<f64> = s.time_s.iter().map(|v| v * 1e3).collect();
        let band: Vec<f64> = s.se_n.iter().map(|v| 1.96 * v).collect();
        let (tlo, thi) = extent(t.iter().copied());
        let (ylo, yhi) = extent(
            s.along_n
                .iter()
                .chain(&s.across_n)
                .copied()
                .chain(s.along_n.iter().zip(&band).map(|(a, b)| a + b))
                .chain(s.along_n.iter().zip(&band).map(|(a, b)| a - b))
                .chain(s.best_along_n.iter().copied())
                .chain(s.best_unabsorbed_along_n.iter().copied())
                .chain([0.0]),
        );
        let mut c = chart(
            &left,
            Frame::FIGURE,
            None,
            padded(tlo, thi, 0.02),
            padded(ylo, yhi, 0.08),
        )?;
        axes(
            &mut c,
            "time since touch-down (ms)",
            "missing force, measured − model (N)",
            8,
            6,
            RGBColor(235, 235, 235),
        )?;
        let upper: Vec<(f64, f64)> = t
            .iter()
            .zip(s.along_n.iter().zip(&band))
            .map(|(&x, (a, b))| (x, a + b))
            .collect();
        let lower: Vec<(f64, f64)> = t
            .iter()
            .zip(s.along_n.iter().zip(&band))
            .map(|(&x, (a, b))| (x, a - b))
            .rev()
            .collect();
        let poly: Vec<(f64, f64)> = upper.into_iter().chain(lower).collect();
        c.draw_series(std::iter::once(Polygon::new(
            poly,
            MODEL.mix(0.18).filled(),
        )))?
        .label("95% band (noise floor, smoothed)")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], MODEL.mix(0.18).filled()));
        c.draw_series(LineSeries::new(
            [(tlo, 0.0), (thi, 0.0)],
            LIGHT.stroke_width(1),
        ))?;
        c.draw_series(LineSeries::new(
            t.iter().copied().zip(s.along_n.iter().copied()),
            MODEL.stroke_width(2),
        ))?
        .label("along the leg (+ pushing)")
        .legend(legend_line(MODEL, 2));
        c.draw_series(LineSeries::new(
            t.iter().copied().zip(s.across_n.iter().copied()),
            MODEL_2.stroke_width(2),
        ))?
        .label("across the leg (+ forwards)")
        .legend(legend_line(MODEL_2, 2));
        if s.best_along_n.len() == n {
            if let Some(d) = m.depends_on.first() {
                c.draw_series(DashedLineSeries::new(
                    t.iter().copied().zip(s.best_along_n.iter().copied()),
                    6,
                    4,
                    MEASURED.stroke_width(2),
                ))?
                .label(format!("the force: {}", d.term))
                .legend(legend_dashed!(MEASURED, 2));
                if s.best_unabsorbed_along_n.len() == n {
                    c.draw_series(LineSeries::new(
                        t.iter()
                            .copied()
                            .zip(s.best_unabsorbed_along_n.iter().copied()),
                        MEASURED.stroke_width(2),
                    ))?
                    .label("its part the fit cannot absorb")
                    .legend(legend_line(MEASURED, 2));
                }
            }
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(6)
            .label_font(font(SMALL))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
        // Right: against the variable it follows best.
        let Some(d) = m.depends_on.first() else {
            return placeholder(&right, "no dependence scored");
        };
        if s.best_variable.len() != n {
            return placeholder(&right, "the best variable has no values here");
        }
        let (label, f) = variable_axis(&d.variable);
        let x: Vec<f64> = s.best_variable.iter().map(|v| v * f).collect();
        let (xlo, xhi) = extent(x.iter().copied());
        let (ylo, yhi) = extent(
            s.along_n
                .iter()
                .chain(&s.best_along_n)
                .chain(&s.best_unabsorbed_along_n)
                .copied()
                .chain([0.0]),
        );
        let mut c = chart(
            &right,
            Frame::FIGURE,
            None,
            padded(xlo, xhi, 0.03),
            padded(ylo, yhi, 0.08),
        )?;
        axes(
            &mut c,
            &label,
            "missing force along the leg (N)",
            6,
            6,
            RGBColor(235, 235, 235),
        )?;
        c.draw_series(
            x.iter()
                .zip(&s.along_n)
                .map(|(&a, &b)| Circle::new((a, b), 2, MODEL.filled())),
        )?
        .label("smoothed, per sample")
        .legend(legend_dot(MODEL, 3));
        let mut line: Vec<(f64, f64)> = x
            .iter()
            .copied()
            .zip(s.best_along_n.iter().copied())
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        c.draw_series(DashedLineSeries::new(line, 6, 4, MEASURED.stroke_width(2)))?
            .label(format!("the force: {}", d.term))
            .legend(legend_dashed!(MEASURED, 2));
        if s.best_unabsorbed_along_n.len() == n {
            // In time order: the unabsorbed part is not a function of the
            // variable (compression passes each value twice), so it is drawn
            // as the path the stance traces.
            let seen: Vec<(f64, f64)> = x
                .iter()
                .copied()
                .zip(s.best_unabsorbed_along_n.iter().copied())
                .collect();
            c.draw_series(LineSeries::new(seen, MEASURED.stroke_width(2)))?
                .label(format!(
                    "its part the fit cannot absorb (explains {:.0}%)",
                    d.explained_share * 100.0
                ))
                .legend(legend_line(MEASURED, 2));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .margin(6)
            .label_font(font(SMALL))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
        Ok(())
    }))
}
