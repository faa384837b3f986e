//! The Validation section's cards of issue 27, what the models say about
//! the arm: "Model frequency response" (`model_responses`) and "Error
//! against horizon" (`horizon_chart`). One deferred effect
//! (`ui::scheduler`) gathers both, each figure a piece of the page's queue
//! of its own (`per_model`), and sets their text (`page::figures`, its
//! markup set by `text_table`) and charts only when they change: nothing
//! derived is computed in a reactive flush.

use std::sync::Arc;

use leptos::prelude::*;

use crate::page::figures::html;
use crate::ui::chart::Chart;
use crate::ui::components::horizon_chart::horizon_figures;
use crate::ui::components::model_responses::{self, response_figures};
use crate::ui::components::per_model::PerModel;
use crate::ui::components::text_table::blocks;
use crate::ui::plot::LinePlot;
use crate::ui::scheduler;
use crate::ui::state::{AppState, TrainedModel};

fn set_changed<T: PartialEq + Send + Sync + 'static>(s: RwSignal<T>, v: T) {
    if s.with_untracked(|old| *old != v) {
        s.set(v);
    }
}

/// The cards, of the model `selected` and the models beside it.
#[component]
pub fn ValidationFigures(
    #[prop(into)] selected: Signal<Option<Arc<TrainedModel>>>,
) -> impl IntoView {
    let state = expect_context::<AppState>();
    // Per card its text: responses, horizons.
    let text: [RwSignal<String>; 2] = std::array::from_fn(|_| RwSignal::new(String::new()));
    // Magnitude, phase, error against horizon.
    let plots: [RwSignal<Option<LinePlot>>; 3] = std::array::from_fn(|_| RwSignal::new(None));
    let responses = model_responses::Pieces::new();
    let horizons = PerModel::new("Error against horizon");
    scheduler::deferred("Validation figures", move || {
        let (r, magnitude, phase) = response_figures(state, selected.get(), responses);
        let (h, horizon) = horizon_figures(state, horizons);
        for (s, v) in text.into_iter().zip([r, h]) {
            set_changed(s, html(&v));
        }
        for (s, v) in plots.into_iter().zip([magnitude, phase, horizon]) {
            set_changed(s, v);
        }
    });
    view! {
        <div class="card">
            <h2>"Model frequency response"</h2>
            {blocks(text[0])}
            <div class="grid2">
                <div><Chart label="Model frequency response" plot=plots[0] file="model-frequency-response" zoom=true/></div>
                <div><Chart label="Model phase response" plot=plots[1] file="model-phase-response" zoom=true/></div>
            </div>
        </div>
        <div class="card">
            <h2>"Error against horizon"</h2>
            <p class="muted">"A fit figure belongs to its horizon: 1 step ahead from the measured outputs, k steps, or the free run from the model's own outputs. Compare models at one horizon."</p>
            <div class="grid2">
                <div><Chart label="Error against horizon" plot=plots[2] file="error-against-horizon" width=620 height=340 zoom=false/></div>
                {blocks(text[1])}
            </div>
        </div>
    }
}
