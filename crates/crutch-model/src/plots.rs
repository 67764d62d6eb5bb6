//! SVG figures of a gait cycle, drawn with `plotters` (SVG backend) from
//! plain data, independent of the model's internals:
//!
//! - [`plot_stick_figures`]: the cycle as stick figures at their true x
//!   positions (trunk, legs and arms + crutches in distinct colours, ground
//!   line, foot and crutch contact markers), like a gait-lab figure;
//! - [`plot_panels`]: stacked panels of series against a common abscissa with
//!   vertical markers (phase boundaries), used for `trajectories.svg`
//!   (q, q̇, τ, contact forces against time) and `sweep.svg`.
//!
//! Coordinates are the model's: x forward, y up, metres; the floor is y = 0.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

/// A point in the sagittal plane, `[x, y]` in metres (x forward, y up).
pub type Point = [f64; 2];

/// Colour of the trunk (head–trunk segment) in the stick figures.
pub const TRUNK_COLOR: RGBColor = RGBColor(0x1F, 0x3A, 0x93);
/// Colour of the legs (+ KAFOs) in the stick figures.
pub const LEG_COLOR: RGBColor = RGBColor(0xC0, 0x39, 0x2B);
/// Colour of the arms + crutches in the stick figures.
pub const CRUTCH_COLOR: RGBColor = RGBColor(0x1E, 0x8E, 0x3E);
/// Colour of the ground line.
pub const GROUND_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Colour of the foot-contact markers (filled triangles under the feet).
pub const FOOT_CONTACT_COLOR: RGBColor = RGBColor(0xE6, 0x7E, 0x22);
/// Colour of the crutch-contact markers (filled circles at the tips).
pub const CRUTCH_CONTACT_COLOR: RGBColor = RGBColor(0x8E, 0x44, 0xAD);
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

/// One stick-figure frame: the model's key points at one instant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StickFrame {
    /// Time of the frame in the cycle \[s\].
    pub time_s: f64,
    /// Shoulder (glenohumeral joint) \[m\].
    pub shoulder: Point,
    /// Hip (greater trochanter) \[m\].
    pub hip: Point,
    /// Foot contact point (both feet) \[m\].
    pub foot: Point,
    /// Crutch tip (both crutches) \[m\].
    pub crutch_tip: Point,
    /// Top of the trunk/head, drawn as an extension of the trunk with a head
    /// circle, if given \[m\].
    pub head: Option<Point>,
    /// True if the feet are on the ground at this instant (draws a marker).
    pub foot_contact: bool,
    /// True if the crutch tips are on the ground at this instant (draws a marker).
    pub crutch_contact: bool,
}

/// Input of [`plot_stick_figures`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StickFigureData {
    /// Figure caption.
    pub title: String,
    /// The frames, in time order.
    pub frames: Vec<StickFrame>,
}

fn finite(p: &Point) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Radius of the head circle of the stick figures \[m\].
pub const HEAD_RADIUS_M: f64 = 0.1;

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
/// Each frame draws three segments — trunk (hip → shoulder → neck, with a
/// head circle of radius [`HEAD_RADIUS_M`] centred at `head` if given), legs
/// (hip → foot) and arms + crutches (shoulder → crutch tip) — in
/// [`TRUNK_COLOR`], [`LEG_COLOR`] and [`CRUTCH_COLOR`]; the floor is a line
/// at y = 0; frames whose feet (crutch tips) are on the ground get a
/// triangle (circle) marker at the contact point. Both axes use the same
/// scale (metres), so the figure is geometrically true; frame times are
/// written under the floor where they do not overlap. Frames are drawn with
/// increasing opacity in time so overlapping figures stay readable. The
/// legend sits in a column right of the figure.
pub fn plot_stick_figures(data: &StickFigureData, path: &Path) -> Result<(), PlotError> {
    if data.frames.is_empty() {
        return Err(PlotError::InvalidData {
            what: "stick figures".into(),
            reason: "no frames".into(),
        });
    }
    for (i, f) in data.frames.iter().enumerate() {
        let pts = [f.shoulder, f.hip, f.foot, f.crutch_tip];
        if !pts.iter().all(finite) || f.head.is_some_and(|h| !finite(&h)) || !f.time_s.is_finite() {
            return Err(PlotError::InvalidData {
                what: "stick figures".into(),
                reason: format!("frame {i} has a non-finite coordinate or time"),
            });
        }
    }
    let r = HEAD_RADIUS_M;
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for f in &data.frames {
        for p in [f.shoulder, f.hip, f.foot, f.crutch_tip] {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        if let Some(h) = f.head {
            x0 = x0.min(h[0] - r);
            x1 = x1.max(h[0] + r);
            y1 = y1.max(h[1] + r);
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
    let seg = |a: Point, b: Point| [(a[0], a[1]), (b[0], b[1])];
    chart
        .draw_series(data.frames.iter().enumerate().map(|(i, f)| {
            let top = match f.head {
                Some(h) => {
                    let (dx, dy) = (h[0] - f.shoulder[0], h[1] - f.shoulder[1]);
                    let d = (dx * dx + dy * dy).sqrt();
                    if d > r {
                        [h[0] - r * dx / d, h[1] - r * dy / d]
                    } else {
                        f.shoulder
                    }
                }
                None => f.shoulder,
            };
            PathElement::new(
                vec![
                    (f.hip[0], f.hip[1]),
                    (f.shoulder[0], f.shoulder[1]),
                    (top[0], top[1]),
                ],
                TRUNK_COLOR.mix(alpha(i)).stroke_width(3),
            )
        }))
        .map_err(&err)?;
    chart
        .draw_series(data.frames.iter().enumerate().filter_map(|(i, f)| {
            f.head.map(|h| {
                Circle::new(
                    (h[0], h[1]),
                    (r * scale).round() as i32,
                    TRUNK_COLOR.mix(alpha(i)).stroke_width(2),
                )
            })
        }))
        .map_err(&err)?;
    chart
        .draw_series(data.frames.iter().enumerate().map(|(i, f)| {
            PathElement::new(seg(f.hip, f.foot), LEG_COLOR.mix(alpha(i)).stroke_width(3))
        }))
        .map_err(&err)?;
    chart
        .draw_series(data.frames.iter().enumerate().map(|(i, f)| {
            PathElement::new(
                seg(f.shoulder, f.crutch_tip),
                CRUTCH_COLOR.mix(alpha(i)).stroke_width(2),
            )
        }))
        .map_err(&err)?;
    chart
        .draw_series(
            data.frames.iter().filter(|f| f.foot_contact).map(|f| {
                TriangleMarker::new((f.foot[0], f.foot[1]), 6, FOOT_CONTACT_COLOR.filled())
            }),
        )
        .map_err(&err)?;
    chart
        .draw_series(data.frames.iter().filter(|f| f.crutch_contact).map(|f| {
            Circle::new(
                (f.crutch_tip[0], f.crutch_tip[1]),
                5,
                CRUTCH_CONTACT_COLOR.filled(),
            )
        }))
        .map_err(&err)?;
    // Frame times under the floor at the hip's x, on two rows, skipping
    // labels that would overlap.
    let label_w = 42.0 / scale;
    let mut row_end = [f64::NEG_INFINITY; 2];
    let mut labels = Vec::new();
    for f in &data.frames {
        let x = f.hip[0];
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
    let entries = [
        ("ground".to_string(), Glyph::Line(GROUND_COLOR, 2)),
        ("trunk + head".to_string(), Glyph::Line(TRUNK_COLOR, 3)),
        ("legs + KAFOs".to_string(), Glyph::Line(LEG_COLOR, 3)),
        ("arms + crutches".to_string(), Glyph::Line(CRUTCH_COLOR, 2)),
        (
            "foot contact".to_string(),
            Glyph::Triangle(FOOT_CONTACT_COLOR),
        ),
        (
            "crutch contact".to_string(),
            Glyph::Dot(CRUTCH_CONTACT_COLOR),
        ),
    ];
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

    fn frames(n: usize) -> StickFigureData {
        let frames = (0..n)
            .map(|i| {
                let x = 0.4 * i as f64;
                StickFrame {
                    time_s: 0.2 * i as f64,
                    shoulder: [x, 1.43],
                    hip: [x, 0.93],
                    foot: [x + 0.1, 0.0],
                    crutch_tip: [x + 0.3, if i % 2 == 0 { 0.0 } else { 0.05 }],
                    head: Some([x, 1.7]),
                    foot_contact: i < 3,
                    crutch_contact: i % 2 == 0,
                }
            })
            .collect();
        StickFigureData {
            title: "test cycle".into(),
            frames,
        }
    }

    #[test]
    fn stick_figures_have_every_segment_and_marker() {
        let dir = std::env::temp_dir().join(format!("crutch_plots_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("stick.svg");
        let data = frames(7);
        plot_stick_figures(&data, &path).unwrap();
        let c = svg_census(&std::fs::read_to_string(&path).unwrap());
        let n = |col| {
            c.polylines_by_color
                .get(&svg_color(col))
                .copied()
                .unwrap_or(0)
        };
        // one per frame plus the legend sample
        assert_eq!(n(TRUNK_COLOR), 8);
        assert_eq!(n(LEG_COLOR), 8);
        assert_eq!(n(CRUTCH_COLOR), 8);
        assert_eq!(n(GROUND_COLOR), 2);
        let crutch_marks = c.circles_by_fill[&svg_color(CRUTCH_CONTACT_COLOR)];
        assert_eq!(crutch_marks, 4 + 1);
        let foot_marks = c.polygons_by_fill[&svg_color(FOOT_CONTACT_COLOR)];
        assert_eq!(foot_marks, 3 + 1);
        for label in [
            "trunk + head",
            "legs + KAFOs",
            "arms + crutches",
            "x [m]",
            "0.60 s",
        ] {
            assert!(c.texts.iter().any(|t| t == label), "missing text {label}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn stick_figures_reject_empty_and_nan() {
        let path = std::env::temp_dir().join("never_written.svg");
        assert!(matches!(
            plot_stick_figures(&StickFigureData::default(), &path),
            Err(PlotError::InvalidData { .. })
        ));
        let mut d = frames(2);
        d.frames[1].hip[0] = f64::NAN;
        let e = plot_stick_figures(&d, &path).unwrap_err();
        assert!(e.to_string().contains("frame 1"), "{e}");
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
        let path = std::env::temp_dir().join(format!("crutch_panels_{}.svg", std::process::id()));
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
