//! The chart component: a canvas with an accessible name, drawn from a
//! [`LinePlot`] whenever it changes, with zoom (drag across the plot, or the
//! range fields), reset and PNG export.
//!
//! Each draw sizes the canvas and its text for the CSS width it is shown at
//! (`plot::fit`, `page::chart_size`), and a change of that width (a phone
//! turned, a window resized) redraws it. The canvas carries what the draw
//! used for the tests: `data-text-px` (its smallest text, CSS px) and
//! `data-plot-left` / `data-plot-right` (the plot area's edges, canvas px).

use leptos::prelude::*;

use super::browser;
use super::plot::{self, LinePlot, PLOT_LEFT, PLOT_RIGHT};
use super::scheduler;
use crate::engine::core::decimal::parse_f64;
use crate::page::chart_size::ChartSize;

#[component]
pub fn Chart(
    /// Accessible name of the plot (docs/interfaces.md), e.g. "Time response".
    label: &'static str,
    /// What to draw; `None` draws an empty frame.
    #[prop(into)]
    plot: Signal<Option<LinePlot>>,
    /// File name of the PNG export, without extension.
    #[prop(into)]
    file: String,
    #[prop(default = 300)] height: u32,
    /// Canvas width in pixels (smaller for plots shown in narrow columns, so
    /// their text stays readable).
    #[prop(default = 900)]
    width: u32,
    /// Offer zooming along x.
    #[prop(default = true)]
    zoom: bool,
    /// Called with the x value under a click (a press and release without
    /// a drag), e.g. to pick an order on the "Order selection" chart.
    #[prop(optional)]
    on_pick: Option<Callback<f64>>,
) -> impl IntoView {
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let range = RwSignal::new(None::<(f64, f64)>);
    let from_text = RwSignal::new(String::new());
    let to_text = RwSignal::new(String::new());
    let drag_start = StoredValue::new(None::<f64>);
    let last_extent = StoredValue::new(None::<(f64, f64)>);
    let data_extent_seen = StoredValue::new(None::<Option<(f64, f64)>>);

    // Every draw is a piece of the page's work queue (ui::scheduler), in a
    // task of its own: a section with many charts (Validation has nine)
    // paints its layout at once and then each chart, none of them a long
    // task, the newest request first and a stale one dropped. What the plot
    // is computed from (a spectrum memo, a model's predictions) is computed
    // in that piece too. `data-drawn` counts the draws (tests wait for the
    // first).
    let drawn = RwSignal::new(0u32);
    // The last draw's time (plot built and drawn), for tests/bench/page.mjs.
    let draw_ms = RwSignal::new(0.0_f64);
    // The sizes of the last draw, and a count of the canvas's width changes.
    let text = RwSignal::new(ChartSize::nominal(width, height));
    let resized = width_changes(canvas);
    // The text alternative of what was last drawn (its figures), the
    // canvas's accessible description (`description_id`).
    let figures = RwSignal::new(String::new());
    let figures_id = description_id();
    scheduler::deferred(label, move || {
        let Some(el) = canvas.get() else { return };
        let Some(css_width) = resized.track() else {
            return;
        };
        let started = browser::now_ms();
        let t = plot::fit(&el, css_width, width, height);
        if text.get_untracked() != t {
            text.set(t);
        }
        let mut p = plot.get().unwrap_or_default();
        let described = p.text_alternative();
        if figures.get_untracked() != described {
            figures.set(described);
        }
        let extent = data_extent(&p);
        // New data (another signal, another run) resets the zoom: before
        // the zoom is read, so setting it does not wake this piece again.
        if data_extent_seen
            .get_value()
            .is_some_and(|seen| seen != extent)
        {
            range.set(None);
        }
        data_extent_seen.set_value(Some(extent));
        // Clicks and drags map to the x range drawn (a plot may fix it).
        last_extent.set_value(p.x_range.or(extent));
        if let Some(r) = range.get() {
            p.x_range = Some(r);
        }
        if let Err(e) = p.draw(&el, &t) {
            web_sys::console::warn_1(&e.into());
        }
        draw_ms.set(browser::now_ms() - started);
        drawn.update(|n| *n += 1);
    });
    Effect::new(move |_| match range.get() {
        Some((a, b)) => {
            from_text.set(super::plot::tick(a));
            to_text.set(super::plot::tick(b));
        }
        None => {
            from_text.set(String::new());
            to_text.set(String::new());
        }
    });

    let x_at = move |client_x: f64| -> Option<f64> {
        let el = canvas.get()?;
        let rect = el.get_bounding_client_rect();
        let scale = el.width() as f64 / rect.width().max(1.0);
        let px = (client_x - rect.left()) * scale;
        let (a, b) = range.get_untracked().or(last_extent.get_value())?;
        let t = text.get_untracked();
        let (left, right) = (t.px(PLOT_LEFT), t.px(PLOT_RIGHT));
        let frac = (px - left) / (el.width() as f64 - left - right);
        Some(a + frac.clamp(0.0, 1.0) * (b - a))
    };
    let on_down = move |ev: web_sys::PointerEvent| {
        if zoom || on_pick.is_some() {
            drag_start.set_value(x_at(ev.client_x() as f64));
        }
    };
    let on_up = move |ev: web_sys::PointerEvent| {
        let (Some(a), Some(b)) = (drag_start.get_value(), x_at(ev.client_x() as f64)) else {
            return;
        };
        drag_start.set_value(None);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let full = last_extent.get_value().map_or(1.0, |(x0, x1)| x1 - x0);
        if zoom && hi - lo > full * 1e-2 {
            range.set(Some((lo, hi)));
        } else if let Some(pick) = on_pick {
            pick.run(b);
        }
    };
    let apply_typed = move || {
        let (Some(a), Some(b)) = (
            parse_f64(from_text.get_untracked().trim()),
            parse_f64(to_text.get_untracked().trim()),
        ) else {
            return;
        };
        if a.is_finite() && b.is_finite() && a < b {
            range.set(Some((a, b)));
        }
    };
    let png = move |_| {
        if let Some(el) = canvas.get() {
            let _ = browser::download_canvas_png(&el, &format!("{file}.png"));
        }
    };
    view! {
        <div class="plot-box">
            <canvas class="plot" class:pickable=on_pick.is_some() role="img" aria-label=label node_ref=canvas width=width height=height
                aria-describedby=figures_id.clone()
                data-drawn=move || drawn.get().to_string()
                data-draw-ms=move || format!("{:.1}", draw_ms.get())
                data-text-px=move || format!("{:.2}", text.get().smallest_text_css())
                data-plot-left=move || format!("{:.1}", text.get().px(PLOT_LEFT))
                data-plot-right=move || format!("{:.1}", text.get().px(PLOT_RIGHT))
                on:pointerdown=on_down on:pointerup=on_up></canvas>
            <p class="sr-only" id=figures_id>{move || figures.get()}</p>
            <div class="plot-tools">
                {zoom.then(|| view! {
                    <label>"Zoom start " <input type="number" step="any" prop:value=move || from_text.get()
                        on:input=move |ev| from_text.set(event_target_value(&ev)) on:change=move |_| apply_typed()/></label>
                    <label>"end " <input type="number" step="any" prop:value=move || to_text.get()
                        on:input=move |ev| to_text.set(event_target_value(&ev)) on:change=move |_| apply_typed()/></label>
                    <button on:click=move |_| range.set(None) disabled=move || range.get().is_none()>"Reset zoom"</button>
                })}
                <button on:click=png title="Download this plot as a PNG picture">
                    "PNG" <span class="sr-only">{format!(" of {label}")}</span>
                </button>
            </div>
        </div>
    }
}

/// A page-unique id for a chart's description element, which
/// `aria-describedby` names. The element is visually hidden (`sr-only`),
/// not `hidden`: Chromium computes a description from hidden text once and
/// does not follow its changes (a new chart's figures were never read).
pub fn description_id() -> String {
    thread_local! {
        static NEXT: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    }
    let n = NEXT.with(|c| c.replace(c.get() + 1));
    format!("chart-figures-{n}")
}

fn data_extent(p: &LinePlot) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for l in p.lines.iter().chain(&p.dots) {
        for &(x, _) in &l.points {
            if x.is_finite() {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo < hi).then_some((lo, hi))
}

/// The CSS width of a canvas as its `ResizeObserver` last reported it, and
/// a trigger notified when it changes (a window resized, a phone turned;
/// not its height, which the draw sets), for a draw to track. A draw reads
/// the width from here, never from the element: reading `clientWidth`
/// after the page changed forces the browser to lay the whole page out
/// there and then, and on a first visit each chart's draw did (a quarter
/// of the cold visit's main thread at 4x CPU slowdown, docs/performance.md).
/// The observer reports after the browser's own layout, so a chart's first
/// draw waits for it (the next frame). The observer is disconnected when
/// the owner is cleaned up.
#[derive(Clone, Copy)]
pub struct CssWidth {
    changed: Trigger,
    width: StoredValue<Option<i32>>,
}

impl CssWidth {
    /// The width, tracked (a draw reading it runs again when it changes);
    /// `None` until the canvas has been laid out once.
    pub fn track(&self) -> Option<f64> {
        self.changed.track();
        self.width.get_value().map(f64::from)
    }
}

pub fn width_changes(canvas: NodeRef<leptos::html::Canvas>) -> CssWidth {
    use wasm_bindgen::JsCast;
    use wasm_bindgen::closure::Closure;
    let changed = Trigger::new();
    let width = StoredValue::new(None::<i32>);
    let watch = StoredValue::new_local(None::<(web_sys::ResizeObserver, Closure<dyn FnMut()>)>);
    canvas.on_load(move |el| {
        let seen = el.clone();
        // Called after a layout: reading the width here costs nothing.
        let callback = Closure::<dyn FnMut()>::new(move || {
            let w = Some(seen.client_width());
            if width.try_get_value() != Some(w) {
                width.set_value(w);
                changed.notify();
            }
        });
        match web_sys::ResizeObserver::new(callback.as_ref().unchecked_ref()) {
            Ok(observer) => {
                observer.observe(&el);
                watch.set_value(Some((observer, callback)));
            }
            // No observer (a very old browser): the width as it is now.
            Err(_) => {
                width.set_value(Some(el.client_width()));
                changed.notify();
            }
        }
    });
    on_cleanup(move || {
        watch.try_with_value(|w| {
            if let Some((observer, _)) = w {
                observer.disconnect();
            }
        });
    });
    CssWidth { changed, width }
}
