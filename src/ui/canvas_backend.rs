//! The plotters backend of the page's charts: plotters-canvas's
//! `CanvasBackend` for every drawing call, with text measured without
//! touching the page's layout.
//!
//! plotters measures text on the web (axis labels, tick labels, titles) by
//! appending a `<span>` to the page and reading its `offsetHeight` and
//! `offsetWidth`: a forced layout of the whole document per label, some 60
//! per redraw of the Simulation section's two charts. In live mode that was
//! the largest share of an update after the storage writes. Here both come
//! from the canvas's `measureText`, which needs no layout: the advance width
//! and the font's ascent plus descent (the height of a line of the span
//! when the font has no line gap, as DejaVu Sans, the usual sans-serif of
//! Linux; otherwise a pixel or two less), rounded as the span's were.
//!
//! Filled polygons (the 3D surface's quads, some thousand a draw) are
//! batched: consecutive polygons of one colour become one path filled
//! once, and the fill colour is set only when it changes. Each colour
//! change was a string formatted in wasm, decoded in JavaScript and parsed
//! by the canvas, and each fill a rasterisation pass; in drawing order,
//! so the painter's order of the quads is kept. Any other drawing call,
//! and `present`, fills what is pending first.

use plotters::prelude::DrawingBackend;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

type Error = DrawingErrorKind<<CanvasBackend as DrawingBackend>::ErrorType>;

/// A canvas to draw a chart on (see the module docs).
pub struct PageCanvas {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
    /// The colour of the open path of polygons not filled yet, if any.
    pending: Option<BackendColor>,
    /// The context's fill colour as last set here (`None` once another
    /// call may have changed it).
    fill: Option<BackendColor>,
}

impl PageCanvas {
    /// The backend of `canvas`, or `None` when it has no 2D context.
    pub fn new(canvas: &HtmlCanvasElement) -> Option<PageCanvas> {
        let context = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        Some(PageCanvas {
            inner: CanvasBackend::with_canvas_object(canvas.clone())?,
            context,
            pending: None,
            fill: None,
        })
    }

    /// Fills the pending polygons, before any other drawing.
    fn flush(&mut self) {
        if self.pending.take().is_some() {
            self.context.fill();
        }
    }

    /// Flushes and forgets the fill colour: for a call of the inner
    /// backend, which sets its own.
    fn before_inner(&mut self) {
        self.flush();
        self.fill = None;
    }
}

fn same(a: BackendColor, b: BackendColor) -> bool {
    a.rgb == b.rgb && a.alpha == b.alpha
}

impl Drop for PageCanvas {
    fn drop(&mut self) {
        self.flush();
    }
}

impl DrawingBackend for PageCanvas {
    type ErrorType = <CanvasBackend as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), Error> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Error> {
        self.flush();
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Error> {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let mut vert = vert.into_iter();
        let Some(start) = vert.next() else {
            return Ok(());
        };
        if !self.pending.is_some_and(|p| same(p, colour)) {
            self.flush();
            if !self.fill.is_some_and(|f| same(f, colour)) {
                let (r, g, b) = colour.rgb;
                self.context
                    .set_fill_style_str(&format!("rgba({r},{g},{b},{})", colour.alpha));
                self.fill = Some(colour);
            }
            self.context.begin_path();
            self.pending = Some(colour);
        }
        self.context.move_to(f64::from(start.0), f64::from(start.1));
        for p in vert {
            self.context.line_to(f64::from(p.0), f64::from(p.1));
        }
        self.context.close_path();
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Error> {
        self.before_inner();
        self.inner.draw_text(text, style, pos)
    }

    /// As plotters' own estimate (the unrotated box), without a layout.
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), Error> {
        // The font string draw_text sets (plotters-canvas).
        self.context.set_font(&format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str()
        ));
        let Ok(m) = self.context.measure_text(text) else {
            return Ok((0, 0));
        };
        let height = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
        Ok((m.width().round() as u32, height.round() as u32))
    }
}
