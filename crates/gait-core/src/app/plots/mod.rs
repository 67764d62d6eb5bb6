//! SVG figures of a gait cycle and of sweeps, drawn with `plotters` (SVG
//! backend) from plain data, independent of any model:
//!
//! - [`plot_stick_figures`] (module [`stick`]): the cycle as stick figures
//!   at their true x positions (the model's segments in their styles, ground
//!   line, contact markers), like a gait-lab figure;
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

pub mod stick;
pub use stick::{
    ContactShape, ContactStyle, SegmentStyle, StickFigureData, StickFrame, StickStyle,
    plot_stick_figures,
};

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

pub(super) fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Width of the legend column right of every chart [px].
pub(super) const LEGEND_W: u32 = 175;

/// A legend entry's glyph.
#[derive(Clone, Copy)]
pub(super) enum Glyph {
    Line(RGBColor, u32),
    Triangle(RGBColor),
    Dot(RGBColor),
}

/// Draws a legend (glyph + label per entry) at the top of `area`, outside
/// the chart, so it never hides data.
pub(super) fn draw_legend(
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
/// An axis tick label: the shortest of up to 6 significant digits, without
/// trailing zeros and without a negative zero ("14000", "0.3", "0", "1.5e-5").
pub fn tick_label(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&a) {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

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
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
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

    #[test]
    fn tick_labels_are_short_and_never_negative_zero() {
        for (v, want) in [
            (-0.0, "0"),
            (1e-15, "0"),
            (14000.0, "14000"),
            (0.30000000000000004, "0.3"),
            (-2.5, "-2.5"),
            (1.5e-5, "1.5e-5"),
            (2.0e6, "2e6"),
            (123.456, "123.456"),
            (-0.0001, "-1e-4"),
        ] {
            assert_eq!(tick_label(v), want, "{v}");
        }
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
