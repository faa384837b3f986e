//! The Validation section's cards of issue 27, what the models say about
//! the arm: "Error against horizon" (`horizon_chart`). A deferred effect
//! (`ui::scheduler`) gathers its figures, each a piece of the page's queue
//! of its own (`per_model`), and sets its text (`page::figures`, its markup
//! set by `text_table`) and chart only when they change: nothing derived is
//! computed in a reactive flush.

use leptos::prelude::*;

use crate::page::figures::html;
use crate::ui::chart::Chart;
use crate::ui::components::horizon_chart::horizon_figures;
use crate::ui::components::per_model::PerModel;
use crate::ui::components::text_table::blocks;
use crate::ui::plot::LinePlot;
use crate::ui::scheduler;
use crate::ui::state::AppState;

fn set_changed<T: PartialEq + Send + Sync + 'static>(s: RwSignal<T>, v: T) {
    if s.with_untracked(|old| *old != v) {
        s.set(v);
    }
}

/// The cards, of every model validated.
#[component]
pub fn ValidationFigures() -> impl IntoView {
    let state = expect_context::<AppState>();
    let text = RwSignal::new(String::new());
    let plot = RwSignal::new(None::<LinePlot>);
    let horizons = PerModel::new("Error against horizon");
    scheduler::deferred("Validation figures", move || {
        let (h, horizon) = horizon_figures(state, horizons);
        set_changed(text, html(&h));
        set_changed(plot, horizon);
    });
    view! {
        <div class="card">
            <h2>"Error against horizon"</h2>
            <p class="muted">"A fit figure belongs to its horizon: 1 step ahead from the measured outputs, k steps, or the free run from the model's own outputs. Compare models at one horizon."</p>
            <div class="grid2">
                <div><Chart label="Error against horizon" plot=plot file="error-against-horizon" width=620 height=340 zoom=false/></div>
                {blocks(text)}
            </div>
        </div>
    }
}
