//! Drawing helpers shared by the figures: colours, fonts, SVG rendering,
//! axis labels and number formats.
//!
//! plotters is built without a font backend (no `ttf`, no `ab_glyph`): its
//! SVG backend writes `<text>` elements itself and lays text out with a crude
//! width estimate, so no system font is needed at run time; the browser draws
//! the text in its own sans-serif. plotters writes `font-size` as the style's
//! size / 1.24, so the sizes below are chosen for at least 11 px on the page.

use crate::error::ReportError;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Result of a drawing closure.
pub type Drawn = Result<(), Box<dyn std::error::Error>>;

/// A polyline in data coordinates.
pub type Curve = Vec<(f64, f64)>;

/// The drawing area of one SVG figure.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Measured force, first component (black).
pub const MEASURED: RGBColor = RGBColor(0, 0, 0);
/// Measured force, second component (grey).
pub const MEASURED_2: RGBColor = RGBColor(125, 125, 125);
/// Model, first component (blue).
pub const MODEL: RGBColor = RGBColor(31, 119, 180);
/// Model, second component (orange).
pub const MODEL_2: RGBColor = RGBColor(217, 95, 2);
/// A third model series (purple).
pub const MODEL_3: RGBColor = RGBColor(117, 112, 179);
/// Markers that must stand out on a colour map (red).
pub const HIGHLIGHT: RGBColor = RGBColor(215, 25, 28);
/// Light grey for reference lines.
pub const LIGHT: RGBColor = RGBColor(190, 190, 190);

/// Title size (17 px on the page).
pub const TITLE: f64 = 21.0;
/// Axis description size (13.7 px).
pub const LABEL: f64 = 17.0;
/// Tick label and legend size (12.1 px).
pub const TICK: f64 = 15.0;
/// Small-multiple text size (11.3 px).
pub const SMALL: f64 = 14.0;

/// A sans-serif font of `size`.
pub fn font(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().into()
}

/// A bold sans-serif font of `size`.
pub fn bold(size: f64) -> TextStyle<'static> {
    ("sans-serif", size)
        .into_font()
        .style(FontStyle::Bold)
        .into()
}

/// Where a chart sits in its area (px): the outer margin (`margin_right`
/// on the right) and the room for the tick labels beneath and to the left.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    /// Margin on the top, left and bottom.
    pub margin: u32,
    /// Margin on the right.
    pub margin_right: u32,
    /// Height of the x tick-label area.
    pub x_labels: u32,
    /// Width of the y tick-label area.
    pub y_labels: u32,
}

impl Frame {
    /// The frame of a full-size figure's chart.
    pub const FIGURE: Frame = Frame::new(10, 24, 50, 80);

    /// A frame.
    pub const fn new(margin: u32, margin_right: u32, x_labels: u32, y_labels: u32) -> Frame {
        Frame {
            margin,
            margin_right,
            x_labels,
            y_labels,
        }
    }
}

/// A cartesian chart over two `f64` ranges.
pub type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The largest magnitude an axis reaches: no quantity the figures draw
/// (forces in N, lengths in m, times in s, stiffness in N/m, costs) comes
/// near it, and beyond it plotters' tick computation can loop for ever.
pub const AXIS_LIMIT: f64 = 1e12;

/// What [`sane_range`] did to a range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeFix {
    /// Nothing: the range was finite, ordered and moderate.
    None,
    /// Not finite or not ordered: replaced by 0..1.
    Replaced,
    /// Beyond ±[`AXIS_LIMIT`] or too narrow for its magnitude: clamped or widened.
    Clamped,
}

/// A range that plotters can draw ticks for: both ends finite, ordered,
/// within ±[`AXIS_LIMIT`], and at least 1e-9 of its magnitude wide. A range
/// that is not becomes one (0..1 when nothing of it is usable), and says so.
pub fn sane_range(r: std::ops::Range<f64>) -> (std::ops::Range<f64>, RangeFix) {
    let (lo, hi) = (r.start, r.end);
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return (0.0..1.0, RangeFix::Replaced);
    }
    let mut fix = RangeFix::None;
    let (mut lo, mut hi) = (lo, hi);
    if lo < -AXIS_LIMIT || hi > AXIS_LIMIT {
        lo = lo.clamp(-AXIS_LIMIT, AXIS_LIMIT);
        hi = hi.clamp(-AXIS_LIMIT, AXIS_LIMIT);
        fix = RangeFix::Clamped;
    }
    let magnitude = lo.abs().max(hi.abs()).max(1e-12);
    if hi - lo < 1e-9 * magnitude {
        let mid = 0.5 * (lo + hi);
        let half = 0.5e-6 * magnitude;
        lo = mid - half;
        hi = mid + half;
        if fix == RangeFix::None && r.end > r.start {
            fix = RangeFix::Clamped;
        }
    }
    (lo..hi, fix)
}

/// The note a figure shows when an axis had to be fixed ([`sane_range`]).
pub const RANGE_NOTE: &str =
    "note: values beyond ±1e12 or not finite are outside this figure (check the data)";

/// [`sane_range`] of `x` and `y`, drawing [`RANGE_NOTE`] at the top of
/// `area` when either needed a fix.
pub fn sane_ranges(
    area: &Area<'_>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (x, fx) = sane_range(x);
    let (y, fy) = sane_range(y);
    if fx != RangeFix::None || fy != RangeFix::None {
        let _ = area.draw(&Text::new(
            RANGE_NOTE.to_string(),
            (4, 2),
            font(TICK).color(&HIGHLIGHT),
        ));
    }
    (x, y)
}

/// The one set-up of the figures' cartesian charts: `frame` on `area`,
/// titled `caption` (with its style) when given, over `x` × `y` (made
/// drawable by [`sane_ranges`], with a note when they were not).
pub fn chart<'a, 'b>(
    area: &'a Area<'b>,
    frame: Frame,
    caption: Option<(&str, TextStyle<'_>)>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    let (x, y) = sane_ranges(area, x, y);
    let mut b = ChartBuilder::on(area);
    if let Some((text, style)) = caption {
        b.caption(text, style);
    }
    b.margin(frame.margin)
        .margin_right(frame.margin_right)
        .x_label_area_size(frame.x_labels)
        .y_label_area_size(frame.y_labels)
        .build_cartesian_2d(x, y)
}

/// The axes of a cartesian chart in the figures' common style: both
/// descriptions (with units), `nx` × `ny` tick labels in [`tick`] format, and
/// the light grid lines drawn in `light`.
pub fn axes(
    c: &mut Chart<'_, '_>,
    x_desc: &str,
    y_desc: &str,
    nx: usize,
    ny: usize,
    light: impl Into<ShapeStyle>,
) -> Drawn {
    let xf = |v: &f64| tick(*v);
    let yf = |v: &f64| tick(*v);
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(TICK))
        .axis_desc_style(font(LABEL))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_labels(nx)
        .y_labels(ny)
        .light_line_style(light)
        .draw()?;
    Ok(())
}

/// Renders a `width` × `height` SVG with `draw` on a white background.
pub fn svg(
    width: u32,
    height: u32,
    draw: impl FnOnce(&Area<'_>) -> Drawn,
) -> Result<String, ReportError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| ReportError::Draw(e.to_string()))?;
        draw(&root).map_err(|e| ReportError::Draw(e.to_string()))?;
        root.present()
            .map_err(|e| ReportError::Draw(e.to_string()))?;
    }
    Ok(out)
}

/// Draws a centred message where a plot cannot be drawn.
pub fn placeholder(area: &Area<'_>, msg: &str) -> Drawn {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        msg.to_string(),
        (w as i32 / 2, h as i32 / 2),
        font(TICK)
            .color(&MEASURED_2)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
    ))?;
    Ok(())
}

/// `lo..hi` widened by `pad` of its span on both sides (and made non-empty).
pub fn padded(lo: f64, hi: f64, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let span = (hi - lo).abs().max(1e-9 * lo.abs().max(1.0)).max(1e-12);
    sane_range((lo - pad * span)..(hi + pad * span)).0
}

/// Minimum and maximum of finite values (`(inf, -inf)` when there are none).
pub fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// How a value in `unit` is shown on an axis: the factor it is multiplied
/// by and the unit shown (stiffness in kN/m, as the paper's Fig. 5 and Table 1).
pub fn display_unit(unit: &str) -> (f64, String) {
    match unit {
        "N/m" => (1e-3, "kN/m".into()),
        "N/m²" => (1e-3, "kN/m²".into()),
        u => (1.0, u.to_string()),
    }
}

/// An axis label for a parameter: its name without a unit suffix and with
/// spaces, then its display unit (`angle_of_attack_deg`, deg → "angle of
/// attack (deg)"; `k`, N/m → "k (kN/m)").
pub fn param_label(name: &str, unit: &str) -> String {
    let (_, shown) = display_unit(unit);
    let mut base = name.to_string();
    for suffix in ["_deg", "_m_s", "_kg", "_m", "_s", "_N"] {
        if let Some(b) = base.strip_suffix(suffix) {
            base = b.to_string();
            break;
        }
    }
    let base = base.replace('_', " ");
    if shown.is_empty() || shown == "1" {
        base
    } else {
        format!("{base} ({shown})")
    }
}

/// A tick label: the value with the fewest decimals (at most 6) that show
/// it exactly, so that 0.30000000000000004 reads 0.3 and -0.0 reads 0.
pub fn tick(v: f64) -> String {
    let mut s = format!("{v:.6}");
    for d in 0..=6 {
        let t = format!("{v:.d$}");
        if let Ok(back) = t.parse::<f64>() {
            if (back - v).abs() <= 1e-9 * v.abs().max(1.0) {
                s = t;
                break;
            }
        }
    }
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The nice number (1, 2 or 5 times a power of ten, as plotters' ticks) nearest above `raw`.
pub fn nice_step(raw: f64) -> f64 {
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    let f = raw / p;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * p
}

/// A number for people with about four significant digits.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A legend entry: a short line in `color`.
pub fn legend_line(color: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
}

/// A line through `points` in `color`, `width` px wide, with its legend
/// entry `label` (the same line, 20 px long).
pub fn labelled_line(
    c: &mut ChartContext<
        '_,
        SVGBackend<'_>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    points: impl IntoIterator<Item = (f64, f64)>,
    color: RGBColor,
    width: u32,
    label: impl Into<String>,
) -> Drawn {
    c.draw_series(LineSeries::new(points, color.stroke_width(width)))?
        .label(label)
        .legend(legend_line(color, width));
    Ok(())
}

/// A legend entry: a dashed line (three dashes over 20 px) in a colour of
/// a given width. (A macro: the composed element's type depends on the backend.)
macro_rules! legend_dashed {
    ($color:expr, $width:expr) => {{
        let style = $color.stroke_width($width);
        move |(x, y): (i32, i32)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (5, 0)], style)
                + PathElement::new(vec![(8, 0), (13, 0)], style)
                + PathElement::new(vec![(16, 0), (20, 0)], style)
        }
    }};
}
pub(crate) use legend_dashed;

/// A legend entry: a marker in `color`.
pub fn legend_dot(color: RGBColor, size: i32) -> impl Fn((i32, i32)) -> Circle<(i32, i32), i32> {
    move |(x, y)| Circle::new((x + 10, y), size, color.filled())
}

#[cfg(test)]
mod range_tests {
    use super::*;

    #[test]
    fn absurd_ranges_become_drawable_and_say_so() {
        assert_eq!(sane_range(0.0..2000.0), (0.0..2000.0, RangeFix::None));
        assert_eq!(sane_range(f64::NAN..1.0).1, RangeFix::Replaced);
        assert_eq!(sane_range(0.0..f64::INFINITY).1, RangeFix::Replaced);
        assert_eq!(sane_range(3.0..1.0).1, RangeFix::Replaced);
        let (r, f) = sane_range(-1e308..1e308);
        assert_eq!(
            (r.start, r.end, f),
            (-AXIS_LIMIT, AXIS_LIMIT, RangeFix::Clamped)
        );
        let (r, _) = sane_range(1e11..1e11 + 1e-9);
        assert!(r.end - r.start >= 1e-9 * 1e11, "{r:?}");
        let (r, f) = sane_range(5.0..5.0);
        assert!(r.end > r.start && f == RangeFix::None);
        assert!(padded(0.0, 1e308, 0.1).end <= AXIS_LIMIT);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_drop_unit_suffixes_and_show_display_units() {
        assert_eq!(
            param_label("angle_of_attack_deg", "deg"),
            "angle of attack (deg)"
        );
        assert_eq!(param_label("k", "N/m"), "k (kN/m)");
        assert_eq!(param_label("mu", "1"), "mu");
    }

    #[test]
    fn ticks_and_numbers_round_for_people() {
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(-0.0), "0");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(4000.0), "4000");
        assert_eq!(nice_step(0.23), 0.5);
        assert_eq!(nice_step(7.0), 10.0);
        assert_eq!(num(16177.85), "16178");
        assert_eq!(num(0.0030033), "0.003003");
        assert_eq!(num(5.3123), "5.312");
    }

    #[test]
    fn an_svg_with_text_renders_without_a_font_backend() {
        let s = svg(200, 100, |root| {
            root.draw(&Text::new("Fy (N) <&>", (10, 50), font(TICK)))?;
            Ok(())
        })
        .unwrap();
        assert!(
            s.contains("<svg") && s.contains("Fy (N) &lt;&amp;&gt;"),
            "{s}"
        );
    }
}
