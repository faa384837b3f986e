// The example course page's few lines (docs/interfaces.md 4.4): frame the
// app with this page's origin as host-origin, size the frame to the height
// the app posts, and list its results. Messages from any other origin are
// ignored; the app takes no command, so nothing is sent to it.
const params = new URLSearchParams(location.search);
// The app's address (default: beside this page) and the exercise's keys.
const APP = new URL(params.get("app") || "./", location.href);
const EXERCISE = params.get("q") ?? "sections=simulation,results&lock=length,payload&payload=0.05";
// Where the app posts its messages: this page (an empty host-origin, for
// a test, posts none).
const HOST_ORIGIN = params.get("host-origin") ?? location.origin;
const frame = document.getElementById("flexarm");
const log = document.getElementById("log");
window.flexarmMessages = [];

window.addEventListener("message", (event) => {
  if (event.origin !== APP.origin) return;
  const m = typeof event.data === "string" ? JSON.parse(event.data) : event.data;
  window.flexarmMessages.push(m);
  if (m.type === "flexarm:resize") frame.style.height = m.height + "px";
  if (m.type === "flexarm:ready" || m.type === "flexarm:result") {
    log.textContent += JSON.stringify(m) + "\n";
  }
});

const src = new URL(APP);
src.search = "embed=1" + (HOST_ORIGIN ? "&host-origin=" + encodeURIComponent(HOST_ORIGIN) : "") +
  (EXERCISE ? "&" + EXERCISE : "");
frame.src = src.href;
