//! Charts drawn with plotters on a `<canvas>`: line plots (time responses,
//! spectra, SSE curves), stem plots with confidence bands (correlation tests)
//! and the 3D surface of y(x, t). Pure drawing: the panels prepare the data.
//!
//! Colours are the Okabe–Ito palette, distinguishable with the common forms
//! of colour blindness, on the ground, ink and grid of the page's theme
//! (`ui::theme::chart`, light or dark).
//!
//! Every draw takes a [`ChartSize`] (`page::chart_size`): the canvas's size
//! and the scale of its fonts, margins and label areas for the CSS width the
//! chart is shown at ([`fit`] measures it and sizes the canvas), so a chart
//! on a phone's column has the same text on the screen as on a desktop.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas_backend::PageCanvas;
use super::theme;
use crate::engine::signal::stats::decimate_polyline;
use crate::page::chart_figures::{LineFigures, Series, describe_lines};
use crate::page::chart_size::{ChartSize, PLOT_MARGIN_X, SMALLEST_TEXT};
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

/// The palette on the theme's ground (`ui::theme` knows no palette).
impl theme::ChartColours {
    /// A data line's colour on this ground: the palette's black becomes the
    /// ink (white on a dark chart) and its blue the theme's [`blue`](Self::blue);
    /// the other Okabe–Ito colours stand out on both grounds and are kept.
    pub fn line_colour(&self, c: RGBColor) -> RGBColor {
        if c == BLACK {
            self.ink
        } else if c == PALETTE[0] {
            self.blue
        } else {
            c
        }
    }
}

pub(super) const FONT: &str = "sans-serif";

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
    /// No numbers under the x axis: its markers name every x that means
    /// something (the horizons of "Error against horizon", whose log10
    /// positions would read as horizons).
    pub x_numbers_hidden: bool,
    /// Figures for the chart's text alternative that its lines do not
    /// name (a spectrum's peaks, a prediction's fit), one sentence each.
    pub notes: Vec<String>,
    /// Shaded x intervals `(from, to)` behind the lines (where the
    /// coherence is low), named in the legend by `shaded_label`.
    pub shaded: Vec<(f64, f64)>,
    pub shaded_label: String,
}

pub(super) type Area = DrawingArea<PageCanvas, Shift>;

/// The sizes to draw `canvas` with at its CSS width (`css_width`, from
/// `chart::CssWidth`: never read from the element, which would force a
/// layout) and the screen's pixel ratio, its nominal canvas being `width` ×
/// `height`; the canvas is resized to them (which clears it: a draw
/// follows). A canvas not laid out (width 0) keeps its nominal size.
pub fn fit(canvas: &HtmlCanvasElement, css_width: f64, width: u32, height: u32) -> ChartSize {
    let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    let t = ChartSize::at(width, height, css_width, dpr);
    if canvas.width() != t.width {
        canvas.set_width(t.width);
    }
    if canvas.height() != t.height {
        canvas.set_height(t.height);
    }
    t
}

/// A font of `design` px (at least [`SMALLEST_TEXT`]) scaled as `t` draws.
pub(super) fn font(t: &ChartSize, design: f64) -> (&'static str, f64) {
    debug_assert!(
        design >= SMALLEST_TEXT,
        "a chart text under the smallest size"
    );
    (FONT, t.px(design))
}

/// The drawing area of a canvas, sized from its width/height attributes.
pub(super) fn area(canvas: &HtmlCanvasElement) -> Result<Area, String> {
    let backend =
        PageCanvas::new(canvas).ok_or_else(|| "the canvas has no 2D context".to_string())?;
    Ok(backend.into_drawing_area())
}

/// Where a legend stands in its plot area.
#[derive(Clone, Copy)]
pub(super) enum Corner {
    UpperRight,
    LowerLeft,
    LowerRight,
}

/// The legend box of a plot area: each entry's mark (a stroke from `from`
/// to `to` px right of the entry's left edge) and label, in `corner`, laid
/// out as plotters' series labels are (a 30 px mark column, 10 px margins,
/// lines 1.25 font sizes apart), on white, with a grey border if `border`.
/// Drawn here because plotters measures each series label with a `<span>`
/// added to the page and read back (`FontDesc::box_size`), three times a
/// label: a forced layout of the whole page each time, most of a chart's
/// draw when the page has just changed (docs/performance.md). The canvas
/// measures the text instead (`PageCanvas::estimate_text_size`).
pub(super) fn draw_legend(
    area: &Area,
    entries: &[(&str, ShapeStyle, i32, i32)],
    corner: Corner,
    border: bool,
    t: &ChartSize,
) -> Result<(), String> {
    const MARK: i32 = 30;
    const MARGIN: i32 = 10;
    if entries.is_empty() {
        return Ok(());
    }
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let colours = theme::chart();
    let (family, size) = font(t, 12.0);
    let style: TextStyle = (family, size).into_font().color(&colours.ink);
    let step = size * 1.25;
    let mut boxes = Vec::with_capacity(entries.len());
    let (mut w, mut h) = (0, 0);
    for (i, (label, ..)) in entries.iter().enumerate() {
        let (dx, dy) = area.estimate_text_size(label, &style).map_err(err)?;
        let y = (i as f64 * step).round() as i32;
        w = w.max(dx as i32);
        h = h.max(y + dy as i32);
        boxes.push((y, dy as i32));
    }
    let (w, h) = (w + MARK + 2 * MARGIN, h + 2 * MARGIN);
    let (area_w, area_h) = area.dim_in_pixel();
    let (x, y) = match corner {
        Corner::UpperRight => (area_w as i32 - w - 5, 5),
        Corner::LowerLeft => (5, area_h as i32 - h - 5),
        Corner::LowerRight => (area_w as i32 - w - 5, area_h as i32 - h - 5),
    };
    let frame = [(x, y), (x + w, y + h)];
    area.draw(&Rectangle::new(
        frame,
        colours.background.mix(0.85).filled(),
    ))
    .map_err(err)?;
    if border {
        area.draw(&Rectangle::new(frame, colours.legend_line))
            .map_err(err)?;
    }
    for ((label, mark, from, to), (dy, text_h)) in entries.iter().zip(boxes) {
        let top = y + MARGIN + dy;
        area.draw(&Text::new(*label, (x + MARGIN + MARK, top), style.clone()))
            .map_err(err)?;
        let mid = top + text_h / 2;
        area.draw(&PathElement::new(
            vec![(x + MARGIN + from, mid), (x + MARGIN + to, mid)],
            *mark,
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Design size of a chart's title, px.
pub(super) const TITLE: f64 = 15.0;

/// Under this CSS width a 3D chart's axis names go under the surface.
pub(super) const NARROW_CSS: f64 = 480.0;

/// A title in `root`'s width less `margin` pixels each side: one line at
/// its design size when it fits, else smaller (down to the smallest text
/// size), else broken at spaces into lines of that size. Returns the font
/// size in canvas pixels and the lines; every line but the last is drawn
/// here, above the returned area (the last is the chart's caption, where
/// plotters puts a one-line title).
pub(super) fn title_lines(
    root: &Area,
    title: &str,
    t: &ChartSize,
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
        area = area
            .titled(line, (FONT, px).into_font().color(&theme::chart().ink))
            .map_err(err)?;
    }
    Ok((px, last, area))
}

pub(super) fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

pub(super) fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// Widens a degenerate or tight range so the chart has room.
pub(super) fn padded((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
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
    /// The chart's text alternative (`page::chart_figures`): its title,
    /// ranges, each line's extremes, markers, band and notes.
    pub fn text_alternative(&self) -> String {
        describe_lines(&LineFigures {
            title: &self.title,
            x_label: &self.x_label,
            y_label: &self.y_label,
            series: self
                .lines
                .iter()
                .chain(&self.dots)
                .map(|l| Series {
                    label: &l.label,
                    points: &l.points,
                })
                .collect(),
            markers: &self.markers,
            band: self.band,
            notes: &self.notes,
        })
    }

    /// Draws the chart into `canvas` with the sizes `t`; an empty plot
    /// says "No data yet".
    pub fn draw(&self, canvas: &HtmlCanvasElement, t: &ChartSize) -> Result<(), String> {
        let colours = theme::chart();
        let root = area(canvas)?;
        root.fill(&colours.background).map_err(err)?;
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
                font(t, 16.0).into_font().color(&colours.muted),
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
            .caption(&title, (FONT, title_px).into_font().color(&colours.ink))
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
            .x_labels(if self.x_numbers_hidden { 0 } else { t.x_labels })
            .y_labels(t.y_labels)
            .label_style(font(t, 12.0).into_font().color(&colours.ink))
            .axis_desc_style(font(t, 13.0).into_font().color(&colours.ink))
            .axis_style(colours.ink)
            .bold_line_style(colours.grid_bold)
            .light_line_style(colours.grid)
            .draw()
            .map_err(err)?;
        let shade = RGBColor(255, 214, 153).mix(0.45);
        if !self.shaded.is_empty() {
            chart
                .draw_series(
                    self.shaded
                        .iter()
                        .filter(|(a, b)| *b >= x0 && *a <= x1)
                        .map(|&(a, b)| {
                            Rectangle::new([(a.max(x0), y0), (b.min(x1), y1)], shade.filled())
                        }),
                )
                .map_err(err)?;
        }
        if let Some(b) = self.band {
            for level in [b, -b] {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x0, level), (x1, level)],
                        6,
                        4,
                        colours.band.stroke_width(colours.line),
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
                    colours.marker.stroke_width(1),
                ))
                .map_err(err)?;
            // A label in the right fifth of the plot ends at its line, so
            // it is not cut off at the edge.
            let style = font(t, 11.0).into_font().color(&colours.muted);
            let style = if *x > x0 + 0.8 * (x1 - x0) {
                style.pos(Pos::new(HPos::Right, VPos::Top))
            } else {
                style
            };
            chart
                .draw_series(std::iter::once(Text::new(label.clone(), (*x, y1), style)))
                .map_err(err)?;
        }
        // The legend's entries: label, colour, and where its mark runs
        // (from, to: px right of the entry's left edge).
        let mut legend: Vec<(&str, ShapeStyle, i32, i32)> = Vec::new();
        if !self.shaded.is_empty() && !self.shaded_label.is_empty() {
            legend.push((&self.shaded_label, shade.stroke_width(10), 0, 18));
        }
        // A joined line is drawn decimated to the plot's pixel columns (at
        // most four points per column: first, min, max, last), so a long
        // record costs what a short one does and looks the same.
        let columns = (canvas.width() as usize)
            .saturating_sub(t.px_u32(PLOT_MARGIN_X) as usize)
            .max(1);
        let mut decimated = Vec::new();
        for line in &self.lines {
            let color = colours.line_colour(line.color);
            let mut pts: Vec<(f64, f64)> = line
                .points
                .iter()
                .filter_map(|&(x, y)| transform(y).map(|y| (x, y)))
                .collect();
            if !line.stems {
                decimate_polyline(&pts, (x0, x1), columns, &mut decimated);
                std::mem::swap(&mut pts, &mut decimated);
            }
            if line.stems {
                chart
                    .draw_series(pts.iter().map(|&(x, y)| {
                        PathElement::new(
                            vec![(x, 0.0), (x, y)],
                            color.stroke_width(colours.line + 1),
                        )
                    }))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(colours.line)))
                    .map_err(err)?;
            }
            if !line.label.is_empty() {
                legend.push((&line.label, color.stroke_width(2), 0, 18));
            }
        }
        for dots in &self.dots {
            let color = colours.line_colour(dots.color);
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
            chart
                .draw_series(
                    strokes.map(|s| PathElement::new(s, color.stroke_width(colours.line + 1))),
                )
                .map_err(err)?;
            if !dots.label.is_empty() {
                legend.push((&dots.label, color.stroke_width(2), 4, 14));
            }
        }
        let corner = if self.legend_lower_left {
            Corner::LowerLeft
        } else {
            Corner::UpperRight
        };
        draw_legend(
            &chart.plotting_area().strip_coord_spec(),
            &legend,
            corner,
            true,
            t,
        )?;
        root.present().map_err(err)?;
        Ok(())
    }
}
