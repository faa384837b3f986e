// The job worker: loads the page's own wasm module, whose entry point sees no
// `window` and serves long jobs instead of mounting the app
// (src/main.rs, src/ui/worker.rs). It posts "ready" once it listens; any
// other text it posts is a failure the page reports.
import init from "./app.js";

init({ module_or_path: "./app_bg.wasm" }).catch((e) => {
  self.postMessage(`the background worker could not load its module: ${e}`);
});
