// A static server on the loopback for the engine smoke test: the built
// page as it is, except that index.html gets tests/engines/probe.js as its
// first script (the console-error record WebKit's WebDriver cannot read
// otherwise). Same origin, so the page's CSP (script-src 'self') allows it.
import http from "node:http";
import fs from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";

const PROBE = "/__engines_probe.js";
const probeFile = path.join(path.dirname(fileURLToPath(import.meta.url)), "probe.js");

const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".wasm": "application/wasm",
  ".css": "text/css; charset=utf-8",
  ".svg": "image/svg+xml",
  ".png": "image/png",
  ".json": "application/json",
  ".webmanifest": "application/manifest+json",
};

/** Serves `dir` at http://127.0.0.1:`port`/; resolves to the server once listening. */
export function serve(dir, port) {
  const root = path.resolve(dir);
  const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, "http://localhost");
    let rel = decodeURIComponent(url.pathname);
    if (rel === PROBE) return send(res, 200, TYPES[".js"], await fs.readFile(probeFile));
    if (rel.endsWith("/")) rel += "index.html";
    const file = path.join(root, rel);
    if (!file.startsWith(root + path.sep)) return send(res, 403, "text/plain", "outside the page");
    let body;
    try {
      body = await fs.readFile(file);
    } catch {
      return send(res, 404, "text/plain", "not found");
    }
    if (path.basename(file) === "index.html") {
      body = body.toString("utf8").replace(/<head>/i, `<head><script src="${PROBE}"></script>`);
    }
    send(res, 200, TYPES[path.extname(file)] || "application/octet-stream", body);
  });
  return new Promise((resolve, reject) => {
    server.once("error", reject);
    server.listen(port, "127.0.0.1", () => resolve(server));
  });
}

function send(res, status, type, body) {
  res.writeHead(status, { "content-type": type, "cache-control": "no-store" });
  res.end(body);
}
