// The job worker: loads the page's own wasm module, whose entry point sees no
// `window` and serves long jobs instead of mounting the app
// (src/main.rs, src/ui/worker.rs). It posts the event `Ready` once it
// listens; a module that does not load is the event `Failed` (as JSON text,
// the shape serde gives engine::jobs::JobEvent::Failed), which the page
// reports.
import init from "./app.js";

init({ module_or_path: "./app_bg.wasm" }).catch((e) => {
  self.postMessage(JSON.stringify({ Failed: { message: `the background worker could not load its module: ${e}` } }));
});
