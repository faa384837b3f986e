//! Web entry point. The same module runs in two places: on the page, where it
//! mounts the Leptos app, and in the job worker (`www/job_worker.js`), which
//! has no `window`, where it serves long jobs. One module instead of a second
//! worker build keeps the download small: the engine is shipped once.

#[cfg(target_arch = "wasm32")]
fn main() {
    console_error_panic_hook::set_once();
    if web_sys::window().is_some() {
        flexarm::ui::mount();
    } else {
        flexarm::ui::worker::start();
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("the page is built for wasm32 with Trunk; the native command line is `flexarm`");
}
