//! Figures: one description drawn to both PNG and SVG with plotters, using no system libraries
//! (bitmap + SVG backends, the DejaVu Sans font embedded by the `dejavu` crate and registered once).
//!
//! A [`Figure`] is a title and one or more vertically stacked [`Panel`]s (e.g. a quantity with the
//! track curvature beneath it); a panel holds line/point series and optionally a [`Heatmap`].

use crate::output::{OutputError, commit_temp, ensure_dir, temp_path, write_atomic};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Polyline (NaN values break the line).
    Line,
    /// Dashed polyline.
    Dashed,
    /// Small filled circles.
    Points,
    /// Large filled circles (a few points that must stand out).
    Marks,
    /// Large hollow circles (e.g. censored values beside [`Style::Marks`]).
    Rings,
    /// Thin (1 px), faded polyline: many members behind a summary line.
    Thin,
    /// Filled translucent polygons, one per finite run of the points (NaN separates them):
    /// a band between two curves or bars, see [`Series::band`].
    Band,
}

/// One named data series (x, y) in the panel's units.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Data points.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Palette index (None: next colour).
    pub color: Option<usize>,
}

impl Series {
    /// A line series.
    pub fn line(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.to_string(),
            points,
            style: Style::Line,
            color: None,
        }
    }
    /// A point series.
    pub fn points(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.to_string(),
            points,
            style: Style::Points,
            color: None,
        }
    }
    /// A band between `lower` and `upper` over x, from rows (x, lower, upper), drawn filled:
    /// each run of finite rows becomes one polygon (the upper edge left to right, then the
    /// lower edge back), so a non-finite row ends the band there. A bar is a band of two rows.
    pub fn band(label: &str, rows: &[(f64, f64, f64)]) -> Self {
        let mut points = Vec::new();
        let mut run: Vec<(f64, f64, f64)> = Vec::new();
        let flush = |run: &mut Vec<(f64, f64, f64)>, points: &mut Vec<(f64, f64)>| {
            if run.len() >= 2 {
                points.extend(run.iter().map(|r| (r.0, r.2)));
                points.extend(run.iter().rev().map(|r| (r.0, r.1)));
                points.push((f64::NAN, f64::NAN));
            }
            run.clear();
        };
        for &r in rows {
            if r.0.is_finite() && r.1.is_finite() && r.2.is_finite() {
                run.push(r);
            } else {
                flush(&mut run, &mut points);
            }
        }
        flush(&mut run, &mut points);
        Self {
            label: label.to_string(),
            points,
            style: Style::Band,
            color: None,
        }
    }
    /// The same series with a given style.
    pub fn styled(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
    /// The same series with a fixed palette colour.
    pub fn colored(mut self, color: usize) -> Self {
        self.color = Some(color);
        self
    }
}

/// A colour map over a rectangular grid of cells.
#[derive(Debug, Clone)]
pub struct Heatmap {
    /// Cell edges along x (nx + 1 values, increasing).
    pub x_edges: Vec<f64>,
    /// Cell edges along y (ny + 1 values, increasing).
    pub y_edges: Vec<f64>,
    /// Values, row-major `values[iy * nx + ix]`; NaN cells are left blank.
    pub values: Vec<f64>,
    /// What the colour means, with unit (shown in the panel caption with the range).
    pub label: String,
}

/// One set of axes.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Axis label with unit, e.g. "lateral position y (mm)".
    pub x_label: String,
    /// Axis label with unit.
    pub y_label: String,
    /// Data series.
    pub series: Vec<Series>,
    /// Fixed x range (None: from the data).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (None: from the data).
    pub y_range: Option<(f64, f64)>,
    /// Optional colour map drawn under the series.
    pub heatmap: Option<Heatmap>,
    /// Relative height in the stack (default 1).
    pub weight: f64,
}

impl Panel {
    /// A panel with axis labels.
    pub fn new(x_label: &str, y_label: &str) -> Self {
        Self {
            x_label: x_label.into(),
            y_label: y_label.into(),
            weight: 1.0,
            ..Default::default()
        }
    }
    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// A figure: title and stacked panels, drawn at `width` × `height` pixels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Panels from top to bottom.
    pub panels: Vec<Panel>,
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
}

impl Figure {
    /// A 1000 × 650 figure with one panel.
    pub fn new(title: &str, panel: Panel) -> Self {
        Self {
            title: title.into(),
            panels: vec![panel],
            width: 1000,
            height: 650,
        }
    }
    /// Adds a panel beneath.
    pub fn stacked(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self.height += 200;
        self
    }
}

/// Errors drawing a figure.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The drawing backend failed.
    #[error("drawing {path}: {what}")]
    Draw {
        /// Target file.
        path: PathBuf,
        /// Explanation.
        what: String,
    },
    /// Writing the file failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid TTF; a failure here would only lose text, not the figure.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Draws the figure to `dir/stem.png` and `dir/stem.svg`; returns both paths.
pub fn save(fig: &Figure, dir: &Path, stem: &str) -> Result<[PathBuf; 2], FigureError> {
    register_font();
    ensure_dir(dir).map_err(FigureError::Output)?;
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let tmp = temp_path(&png);
    let tmp = tmp.with_file_name(format!(
        "{}.png",
        tmp.file_name().and_then(|n| n.to_str()).unwrap_or("t")
    ));
    {
        let root = BitMapBackend::new(&tmp, (fig.width, fig.height)).into_drawing_area();
        draw(fig, &root).map_err(|what| FigureError::Draw {
            path: png.clone(),
            what,
        })?;
        root.present().map_err(|e| FigureError::Draw {
            path: png.clone(),
            what: e.to_string(),
        })?;
    }
    commit_temp(&tmp, &png)?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (fig.width, fig.height)).into_drawing_area();
        draw(fig, &root).map_err(|what| FigureError::Draw {
            path: svg.clone(),
            what,
        })?;
        root.present().map_err(|e| FigureError::Draw {
            path: svg.clone(),
            what: e.to_string(),
        })?;
    }
    write_atomic(&svg, text.as_bytes())?;
    Ok([png, svg])
}

fn finite_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

fn padded((lo, hi): (f64, f64)) -> (f64, f64) {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.04 * span
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn panel_ranges(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let hx = p
        .heatmap
        .as_ref()
        .and_then(|h| finite_range(h.x_edges.iter().copied()));
    let hy = p
        .heatmap
        .as_ref()
        .and_then(|h| finite_range(h.y_edges.iter().copied()));
    let dx = finite_range(
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.0))
            .chain(hx.into_iter().flat_map(|r| [r.0, r.1])),
    );
    let dy = finite_range(
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.1))
            .chain(hy.into_iter().flat_map(|r| [r.0, r.1])),
    );
    let x = p
        .x_range
        .unwrap_or_else(|| padded(dx.unwrap_or((0.0, 1.0))));
    let y = p
        .y_range
        .unwrap_or_else(|| padded(dy.unwrap_or((0.0, 1.0))));
    (x, y)
}

/// Viridis-like colour ramp for t in [0, 1].
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] = [
        (0.0, (68, 1, 84)),
        (0.25, (59, 82, 139)),
        (0.5, (33, 145, 140)),
        (0.75, (94, 201, 98)),
        (1.0, (253, 231, 37)),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = STOPS.iter().position(|s| s.0 >= t).unwrap_or(4).max(1);
    let (t0, c0) = STOPS[k - 1];
    let (t1, c1) = STOPS[k];
    let f = (t - t0) / (t1 - t0);
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2))
}

fn draw<DB: DrawingBackend>(fig: &Figure, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&fig.title, ("sans-serif", 26)).map_err(e)?;
    let total: f64 = fig.panels.iter().map(|p| p.weight.max(0.1)).sum();
    let (_, h) = body.dim_in_pixel();
    let mut breaks = Vec::new();
    let mut acc = 0.0;
    for p in &fig.panels[..fig.panels.len().saturating_sub(1)] {
        acc += p.weight.max(0.1);
        breaks.push((acc / total * h as f64) as i32);
    }
    let areas = body.split_by_breakpoints(Vec::<i32>::new(), breaks);
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(panel, area)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(p: &Panel, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let ((x0, x1), (y0, y1)) = panel_ranges(p);
    let caption = p.heatmap.as_ref().map(|h| {
        let r = finite_range(h.values.iter().copied()).unwrap_or((0.0, 0.0));
        format!("colour: {} from {:.4} to {:.4}", h.label, r.0, r.1)
    });
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75);
    if let Some(c) = &caption {
        builder.caption(c, ("sans-serif", 16));
    }
    let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    if let Some(h) = &p.heatmap {
        let nx = h.x_edges.len().saturating_sub(1);
        let (lo, hi) = finite_range(h.values.iter().copied()).unwrap_or((0.0, 1.0));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let cells = h
            .values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .filter_map(|(k, v)| {
                let (ix, iy) = (k % nx.max(1), k / nx.max(1));
                if iy + 1 >= h.y_edges.len() || ix + 1 >= h.x_edges.len() {
                    return None;
                }
                let c = ramp((v - lo) / span);
                Some(Rectangle::new(
                    [
                        (h.x_edges[ix], h.y_edges[iy]),
                        (h.x_edges[ix + 1], h.y_edges[iy + 1]),
                    ],
                    c.filled(),
                ))
            });
        chart.draw_series(cells).map_err(e)?;
    }
    let mut next = 0usize;
    let mut any_label = false;
    for s in &p.series {
        let color = PALETTE[s.color.unwrap_or_else(|| {
            next += 1;
            next - 1
        }) % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .collect();
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for q in &s.points {
            if q.0.is_finite() && q.1.is_finite() {
                runs.last_mut().expect("non-empty").push(*q);
            } else if !runs.last().expect("non-empty").is_empty() {
                runs.push(Vec::new());
            }
        }
        let style = ShapeStyle::from(&color).stroke_width(2);
        let anno = match s.style {
            Style::Points => chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 2, color.filled())))
                .map_err(e)?,
            Style::Line => chart
                .draw_series(runs.into_iter().map(|r| PathElement::new(r, style)))
                .map_err(e)?,
            Style::Dashed => chart
                .draw_series(runs.into_iter().flat_map(|r| {
                    let n = r.len();
                    (0..n.saturating_sub(1))
                        .step_by(2)
                        .map(move |i| PathElement::new(vec![r[i], r[(i + 1).min(n - 1)]], style))
                        .collect::<Vec<_>>()
                }))
                .map_err(e)?,
            Style::Marks => chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 5, color.filled())))
                .map_err(e)?,
            Style::Rings => chart
                .draw_series(
                    pts.iter()
                        .map(|&q| Circle::new(q, 5, color.stroke_width(2))),
                )
                .map_err(e)?,
            Style::Thin => chart
                .draw_series(runs.into_iter().map(|r| {
                    PathElement::new(r, ShapeStyle::from(&color.mix(0.45)).stroke_width(1))
                }))
                .map_err(e)?,
            Style::Band => chart
                .draw_series(
                    runs.into_iter()
                        .filter(|r| r.len() >= 3)
                        .map(|r| Polygon::new(r, color.mix(0.25).filled())),
                )
                .map_err(e)?,
        };
        if !s.label.is_empty() {
            any_label = true;
            let a = anno.label(s.label.clone());
            match s.style {
                Style::Band => a.legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.mix(0.25).filled())
                }),
                Style::Marks => a.legend(move |(x, y)| Circle::new((x + 9, y), 5, color.filled())),
                Style::Rings => {
                    a.legend(move |(x, y)| Circle::new((x + 9, y), 5, color.stroke_width(2)))
                }
                Style::Thin => a.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.mix(0.45).stroke_width(1))
                }),
                _ => a.legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
                }),
            };
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The PNG decodes, has the requested size, and is not blank (many distinct pixel values
    /// beyond the white background: axes, text and the curve).
    #[test]
    fn figure_png_decodes_with_size_and_content() {
        let dir = tempfile::tempdir().unwrap();
        let pts: Vec<(f64, f64)> = (0..100)
            .map(|i| (i as f64, (i as f64 * 0.1).sin()))
            .collect();
        let fig = Figure::new(
            "test",
            Panel::new("x (m)", "y (mm)").with(Series::line("sin", pts)),
        );
        let [png, svg] = save(&fig, dir.path(), "f").unwrap();
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1000, 650));
        let non_white = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|c| c != &[255, 255, 255])
            .count();
        assert!(non_white > 2000, "only {non_white} non-white pixels");
        let s = std::fs::read_to_string(svg).unwrap();
        assert!(s.contains("<svg") && s.contains("sin"));
    }
}
