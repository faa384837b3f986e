//! Web-worker entry: runs long jobs (network training, GA generations) off the page's thread.

#[cfg(target_arch = "wasm32")]
fn main() {
    console_error_panic_hook::set_once();
    flexarm::ui::worker::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {}
