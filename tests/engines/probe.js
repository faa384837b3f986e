// Served by tests/engines/serve.mjs as the first script of the page, before
// the app's own: records what a person would see as an error in the
// console (console.error, uncaught errors, failed resource loads, refused
// CSP loads, unhandled rejections) in window.__engineErrors. WebKit's
// classic WebDriver has no console to read, so both engines use this list
// (Firefox adds what WebDriver BiDi reports).
(() => {
  const errors = (window.__engineErrors = []);
  const note = (kind, what) => errors.push(`${kind}: ${what}`);
  const consoleError = console.error;
  console.error = function (...args) {
    note("console.error", args.map(String).join(" "));
    return consoleError.apply(this, args);
  };
  // Capture phase: a failed <script> or <link> load fires a non-bubbling error.
  addEventListener("error", (e) => {
    const t = e.target;
    note("error", e.message || (t && (t.src || t.href)) || "a resource failed to load");
  }, true);
  addEventListener("unhandledrejection", (e) => note("unhandled rejection", String(e.reason)));
  addEventListener("securitypolicyviolation", (e) => note("CSP", `${e.violatedDirective} refused ${e.blockedURI}`));
})();
