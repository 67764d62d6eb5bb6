//! Stick figures of a gait cycle: the model's segments at evenly spaced
//! instants, drawn at their true positions over the floor.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{GROUND_COLOR, Glyph, LEGEND_W, PlotError, Point, draw_err, draw_legend};

/// How one kind of segment of the stick figures is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentStyle {
    /// Legend label, e.g. "trunk + head".
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// Line width \[px\].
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
        .x_label_formatter(&|v| super::tick_label(*v))
        .y_label_formatter(&|v| super::tick_label(*v))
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
                f.segments
                    .iter()
                    .filter(|(s, _)| *s == k)
                    .map(move |(_, pts)| {
                        PathElement::new(
                            pts.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
                            st.color.mix(alpha(i)).stroke_width(st.width),
                        )
                    })
            }))
            .map_err(&err)?;
        chart
            .draw_series(frames.flat_map(|(i, f)| {
                f.circles
                    .iter()
                    .filter(|(s, _, _)| *s == k)
                    .map(move |(_, c, r)| {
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
                .draw_series(
                    points.map(|p| TriangleMarker::new((p[0], p[1]), 6, st.color.filled())),
                )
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

#[cfg(test)]
mod tests {
    use super::super::{svg_census, svg_color};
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
        for label in [
            "trunk",
            "leg",
            "foot contact",
            "tip contact",
            "x [m]",
            "0.60 s",
        ] {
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
}
