//! The paper's Fig. 5 maps: x_JUMP, Δr_MAX and F_MAX over angle of attack ×
//! leg stiffness, as colour maps with labelled contour lines, the optimum
//! angle of attack per stiffness, and the athlete's fitted point.

use super::contour::{contour, levels, Field};
use super::plot::*;
use crate::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use takeoff_model::SweepGrid;

/// One of the mapped quantities.
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    /// File name stem part (`x_jump`).
    pub key: &'static str,
    /// Title of the map.
    pub title: &'static str,
    /// Label of the colour bar, with unit.
    pub label: &'static str,
    /// Whether its map shows the best first-axis value at each value of the
    /// second (the longest jump per stiffness: only for x_JUMP).
    pub optimum: bool,
}

/// The three maps of Fig. 5.
pub const QUANTITIES: [Quantity; 3] = [
    Quantity {
        key: "x_jump",
        title: "Jump distance x_JUMP",
        label: "x_JUMP (m)",
        optimum: true,
    },
    Quantity {
        key: "dr_max",
        title: "Maximum leg shortening Δr_MAX",
        label: "Δr_MAX (m)",
        optimum: false,
    },
    Quantity {
        key: "f_max",
        title: "Maximum active force F_MAX",
        label: "F_MAX (N)",
        optimum: false,
    },
];

impl Quantity {
    /// The grid's values of this quantity.
    pub fn values<'a>(&self, g: &'a SweepGrid) -> &'a [Option<f64>] {
        match self.key {
            "x_jump" => &g.x_jump_m,
            "dr_max" => &g.dr_max_m,
            _ => &g.f_max_n,
        }
    }
}

/// Viridis at nine stops (matplotlib's colour map, sampled every 1/8).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of `s` in [0, 1] on viridis.
pub fn viridis(s: f64) -> RGBColor {
    let s = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    } * 8.0;
    let k = (s.floor() as usize).min(7);
    let f = s - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |x: u8, y: u8| (x as f64 + f * (y as f64 - x as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cells without a value (the jumper did not take off).
const NO_VALUE: RGBColor = RGBColor(222, 222, 222);

/// The edges of the cells around grid values `v` (midpoints, and half a step
/// beyond the ends).
fn cell_edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut e = Vec::with_capacity(v.len() + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    for w in v.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = v.len();
    e.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    e
}

/// A map of `q` over the grid. `marker` is the athlete's (x, y) in the
/// grid's units. The axes' units come from the parameters' declarations
/// `units` (x, y).
pub fn map(
    g: &SweepGrid,
    q: Quantity,
    marker: Option<(f64, f64)>,
    units: (&str, &str),
) -> Result<String, ReportError> {
    let f = map_figure(g, q, marker, units);
    svg(900, 700, |root| {
        let root = root.titled(&f.title, bold(TITLE))?;
        let (main, bar) = root.split_horizontally(770);
        draw_map(&main, &f)?;
        draw_colour_bar(&bar, &f)
    })
}

/// What one map draws, computed: the cells in display units, the colour
/// scale, the contour lines, the optimum and the marker.
struct MapFigure<'a> {
    /// Title.
    title: String,
    /// Label of the colour bar.
    label: &'static str,
    /// Axis descriptions.
    xlabel: String,
    /// Axis descriptions.
    ylabel: String,
    /// The quantity's values, row-major.
    values: &'a [Option<f64>],
    /// Grid values in display units.
    xs: Vec<f64>,
    /// Grid values in display units.
    ys: Vec<f64>,
    /// Cell edges.
    xe: Vec<f64>,
    /// Cell edges.
    ye: Vec<f64>,
    /// Axis ranges.
    xr: std::ops::Range<f64>,
    /// Axis ranges.
    yr: std::ops::Range<f64>,
    /// The colour scale.
    vmin: f64,
    /// The colour scale.
    vmax: f64,
    /// Contour levels.
    lv: Vec<f64>,
    /// Each level's polylines.
    lines: Vec<(f64, Vec<Curve>)>,
    /// The best first-axis value per second-axis value (when the quantity asks for it).
    best: Vec<(f64, f64)>,
    /// Cells without a value.
    none_count: usize,
    /// The athlete's point in display units.
    marker: Option<(f64, f64)>,
}

impl MapFigure<'_> {
    /// A value on the colour scale, 0 to 1.
    fn norm(&self, v: f64) -> f64 {
        (v - self.vmin) / (self.vmax - self.vmin)
    }
}

/// Computes one map.
fn map_figure<'a>(
    g: &'a SweepGrid,
    q: Quantity,
    marker: Option<(f64, f64)>,
    units: (&str, &str),
) -> MapFigure<'a> {
    let values = q.values(g);
    let (fx, _) = display_unit(units.0);
    let (fy, _) = display_unit(units.1);
    let xlabel = param_label(&g.x.name, units.0);
    let ylabel = param_label(&g.y.name, units.1);
    let xs: Vec<f64> = g.x_values.iter().map(|v| v * fx).collect();
    let ys: Vec<f64> = g.y_values.iter().map(|v| v * fy).collect();
    let (xe, ye) = (cell_edges(&xs), cell_edges(&ys));
    let xr = xe[0]..xe[xe.len() - 1];
    let yr = ye[0]..ye[ye.len() - 1];
    let (vmin, vmax) = extent(values.iter().flatten().copied());
    let has_values = vmin.is_finite();
    let (vmin, vmax) = match (has_values, vmax > vmin) {
        (true, true) => (vmin, vmax),
        (true, false) => (vmin - 0.5, vmin + 0.5),
        // Nothing took off: an empty (grey) map on a nominal colour scale.
        (false, _) => (0.0, 1.0),
    };
    let field = Field {
        xs: &xs,
        ys: &ys,
        values,
    };
    let lv = if has_values {
        levels(vmin, vmax, 7)
    } else {
        Vec::new()
    };
    let lines: Vec<(f64, Vec<Curve>)> = lv.iter().map(|&l| (l, contour(&field, l))).collect();
    let best: Vec<(f64, f64)> = if q.optimum {
        (0..ys.len())
            .filter_map(|j| {
                (0..xs.len())
                    .filter_map(|i| values[i * ys.len() + j].map(|v| (i, v)))
                    .fold(None, |b: Option<(usize, f64)>, c| match b {
                        Some(b) if b.1 >= c.1 => Some(b),
                        _ => Some(c),
                    })
                    .map(|(i, _)| (xs[i], ys[j]))
            })
            .collect()
    } else {
        Vec::new()
    };
    MapFigure {
        title: format!("{} ({})", q.title, g.model),
        label: q.label,
        xlabel,
        ylabel,
        values,
        none_count: values.iter().filter(|v| v.is_none()).count(),
        marker: marker.map(|(mx, my)| (mx * fx, my * fy)),
        xs,
        ys,
        xe,
        ye,
        xr,
        yr,
        vmin,
        vmax,
        lv,
        lines,
        best,
    }
}

/// Draws the map: cells, contour lines with labels, optimum, marker, legend.
fn draw_map(main: &Area<'_>, f: &MapFigure<'_>) -> Drawn {
    let (xs, ys, xe, ye, xr, yr) = (&f.xs, &f.ys, &f.xe, &f.ye, &f.xr, &f.yr);
    let (values, lines, best, none_count, marker) =
        (f.values, &f.lines, &f.best, f.none_count, f.marker);
    let xf = |v: &f64| tick(*v);
    let yf = |v: &f64| tick(*v);
    let mut c = chart(
        main,
        Frame::new(10, 16, 52, 78),
        None,
        xr.clone(),
        yr.clone(),
    )?;
    c.configure_mesh()
        .x_desc(f.xlabel.as_str())
        .y_desc(f.ylabel.as_str())
        .label_style(font(TICK))
        .axis_desc_style(font(LABEL))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_labels(9)
        .y_labels(9)
        .disable_mesh()
        .draw()?;
    c.draw_series((0..xs.len()).flat_map(|i| {
        let (xe, ye, ys) = (&xe, &ye, &ys);
        (0..ys.len()).map(move |j| {
            let colour = match values[i * ys.len() + j] {
                Some(v) => viridis(f.norm(v)),
                None => NO_VALUE,
            };
            Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], colour.filled())
        })
    }))?;
    for (_, polylines) in lines {
        for p in polylines {
            c.draw_series(LineSeries::new(
                p.iter().copied(),
                WHITE.mix(0.8).stroke_width(3),
            ))?;
            c.draw_series(LineSeries::new(p.iter().copied(), MEASURED.stroke_width(1)))?;
        }
    }
    // A label in the middle of every line long enough to carry one
    // (the longest of each level always gets one).
    let min_len = (xs.len().max(ys.len()) / 4).max(3);
    for (level, polylines) in lines {
        let longest = polylines.iter().map(Vec::len).max().unwrap_or(0);
        for p in polylines
            .iter()
            .filter(|p| p.len() >= min_len.min(longest).max(3))
        {
            let at = p[p.len() / 2];
            let text = tick(*level);
            let w = (text.chars().count() as f64 * 7.5 + 6.0) as i32;
            c.draw_series(std::iter::once(
                EmptyElement::at(at)
                    + Rectangle::new([(-w / 2, -9), (w / 2, 9)], WHITE.mix(0.85).filled())
                    + Text::new(
                        text,
                        (0, 0),
                        font(TICK).pos(Pos::new(HPos::Center, VPos::Center)),
                    ),
            ))?;
        }
    }
    if best.len() > 1 {
        c.draw_series(DashedLineSeries::new(
            best.iter().copied(),
            10,
            6,
            HIGHLIGHT.stroke_width(2),
        ))?
        .label("longest jump per stiffness")
        .legend(legend_dashed!(HIGHLIGHT, 2));
    }
    if none_count > 0 {
        c.draw_series(std::iter::once(Rectangle::new(
            [(xr.start, yr.start), (xr.start, yr.start)],
            NO_VALUE.filled(),
        )))?
        .label("no take-off")
        .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], NO_VALUE.filled()));
    }
    if let Some(p) = marker {
        c.draw_series(std::iter::once(
            EmptyElement::at(p)
                + Circle::new((0, 0), 9, WHITE.stroke_width(5))
                + Circle::new((0, 0), 9, HIGHLIGHT.stroke_width(3))
                + Circle::new((0, 0), 2, HIGHLIGHT.filled()),
        ))?
        .label("this fit")
        .legend(|(x, y)| Circle::new((x + 10, y), 6, HIGHLIGHT.stroke_width(3)));
    }
    if best.len() > 1 || none_count > 0 || marker.is_some() {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(10)
            .label_font(font(TICK))
            .background_style(WHITE.mix(0.9))
            .border_style(LIGHT)
            .draw()?;
    }
    Ok(())
}

/// Draws the colour bar beside the map, with the contour levels.
fn draw_colour_bar(bar: &Area<'_>, f: &MapFigure<'_>) -> Drawn {
    let (vmin, vmax, lv) = (f.vmin, f.vmax, &f.lv);
    let br = crate::plot::sane_range(vmin..vmax).0;
    let bf = |v: &f64| tick(*v);
    let mut b = ChartBuilder::on(bar)
        .margin_top(10)
        .margin_bottom(62)
        .margin_right(4)
        .y_label_area_size(0)
        .right_y_label_area_size(72)
        .build_cartesian_2d(0.0..1.0, br.clone())?;
    b.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(f.label)
        .label_style(font(TICK))
        .axis_desc_style(font(LABEL))
        .y_label_formatter(&bf)
        .y_labels(8)
        .draw()?;
    let n = 120;
    b.draw_series((0..n).map(|k| {
        let (a, z) = (
            vmin + (vmax - vmin) * k as f64 / n as f64,
            vmin + (vmax - vmin) * (k + 1) as f64 / n as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, z)],
            viridis(f.norm(0.5 * (a + z))).filled(),
        )
    }))?;
    for l in lv {
        b.draw_series(LineSeries::new(
            [(0.0, *l), (1.0, *l)],
            MEASURED.stroke_width(1),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_purple_to_yellow() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }

    #[test]
    fn cells_are_centred_on_the_grid_values() {
        assert_eq!(cell_edges(&[1.0, 2.0, 3.0]), vec![0.5, 1.5, 2.5, 3.5]);
    }
}
