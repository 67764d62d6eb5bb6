//! SVG figures of a gait cycle and of sweeps, drawn with `plotters` (SVG
//! backend) from plain data, independent of any model:
//!
//! - [`plot_stick_figures`]: the cycle as stick figures at their true x
//!   positions (the model's segments in their styles, ground line, contact
//!   markers), like a gait-lab figure;
//! - [`plot_panels`]: stacked panels of series against a common abscissa with
//!   vertical markers (phase boundaries), used for `trajectories.svg` and
//!   `sweep.svg`;
//! - [`svg_census`]: counts of the elements of such a file, for tests.
//!
//! Coordinates are the model's: x forward, y up, metres; the floor is y = 0.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

/// A point in the sagittal plane, `[x, y]` in metres (x forward, y up).
pub type Point = [f64; 2];

/// Colour of the ground line.
pub const GROUND_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Colour of the phase-boundary marker lines in [`plot_panels`].
pub const MARKER_COLOR: RGBColor = RGBColor(0x80, 0x80, 0x80);

/// Line colours of the series of one panel, in order (cycled).
pub const SERIES_COLORS: [RGBColor; 6] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
];

/// Errors of the plotting functions.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The input has nothing to draw or is inconsistent.
    #[error("cannot plot {what}: {reason}")]
    InvalidData {
        /// Which input is wrong.
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The SVG backend failed (e.g. the file cannot be written).
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The output file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// How one kind of segment of the stick figures is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentStyle {
    /// Legend label, e.g. "trunk + head".
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// Line width [px].
    pub width: u32,
}

/// The glyph of a contact marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactShape {
    /// A filled triangle (e.g. under the feet).
    Triangle,
    /// A filled circle (e.g. at crutch tips).
    Dot,
}

/// How one kind of contact of the stick figures is marked.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactStyle {
    /// Legend label, e.g. "foot contact".
    pub label: String,
    /// Fill colour.
    pub color: RGBColor,
    /// Glyph.
    pub shape: ContactShape,
}

/// The styles the frames of a [`StickFigureData`] refer to by index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StickStyle {
    /// Segment kinds, drawn in this order.
    pub segments: Vec<SegmentStyle>,
    /// Contact kinds.
    pub contacts: Vec<ContactStyle>,
}

/// One stick-figure frame: the model's geometry at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StickFrame {
    /// Time of the frame in the cycle \[s\].
    pub time_s: f64,
    /// x at which the frame's time is written under the floor \[m\].
    pub label_x: f64,
    /// Polylines `(segment style index, points)` \[m\].
    pub segments: Vec<(usize, Vec<Point>)>,
    /// Circles `(segment style index, centre, radius)` \[m\], e.g. a head.
    pub circles: Vec<(usize, Point, f64)>,
    /// Closed contacts `(contact style index, point)` \[m\].
    pub contacts: Vec<(usize, Point)>,
}

/// Input of [`plot_stick_figures`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StickFigureData {
    /// Figure caption.
    pub title: String,
    /// The styles of segments and contacts.
    pub style: StickStyle,
    /// The frames, in time order.
    pub frames: Vec<StickFrame>,
}

fn finite(p: &Point) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Width of the legend column right of every chart [px].
const LEGEND_W: u32 = 175;

/// A legend entry's glyph.
#[derive(Clone, Copy)]
enum Glyph {
    Line(RGBColor, u32),
    Triangle(RGBColor),
    Dot(RGBColor),
}

/// Draws a legend (glyph + label per entry) at the top of `area`, outside
/// the chart, so it never hides data.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[(String, Glyph)],
    top: i32,
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    for (k, (label, glyph)) in entries.iter().enumerate() {
        let y = top + 18 * k as i32;
        match *glyph {
            Glyph::Line(c, w) => area
                .draw(&PathElement::new([(6, y), (28, y)], c.stroke_width(w)))
                .map_err(&err)?,
            Glyph::Triangle(c) => area
                .draw(&TriangleMarker::new((17, y), 6, c.filled()))
                .map_err(&err)?,
            Glyph::Dot(c) => area
                .draw(&Circle::new((17, y), 5, c.filled()))
                .map_err(&err)?,
        }
        area.draw(&Text::new(
            label.clone(),
            (34, y),
            ("sans-serif", 12)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(&err)?;
    }
    Ok(())
}

/// Draws the gait cycle as stick figures at their true x positions and
/// writes an SVG file to `path`.
///
/// Each frame draws its segments in their [`SegmentStyle`] and its circles
/// in their style's colour (2 px), the floor is a line at y = 0, and every
/// closed contact gets its [`ContactStyle`] marker. Both
/// axes use the same scale (metres), so the figure is geometrically true;
/// frame times are written under the floor where they do not overlap.
/// Frames are drawn with increasing opacity in time so overlapping figures
/// stay readable. The legend sits in a column right of the figure.
pub fn plot_stick_figures(data: &StickFigureData, path: &Path) -> Result<(), PlotError> {
    if data.frames.is_empty() {
        return Err(PlotError::InvalidData {
            what: "stick figures".into(),
            reason: "no frames".into(),
        });
    }
    let (nseg, ncon) = (data.style.segments.len(), data.style.contacts.len());
    for (i, f) in data.frames.iter().enumerate() {
        let ok = f.time_s.is_finite()
            && f.label_x.is_finite()
            && f.segments.iter().all(|(_, s)| s.iter().all(finite))
            && f.circles.iter().all(|(_, c, r)| finite(c) && r.is_finite())
            && f.contacts.iter().all(|(_, p)| finite(p));
        if !ok {
            return Err(PlotError::InvalidData {
                what: "stick figures".into(),
                reason: format!("frame {i} has a non-finite coordinate or time"),
            });
        }
        let styled = f.segments.iter().all(|(k, _)| *k < nseg)
            && f.circles.iter().all(|(k, _, _)| *k < nseg)
            && f.contacts.iter().all(|(k, _)| *k < ncon);
        if !styled {
            return Err(PlotError::InvalidData {
                what: "stick figures".into(),
                reason: format!("frame {i} refers to a style that is not defined"),
            });
        }
    }
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut extend = |p: Point, r: f64| {
        x0 = x0.min(p[0] - r);
        x1 = x1.max(p[0] + r);
        y1 = y1.max(p[1] + r);
    };
    for f in &data.frames {
        for p in f.segments.iter().flat_map(|(_, s)| s) {
            extend(*p, 0.0);
        }
        for (_, c, r) in &f.circles {
            extend(*c, *r);
        }
        for (_, p) in &f.contacts {
            extend(*p, 0.0);
        }
    }
    let pad = 0.1;
    let (x0, x1) = (x0 - pad, x1 + pad);
    let (y0, y1) = (-0.3, y1.max(0.5) + 0.05);
    // Equal scale: plotting area height 460 px.
    let plot_h = 460.0;
    let scale = plot_h / (y1 - y0);
    let plot_w = ((x1 - x0) * scale).clamp(420.0, 4000.0);
    let width = (plot_w + 70.0) as u32 + LEGEND_W;
    let height = (plot_h + 100.0) as u32;

    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    let err = draw_err(path);
    root.fill(&WHITE).map_err(&err)?;
    let root = root.titled(&data.title, ("sans-serif", 15)).map_err(&err)?;
    let (plot_area, legend_area) = root.split_horizontally(width - LEGEND_W);
    // keep the scale equal: widen x if the clamp made the area wider
    let x1 = x0 + (plot_w / scale).max(x1 - x0);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(&err)?;

    chart
        .draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            GROUND_COLOR.stroke_width(2),
        ))
        .map_err(&err)?;
    let n = data.frames.len();
    let alpha = |i: usize| {
        if n == 1 {
            1.0
        } else {
            0.3 + 0.7 * i as f64 / (n - 1) as f64
        }
    };
    for (k, st) in data.style.segments.iter().enumerate() {
        let frames = data.frames.iter().enumerate();
        chart
            .draw_series(frames.clone().flat_map(|(i, f)| {
                f.segments.iter().filter(|(s, _)| *s == k).map(move |(_, pts)| {
                    PathElement::new(
                        pts.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                        st.color.mix(alpha(i)).stroke_width(st.width),
                    )
                })
            }))
            .map_err(&err)?;
        chart
            .draw_series(frames.flat_map(|(i, f)| {
                f.circles.iter().filter(|(s, _, _)| *s == k).map(move |(_, c, r)| {
                    Circle::new(
                        (c[0], c[1]),
                        (r * scale).round() as i32,
                        st.color.mix(alpha(i)).stroke_width(2),
                    )
                })
            }))
            .map_err(&err)?;
    }
    for (k, st) in data.style.contacts.iter().enumerate() {
        let points = data
            .frames
            .iter()
            .flat_map(|f| f.contacts.iter().filter(|(c, _)| *c == k).map(|(_, p)| *p));
        match st.shape {
            ContactShape::Triangle => chart
                .draw_series(points.map(|p| TriangleMarker::new((p[0], p[1]), 6, st.color.filled())))
                .map(|_| ()),
            ContactShape::Dot => chart
                .draw_series(points.map(|p| Circle::new((p[0], p[1]), 5, st.color.filled())))
                .map(|_| ()),
        }
        .map_err(&err)?;
    }
    // Frame times under the floor, on two rows, skipping labels that would
    // overlap.
    let label_w = 42.0 / scale;
    let mut row_end = [f64::NEG_INFINITY; 2];
    let mut labels = Vec::new();
    for f in &data.frames {
        let x = f.label_x;
        if let Some(row) = (0..2).find(|&k| x - 0.5 * label_w > row_end[k]) {
            row_end[row] = x + 0.5 * label_w;
            labels.push(Text::new(
                format!("{:.2} s", f.time_s),
                (x, -0.08 - 0.1 * row as f64),
                ("sans-serif", 11)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ));
        }
    }
    chart.draw_series(labels).map_err(&err)?;
    let mut entries = vec![("ground".to_string(), Glyph::Line(GROUND_COLOR, 2))];
    for s in &data.style.segments {
        entries.push((s.label.clone(), Glyph::Line(s.color, s.width)));
    }
    for c in &data.style.contacts {
        let glyph = match c.shape {
            ContactShape::Triangle => Glyph::Triangle(c.color),
            ContactShape::Dot => Glyph::Dot(c.color),
        };
        entries.push((c.label.clone(), glyph));
    }
    draw_legend(&legend_area, &entries, 30, path)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// One curve of a [`Panel`]: `y` against `x`; non-finite values break the line.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Abscissa values (e.g. time \[s\] or a swept parameter).
    pub x: Vec<f64>,
    /// Ordinate values, same length as `x`.
    pub y: Vec<f64>,
}

/// One panel of [`plot_panels`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Panel caption (e.g. "q: angles").
    pub title: String,
    /// Axis description with unit (e.g. "angle \[deg\]").
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

/// A vertical marker line drawn across every panel, labelled at its top
/// (used for phase boundaries / events).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VerticalMarker {
    /// Abscissa of the line.
    pub x: f64,
    /// Label written beside the line, in every panel.
    pub label: String,
}

/// Input of [`plot_panels`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PanelFigure {
    /// Figure caption.
    pub title: String,
    /// Abscissa description with unit, shared by all panels (e.g. "time \[s\]").
    pub x_label: String,
    /// Panels, drawn top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical markers (phase boundaries), drawn in every panel.
    pub markers: Vec<VerticalMarker>,
    /// Also draw a circle at every data point (for sweeps with few points).
    pub show_points: bool,
}

/// Splits a curve into runs of finite points.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

fn range_of(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let d = 0.5 * (1.0 + lo.abs()) * 1e-2;
        return Some((lo - d, hi + d));
    }
    let d = 0.05 * (hi - lo);
    Some((lo - d, hi + d))
}

/// Draws `fig` as stacked panels sharing the abscissa and writes an SVG file
/// to `path`.
///
/// Every panel gets its caption, axis labels, a legend with one entry per
/// series (colours from [`SERIES_COLORS`]) and every marker of
/// `fig.markers` as a dashed-looking grey vertical line ([`MARKER_COLOR`])
/// with its label. A panel whose series have no finite value is drawn empty
/// with the note "no data".
pub fn plot_panels(fig: &PanelFigure, path: &Path) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::InvalidData {
            what: fig.title.clone(),
            reason: "no panels".into(),
        });
    }
    for p in &fig.panels {
        for s in &p.series {
            if s.x.len() != s.y.len() {
                return Err(PlotError::InvalidData {
                    what: format!("series '{}' of panel '{}'", s.label, p.title),
                    reason: format!("x has {} values, y has {}", s.x.len(), s.y.len()),
                });
            }
        }
    }
    let xs = fig
        .panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.x.iter().copied()))
        .chain(fig.markers.iter().map(|m| m.x));
    let (xa, xb) = range_of(xs).ok_or_else(|| PlotError::InvalidData {
        what: fig.title.clone(),
        reason: "no finite abscissa value".into(),
    })?;

    let panel_h = 230u32;
    let width = 900u32 + LEGEND_W;
    let height = 40 + panel_h * fig.panels.len() as u32;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    let err = draw_err(path);
    root.fill(&WHITE).map_err(&err)?;
    let root = root.titled(&fig.title, ("sans-serif", 20)).map_err(&err)?;
    let areas = root.split_evenly((fig.panels.len(), 1));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(fig, panel, area, (xa, xb), path)?;
    }
    root.present().map_err(&err)?;
    Ok(())
}

fn draw_panel(
    fig: &PanelFigure,
    panel: &Panel,
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    (xa, xb): (f64, f64),
    path: &Path,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let (w, _) = area.dim_in_pixel();
    let (area, legend_area) = area.split_horizontally(w.saturating_sub(LEGEND_W));
    let ys = panel.series.iter().flat_map(|s| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(a, _)| a.is_finite())
            .map(|(_, b)| *b)
    });
    let (ya, yb, empty) = match range_of(ys) {
        Some((a, b)) => (a, b, false),
        None => (-1.0, 1.0, true),
    };
    let mut chart = ChartBuilder::on(&area)
        .caption(&panel.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(xa..xb, ya..yb)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .x_desc(&fig.x_label)
        .y_desc(&panel.y_label)
        .draw()
        .map_err(&err)?;
    let mid = 0.5 * (xa + xb);
    for m in &fig.markers {
        chart
            .draw_series(LineSeries::new(
                [(m.x, ya), (m.x, yb)],
                MARKER_COLOR.stroke_width(1),
            ))
            .map_err(&err)?;
        // label inside the plot: right of the line in the left half, left of it in the right half
        let h = if m.x <= mid { HPos::Left } else { HPos::Right };
        let dx = 0.005 * (xb - xa) * if m.x <= mid { 1.0 } else { -1.0 };
        chart
            .draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (m.x + dx, yb),
                ("sans-serif", 11)
                    .into_font()
                    .color(&MARKER_COLOR)
                    .pos(Pos::new(h, VPos::Top)),
            )))
            .map_err(&err)?;
    }
    let mut entries = Vec::new();
    for (k, s) in panel.series.iter().enumerate() {
        let color = SERIES_COLORS[k % SERIES_COLORS.len()];
        let runs = finite_runs(&s.x, &s.y);
        let style = color.stroke_width(2);
        for run in &runs {
            chart
                .draw_series(LineSeries::new(run.iter().copied(), style))
                .map_err(&err)?;
            if fig.show_points {
                chart
                    .draw_series(run.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(&err)?;
            }
        }
        if !runs.is_empty() {
            entries.push((s.label.clone(), Glyph::Line(color, 2)));
        }
    }
    if empty {
        chart
            .draw_series(std::iter::once(Text::new(
                "no data",
                (0.5 * (xa + xb), 0.0),
                ("sans-serif", 14).into_font().color(&BLACK),
            )))
            .map_err(&err)?;
    }
    draw_legend(&legend_area, &entries, 40, path)?;
    Ok(())
}

/// Counts of the elements of an SVG file written by this module, for tests
/// and for checking figures from the command line.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SvgCensus {
    /// Number of `<polyline>` elements per stroke colour (e.g. `"#1F3A93"`).
    pub polylines_by_color: std::collections::BTreeMap<String, usize>,
    /// Number of `<circle>` elements per fill colour.
    pub circles_by_fill: std::collections::BTreeMap<String, usize>,
    /// Number of `<polygon>` elements per fill colour.
    pub polygons_by_fill: std::collections::BTreeMap<String, usize>,
    /// The text content of every `<text>` element.
    pub texts: Vec<String>,
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

/// Parses the SVG text written by this module (one element per tag, as the
/// plotters SVG backend writes it) into an [`SvgCensus`].
pub fn svg_census(svg: &str) -> SvgCensus {
    let mut c = SvgCensus::default();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').unwrap_or(rest.len());
        let tag = &rest[..end];
        let name = tag.split_whitespace().next().unwrap_or("");
        match name {
            "polyline" => {
                let col = attr(tag, "stroke").unwrap_or("").to_string();
                *c.polylines_by_color.entry(col).or_default() += 1;
            }
            "circle" => {
                let col = attr(tag, "fill").unwrap_or("").to_string();
                *c.circles_by_fill.entry(col).or_default() += 1;
            }
            "polygon" => {
                let col = attr(tag, "fill").unwrap_or("").to_string();
                *c.polygons_by_fill.entry(col).or_default() += 1;
            }
            "text" => {
                let body = &rest[(end + 1).min(rest.len())..];
                let close = body.find("</text>").unwrap_or(body.len());
                c.texts.push(unescape(body[..close].trim()));
            }
            _ => {}
        }
        rest = &rest[end.min(rest.len())..];
    }
    c
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The `#RRGGBB` string plotters writes for `c`.
pub fn svg_color(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRUNK: RGBColor = RGBColor(0x1F, 0x3A, 0x93);
    const LEG: RGBColor = RGBColor(0xC0, 0x39, 0x2B);
    const FOOT: RGBColor = RGBColor(0xE6, 0x7E, 0x22);
    const TIP: RGBColor = RGBColor(0x8E, 0x44, 0xAD);

    /// `n` frames of a two-segment figure with a head circle, foot
    /// contacts in the first three frames and tip contacts in every other.
    fn frames(n: usize) -> StickFigureData {
        let style = StickStyle {
            segments: vec![
                SegmentStyle {
                    label: "trunk".into(),
                    color: TRUNK,
                    width: 3,
                },
                SegmentStyle {
                    label: "leg".into(),
                    color: LEG,
                    width: 3,
                },
            ],
            contacts: vec![
                ContactStyle {
                    label: "foot contact".into(),
                    color: FOOT,
                    shape: ContactShape::Triangle,
                },
                ContactStyle {
                    label: "tip contact".into(),
                    color: TIP,
                    shape: ContactShape::Dot,
                },
            ],
        };
        let frames = (0..n)
            .map(|i| {
                let x = 0.4 * i as f64;
                let mut contacts = vec![];
                if i < 3 {
                    contacts.push((0, [x + 0.1, 0.0]));
                }
                if i % 2 == 0 {
                    contacts.push((1, [x + 0.3, 0.0]));
                }
                StickFrame {
                    time_s: 0.2 * i as f64,
                    label_x: x,
                    segments: vec![
                        (0, vec![[x, 0.93], [x, 1.43], [x, 1.6]]),
                        (1, vec![[x, 0.93], [x + 0.1, 0.0]]),
                    ],
                    circles: vec![(0, [x, 1.7], 0.1)],
                    contacts,
                }
            })
            .collect();
        StickFigureData {
            title: "test cycle".into(),
            style,
            frames,
        }
    }

    #[test]
    fn stick_figures_have_every_segment_and_marker() {
        let dir = std::env::temp_dir().join(format!("gait_core_plots_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("stick.svg");
        plot_stick_figures(&frames(7), &path).unwrap();
        let c = svg_census(&std::fs::read_to_string(&path).unwrap());
        let n = |col| {
            c.polylines_by_color
                .get(&svg_color(col))
                .copied()
                .unwrap_or(0)
        };
        // one per frame plus the legend sample
        assert_eq!(n(TRUNK), 8);
        assert_eq!(n(LEG), 8);
        assert_eq!(n(GROUND_COLOR), 2);
        assert_eq!(c.circles_by_fill[&svg_color(TIP)], 4 + 1);
        assert_eq!(c.polygons_by_fill[&svg_color(FOOT)], 3 + 1);
        for label in ["trunk", "leg", "foot contact", "tip contact", "x [m]", "0.60 s"] {
            assert!(c.texts.iter().any(|t| t == label), "missing text {label}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn stick_figures_reject_empty_nan_and_unstyled() {
        let path = std::env::temp_dir().join("never_written.svg");
        assert!(matches!(
            plot_stick_figures(&StickFigureData::default(), &path),
            Err(PlotError::InvalidData { .. })
        ));
        let mut d = frames(2);
        d.frames[1].segments[1].1[0][0] = f64::NAN;
        let e = plot_stick_figures(&d, &path).unwrap_err();
        assert!(e.to_string().contains("frame 1"), "{e}");
        let mut d = frames(2);
        d.frames[0].contacts.push((7, [0.0, 0.0]));
        let e = plot_stick_figures(&d, &path).unwrap_err();
        assert!(e.to_string().contains("frame 0"), "{e}");
    }

    #[test]
    fn panels_have_all_series_and_markers() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.04).collect();
        let mk = |label: &str, f: fn(f64) -> f64| Series {
            label: label.into(),
            x: t.clone(),
            y: t.iter().map(|&v| f(v)).collect(),
        };
        let mut gap = mk("gap", f64::cos);
        gap.y[20] = f64::NAN; // breaks the line into two runs
        let fig = PanelFigure {
            title: "traj".into(),
            x_label: "time [s]".into(),
            panels: vec![
                Panel {
                    title: "q".into(),
                    y_label: "angle [deg]".into(),
                    series: vec![mk("sigma", f64::sin), mk("phi", f64::cos)],
                },
                Panel {
                    title: "tau".into(),
                    y_label: "moment [N m]".into(),
                    series: vec![gap],
                },
                Panel {
                    title: "empty".into(),
                    y_label: "force [N]".into(),
                    series: vec![],
                },
            ],
            markers: vec![VerticalMarker {
                x: 1.0,
                label: "crutch strike".into(),
            }],
            show_points: false,
        };
        let path =
            std::env::temp_dir().join(format!("gait_core_panels_{}.svg", std::process::id()));
        plot_panels(&fig, &path).unwrap();
        let c = svg_census(&std::fs::read_to_string(&path).unwrap());
        std::fs::remove_file(&path).ok();
        let n = |col| {
            c.polylines_by_color
                .get(&svg_color(col))
                .copied()
                .unwrap_or(0)
        };
        assert_eq!(n(MARKER_COLOR), 3, "one boundary line per panel");
        assert_eq!(c.texts.iter().filter(|t| *t == "crutch strike").count(), 3);
        // series 0 of panel 1 (sigma) + series 0 of panel 2 (two runs) + 2 legend samples
        assert_eq!(n(SERIES_COLORS[0]), 1 + 2 + 2);
        assert_eq!(n(SERIES_COLORS[1]), 1 + 1);
        for label in [
            "q",
            "tau",
            "empty",
            "no data",
            "sigma",
            "phi",
            "gap",
            "moment [N m]",
        ] {
            assert!(c.texts.iter().any(|t| t == label), "missing text {label}");
        }
    }

    #[test]
    fn panels_reject_mismatched_series() {
        let fig = PanelFigure {
            panels: vec![Panel {
                series: vec![Series {
                    label: "bad".into(),
                    x: vec![0.0, 1.0],
                    y: vec![0.0],
                }],
                ..Default::default()
            }],
            ..Default::default()
        };
        let e = plot_panels(&fig, Path::new("/nonexistent/x.svg")).unwrap_err();
        assert!(e.to_string().contains("'bad'"), "{e}");
    }
}
