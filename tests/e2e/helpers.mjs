// Shared set-up for the browser tests: Debian's Chromium driven by
// playwright-core, one fresh context per test, console errors and
// requests to other origins collected so each test can assert there were none.
import assert from "node:assert/strict";
import { chromium } from "playwright-core";

export const BASE = process.env.FLEXARM_URL || "http://127.0.0.1:8765/";

const ARGS = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
];

let browser;
export async function getBrowser() {
  if (!browser) {
    browser = await chromium.launch({
      executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
      headless: true,
      args: ARGS,
    });
  }
  return browser;
}

export async function closeBrowser() {
  if (browser) await browser.close();
  browser = undefined;
}

/** A new context and page; `watch.errors` and `watch.foreign` collect
 * problems. Ready once the button named `ready` shows (a link's `tab=`
 * opens another section than Simulation). */
export async function openPage(query = "", options = {}, ready = "Simulate") {
  const b = await getBrowser();
  const context = await b.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 900 }, ...options });
  const page = await context.newPage();
  const origin = new URL(BASE).origin;
  const watch = { errors: [], foreign: [] };
  page.on("console", (m) => { if (m.type() === "error") watch.errors.push(m.text()); });
  page.on("pageerror", (e) => watch.errors.push(String(e)));
  context.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith(origin) && !u.startsWith("data:") && !u.startsWith("blob:")) watch.foreign.push(u);
  });
  await page.goto(BASE + query);
  await page.getByRole("button", { name: ready }).waitFor();
  return { context, page, watch };
}

/** Fraction of non-white pixels of a canvas found by accessible name. */
/** The canvas named `name`, once drawn: charts draw first one task after
 * they mount (src/ui/chart.rs counts draws in `data-drawn`); other canvases
 * have no count and are taken as they are. */
async function drawnCanvas(page, name) {
  const canvas = page.getByRole("img", { name, exact: true });
  await canvas.waitFor();
  await page.waitForFunction((n) => {
    const c = [...document.querySelectorAll('canvas[role="img"]')].find((e) => e.getAttribute("aria-label") === n);
    return c && c.getAttribute("data-drawn") !== "0";
  }, name);
  return canvas;
}

export async function inkFraction(page, name) {
  const canvas = await drawnCanvas(page, name);
  return canvas.evaluate((c) => {
    const ctx = c.getContext("2d");
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    let ink = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] < 235 || data[i + 1] < 235 || data[i + 2] < 235) ink++;
    }
    return ink / (data.length / 4);
  });
}

/** Distinct colours used in a canvas (a drawn line adds colours beyond the frame's). */
export async function colourCount(page, name) {
  return (await drawnCanvas(page, name)).evaluate((c) => {
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    const seen = new Set();
    for (let i = 0; i < data.length; i += 16) seen.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
    return seen.size;
  });
}

export async function simulate(page) {
  await page.getByRole("button", { name: "Simulate" }).click();
  const status = page.getByRole("status").filter({ hasText: "Simulated" });
  await status.waitFor({ timeout: 30000 });
  return status.textContent();
}

/** Opens the `tab` section and generates its data set from the simulation. */
export async function generateData(page, tab) {
  await page.getByRole("tab", { name: tab }).click();
  await page.getByRole("button", { name: "Generate data set" }).click();
  await page.getByText(/^Generated \d+ samples/).waitFor();
}

/** Runs the GA of the GA section until its model is trained. */
export async function runGa(page) {
  await page.getByRole("button", { name: "Run GA" }).click();
  await page.getByText(/^Trained GA/).waitFor({ timeout: 120000 });
}

export async function chooseFile(page, buttonName, name, content) {
  const [chooser] = await Promise.all([
    page.waitForEvent("filechooser"),
    page.getByRole("button", { name: buttonName, exact: true }).click(),
  ]);
  await chooser.setFiles({ name, mimeType: "text/plain", buffer: Buffer.from(content) });
}

/** Starts watching a job on the main thread: the long tasks
 * (PerformanceObserver `longtask`), the requestAnimationFrame gaps (printed
 * only: they depend on the machine's load) and every value the progress bar
 * named `bar` shows, with whether the job was still running then. */
export async function watchJob(page, bar) {
  await page.evaluate((bar) => {
    const w = { longTasks: [], gaps: [], progress: [], stop: false };
    window.__job = w;
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) w.longTasks.push(Math.round(e.duration));
    }).observe({ type: "longtask" });
    let last = performance.now();
    const frame = (t) => {
      w.gaps.push(t - last);
      last = t;
      if (!w.stop) requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    new MutationObserver(() => {
      const b = document.querySelector(`[role="progressbar"][aria-label="${bar}"]`);
      if (b) w.progress.push([Number(b.getAttribute("aria-valuenow")), Number(b.getAttribute("aria-valuemax"))]);
    }).observe(document.body, { subtree: true, childList: true, attributes: true, attributeFilter: ["aria-valuenow"] });
    // The queue's task count when the job's result arrives (a "Trained …" or
    // "Swept …" status that was not there before): the result's work is every
    // task from then until the queue is idle, however many bursts it takes
    // (a new chart's first draw waits for its layout, a burst of its own).
    const results = () => [...document.querySelectorAll('[role="status"]')]
      .map((e) => e.textContent)
      .filter((t) => /^(Trained|Swept) /.test(t));
    const before = new Set(results());
    const seen = new MutationObserver(() => {
      if (results().some((t) => !before.has(t))) {
        w.slicesAtResult = Number(document.querySelector(".work-status")?.dataset.slices);
        seen.disconnect();
      }
    });
    seen.observe(document.body, { subtree: true, childList: true, characterData: true });
  }, bar);
}

/** Ends the watch of [`watchJob`] and asserts what does not depend on the
 * machine's load: the job ran in the worker (no main-thread task of the job's
 * own length `jobMs`, the time its status reports, and none over a generous
 * 500 ms guard, which a job that fell back onto the main thread would break),
 * its progress arrived while it ran (at least two values strictly between
 * 0 and the total), and the work its result caused went as `minSlices` or
 * more tasks of the page's drawing queue (`data-slices` from the result's
 * status until the queue is idle, docs/interfaces.md
 * 4.1). Returns the figures, to print. */
export async function checkJob(page, what, jobMs, minSlices = 1) {
  // The result's work done: the page's drawing queue empty again.
  await page.waitForFunction(() => document.querySelector(".work-status")?.dataset.busy === "false");
  const slicesNow = Number(await page.locator(".work-status").getAttribute("data-slices"));
  const w = await page.evaluate(() => {
    window.__job.stop = true;
    return window.__job;
  });
  const longest = Math.max(0, ...w.longTasks);
  const gaps = w.gaps.slice(1);
  const figures = {
    job_ms: jobMs,
    long_tasks: w.longTasks,
    frames: gaps.length,
    max_frame_gap_ms: Number(Math.max(0, ...gaps).toFixed(1)),
    progress_totals: [...new Set(w.progress.map(([, max]) => max))],
    result_slices: slicesNow - w.slicesAtResult,
  };
  const between = new Set(w.progress.filter(([now, max]) => now > 0 && now < max).map(([now]) => now));
  assert.ok(between.size >= 2, `${what}: progress seen while it ran: ${JSON.stringify(w.progress)}`);
  assert.ok(longest < 500, `${what}: a main-thread task of ${longest} ms (the job on the main thread?)`);
  assert.ok(longest < jobMs, `${what}: a main-thread task of ${longest} ms during a ${jobMs} ms job`);
  // The result's work went in slices (tasks of ui::scheduler's queue from
  // the result's arrival until the queue is idle).
  assert.ok(Number.isFinite(w.slicesAtResult), `${what}: no result status seen`);
  const used = slicesNow - w.slicesAtResult;
  assert.ok(used >= minSlices, `${what}: the result's work used ${used} slices, expected ${minSlices} or more`);
  return figures;
}

/** The job's time the status reports ("... in 840 ms ..."). */
export function jobMs(status) {
  const m = status.match(/ in (\d+) ms/);
  if (!m) throw new Error(`no time in ${status}`);
  return Number(m[1]);
}
