//! The page's colours: light or dark. The browser's `prefers-color-scheme`
//! decides unless the link forces one (`theme=dark`, `theme=light`;
//! `theme=projector` is light, with large type and thick chart lines).
//!
//! The choice is one class on the root element, `theme-dark`, which
//! www/style.css turns into the dark palette; the canvas charts draw in
//! the colours of that same palette, reading its `--chart-*` custom
//! properties at every draw ([`chart`]), so each colour is written once, in
//! style.css. When the browser's scheme changes while the page is open the
//! class follows and every chart (each reads [`chart`] in its drawing
//! piece, which tracks the scheme) is drawn again.

use std::cell::Cell;

use leptos::prelude::*;
use plotters::style::RGBColor;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::page::frame::Theme;
use crate::page::view::hex_colour;

/// The root element's class of the dark theme (www/style.css).
const DARK_CLASS: &str = "theme-dark";

thread_local! {
    /// Whether the page is dark now; set once by [`start`].
    static DARK: Cell<Option<RwSignal<bool>>> = const { Cell::new(None) };
}

/// Applies the link's theme (`None`: the browser's scheme, followed as it
/// changes). Call once, before the charts draw.
pub fn start(forced: Option<Theme>) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let Some(document) = window.document() else {
        return;
    };
    let media = window
        .match_media("(prefers-color-scheme: dark)")
        .ok()
        .flatten();
    let dark = match forced {
        Some(t) => t == Theme::Dark,
        None => media.as_ref().is_some_and(|m| m.matches()),
    };
    let signal = RwSignal::new(dark);
    DARK.with(|d| d.set(Some(signal)));
    if forced == Some(Theme::Projector)
        && let Some(body) = document.body()
    {
        let _ = body.class_list().add_1("projector");
    }
    let root = document.document_element();
    let mark = move |dark: bool| {
        if let Some(root) = &root {
            let _ = root.class_list().toggle_with_force(DARK_CLASS, dark);
        }
    };
    mark(dark);
    if forced.is_none()
        && let Some(media) = media
    {
        let query = media.clone();
        let on_change = Closure::<dyn FnMut()>::new(move || {
            let dark = query.matches();
            mark(dark);
            signal.set(dark);
        });
        let _ =
            media.add_event_listener_with_callback("change", on_change.as_ref().unchecked_ref());
        // The listener lives as long as the page.
        on_change.forget();
    }
}

/// The colours (and line width) a chart is drawn in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartColours {
    pub background: RGBColor,
    /// Titles, axes, tick labels.
    pub ink: RGBColor,
    /// Secondary text: marker labels, "No data yet".
    pub muted: RGBColor,
    /// The light grid lines and the bold ones.
    pub grid: RGBColor,
    pub grid_bold: RGBColor,
    /// Dashed vertical markers (analytic modes, the data split).
    pub marker: RGBColor,
    /// The ± confidence band.
    pub band: RGBColor,
    pub legend_line: RGBColor,
    /// The palette's blue on this ground: the Okabe–Ito blue on a light
    /// chart, a lighter blue on a dark one (the Okabe–Ito blue has 3.4:1
    /// contrast there, under the 4.5:1 kept for the first line of a chart).
    pub blue: RGBColor,
    /// Data lines' width in canvas pixels (the projector's are thicker).
    pub line: u32,
}

/// The light theme's chart colours, also used where a property is unreadable.
const LIGHT: ChartColours = ChartColours {
    background: RGBColor(255, 255, 255),
    ink: RGBColor(27, 38, 49),
    muted: RGBColor(86, 100, 111),
    grid: RGBColor(236, 240, 243),
    grid_bold: RGBColor(195, 204, 211),
    marker: RGBColor(120, 130, 140),
    band: RGBColor(213, 94, 0),
    legend_line: RGBColor(200, 200, 200),
    // The Okabe–Ito blue, `plot::PALETTE[0]`.
    blue: RGBColor(0, 114, 178),
    line: 1,
};

/// The chart colours of the page now, read from style.css's `--chart-*`
/// properties on the body (where `theme=projector` sets its own). Tracks
/// the scheme: a drawing piece that calls it is run again when it changes.
pub fn chart() -> ChartColours {
    if let Some(dark) = DARK.with(Cell::get) {
        dark.track();
    }
    let style = web_sys::window().and_then(|w| {
        let body = w.document()?.body()?;
        w.get_computed_style(&body).ok().flatten()
    });
    let Some(style) = style else {
        return LIGHT;
    };
    let read = |name: &str| style.get_property_value(name).unwrap_or_default();
    let colour = |name: &str, fallback: RGBColor| {
        hex_colour(&read(name)).map_or(fallback, |(r, g, b)| RGBColor(r, g, b))
    };
    ChartColours {
        background: colour("--chart-bg", LIGHT.background),
        ink: colour("--chart-ink", LIGHT.ink),
        muted: colour("--chart-muted", LIGHT.muted),
        grid: colour("--chart-grid", LIGHT.grid),
        grid_bold: colour("--chart-grid-bold", LIGHT.grid_bold),
        marker: colour("--chart-marker", LIGHT.marker),
        band: colour("--chart-band", LIGHT.band),
        legend_line: colour("--chart-legend-line", LIGHT.legend_line),
        blue: colour("--chart-blue", LIGHT.blue),
        line: read("--chart-line")
            .trim()
            .parse::<u32>()
            .ok()
            .filter(|w| (1..=8).contains(w))
            .unwrap_or(LIGHT.line),
    }
}
