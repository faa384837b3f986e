//! The GA section's "Order selection" chart (issue 15): the least-squares
//! ARX scan of orders 1…20 on the GA's data, input, output and split
//! ([`OrderScan`]): the one-step loss on the test part and Akaike's
//! criterion on the estimation part against the order, the AIC minimum
//! marked. Clicking an order sets "Order of GA model"; a button copies the
//! GA order to the NN section's lags (ny = nu), which a user sets there on
//! purpose rather than having them change behind their back.
//!
//! The scan runs on the page in small tasks (a few orders per task, a
//! budget of [`TASK_MS`]), after the data change and off the task that
//! brought them; the last finished scan is cached, so coming back to the
//! section does not redo it.

use std::cell::RefCell;
use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::ga::ArxGaConfig;
use crate::engine::ident::arx::orders::{Criterion, OrderPoint, OrderScan};
use crate::ui::browser;
use crate::ui::chart::Chart;
use crate::ui::components::data_chooser::DataChoice;
use crate::ui::components::fields::NumberSetting;
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::AppState;

/// Highest order scanned (the GA's "Order of GA model" field goes to 20).
pub const MAX_SCAN_ORDER: usize = 20;

/// Work per browser task, ms: far under a frame gap of 50 ms.
const TASK_MS: f64 = 6.0;

/// What the scan is of: data set (by identity), input, output, split.
type Key = (usize, String, String, usize);

/// A finished (or stopped) scan.
struct Scanned {
    points: Vec<OrderPoint>,
    rows: usize,
    test_rows: usize,
    /// The AIC minimum, and whether some order had dependent regressors.
    chosen: Option<(usize, bool)>,
}

thread_local! {
    static LAST: RefCell<Option<(Key, Arc<Scanned>)>> = const { RefCell::new(None) };
}

/// The chart: `ln` of the test part's mean squared one-step error and
/// AIC/m = ln(SSE/m) + 2p/m (the same units: a log mean square), both per
/// order, with the AIC minimum and the GA's current order marked.
fn chart(s: &Scanned, output: &str, ga_order: Option<usize>) -> Option<LinePlot> {
    let best = s.chosen?.0;
    let test: Vec<(f64, f64)> = s
        .points
        .iter()
        .map(|p| (p.order as f64, (p.test_sse / s.test_rows as f64).ln()))
        .collect();
    let aic: Vec<(f64, f64)> = s
        .points
        .iter()
        .map(|p| (p.order as f64, p.aic / s.rows as f64))
        .collect();
    let mut markers = vec![(best as f64, format!(" AIC min: {best} "))];
    if let Some(k) = ga_order.filter(|&k| k != best) {
        markers.push((k as f64, format!(" GA order {k} ")));
    }
    Some(LinePlot {
        title: format!("Least-squares ARX of orders 1–{}: {output}", s.points.len()),
        x_label: "Order k (ny = nu = k)".into(),
        y_label: "ln(mean squared error)".into(),
        lines: vec![
            Line::new("test part: ln MSE (one-step)", test.clone(), PALETTE[0]),
            Line::new("estimation part: AIC / m", aic.clone(), PALETTE[1]),
        ],
        dots: vec![
            Line::new("", test, PALETTE[0]),
            Line::new("", aic, PALETTE[1]),
        ],
        markers,
        // Half an order of room at both ends, so the end points and their
        // markers are not on the frame.
        x_range: Some((0.5, s.points.len() as f64 + 0.5)),
        legend_lower_left: true,
        ..Default::default()
    })
}

#[component]
pub fn OrderSelection(choice: DataChoice, order: NumberSetting) -> impl IntoView {
    let state = expect_context::<AppState>();
    let scanned = RwSignal::new(None::<Arc<Scanned>>);
    let status = RwSignal::new(String::new());
    let run_id = StoredValue::new(0u32);
    let key = Memo::new(move |_| {
        choice.problem(state).ok().map(|p| {
            let id = Arc::as_ptr(&p.data) as usize;
            (id, p.input, p.output, p.split)
        })
    });
    Effect::new(move |_| {
        let Some(k) = key.get() else {
            scanned.set(None);
            return;
        };
        let cached = LAST.with(|c| {
            c.borrow()
                .as_ref()
                .filter(|(ck, _)| *ck == k)
                .map(|(_, s)| s.clone())
        });
        if let Some(s) = cached {
            scanned.set(Some(s));
            status.set(String::new());
            return;
        }
        let Ok(problem) = choice.problem(state) else {
            return;
        };
        let (Some(u), Some(y)) = (
            problem.data.column(&problem.input),
            problem.data.column(&problem.output),
        ) else {
            return;
        };
        let delay = ArxGaConfig::default().delay;
        let mut scan = match OrderScan::new(u, y, problem.split, delay, MAX_SCAN_ORDER) {
            Ok(s) => s,
            Err(e) => {
                scanned.set(None);
                status.set(format!("Order selection not possible: {e}"));
                return;
            }
        };
        run_id.update_value(|n| *n += 1);
        let id = run_id.get_value();
        status.set(format!("Fitting orders 1–{}…", scan.max_order()));
        wasm_bindgen_futures::spawn_local(async move {
            loop {
                browser::next_task().await;
                // A newer scan, or the section closed.
                if run_id.try_get_value() != Some(id) {
                    return;
                }
                let started = browser::now_ms();
                while !scan.step() && browser::now_ms() - started < TASK_MS {}
                if scan.done() {
                    break;
                }
            }
            let s = Arc::new(Scanned {
                points: scan.points().to_vec(),
                rows: scan.rows(),
                test_rows: scan.test_rows(),
                chosen: scan
                    .chosen(Criterion::Aic)
                    .map(|k| (k, scan.points().iter().any(|p| p.rank_deficient))),
            });
            LAST.with(|c| *c.borrow_mut() = Some((k, s.clone())));
            let _ = scanned.try_set(Some(s));
            let _ = status.try_set(String::new());
        });
    });
    let ga_order = move || order.value().ok().map(|v| v as usize);
    let plot = Signal::derive(move || {
        let s = scanned.get()?;
        chart(&s, &choice.output.get(), ga_order())
    });
    let chosen = move || scanned.with(|s| s.as_ref()?.chosen);
    // A click picks the nearest order drawn.
    let pick = Callback::new(move |x: f64| {
        let n = scanned.with_untracked(|s| s.as_ref().map_or(0, |s| s.points.len()));
        if n > 0 && x.is_finite() {
            let k = x.round().clamp(1.0, n as f64);
            order.text.set(format!("{k}"));
        }
    });
    let use_for_nn = move |_| {
        if let Some(k) = ga_order() {
            state.settings.update(|m| {
                m.insert(crate::page::nn::NY.kept_key(), k.to_string());
                m.insert(crate::page::nn::NU.kept_key(), k.to_string());
            });
            status.set(format!("NN lags set to ny = nu = {k} (NN model section)."));
        }
    };
    view! {
        <h3>"Order selection"</h3>
        <Chart label="Order selection" plot=plot file="order-selection" height=260 zoom=false on_pick=pick/>
        <p class="muted">{move || match chosen() {
            Some((k, dependent)) => format!(
                "AIC minimum at order {k} (Akaike's criterion on the estimation part, as Best of attempted orders uses; test loss: one-step errors on the held-out part). Click an order to set the Order of GA model.{}{}",
                if k == MAX_SCAN_ORDER { " The minimum is the highest order scanned: on noise-free simulated data every order fits better than the last; the criterion earns its keep on measured, noisy data." } else { "" },
                if dependent { " Some orders have dependent regressors: the data do not determine them." } else { "" }),
            None => String::new(),
        }}</p>
        <div class="actions">
            <button on:click=move |_| { if let Some((k, _)) = chosen() { order.text.set(k.to_string()) } } disabled=move || chosen().is_none()>
                {move || chosen().map_or_else(|| "Use the AIC minimum".to_string(), |(k, _)| format!("Use the AIC minimum ({k})"))}
            </button>
            <button on:click=use_for_nn disabled=move || ga_order().is_none()>
                {move || ga_order().map_or_else(|| "Use as NN lags".to_string(), |k| format!("Use order {k} as NN lags"))}
            </button>
        </div>
        <p role="status" class="muted">{move || status.get()}</p>
    }
}
