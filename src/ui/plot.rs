//! Charts drawn with plotters on a `<canvas>`: line plots (time responses,
//! spectra, SSE curves), stem plots with confidence bands (correlation tests)
//! and the 3D surface of y(x, t). Pure drawing: the panels prepare the data.
//!
//! Colours are the Okabe–Ito palette, distinguishable with the common forms
//! of colour blindness.
//!
//! Every draw takes a [`ChartText`] (`page::chart_text`): the canvas's size
//! and the scale of its fonts, margins and label areas for the CSS width the
//! chart is shown at ([`fit`] measures it and sizes the canvas), so a chart
//! on a phone's column has the same text on the screen as on a desktop.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas_backend::PageCanvas;
use crate::engine::signal::stats::decimate_polyline;
use crate::page::chart_text::{ChartText, PLOT_MARGIN_X, SMALLEST_TEXT};
use crate::page::view::ColourMap;
use web_sys::HtmlCanvasElement;

/// Okabe–Ito colours, in the order lines are given them.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

const FONT: &str = "sans-serif";

/// Design pixels of a line plot's left edge to its plot area (the y label
/// area, 68, and the margin, 8) and of its right margin: the chart
/// component maps a click to x with them, scaled as drawn.
pub const PLOT_LEFT: f64 = 76.0;
pub const PLOT_RIGHT: f64 = 16.0;

/// One line of a [`LinePlot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    /// Draw vertical stems from zero instead of a joined line.
    pub stems: bool,
}

impl Line {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Line {
            label: label.into(),
            points,
            color,
            stems: false,
        }
    }
}

/// A 2D chart: lines, optional log-scaled y, vertical markers and ± bands.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
    /// Plot log10(y); non-positive values are dropped.
    pub log_y: bool,
    /// Fixed x range (zoom); `None` = the data's extent.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` = the data's extent (with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Vertical dashed markers with labels (analytic modes, the data split).
    pub markers: Vec<(f64, String)>,
    /// Horizontal dashed lines at ±band (95 % confidence bands).
    pub band: Option<f64>,
    /// Point series, drawn as "+" marks without a joining line (measured
    /// values over model lines).
    pub dots: Vec<Line>,
    /// The legend in the lower left corner instead of the upper right (for
    /// falling curves, whose upper right holds the markers' labels).
    pub legend_lower_left: bool,
}

type Area = DrawingArea<PageCanvas, Shift>;

/// The sizes to draw `canvas` with at its CSS width and the screen's pixel
/// ratio, its nominal canvas being `width` × `height`; the canvas is
/// resized to them (which clears it: a draw follows). A canvas not laid out
/// (no width yet) keeps its nominal size.
pub fn fit(canvas: &HtmlCanvasElement, width: u32, height: u32) -> ChartText {
    let css_width = canvas.client_width() as f64;
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let t = ChartText::at(width, height, css_width, dpr);
    if canvas.width() != t.width {
        canvas.set_width(t.width);
    }
    if canvas.height() != t.height {
        canvas.set_height(t.height);
    }
    t
}

/// A font of `design` px (at least [`SMALLEST_TEXT`]) scaled as `t` draws.
fn font(t: &ChartText, design: f64) -> (&'static str, f64) {
    debug_assert!(
        design >= SMALLEST_TEXT,
        "a chart text under the smallest size"
    );
    (FONT, t.px(design))
}

/// The drawing area of a canvas, sized from its width/height attributes.
fn area(canvas: &HtmlCanvasElement) -> Result<Area, String> {
    let backend =
        PageCanvas::new(canvas).ok_or_else(|| "the canvas has no 2D context".to_string())?;
    Ok(backend.into_drawing_area())
}

/// Design size of a chart's title, px.
const TITLE: f64 = 15.0;

/// Under this CSS width a 3D chart's axis names go under the surface.
const NARROW_CSS: f64 = 480.0;

/// A title in `root`'s width less `margin` pixels each side: one line at
/// its design size when it fits, else smaller (down to the smallest text
/// size), else broken at spaces into lines of that size. Returns the font
/// size in canvas pixels and the lines; every line but the last is drawn
/// here, above the returned area (the last is the chart's caption, where
/// plotters puts a one-line title).
fn title_lines(
    root: &Area,
    title: &str,
    t: &ChartText,
    margin: f64,
) -> Result<(f64, String, Area), String> {
    let room = (root.dim_in_pixel().0 as f64 - 2.0 * margin).max(1.0);
    let width = |text: &str, px: f64| -> Result<f64, String> {
        let style: TextStyle = (FONT, px).into();
        Ok(root.estimate_text_size(text, &style).map_err(err)?.0 as f64)
    };
    let mut px = t.px(TITLE);
    let full = width(title, px)?;
    if full <= room {
        return Ok((px, title.to_string(), root.clone()));
    }
    px = (px * room / full).max(t.px(SMALLEST_TEXT));
    let mut lines: Vec<String> = Vec::new();
    for word in title.split(' ') {
        match lines.last_mut() {
            Some(line) if width(&format!("{line} {word}"), px)? <= room => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    let last = lines.pop().unwrap_or_default();
    let mut area = root.clone();
    for line in &lines {
        area = area.titled(line, (FONT, px)).map_err(err)?;
    }
    Ok((px, last, area))
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// Widens a degenerate or tight range so the chart has room.
fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1.0) {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - d, hi + d)
    } else {
        (lo - span * frac, hi + span * frac)
    }
}

/// A label of a log-scaled axis at `log10(y) = v`: `1e-3` at whole decades,
/// otherwise the value with three significant digits (`2.51e-3`), so an axis
/// that spans a fraction of a decade still has distinct labels.
pub fn log_tick(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("1e{}", v.round() as i64)
    } else {
        format!("{:.2e}", 10f64.powf(v))
    }
}

/// Short axis numbers: 3 significant figures, engineering-friendly.
pub fn tick(v: f64) -> String {
    // Ticks computed as sums of steps land at ±1e-17 instead of 0.
    if v.abs() < 1e-15 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        format!("{v:.2}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .into()
    } else {
        format!("{v:.4}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .into()
    }
}

impl LinePlot {
    /// Draws the chart into `canvas` with the sizes `t`; an empty plot
    /// says "No data yet".
    pub fn draw(&self, canvas: &HtmlCanvasElement, t: &ChartText) -> Result<(), String> {
        let root = area(canvas)?;
        root.fill(&WHITE).map_err(err)?;
        let transform = |y: f64| -> Option<f64> {
            if self.log_y {
                (y > 0.0 && y.is_finite()).then(|| y.log10())
            } else {
                y.is_finite().then_some(y)
            }
        };
        let all_x = self
            .lines
            .iter()
            .chain(&self.dots)
            .flat_map(|l| l.points.iter().map(|p| p.0));
        let Some(data_x) = self.x_range.or_else(|| extent(all_x)) else {
            root.draw(&Text::new(
                "No data yet",
                (t.px(20.0) as i32, t.px(30.0) as i32),
                font(t, 16.0).into_font().color(&RGBColor(86, 100, 111)),
            ))
            .map_err(err)?;
            root.present().map_err(err)?;
            return Ok(());
        };
        let (x0, x1) = if data_x.0 == data_x.1 {
            padded(data_x, 0.0)
        } else {
            data_x
        };
        let visible_y = self.lines.iter().chain(&self.dots).flat_map(|l| {
            l.points
                .iter()
                .filter(move |p| p.0 >= x0 && p.0 <= x1)
                .filter_map(|p| transform(p.1))
                .chain(l.stems.then_some(0.0))
        });
        let band_y = self.band.into_iter().flat_map(|b| [b, -b]);
        let (y0, y1) = self
            .y_range
            .or_else(|| extent(visible_y.chain(band_y)).map(|r| padded(r, 0.05)))
            .unwrap_or((-1.0, 1.0));
        let (title_px, title, titled) = title_lines(&root, &self.title, t, t.px(12.0))?;
        let mut chart = ChartBuilder::on(&titled)
            .margin(t.px_u32(8.0))
            .margin_right(t.px_u32(PLOT_RIGHT))
            .caption(&title, (FONT, title_px))
            .x_label_area_size(t.px_u32(38.0))
            .y_label_area_size(t.px_u32(PLOT_LEFT - 8.0))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        let log = self.log_y;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| if log { log_tick(*v) } else { tick(*v) })
            .x_labels(t.x_labels)
            .y_labels(t.y_labels)
            .label_style(font(t, 12.0))
            .axis_desc_style(font(t, 13.0))
            .light_line_style(RGBColor(236, 240, 243))
            .draw()
            .map_err(err)?;
        if let Some(b) = self.band {
            for level in [b, -b] {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x0, level), (x1, level)],
                        6,
                        4,
                        RGBColor(213, 94, 0).stroke_width(1),
                    ))
                    .map_err(err)?;
            }
        }
        for (x, label) in &self.markers {
            if *x < x0 || *x > x1 {
                continue;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(*x, y0), (*x, y1)],
                    4,
                    4,
                    RGBColor(120, 130, 140).stroke_width(1),
                ))
                .map_err(err)?;
            // A label in the right fifth of the plot ends at its line, so
            // it is not cut off at the edge.
            let style = font(t, 11.0).into_font().color(&RGBColor(86, 100, 111));
            let style = if *x > x0 + 0.8 * (x1 - x0) {
                style.pos(Pos::new(HPos::Right, VPos::Top))
            } else {
                style
            };
            chart
                .draw_series(std::iter::once(Text::new(label.clone(), (*x, y1), style)))
                .map_err(err)?;
        }
        let mut labelled = false;
        // A joined line is drawn decimated to the plot's pixel columns (at
        // most four points per column: first, min, max, last), so a long
        // record costs what a short one does and looks the same.
        let columns = (canvas.width() as usize)
            .saturating_sub(t.px_u32(PLOT_MARGIN_X) as usize)
            .max(1);
        let mut decimated = Vec::new();
        for line in &self.lines {
            let color = line.color;
            let mut pts: Vec<(f64, f64)> = line
                .points
                .iter()
                .filter_map(|&(x, y)| transform(y).map(|y| (x, y)))
                .collect();
            if !line.stems {
                decimate_polyline(&pts, (x0, x1), columns, &mut decimated);
                std::mem::swap(&mut pts, &mut decimated);
            }
            let anno = if line.stems {
                chart
                    .draw_series(pts.iter().map(|&(x, y)| {
                        PathElement::new(vec![(x, 0.0), (x, y)], color.stroke_width(2))
                    }))
                    .map_err(err)?
            } else {
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(1)))
                    .map_err(err)?
            };
            if !line.label.is_empty() {
                labelled = true;
                anno.label(line.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
            }
        }
        for dots in &self.dots {
            let color = dots.color;
            let pts: Vec<(f64, f64)> = dots
                .points
                .iter()
                .filter_map(|&(x, y)| transform(y).map(|y| (x, y)))
                .collect();
            // A "+" of two short strokes per point, 9 px across.
            let (px, py) = (
                (x1 - x0) * 4.5 / canvas.width().max(1) as f64,
                (y1 - y0) * 4.5 / canvas.height().max(1) as f64,
            );
            let strokes = pts.iter().flat_map(|&(x, y)| {
                [
                    vec![(x - px, y), (x + px, y)],
                    vec![(x, y - py), (x, y + py)],
                ]
            });
            let anno = chart
                .draw_series(strokes.map(|s| PathElement::new(s, color.stroke_width(2))))
                .map_err(err)?;
            if !dots.label.is_empty() {
                labelled = true;
                anno.label(dots.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x + 4, y), (x + 14, y)], color.stroke_width(2))
                });
            }
        }
        if labelled {
            chart
                .configure_series_labels()
                .position(if self.legend_lower_left {
                    SeriesLabelPosition::LowerLeft
                } else {
                    SeriesLabelPosition::UpperRight
                })
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(font(t, 12.0))
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }
}

impl ColourMap {
    /// Colour of `v` in 0..=1 (piecewise-linear through a few anchors).
    pub fn colour(self, v: f64) -> RGBColor {
        const VIRIDIS: [(u8, u8, u8); 5] = [
            (68, 1, 84),
            (59, 82, 139),
            (33, 145, 140),
            (94, 201, 98),
            (253, 231, 37),
        ];
        const CIVIDIS: [(u8, u8, u8); 5] = [
            (0, 32, 77),
            (65, 77, 107),
            (124, 123, 120),
            (188, 175, 111),
            (255, 234, 70),
        ];
        const GREY: [(u8, u8, u8); 2] = [(30, 30, 30), (235, 235, 235)];
        let anchors: &[(u8, u8, u8)] = match self {
            ColourMap::Viridis => &VIRIDIS,
            ColourMap::Cividis => &CIVIDIS,
            ColourMap::Grey => &GREY,
        };
        let v = if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let pos = v * (anchors.len() - 1) as f64;
        let i = (pos.floor() as usize).min(anchors.len() - 2);
        let f = pos - i as f64;
        let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
        let (a, b) = (anchors[i], anchors[i + 1]);
        RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// A surface z(x, t) on a regular grid, row-major `[t][x]`.
pub struct SurfacePlot<'a> {
    pub title: String,
    pub x: &'a [f64],
    pub t: &'a [f64],
    pub z: &'a [f64],
    pub z_label: String,
    /// View angles in radians.
    pub azimuth: f64,
    pub elevation: f64,
    pub colours: ColourMap,
}

impl SurfacePlot<'_> {
    /// The axes' names, drawn as plain text under the surface (plotters'
    /// 3D axes carry no descriptions).
    fn axis_names(&self) -> [String; 3] {
        [
            "x: position (m)".into(),
            "t: time (s)".into(),
            format!("vertical: {}", self.z_label),
        ]
    }

    pub fn draw(&self, canvas: &HtmlCanvasElement, t: &ChartText) -> Result<(), String> {
        let root = area(canvas)?;
        root.fill(&WHITE).map_err(err)?;
        let (nx, nt) = (self.x.len(), self.t.len());
        if nx < 2 || nt < 2 || self.z.len() != nx * nt {
            root.draw(&Text::new(
                "No data yet",
                (t.px(20.0) as i32, t.px(30.0) as i32),
                font(t, 16.0),
            ))
            .map_err(err)?;
            return root.present().map_err(err);
        }
        // The axes' names on one line as designed, over the bottom margin;
        // where that line is wider than the canvas (a phone), one name a
        // line under the surface, which is drawn above them.
        let note = font(t, 12.0).into_font().color(&RGBColor(60, 70, 80));
        let names = self.axis_names();
        let one_line = names.join("   ");
        let (w, h) = root.dim_in_pixel();
        let inset = t.px(12.0);
        let fits = root.estimate_text_size(&one_line, &note).map_err(err)?.0 as f64
            <= w as f64 - 2.0 * inset;
        let lines: Vec<String> = if fits { vec![one_line] } else { names.to_vec() };
        // On a narrow chart the names would cover the axes' numbers: they go
        // under the surface there too.
        let over = fits && w as f64 * t.css_per_px >= NARROW_CSS;
        let line_h = t.px(16.0);
        let whole = root.clone();
        let (root, names_at) = if over {
            (root.clone(), h as f64 - t.px(18.0))
        } else {
            let text_h = line_h * lines.len() as f64 + t.px(6.0);
            let (upper, _) = root.split_vertically(h.saturating_sub(text_h.ceil() as u32));
            (upper, h as f64 - text_h + t.px(2.0))
        };
        let (z0, z1) = padded(extent(self.z.iter().copied()).unwrap_or((-1.0, 1.0)), 0.02);
        let (x0, x1) = (self.x[0], self.x[nx - 1]);
        let (t0, t1) = (self.t[0], self.t[nt - 1]);
        let (title_px, title, titled) = title_lines(&root, &self.title, t, t.px(10.0))?;
        let mut chart = ChartBuilder::on(&titled)
            .margin(t.px_u32(10.0))
            .caption(&title, (FONT, title_px))
            .build_cartesian_3d(x0..x1, z0..z1, t0..t1)
            .map_err(err)?;
        chart.with_projection(|mut pb| {
            pb.yaw = self.azimuth;
            pb.pitch = self.elevation;
            pb.scale = 0.82;
            pb.into_matrix()
        });
        chart
            .configure_axes()
            .x_labels(t.x_labels)
            .y_labels(t.y_labels)
            .z_labels(t.x_labels)
            .label_style(font(t, 11.0))
            .x_formatter(&|v| tick(*v))
            .y_formatter(&|v| tick(*v))
            .z_formatter(&|v| tick(*v))
            .light_grid_style(RGBColor(230, 234, 238))
            .max_light_lines(3)
            .draw()
            .map_err(err)?;
        // Quads drawn back to front as plotters emits them; each takes the
        // colour of its mean height.
        let span = (z1 - z0).max(f64::MIN_POSITIVE);
        let mut quads = Vec::with_capacity((nx - 1) * (nt - 1));
        for j in 0..nt - 1 {
            for i in 0..nx - 1 {
                let z = |jj: usize, ii: usize| self.z[jj * nx + ii];
                let corners = [
                    (self.x[i], z(j, i), self.t[j]),
                    (self.x[i + 1], z(j, i + 1), self.t[j]),
                    (self.x[i + 1], z(j + 1, i + 1), self.t[j + 1]),
                    (self.x[i], z(j + 1, i), self.t[j + 1]),
                ];
                let mean = corners.iter().map(|c| c.1).sum::<f64>() / 4.0;
                let colour = self.colours.colour((mean - z0) / span);
                quads.push(Polygon::new(corners.to_vec(), colour.filled()));
            }
        }
        chart.draw_series(quads).map_err(err)?;
        for (k, line) in lines.iter().enumerate() {
            let y = names_at + k as f64 * line_h;
            whole
                .draw(&Text::new(line.as_str(), (inset as i32, y as i32), &note))
                .map_err(err)?;
        }
        whole.present().map_err(err)
    }
}

/// Top view of the arm at one instant: the rigid line at θ and the bent arm.
pub fn draw_arm(
    canvas: &HtmlCanvasElement,
    t: &ChartText,
    x: &[f64],
    total: &[f64],
    theta: f64,
    time: f64,
    deflection_scale: f64,
) -> Result<(), String> {
    let root = area(canvas)?;
    root.fill(&WHITE).map_err(err)?;
    let length = x.last().copied().unwrap_or(1.0).max(1e-9);
    let r = length * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .margin(t.px_u32(10.0))
        .caption(format!("Top view at t = {time:.3} s"), font(t, TITLE))
        .x_label_area_size(t.px_u32(30.0))
        .y_label_area_size(t.px_u32(50.0))
        .build_cartesian_2d(-r * 0.3..r, -r * 0.65..r * 0.65)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("X₀ (m)")
        .y_desc("Y₀ (m)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .x_labels(t.x_labels)
        .y_labels(t.y_labels)
        .label_style(font(t, 11.0))
        .axis_desc_style(font(t, 11.0))
        .light_line_style(RGBColor(240, 243, 246))
        .draw()
        .map_err(err)?;
    let (c, s) = (theta.cos(), theta.sin());
    // The moving frame rotates with θ; the elastic part w = y − xθ is drawn
    // perpendicular to the rigid line, magnified by `deflection_scale`.
    let rigid = vec![(0.0, 0.0), (length * c, length * s)];
    let bent: Vec<(f64, f64)> = x
        .iter()
        .zip(total)
        .map(|(&xi, &yi)| {
            let w = (yi - xi * theta) * deflection_scale;
            (xi * c - w * s, xi * s + w * c)
        })
        .collect();
    chart
        .draw_series(DashedLineSeries::new(
            rigid,
            6,
            4,
            RGBColor(120, 130, 140).stroke_width(2),
        ))
        .map_err(err)?
        .label("rigid line at θ")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RGBColor(120, 130, 140)));
    let tip = *bent.last().unwrap_or(&(0.0, 0.0));
    chart
        .draw_series(LineSeries::new(bent, PALETTE[0].stroke_width(4)))
        .map_err(err)?
        .label(if deflection_scale == 1.0 {
            "arm".to_string()
        } else {
            format!("arm (deflection ×{deflection_scale:.0})")
        })
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], PALETTE[0].stroke_width(3)));
    chart
        .draw_series([
            Circle::new((0.0, 0.0), 8, PALETTE[4].filled()),
            Circle::new(tip, 6, PALETTE[1].filled()),
        ])
        .map_err(err)?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .label_font(font(t, 12.0))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
