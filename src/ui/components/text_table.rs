//! A card's text of the Validation figures: the markup `page::figures::
//! html` writes from its blocks, set as the content of one element (a view
//! per kind of element cost a view type of its own in the wasm).

use leptos::prelude::*;

/// An element holding the markup `html`, redrawn whenever it changes.
pub fn blocks(html: RwSignal<String>) -> impl IntoView {
    view! { <div inner_html=move || html.get()></div> }
}
