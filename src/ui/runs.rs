//! The page's simulation runs: the form's setup simulated in slices between
//! browser tasks ([`run_sliced`]), made the current run ([`run_simulation`],
//! which "Simulate", the live mode and the first visit call), and Cancel.
//! Shared by the Simulation section, its live switch and the data choosers
//! of the NN and GA sections ("Generate data set").

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::sim::params::Setup;
use crate::engine::sim::simulate::{SimError, Simulation, Simulator};
use crate::ui::browser;
use crate::ui::slices::run_in_slices;
use crate::ui::state::AppState;

/// Runs the FD simulation of the form's setup and makes it the current run
/// (and, with `replace_data`, the current data set); see [`run_sliced`].
pub fn run_simulation(state: AppState, announce: bool, replace_data: bool) {
    let Ok(setup) = state.setup.get_untracked() else {
        state
            .sim_status
            .set("Fix the highlighted fields first.".into());
        return;
    };
    let done = move |sim: Simulation, ms: f64| {
        let status = format!(
            "Simulated {} s ({} segments, {} FD steps of {:.2} µs, {} samples) in {:.0} ms",
            setup.sim.duration,
            setup.sim.segments,
            sim.fd_steps,
            sim.fd_dt * 1e6,
            sim.data.len(),
            ms.max(1.0)
        );
        if replace_data {
            state.data.set(Some(Arc::new(sim.data.clone())));
            state.data_imported.set(false);
        }
        state.simulation.set(Some(Arc::new(sim)));
        if announce {
            state.sim_status.set(status);
        }
    };
    let failed = move |e: String| state.sim_status.set(format!("Simulation stopped: {e}"));
    if run_sliced(state, &setup, done, failed) {
        state.sim_status.set("Simulating…".into());
    }
}

/// Runs the simulation of `setup`: `done` gets the result and the wall time
/// (ms), `failed` the reason. A run that takes longer than one slice
/// ([`run_in_slices`]) continues in later tasks, so the page keeps painting; it
/// shows its progress in `state.sim_progress`, and Cancel (or a newer run)
/// stops it. Returns whether the run continues in the background.
pub fn run_sliced(
    state: AppState,
    setup: &Setup,
    done: impl FnOnce(Simulation, f64) + 'static,
    failed: impl FnOnce(String) + 'static,
) -> bool {
    let run = match Simulator::new(setup) {
        Ok(run) => run,
        Err(e) => {
            failed(e.to_string());
            return false;
        }
    };
    let generation = state.sim_generation.get_value() + 1;
    state.sim_generation.set_value(generation);
    let started = browser::now_ms();
    run_in_slices(
        run,
        advance_chunk,
        move || state.sim_generation.get_value() == generation,
        move |run| state.sim_progress.set(Some(run.progress())),
        move |run| {
            state.sim_progress.set(None);
            done(run.finish(), browser::now_ms() - started);
        },
        move |e| {
            state.sim_progress.set(None);
            failed(e.to_string());
        },
    )
}

/// Stops the running simulation, if any; the previous run stays.
pub fn cancel_simulation(state: AppState) {
    let Some((done, total)) = state.sim_progress.get_untracked() else {
        return;
    };
    state
        .sim_generation
        .set_value(state.sim_generation.get_value() + 1);
    state.sim_progress.set(None);
    state.sim_status.set(format!(
        "Simulation cancelled after {done} of {total} FD steps ({:.0} %).",
        100.0 * done as f64 / total.max(1) as f64
    ));
}

/// One chunk of `run`: about a million point updates, a millisecond or two.
fn advance_chunk(run: &mut Simulator) -> Result<bool, SimError> {
    let (_, total) = run.progress();
    let per_step = run.point_updates() / total.max(1) as f64;
    run.advance(((1e6 / per_step.max(1.0)) as usize).max(64))
}
