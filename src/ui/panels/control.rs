//! The Control section: closed-loop hub-angle control test-bed (being built).

use leptos::prelude::*;

#[component]
pub fn ControlPanel() -> impl IntoView {
    view! {
        <section class="panel wide" aria-label="Control">
            <div class="card">
                <h2>"Controller test-bed"</h2>
                <p class="muted">"Closed-loop PD control with input shaping is not in this build yet."</p>
            </div>
        </section>
    }
}
