// FlexArm Lab service worker: caches the app shell so the app loads and works
// offline after the first visit. BUILD_ID is replaced at build time
// (scripts/post_build.py) so every deployment gets a fresh cache and the page
// can offer "update available".
const BUILD_ID = "__BUILD_ID__";
const CACHE = "flexarm-" + BUILD_ID;
const SHELL = [
  "./",
  "index.html",
  "boot.js",
  "app.js",
  "app_bg.wasm",
  "job_worker.js",
  "style.css",
  "icon.svg",
  "icon-192.png",
  "manifest.webmanifest",
];

self.addEventListener("install", (event) => {
  event.waitUntil(caches.open(CACHE).then((cache) => cache.addAll(SHELL)));
});

self.addEventListener("activate", (event) => {
  event.waitUntil(
    caches.keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith("flexarm-") && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim())
  );
});

self.addEventListener("message", (event) => {
  if (event.data === "skip-waiting") self.skipWaiting();
});

self.addEventListener("fetch", (event) => {
  const request = event.request;
  if (request.method !== "GET" || new URL(request.url).origin !== self.location.origin) return;
  event.respondWith(
    caches.open(CACHE).then(async (cache) => {
      const hit = await cache.match(request, { ignoreSearch: request.mode === "navigate" });
      if (hit) return hit;
      try {
        return await fetch(request);
      } catch (e) {
        if (request.mode === "navigate") {
          const shell = await cache.match("index.html");
          if (shell) return shell;
        }
        throw e;
      }
    })
  );
});
