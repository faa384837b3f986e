//! The Results section's views of the arm in space: the 3D surface of its
//! displacement over position and time ([`SurfacePlot`], coloured by a
//! [`ColourMap`]) and its top view at one instant ([`draw_arm`]), drawn
//! with plotters on the page's canvas backend with the sizes `plot::fit`
//! gives for the canvas's CSS width (`page::chart_size`), in the theme's
//! colours (`ui::theme::chart`).

use plotters::prelude::*;

use super::plot::{
    Corner, FONT, NARROW_CSS, PALETTE, TITLE, area, draw_legend, err, extent, font, padded, tick,
    title_lines,
};
use super::theme;
use crate::page::chart_figures::number;
use crate::page::chart_size::ChartSize;
use crate::page::view::ColourMap;
use web_sys::HtmlCanvasElement;

/// Colour steps of the surface's map: neighbouring quads of one step share
/// a colour, so the backend fills them as one path (`canvas_backend`);
/// 64 steps of a perceptual map show no banding at a quad's size.
const COLOUR_LEVELS: f64 = 64.0;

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

    pub fn draw(&self, canvas: &HtmlCanvasElement, t: &ChartSize) -> Result<(), String> {
        let colours = theme::chart();
        let root = area(canvas)?;
        root.fill(&colours.background).map_err(err)?;
        let (nx, nt) = (self.x.len(), self.t.len());
        if nx < 2 || nt < 2 || self.z.len() != nx * nt {
            root.draw(&Text::new(
                "No data yet",
                (t.px(20.0) as i32, t.px(30.0) as i32),
                font(t, 16.0).into_font().color(&colours.muted),
            ))
            .map_err(err)?;
            return root.present().map_err(err);
        }
        // The axes' names on one line as designed, over the bottom margin;
        // where that line is wider than the canvas (a phone), one name a
        // line under the surface, which is drawn above them.
        let note = font(t, 12.0).into_font().color(&colours.ink);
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
            .caption(&title, (FONT, title_px).into_font().color(&colours.ink))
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
            .label_style(font(t, 11.0).into_font().color(&colours.ink))
            .bold_grid_style(colours.grid_bold)
            .x_formatter(&|v| tick(*v))
            .y_formatter(&|v| tick(*v))
            .z_formatter(&|v| tick(*v))
            .light_grid_style(colours.grid)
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
                let level = ((mean - z0) / span * COLOUR_LEVELS).round() / COLOUR_LEVELS;
                let colour = self.colours.colour(level);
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

/// The top view's text alternative: the instant, the hub angle and where
/// the tip is (its elastic deflection from the rigid line included).
pub fn arm_text_alternative(x: &[f64], total: &[f64], theta: f64, time: f64) -> String {
    let (Some(&length), Some(&tip)) = (x.last(), total.last()) else {
        return format!("Top view at t = {} s. No data yet.", number(time));
    };
    format!(
        "Top view at t = {} s. Hub angle {} rad; the tip is {} m from the rigid line at θ.",
        number(time),
        number(theta),
        number(tip - length * theta)
    )
}

/// Top view of the arm at one instant: the rigid line at θ and the bent arm.
pub fn draw_arm(
    canvas: &HtmlCanvasElement,
    t: &ChartSize,
    x: &[f64],
    total: &[f64],
    theta: f64,
    time: f64,
    deflection_scale: f64,
) -> Result<(), String> {
    let colours = theme::chart();
    let root = area(canvas)?;
    root.fill(&colours.background).map_err(err)?;
    let length = x.last().copied().unwrap_or(1.0).max(1e-9);
    let r = length * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .margin(t.px_u32(10.0))
        .caption(
            format!("Top view at t = {time:.3} s"),
            font(t, TITLE).into_font().color(&colours.ink),
        )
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
        .label_style(font(t, 11.0).into_font().color(&colours.ink))
        .axis_desc_style(font(t, 11.0).into_font().color(&colours.ink))
        .axis_style(colours.ink)
        .bold_line_style(colours.grid_bold)
        .light_line_style(colours.grid)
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
            colours.marker.stroke_width(2),
        ))
        .map_err(err)?;
    let tip = *bent.last().unwrap_or(&(0.0, 0.0));
    let arm_colour = colours.line_colour(PALETTE[0]);
    chart
        .draw_series(LineSeries::new(bent, arm_colour.stroke_width(4)))
        .map_err(err)?;
    chart
        .draw_series([
            Circle::new((0.0, 0.0), 8, PALETTE[4].filled()),
            Circle::new(tip, 6, PALETTE[1].filled()),
        ])
        .map_err(err)?;
    let arm = if deflection_scale == 1.0 {
        "arm".to_string()
    } else {
        format!("arm (deflection ×{deflection_scale:.0})")
    };
    let legend = [
        ("rigid line at θ", colours.marker.stroke_width(1), 0, 18),
        (arm.as_str(), arm_colour.stroke_width(3), 0, 18),
    ];
    let area = chart.plotting_area().strip_coord_spec();
    draw_legend(&area, &legend, Corner::LowerRight, false, t)?;
    root.present().map_err(err)
}
