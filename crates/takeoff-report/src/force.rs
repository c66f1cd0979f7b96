//! The figures of one fit, after the paper's Fig. 8: the GRF over time with
//! its residual (8A), the GRF in the Fx–Fy plane (8B), the mass paths (8C)
//! and force over leg length (8D).

use super::data::{FitData, Measured, ModelRun};
use super::plot::*;
use crate::document::PhaseRule;
use crate::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Light tints for the passive, active and late phases.
const PHASE_TINTS: [RGBColor; 3] = [
    RGBColor(253, 219, 199),
    RGBColor(209, 229, 240),
    RGBColor(217, 240, 211),
];

/// The frame of the GRF figure's two charts.
const GRF_FRAME: Frame = Frame::new(8, 24, 48, 80);

/// Model GRF sampled every `dt` over [a, b] on the measured time base (ms, N).
fn model_series(run: &ModelRun, a: f64, b: f64, dt: f64) -> Vec<(f64, f64, f64)> {
    let n = ((b - a) / dt).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let t = a + (b - a) * i as f64 / n as f64;
            let f = run.grf(t);
            (t * 1e3, f.x, f.y)
        })
        .collect()
}

/// The time window shown (s from touch-down): a little before touch-down
/// to the end of the compared window.
fn window(m: &Measured) -> (f64, f64) {
    let first = m.time_s.first().copied().unwrap_or(0.0);
    let last = m.time_s.last().copied().unwrap_or(m.contact_time_s);
    (
        (-0.010f64).max(first),
        (m.contact_time_s + m.margin_s)
            .min(last)
            .max(m.contact_time_s),
    )
}

/// Fig. 8A: measured and model Fx, Fy over time with the phases shaded (as
/// `phases` bounds them), and the residual (model − measured) beneath.
pub fn grf(fit: &FitData, phases: &PhaseRule) -> Result<String, ReportError> {
    let m = &fit.measured;
    let (a, b) = window(m);
    let idx: Vec<usize> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] >= a && m.time_s[i] <= b)
        .collect();
    let meas: Vec<(f64, f64, f64)> = idx
        .iter()
        .map(|&i| (m.time_s[i] * 1e3, m.fx_n[i], m.fy_n[i]))
        .collect();
    let model = fit.run.as_ref().ok().map(|r| model_series(r, a, b, 0.0005));
    let residual: Vec<(f64, f64, f64)> = match &fit.run {
        Ok(r) => m
            .compared()
            .filter(|&i| m.time_s[i] <= b)
            .map(|i| {
                let f = r.grf(m.time_s[i]);
                (m.time_s[i] * 1e3, f.x - m.fx_n[i], f.y - m.fy_n[i])
            })
            .collect(),
        Err(_) => Vec::new(),
    };
    let all = meas.iter().chain(model.iter().flatten());
    let (lo, hi) = extent(all.flat_map(|p| [p.1, p.2]));
    let yr = (lo.min(0.0) - 0.05 * (hi - lo))..(hi + 0.14 * (hi - lo));
    let xr = (a * 1e3)..(b * 1e3);
    let title = format!(
        "Ground reaction force: measured and {} model",
        fit.result.model
    );
    svg(1000, 720, |root| {
        let root = root.titled(&title, bold(TITLE))?;
        let (top, bottom) = root.split_vertically(460);
        let xf = |v: &f64| tick(*v);
        let mut c = chart(&top, GRF_FRAME, None, xr.clone(), yr.clone())?;
        axes(
            &mut c,
            "time from touch-down (ms)",
            "Fx, Fy (N)",
            10,
            8,
            WHITE.mix(0.0),
        )?;
        for ((name, p0, p1), tint) in phases.bounds(m.contact_time_s).iter().zip(PHASE_TINTS) {
            if p1 <= p0 {
                continue;
            }
            c.draw_series(std::iter::once(Rectangle::new(
                [(p0 * 1e3, yr.start), (p1 * 1e3, yr.end)],
                tint.mix(0.55).filled(),
            )))?;
            c.draw_series(std::iter::once(Text::new(
                phases.label(name),
                (0.5 * (p0 + p1) * 1e3, yr.end - 0.02 * (yr.end - yr.start)),
                font(TICK)
                    .color(&MEASURED_2)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            )))?;
        }
        c.draw_series(LineSeries::new(
            [(xr.start, 0.0), (xr.end, 0.0)],
            LIGHT.stroke_width(1),
        ))?;
        // The model beneath, wide; the measurement on top, thin, so both
        // stay visible where they agree.
        if let Some(model) = &model {
            labelled_line(
                &mut c,
                model.iter().map(|p| (p.0, p.2)),
                MODEL,
                4,
                "Fy model",
            )?;
            labelled_line(
                &mut c,
                model.iter().map(|p| (p.0, p.1)),
                MODEL_2,
                4,
                "Fx model",
            )?;
        }
        labelled_line(
            &mut c,
            meas.iter().map(|p| (p.0, p.2)),
            MEASURED,
            1,
            "Fy measured",
        )?;
        labelled_line(
            &mut c,
            meas.iter().map(|p| (p.0, p.1)),
            MEASURED_2,
            1,
            "Fx measured",
        )?;
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(12)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;

        // The residual strip.
        let (rlo, rhi) = extent(residual.iter().flat_map(|p| [p.1, p.2]));
        let noise = m.noise_sd_n.unwrap_or(0.0);
        let r = rlo.abs().max(rhi.abs()).max(2.0 * noise).max(1.0) * 1.1;
        let rr = -r..r;
        let rf = |v: &f64| tick(*v);
        let caption = "residual: Fy blue, Fx orange; grey band ± noise SD of the recording";
        let mut c = chart(
            &bottom,
            GRF_FRAME,
            Some((caption, font(TICK))),
            xr.clone(),
            rr.clone(),
        )?;
        c.configure_mesh()
            .x_desc("time from touch-down (ms)")
            .y_desc("model − measured (N)")
            .label_style(font(TICK))
            .axis_desc_style(font(LABEL))
            .x_label_formatter(&xf)
            .y_label_formatter(&rf)
            .x_labels(10)
            .y_labels(5)
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        if residual.is_empty() {
            let (w, h) = bottom.dim_in_pixel();
            bottom.draw(&Text::new(
                "no model: the fitted parameters could not be simulated",
                (w as i32 / 2, h as i32 / 2),
                font(TICK)
                    .color(&MEASURED_2)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))?;
            return Ok(());
        }
        if noise > 0.0 {
            c.draw_series(std::iter::once(Rectangle::new(
                [(xr.start, -noise), (xr.end, noise)],
                LIGHT.mix(0.45).filled(),
            )))?;
        }
        c.draw_series(LineSeries::new(
            [(xr.start, 0.0), (xr.end, 0.0)],
            MEASURED_2.stroke_width(1),
        ))?;
        c.draw_series(LineSeries::new(
            residual.iter().map(|p| (p.0, p.2)),
            MODEL.stroke_width(2),
        ))?;
        c.draw_series(LineSeries::new(
            residual.iter().map(|p| (p.0, p.1)),
            MODEL_2.stroke_width(2),
        ))?;
        Ok(())
    })
}

/// Fig. 8B: the GRF in the Fx–Fy plane over the contact, with a dot every 10 ms.
pub fn fx_fy(fit: &FitData) -> Result<String, ReportError> {
    let m = &fit.measured;
    let tc = m.contact_time_s;
    let meas: Vec<(f64, f64)> = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] >= 0.0 && m.time_s[i] <= tc)
        .map(|i| (m.fx_n[i], m.fy_n[i]))
        .collect();
    let model: Option<Vec<(f64, f64)>> = fit.run.as_ref().ok().map(|r| {
        let end = r.sim.end_time();
        let n = (end / 0.0005).ceil().max(1.0) as usize;
        (0..=n)
            .map(|i| {
                let f = r.sim.grf_at(end * i as f64 / n as f64);
                (f.x, f.y)
            })
            .collect()
    });
    let ticks_ms: Vec<f64> = (1..)
        .map(|k| k as f64 * 0.010)
        .take_while(|t| *t < tc)
        .collect();
    let meas_dots: Vec<(f64, f64)> = ticks_ms
        .iter()
        .filter_map(|t| {
            let i = m.time_s.iter().position(|s| s >= t)?;
            Some((m.fx_n[i], m.fy_n[i]))
        })
        .collect();
    let model_dots: Vec<(f64, f64)> = match &fit.run {
        Ok(r) => ticks_ms
            .iter()
            .map(|t| r.grf(*t))
            .filter(|f| f.x != 0.0 || f.y != 0.0)
            .map(|f| (f.x, f.y))
            .collect(),
        Err(_) => Vec::new(),
    };
    let (xlo, xhi) = extent(meas.iter().chain(model.iter().flatten()).map(|p| p.0));
    let (_, yhi) = extent(meas.iter().chain(model.iter().flatten()).map(|p| p.1));
    let xr = padded(xlo, xhi, 0.08);
    let yr = (0.0f64.min(-0.02 * yhi))..(yhi * 1.06);
    svg(760, 660, |root| {
        let root = root.titled("GRF in the Fx–Fy plane (contact)", bold(TITLE))?;
        let mut c = chart(&root, Frame::FIGURE, None, xr.clone(), yr.clone())?;
        axes(
            &mut c,
            "Fx (N), + forward",
            "Fy (N)",
            6,
            8,
            RGBColor(235, 235, 235),
        )?;
        c.draw_series(LineSeries::new(
            [(0.0, yr.start), (0.0, yr.end)],
            LIGHT.stroke_width(1),
        ))?;
        if let Some(model) = &model {
            labelled_line(&mut c, model.iter().copied(), MODEL, 4, "model")?;
            c.draw_series(
                model_dots
                    .iter()
                    .map(|p| Circle::new(*p, 5, MODEL.filled())),
            )?
            .label("model every 10 ms from touch-down")
            .legend(legend_dot(MODEL, 5));
        }
        labelled_line(&mut c, meas.iter().copied(), MEASURED, 1, "measured")?;
        c.draw_series(
            meas_dots
                .iter()
                .map(|p| Circle::new(*p, 3, MEASURED.filled())),
        )?
        .label("measured every 10 ms")
        .legend(legend_dot(MEASURED, 3));
        // The lower left of the plane is empty in a take-off (braking
        // comes with a large vertical force).
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .margin(12)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
        Ok(())
    })
}

/// Fig. 8D: |F| over the distance from the ball of the foot to the c.g.,
/// measured (c.g. from the integrated GRF) and model; the model's leg spring
/// (pivot to body mass) dashed.
pub fn force_length(fit: &FitData) -> Result<String, ReportError> {
    let m = &fit.measured;
    let meas: Vec<(f64, f64)> = m
        .cg_path
        .iter()
        .map(|s| ((s.pos_m[0].powi(2) + s.pos_m[1].powi(2)).sqrt(), s.force_n))
        .collect();
    let model_cg: Vec<(f64, f64)> = match &fit.run {
        Ok(r) => r
            .sim
            .time_series(0.0005)
            .iter()
            .map(|s| (s.cg.pos.norm(), (s.fx_n * s.fx_n + s.fy_n * s.fy_n).sqrt()))
            .collect(),
        Err(_) => Vec::new(),
    };
    let pts = || meas.iter().chain(&model_cg);
    let (xlo, xhi) = extent(pts().map(|p| p.0));
    let (_, yhi) = extent(pts().map(|p| p.1));
    let xr = padded(xlo, xhi, 0.05);
    let yr = 0.0..(yhi.max(1.0) * 1.08);
    svg(760, 600, |root| {
        let root = root.titled("Force over leg length", bold(TITLE))?;
        let mut c = chart(&root, Frame::FIGURE, None, xr.clone(), yr.clone())?;
        axes(
            &mut c,
            "leg length r: ball of the foot to c.g. (m)",
            "|F| (N)",
            8,
            8,
            RGBColor(235, 235, 235),
        )?;
        if !model_cg.is_empty() {
            labelled_line(&mut c, model_cg.iter().copied(), MODEL, 4, "model")?;
        }
        if !meas.is_empty() {
            labelled_line(
                &mut c,
                meas.iter().copied(),
                MEASURED,
                1,
                "measured (c.g. from the integrated GRF)",
            )?;
        }
        // Where the loop starts and ends.
        let ends = if model_cg.is_empty() {
            &meas
        } else {
            &model_cg
        };
        if let (Some(first), Some(last)) = (ends.first(), ends.last()) {
            // Labels point inwards, away from the plot's edges.
            let mid = 0.5 * (xr.start + xr.end);
            for (p, text) in [(first, "touch-down"), (last, "take-off")] {
                let (dx, h) = if p.0 > mid {
                    (-8, HPos::Right)
                } else {
                    (8, HPos::Left)
                };
                c.draw_series(std::iter::once(
                    EmptyElement::at(*p)
                        + Circle::new((0, 0), 4, MEASURED.filled())
                        + Text::new(text, (dx, -6), font(TICK).pos(Pos::new(h, VPos::Bottom))),
                ))?;
            }
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .margin(12)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
        Ok(())
    })
}

/// Colours of the model's extra point masses.
const BODY_COLOURS: [RGBColor; 3] = [MODEL_2, RGBColor(102, 166, 30), RGBColor(231, 41, 138)];

/// Fig. 8C: the paths of the body mass, the extra point masses and the c.g.
/// in the model, and the measured c.g., to scale.
pub fn paths(fit: &FitData) -> Result<String, ReportError> {
    let p = paths_figure(fit);
    svg(820, 700, |root| draw_paths(root, &p))
}

/// The model's paths over the stance (m, from the ball of the foot).
struct ModelPaths {
    /// The c.g.
    cg: Vec<(f64, f64)>,
    /// The body mass.
    body: Vec<(f64, f64)>,
    /// Each extra point mass, with its name.
    extra: Vec<(String, Vec<(f64, f64)>)>,
    /// The leg at touch-down and at take-off.
    legs: Vec<[(f64, f64); 2]>,
    /// The line through the masses every 20 ms.
    links: Vec<Vec<(f64, f64)>>,
}

/// What Fig. 8C draws, computed: the measured c.g. path with its marks every
/// 5 ms, the model's paths, and the extent of everything (m).
struct PathsFigure {
    /// The measured c.g. path.
    measured: Curve,
    /// Its marks every 5 ms.
    meas_marks: Curve,
    /// The model's paths, when it could be simulated.
    model: Option<ModelPaths>,
    /// Extent of x.
    x: (f64, f64),
    /// Extent of y.
    y: (f64, f64),
}

/// Computes Fig. 8C.
fn paths_figure(fit: &FitData) -> PathsFigure {
    let m = &fit.measured;
    let measured: Vec<(f64, f64)> = m.cg_path.iter().map(|s| (s.pos_m[0], s.pos_m[1])).collect();
    let meas_marks: Vec<(f64, f64)> = m
        .cg_path
        .iter()
        .scan(f64::NEG_INFINITY, |last, s| {
            if s.time_s >= *last + 0.005 - 1e-9 {
                *last = s.time_s;
                Some(Some((s.pos_m[0], s.pos_m[1])))
            } else {
                Some(None)
            }
        })
        .flatten()
        .collect();
    let model = fit.run.as_ref().ok().map(model_paths);
    let mut xs: Vec<f64> = measured.iter().map(|p| p.0).collect();
    let mut ys: Vec<f64> = measured.iter().map(|p| p.1).collect();
    if let Some(mp) = &model {
        for p in mp
            .cg
            .iter()
            .chain(&mp.body)
            .chain(mp.extra.iter().flat_map(|e| &e.1))
            .chain(mp.legs.iter().flatten())
        {
            xs.push(p.0);
            ys.push(p.1);
        }
    }
    xs.push(0.0);
    ys.push(0.0);
    let (xlo, xhi) = extent(xs);
    let (ylo, yhi) = extent(ys);
    PathsFigure {
        measured,
        meas_marks,
        model,
        x: (xlo, xhi),
        y: (ylo, yhi),
    }
}

/// The model's paths, sampled every 0.5 ms over the stance.
fn model_paths(r: &ModelRun) -> ModelPaths {
    let dyn_ = r.sim.dynamics();
    let nb = dyn_.n_bodies();
    let mut names = Vec::new();
    for e in r.model.effects() {
        for _ in 0..e.bodies() {
            names.push(format!("{} point mass", e.name()));
        }
    }
    let end = r.sim.end_time();
    let n = (end / 0.0005).ceil().max(1.0) as usize;
    let mut mp = ModelPaths {
        cg: Vec::new(),
        body: Vec::new(),
        extra: (0..nb)
            .map(|i| {
                (
                    names
                        .get(i)
                        .cloned()
                        .unwrap_or_else(|| format!("point mass {}", i + 1)),
                    Vec::new(),
                )
            })
            .collect(),
        legs: Vec::new(),
        links: Vec::new(),
    };
    for i in 0..=n {
        let t = end * i as f64 / n as f64;
        let y = r.sim.state_at(t);
        let b = dyn_.body(&y).pos;
        let cg = dyn_.centre_of_gravity(&y).pos;
        mp.cg.push((cg.x, cg.y));
        mp.body.push((b.x, b.y));
        for (k, e) in mp.extra.iter_mut().enumerate() {
            let p = dyn_.extra_body(&y, k).pos;
            e.1.push((p.x, p.y));
        }
    }
    // The leg at touch-down and take-off; the line through the masses every 20 ms.
    for t in [0.0, end] {
        let s = r.sim.instant(t);
        let y = r.sim.state_at(t);
        let b = dyn_.body(&y).pos;
        mp.legs.push([(s.cop_x_m, 0.0), (b.x, b.y)]);
    }
    let mut t = 0.0;
    while nb > 0 && t <= end + 1e-9 {
        let y = r.sim.state_at(t);
        let mut line = vec![{
            let b = dyn_.body(&y).pos;
            (b.x, b.y)
        }];
        for k in 0..nb {
            let p = dyn_.extra_body(&y, k).pos;
            line.push((p.x, p.y));
        }
        mp.links.push(line);
        t += 0.020;
    }
    mp
}

/// Draws Fig. 8C.
fn draw_paths(root: &Area<'_>, p: &PathsFigure) -> Drawn {
    let ((xlo, xhi), (ylo, yhi)) = (p.x, p.y);
    let (measured, meas_marks, model) = (&p.measured, &p.meas_marks, &p.model);
    let root = root.titled(
        "Paths of the masses in the model and of the measured c.g. (to scale)",
        bold(TITLE),
    )?;
    // Equal scales on both axes: find the plotting area, then widen the
    // shorter range to fill it.
    let build = |xr: std::ops::Range<f64>, yr: std::ops::Range<f64>| {
        chart(&root, Frame::new(10, 24, 50, 70), None, xr, yr)
    };
    let (pw, ph) = build(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
    let (sx, sy) = ((xhi - xlo) * 1.1, (yhi - ylo.min(0.0)) * 1.1 + 0.02);
    let scale = (pw as f64 / sx).min(ph as f64 / sy);
    let (wx, wy) = (pw as f64 / scale, ph as f64 / scale);
    let cx = 0.5 * (xlo + xhi);
    let y0 = ylo.min(0.0) - 0.02;
    let xr = (cx - 0.5 * wx)..(cx + 0.5 * wx);
    let yr = y0..(y0 + wy);
    let mut c = build(xr.clone(), yr.clone())?;
    axes(
        &mut c,
        "x from the ball of the foot (m), + forward",
        "y (m)",
        8,
        8,
        RGBColor(238, 238, 238),
    )?;
    c.draw_series(LineSeries::new(
        [(xr.start, 0.0), (xr.end, 0.0)],
        MEASURED_2.stroke_width(2),
    ))?;
    c.draw_series(std::iter::once(TriangleMarker::new(
        (0.0, 0.0),
        7,
        MEASURED.filled(),
    )))?;
    if let Some(mp) = &model {
        for leg in &mp.legs {
            c.draw_series(LineSeries::new(leg.iter().copied(), LIGHT.stroke_width(3)))?;
        }
        for l in &mp.links {
            c.draw_series(LineSeries::new(l.iter().copied(), LIGHT.stroke_width(1)))?;
        }
        labelled_line(
            &mut c,
            mp.body.iter().copied(),
            MODEL_3,
            3,
            "model body mass",
        )?;
        for (k, (name, path)) in mp.extra.iter().enumerate() {
            let col = BODY_COLOURS[k % BODY_COLOURS.len()];
            labelled_line(
                &mut c,
                path.iter().copied(),
                col,
                3,
                format!("model {name}"),
            )?;
        }
        c.draw_series(LineSeries::new(
            mp.cg.iter().copied(),
            MODEL.stroke_width(2),
        ))?
        .label("model c.g. (circles every 5 ms)")
        .legend(legend_dot(MODEL, 4));
        c.draw_series(
            mp.cg
                .iter()
                .step_by(10)
                .map(|p| Circle::new(*p, 4, MODEL.stroke_width(1))),
        )?;
    }
    if !measured.is_empty() {
        c.draw_series(
            meas_marks
                .iter()
                .map(|p| Cross::new(*p, 4, MEASURED.stroke_width(1))),
        )?
        .label("measured c.g. (crosses every 5 ms)")
        .legend(|(x, y)| Cross::new((x + 10, y), 4, MEASURED.stroke_width(1)));
    }
    c.draw_series(std::iter::once(
        EmptyElement::at((0.0, 0.0))
            + Text::new(
                "ball of the foot",
                (12, -4),
                font(TICK)
                    .color(&MEASURED_2)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            ),
    ))?;
    c.configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .margin(12)
        .label_font(font(TICK))
        .background_style(WHITE.mix(0.9))
        .border_style(LIGHT)
        .draw()?;
    Ok(())
}

/// Measured Fy with the model's Fy, for a small panel (ms, N): the measured
/// samples in the window and the model every 1 ms.
pub fn fy_pair(m: &Measured, run: Option<&ModelRun>) -> (Curve, Curve) {
    let (a, b) = window(m);
    let meas = (0..m.time_s.len())
        .filter(|&i| m.time_s[i] >= a && m.time_s[i] <= b)
        .map(|i| (m.time_s[i] * 1e3, m.fy_n[i]))
        .collect();
    let model = run
        .map(|r| {
            model_series(r, a, b, 0.001)
                .into_iter()
                .map(|p| (p.0, p.2))
                .collect()
        })
        .unwrap_or_default();
    (meas, model)
}

/// Draws measured and model Fy into a small panel.
pub fn fy_panel(
    area: &Area<'_>,
    title: &str,
    meas: &[(f64, f64)],
    model: &[(f64, f64)],
    xr: std::ops::Range<f64>,
    yr: std::ops::Range<f64>,
) -> Drawn {
    let xf = |v: &f64| tick(*v);
    let yf = |v: &f64| tick(*v);
    let frame = Frame::new(6, 14, 40, 62);
    let mut c = chart(
        area,
        frame,
        Some((title, font(SMALL + 1.0))),
        xr.clone(),
        yr.clone(),
    )?;
    c.configure_mesh()
        .x_desc("time (ms)")
        .y_desc("Fy (N)")
        .label_style(font(SMALL))
        .axis_desc_style(font(SMALL))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_labels(4)
        .y_labels(4)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    if !model.is_empty() {
        c.draw_series(LineSeries::new(
            model.iter().copied(),
            MODEL.stroke_width(3),
        ))?;
    }
    c.draw_series(LineSeries::new(
        meas.iter().copied(),
        MEASURED.stroke_width(1),
    ))?;
    Ok(())
}
