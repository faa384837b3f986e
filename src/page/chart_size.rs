//! How large a chart's text, margins and tick counts are at the size the
//! page shows the chart (issue 26, "a phone is a course device too").
//!
//! Every chart was designed on its nominal canvas (900 × 300 pixels for a
//! time plot) shown one to one: 12 px tick labels, 13 px axis names, 15 px
//! titles, 11 px marker labels. The canvas is stretched to its column's CSS
//! width, so at 390 px of screen a 900-pixel canvas shows at about 330 CSS
//! px and its 12-pixel labels at 4.4 CSS px. [`ChartSize::at`] takes the
//! chart's CSS width and the device pixel ratio and returns what to draw
//! with:
//!
//! - the canvas's own size: as wide as the device's pixels under it (never
//!   less than the nominal width, at most twice it, so a draw's cost is
//!   bounded), and tall enough for the text: never under
//!   [`MIN_CSS_HEIGHT`] CSS px (or the nominal height when that is less);
//! - one `scale`, canvas pixels per design pixel, applied to every font
//!   size, margin and label area: `max(1, canvas px per CSS px)`, so a
//!   design size is at least that many CSS px on the screen and a chart
//!   shown at or above its nominal width looks as designed;
//! - tick counts for the plot area's CSS size, so labels keep their
//!   spacing on a narrow chart.
//!
//! Pure arithmetic, tested natively; `ui::plot` draws with it and the
//! chart component shows [`ChartSize::smallest_text_css`] as the canvas's
//! `data-text-px` (what the phone-width browser test reads).

/// The smallest design size of any chart text (marker labels, the 3D
/// axes' numbers), px: no chart draws text smaller than this at scale 1.
pub const SMALLEST_TEXT: f64 = 11.0;

/// The shortest a chart is drawn, CSS px (when its nominal height is
/// more): room for a title, the tick labels and a readable plot at phone
/// width.
pub const MIN_CSS_HEIGHT: f64 = 200.0;

/// The canvas is at most this many times its nominal width (a 3x phone
/// screen under a wide chart would otherwise triple the pixels to fill).
pub const MAX_WIDTH_FACTOR: f64 = 2.0;

/// Design pixels of a line plot's width outside its plot area: the y label
/// area (68), the left margin (8) and the right margin (16).
pub const PLOT_MARGIN_X: f64 = 92.0;

/// Design pixels of a line plot's height outside its plot area: the title
/// line (about 26), two margins (16) and the x label area (38).
pub const PLOT_MARGIN_Y: f64 = 80.0;

/// CSS px between two tick labels along x (a label is up to 6 characters,
/// some 40 px at 12 px, and mostly 1 to 4) and along y (a 12-px line of
/// text and a gap: the design's ten labels on a time plot's 220-pixel
/// plot area).
const X_TICK_SPACING: f64 = 50.0;
const Y_TICK_SPACING: f64 = 22.0;

/// Plotters' default number of labels per axis: what a chart at its
/// nominal size or wider shows.
const MAX_TICKS: usize = 10;
const MIN_TICKS: usize = 2;

/// The sizes one draw of a chart uses (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartSize {
    /// The canvas's width and height to draw at, canvas pixels.
    pub width: u32,
    pub height: u32,
    /// Canvas pixels per design pixel (fonts, margins, label areas).
    pub scale: f64,
    /// CSS px per canvas pixel: what a canvas pixel measures on the screen.
    pub css_per_px: f64,
    /// The most labels along x and y (plotters picks round values up to it).
    pub x_labels: usize,
    pub y_labels: usize,
}

impl ChartSize {
    /// The chart as designed: its nominal canvas shown one to one (also
    /// what a chart not laid out yet, of no CSS width, is drawn with).
    pub fn nominal(width: u32, height: u32) -> ChartSize {
        ChartSize {
            width: width.max(1),
            height: height.max(1),
            scale: 1.0,
            css_per_px: 1.0,
            x_labels: MAX_TICKS,
            y_labels: MAX_TICKS,
        }
    }

    /// The sizes for a chart of nominal canvas `width` × `height` shown
    /// `css_width` CSS px wide on a screen of `device_pixel_ratio`.
    pub fn at(width: u32, height: u32, css_width: f64, device_pixel_ratio: f64) -> ChartSize {
        if !(css_width.is_finite() && css_width >= 1.0) {
            return ChartSize::nominal(width, height);
        }
        let (nw, nh) = (width.max(1) as f64, height.max(1) as f64);
        let dpr = if device_pixel_ratio.is_finite() && device_pixel_ratio > 0.0 {
            device_pixel_ratio
        } else {
            1.0
        };
        let px_width = (css_width * dpr).round().clamp(nw, nw * MAX_WIDTH_FACTOR);
        let px_per_css = px_width / css_width;
        let css_height = (nh * css_width / nw).max(MIN_CSS_HEIGHT.min(nh));
        let scale = px_per_css.max(1.0);
        // The plot area in CSS px: the design margins scaled as drawn.
        let margin_css = scale / px_per_css;
        let plot_w = css_width - PLOT_MARGIN_X * margin_css;
        let plot_h = css_height - PLOT_MARGIN_Y * margin_css;
        let ticks = |length: f64, spacing: f64| {
            ((length / spacing).floor().max(0.0) as usize).clamp(MIN_TICKS, MAX_TICKS)
        };
        ChartSize {
            width: px_width as u32,
            height: (css_height * px_per_css).round().max(1.0) as u32,
            scale,
            css_per_px: 1.0 / px_per_css,
            x_labels: ticks(plot_w, X_TICK_SPACING),
            y_labels: ticks(plot_h, Y_TICK_SPACING),
        }
    }

    /// A design size (a font, a margin) in canvas pixels.
    pub fn px(&self, design: f64) -> f64 {
        design * self.scale
    }

    /// A design size in whole canvas pixels (margins, label areas), at
    /// least the design size scaled.
    pub fn px_u32(&self, design: f64) -> u32 {
        self.px(design).ceil() as u32
    }

    /// A design size as it measures on the screen, CSS px.
    pub fn css(&self, design: f64) -> f64 {
        self.px(design) * self.css_per_px
    }

    /// The smallest text the chart draws, CSS px.
    pub fn smallest_text_css(&self) -> f64 {
        self.css(SMALLEST_TEXT)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A time plot's canvas in a phone's column (390 px screen, about 330
    /// CSS px of chart): every text at least 11 CSS px, the chart at least
    /// 200 CSS px tall, fewer ticks than on a desktop.
    #[test]
    fn phone_width_text_is_at_least_eleven_css_px() {
        for dpr in [1.0, 2.0, 3.0] {
            let t = ChartSize::at(900, 300, 330.0, dpr);
            assert!(t.smallest_text_css() >= 11.0 - 1e-9, "{t:?}");
            let css_h = t.height as f64 * t.css_per_px;
            assert!((css_h - 200.0).abs() < 1.0, "{css_h}");
            assert!(t.x_labels < MAX_TICKS && t.x_labels >= MIN_TICKS, "{t:?}");
            // The canvas never has fewer pixels than the screen under it.
            assert!(t.width as f64 >= 330.0 * dpr || t.width == 1800, "{t:?}");
        }
    }

    /// Shown at its nominal width (or wider, at 1x) a chart is drawn as
    /// designed: the nominal canvas, scale 1, the default ten ticks.
    #[test]
    fn at_nominal_width_the_design_is_kept() {
        assert_eq!(
            ChartSize::at(900, 300, 900.0, 1.0),
            ChartSize::nominal(900, 300)
        );
        let wide = ChartSize::at(900, 300, 1000.0, 1.0);
        assert_eq!((wide.width, wide.height, wide.scale), (1000, 333, 1.0));
        assert_eq!(wide.x_labels, MAX_TICKS);
    }

    /// A desktop column narrower than the canvas (Results' two columns):
    /// the same aspect, text at its design size in CSS px.
    #[test]
    fn desktop_half_column_keeps_the_aspect_and_design_sizes() {
        let t = ChartSize::at(900, 300, 584.0, 1.0);
        assert_eq!((t.width, t.height), (900, 308));
        assert!((t.css(12.0) - 12.0).abs() < 1e-9);
        let t2 = ChartSize::at(900, 300, 584.0, 2.0);
        assert_eq!(t2.width, 1168);
        assert!((t2.css(12.0) - 12.0).abs() < 1e-9);
        assert_eq!(t.x_labels, t2.x_labels);
    }

    /// A chart not laid out (no CSS width) or given nonsense is drawn as
    /// designed; a device ratio that is not a number counts as 1.
    #[test]
    fn no_width_or_bad_ratio_falls_back() {
        for w in [0.0, -5.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                ChartSize::at(900, 520, w, 1.0),
                ChartSize::nominal(900, 520)
            );
        }
        assert_eq!(
            ChartSize::at(900, 300, 450.0, f64::NAN),
            ChartSize::at(900, 300, 450.0, 1.0)
        );
    }

    /// A short nominal chart is never made taller than designed, and the
    /// canvas's width is bounded whatever the screen.
    #[test]
    fn bounds() {
        let t = ChartSize::at(360, 150, 200.0, 1.0);
        assert!(
            (t.height as f64 * t.css_per_px - 150.0).abs() < 1.0,
            "{t:?}"
        );
        assert_eq!(ChartSize::at(900, 300, 2000.0, 4.0).width, 1800);
    }
}
