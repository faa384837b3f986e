//! The Leptos page over the engine (wasm32 only). `state` owns the engine
//! objects the page shows; `panels` are the sections, built of the shared
//! `components`; `plot`, `surface` (the 3D and top views) and `chart` draw (on
//! `canvas_backend`); `jobs` and
//! `worker` are the two ends of the job workers; `store` the stored session
//! the browser's tabs share; `slices` runs long
//! main-thread work a task at a time, `runs` the page's simulation runs over
//! it; `browser` wraps storage, downloads, the URL and the clock; `embed`
//! is the page in a course page's frame (sections, locks, host messages)
//! and `embed_dialog` the "Embed this" dialog that writes its link,
//! `help` its keyboard use (skip link, keyboard-help dialog), `theme` its
//! colours (light or dark, the charts' too), `header_menu` the header's
//! tools folded into one button at phone width.

mod app;
mod browser;
mod canvas_backend;
mod chart;
mod components;
mod embed;
mod embed_dialog;
mod header_menu;
mod help;
mod jobs;
mod memo_cache;
mod panels;
mod plot;
mod runs;
mod scheduler;
mod slices;
mod state;
mod store;
mod surface;
mod sweep_pool;
mod theme;
pub mod worker;

/// Mounts the app on the page's body, in place of the loading line that
/// `www/index.html` paints while the module downloads and compiles.
pub fn mount() {
    leptos::mount::mount_to_body(app::App);
    if let Some(boot) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("boot"))
    {
        boot.remove();
    }
}
