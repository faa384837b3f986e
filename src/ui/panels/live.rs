//! Live mode of the Simulation section: while the "Live" switch is on,
//! every change of the form (a slider moved, a field typed in) re-simulates
//! and redraws the response and the spectrum, without pressing Simulate.
//!
//! Changes are coalesced, never queued: a change waits [`SETTLE_MS`] for
//! the next ones (a slider sends one per pointer move) and, if a long run
//! is still in flight, for it to land; then one run takes the newest
//! settings, and a change after that start schedules the next. A run is the sliced simulation
//! of the Simulate button ([`run_simulation`]), so input is never blocked
//! for longer than a slice, and a newer run stops an older one.

use leptos::prelude::*;

use crate::ui::browser;
use crate::ui::components::fields::kept_choice;
use crate::ui::runs::run_simulation;
use crate::ui::state::AppState;

/// How long a change waits for the next before its run starts, ms.
pub const SETTLE_MS: i32 = 15;

/// The live switch, bound to the state (kept as `simulation.live`), and the
/// effect that re-simulates on every change while it is on.
#[component]
pub fn LiveSwitch() -> impl IntoView {
    let state = expect_context::<AppState>();
    let live = kept_choice::<bool>(state, &crate::page::view::LIVE);
    // A run is waiting to start: later changes join it (it reads the form
    // when it starts).
    let pending = StoredValue::new(false);
    let schedule = move || {
        if pending.get_value() {
            return;
        }
        pending.set_value(true);
        wasm_bindgen_futures::spawn_local(async move {
            browser::sleep_ms(SETTLE_MS).await;
            // Wait for the run in flight (if any) to land.
            while state.sim_progress.with_untracked(|p| p.is_some()) {
                browser::next_task().await;
            }
            pending.set_value(false);
            if live.try_get_untracked() == Some(true) && state.setup.with_untracked(|s| s.is_ok()) {
                run_simulation(state, true, true);
            }
        });
    };
    // The form changed (or live was switched on): schedule a run.
    Effect::new(move |prev: Option<()>| {
        state.setup.track();
        state.excitation.track();
        let on = live.get();
        if on && prev.is_some() {
            schedule();
        }
    });
    view! {
        <label class="switch">
            <input type="checkbox" role="switch" id="live-switch"
                prop:checked=move || live.get()
                aria-checked=move || live.get().to_string()
                on:change=move |ev| live.set(event_target_checked(&ev))/>
            "Live"
        </label>
        <span class="muted">{move || if live.get() {
            "re-simulates as you change a value"
        } else {
            "off: press Simulate"
        }}</span>
    }
}
