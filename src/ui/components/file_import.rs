//! The one file-import control ([`FileImport`]): a button that opens the
//! browser's file chooser through a hidden file input, reads the chosen file
//! as text (refusing files above a size limit) and hands the file's name and
//! its text, or why it could not be read, to the section. Results (data),
//! the session tools (session) and the models table (model file) use it.

use leptos::prelude::*;

use crate::ui::browser;

/// What a section gets: the file's name and its text (or the read error).
pub type Imported = (String, Result<String, String>);

/// "Import data" and its hidden file input (`aria-label` = `input_label`,
/// file types `accept`); files over `max_bytes` are refused unread.
#[component]
pub fn FileImport(
    /// The button's text, e.g. "Import data".
    label: &'static str,
    /// The accessible name of the file input, e.g. "Data file".
    input_label: &'static str,
    /// The input's `accept` list.
    accept: &'static str,
    /// Largest file read, bytes.
    max_bytes: f64,
    /// Called with the file's name and text once it is read.
    on_import: Callback<Imported>,
) -> impl IntoView {
    let file_input = NodeRef::<leptos::html::Input>::new();
    let on_file = move |_| {
        let Some(file) = file_input
            .get()
            .and_then(|input| browser::take_file(&input))
        else {
            return;
        };
        let name = file.name();
        browser::read_file(file, max_bytes, move |text| on_import.run((name, text)));
    };
    view! {
        <button on:click=move |_| { if let Some(i) = file_input.get() { i.click(); } }>{label}</button>
        <input type="file" class="hidden-file" accept=accept node_ref=file_input aria-label=input_label tabindex="-1" on:change=on_file/>
    }
}
