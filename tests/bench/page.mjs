// A benchmark of the page's smoothness (issue 24), not a test: it asserts
// nothing and scripts/test does not run it. It drives the release page in
// headless Chromium (Debian's, through playwright-core, as tests/e2e) with
// the DevTools CPU throttling at each rate asked for, through: a cold first
// visit to the simulated result (a fresh context: no service worker, no
// cache, no storage), Simulate, every Results signal, the default NN
// training, the default GA run, a 6-value sweep, live mode, the
// Validation section with three models (and each Results chart's draw
// time, `data-draw-ms`, min and median of 15 redraws, for the default 5 s
// record and for a 60 s one), then the NN training and the GA run started
// together, the pair's time over the longer alone printed (issue 25). Per step it prints the longest
// main-thread task (PerformanceObserver `longtask`, which reports tasks of
// 50 ms and more, plus the longest gap between animation frames, which
// bounds every task) and the step's time, with the load average before and
// after.
//
//     node tests/bench/page.mjs http://127.0.0.1:8080/ [--rates 1,4] [--profile] [--trace] [--first]
//         [--trace-out FILE] [--profile-out FILE] [--trace-step TEXT] [--profile-step TEXT]
//
// `--profile` also takes a CPU profile (CDP Profiler) of the cold first
// visit at each rate and prints where its time goes, by function;
// `--trace` a DevTools trace of it, summed over the page's main thread
// (the lazy compilation of wasm functions on their first call, script,
// style and layout, paint), wall and thread time; `--first` stops after
// the cold first visit. `--trace-out` and `--profile-out` keep the trace
// and the profile (FILE.<rate>x.json, FILE.<rate>x.cpuprofile: DevTools'
// Performance panel loads both); `--trace-step` and `--profile-step` take
// them of the step whose name holds TEXT as well (FILE.step.json,
// FILE.step.cpuprofile). The cold visit lets the service worker register
// (a fresh context: its cache is empty), as a student's first visit does.
import os from "node:os";
// playwright-core through the link scripts/test makes (tests/e2e/node_modules).
import { chromium } from "../e2e/node_modules/playwright-core/index.mjs";

const args = process.argv.slice(2);
const URL_ = args.find((a) => !a.startsWith("--")) || process.env.FLEXARM_URL || "http://127.0.0.1:8080/";
const flag = (name) => args.includes(name);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const RATES = opt("--rates", "1,4").split(",").map(Number);

const ARGS = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
];

// In the page from its first script: every long task and every animation
// frame's gap, with their times, so a step's window can be cut out later.
function recorder() {
  const b = { tasks: [], gaps: [] };
  window.__bench = b;
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) b.tasks.push([e.startTime, e.duration]);
    }).observe({ type: "longtask", buffered: true });
  } catch (_) { /* no longtask support */ }
  // The simulated result drawn: the status says "Simulated" and both charts
  // of the Simulation section have drawn (data-drawn), stamped when the
  // last of them changes, not when the queue's burst ends (what the page
  // mounts after its first result is not part of it).
  const drawn = () => {
    const status = [...document.querySelectorAll('[role="status"]')].some((e) => /^Simulated 5 s/.test(e.textContent));
    const charts = ["Time response", "Spectrum"].map((n) => document.querySelector(`canvas[aria-label="${n}"]`));
    return status && charts.every((c) => c && c.dataset.drawn !== "0");
  };
  new MutationObserver((_, obs) => {
    if (b.resultAt === undefined && drawn()) {
      b.resultAt = performance.now();
      obs.disconnect();
    }
  }).observe(document, { subtree: true, childList: true, attributes: true, characterData: true });
  let last = performance.now();
  const frame = (t) => {
    b.gaps.push([last, t - last]);
    last = t;
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

/** Resolves once the page's work queue (ui::scheduler) has finished its
 * burst (`data-busy`), two animation frames later (the last draw painted). Each step
 * first waits for its own outcome (a status line). */
async function settled(page, timeout = 180000) {
  await page.waitForFunction(() => {
    const q = document.querySelector(".work-status");
    return !q || q.dataset.busy === "false";
  }, null, { timeout, polling: 25 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

const now = (page) => page.evaluate(() => performance.now());

/** Runs `body` as a step: its time, longest long task and frame gap.
 * With `--trace-step TEXT`, a step whose name holds TEXT is traced (the
 * main thread and the JavaScript and wasm sampled every 0.1 ms) into
 * `--trace-out`'s file, for DevTools' Performance panel or a script;
 * with `--profile-step TEXT`, CPU-profiled into `--profile-out`'s. */
async function step(page, name, body, rows) {
  const cdp = opt("--trace-step") && name.includes(opt("--trace-step")) ? await page.context().newCDPSession(page) : null;
  const trace = [];
  if (cdp) {
    cdp.on("Tracing.dataCollected", (d) => trace.push(...d.value));
    await cdp.send("Tracing.start", {
      traceConfig: { includedCategories: ["devtools.timeline", "v8", "v8.wasm", "v8.execute", "toplevel", "disabled-by-default-v8.cpu_profiler", "disabled-by-default-devtools.timeline"] },
      transferMode: "ReportEvents",
    });
  }
  const profiled = opt("--profile-step") && name.includes(opt("--profile-step")) ? await page.context().newCDPSession(page) : null;
  if (profiled) {
    await profiled.send("Profiler.enable");
    await profiled.send("Profiler.setSamplingInterval", { interval: 200 });
    await profiled.send("Profiler.start");
  }
  const t0 = await now(page);
  await body();
  await settled(page);
  const t1 = await now(page);
  if (profiled) {
    const { profile } = await profiled.send("Profiler.stop");
    (await import("node:fs")).writeFileSync(`${opt("--profile-out", "/tmp/page-step")}.step.cpuprofile`, JSON.stringify(profile));
    await profiled.detach();
  }
  if (cdp) {
    const done = new Promise((r) => cdp.once("Tracing.tracingComplete", r));
    await cdp.send("Tracing.end");
    await done;
    (await import("node:fs")).writeFileSync(`${opt("--trace-out", "/tmp/page-step")}.step.json`, JSON.stringify({ traceEvents: trace }));
    await cdp.detach();
  }
  const { task, gap } = await page.evaluate(([t0, t1]) => {
    const b = window.__bench;
    const task = Math.max(0, ...b.tasks.filter(([s, d]) => s + d >= t0 && s <= t1).map(([, d]) => d));
    const gap = Math.max(0, ...b.gaps.filter(([s, d]) => s + d >= t0 && s <= t1).map(([, d]) => d));
    return { task, gap };
  }, [t0, t1]);
  rows.push({ step: name, ms: t1 - t0, longTask: task, frameGap: gap });
}

/** Each Results chart's draw time (`data-draw-ms`: the plot built and
 * drawn) over `n` redraws, min and median: the window is narrowed and
 * widened by 10 px in turn, which redraws every chart (each follows its
 * CSS width). The minimum is the figure least disturbed by other work on
 * the machine. */
async function drawTimes(page, n = 15) {
  const seen = {};
  for (let i = 0; i < n; i++) {
    await page.setViewportSize({ width: i % 2 ? 1280 : 1270, height: 900 });
    await page.waitForTimeout(50);
    await settled(page);
    const ms = await page.locator("canvas[data-draw-ms]").evaluateAll((cs) =>
      cs.map((c) => [c.getAttribute("aria-label"), Number(c.dataset.drawMs)]));
    for (const [name, v] of ms) (seen[name] ||= []).push(v);
  }
  await page.setViewportSize({ width: 1280, height: 900 });
  await settled(page);
  const out = {};
  for (const [name, vs] of Object.entries(seen)) {
    vs.sort((a, b) => a - b);
    out[name] = { min: vs[0], median: vs[Math.floor(vs.length / 2)] };
  }
  return out;
}

const slices = (page) => page.evaluate(() => Number(document.querySelector(".work-status")?.dataset.slices || 0));

async function waitStatus(page, re, timeout = 180000) {
  await page.getByText(re).first().waitFor({ timeout });
}

async function run(browser, rate) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  await context.addInitScript(recorder);
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send("Network.enable");
  await cdp.send("Network.clearBrowserCache");
  await cdp.send("Network.setCacheDisabled", { cacheDisabled: true });
  await cdp.send("Emulation.setCPUThrottlingRate", { rate });
  const rows = [];
  const notes = {};
  let profile;
  if (flag("--profile")) {
    await cdp.send("Profiler.enable");
    await cdp.send("Profiler.setSamplingInterval", { interval: 200 });
    await cdp.send("Profiler.start");
  }
  const trace = [];
  let traced;
  if (flag("--trace")) {
    cdp.on("Tracing.dataCollected", (d) => trace.push(...d.value));
    traced = new Promise((r) => cdp.once("Tracing.tracingComplete", r));
    await cdp.send("Tracing.start", {
      traceConfig: { includedCategories: ["devtools.timeline", "v8", "v8.wasm", "v8.execute", "loading", "toplevel", "blink.user_timing", "disabled-by-default-v8.cpu_profiler"] },
      transferMode: "ReportEvents",
    });
  }

  // Cold first visit: navigation start to the simulated result drawn.
  await page.goto(URL_);
  await waitStatus(page, /^Simulated 5 s/);
  await settled(page);
  if (profile === undefined && flag("--profile")) {
    profile = (await cdp.send("Profiler.stop")).profile;
    // For DevTools (Performance panel: load profile) or a script.
    if (opt("--profile-out")) (await import("node:fs")).writeFileSync(`${opt("--profile-out")}.${rate}x.cpuprofile`, JSON.stringify(profile));
  }
  const first = await page.evaluate(() => {
    const b = window.__bench;
    const wasm = performance.getEntriesByType("resource").find((e) => e.name.endsWith(".wasm"));
    const fcp = performance.getEntriesByName("first-contentful-paint")[0];
    const drawn = b.resultAt ?? performance.now();
    return {
      wasm_arrived_ms: wasm ? wasm.responseEnd : null,
      first_contentful_paint_ms: fcp ? fcp.startTime : null,
      result_drawn_ms: drawn,
      longTask: Math.max(0, ...b.tasks.filter(([t]) => t <= drawn).map(([, d]) => d)),
      frameGap: Math.max(0, ...b.gaps.filter(([t]) => t <= drawn).map(([, d]) => d)),
    };
  });
  rows.push({ step: "cold first visit to the simulated result", ms: first.result_drawn_ms, longTask: first.longTask, frameGap: first.frameGap });
  notes.first_visit = first;
  if (traced) {
    await cdp.send("Tracing.end");
    await traced;
    notes.first_visit_main_thread = mainThread(trace, new globalThis.URL(URL_).host, first.result_drawn_ms);
    if (opt("--trace-out")) {
      (await import("node:fs")).writeFileSync(`${opt("--trace-out")}.${rate}x.json`, JSON.stringify({ traceEvents: trace }));
    }
  }
  if (flag("--first")) {
    await context.close();
    return { rows, notes, profile };
  }

  await step(page, "Simulate", async () => {
    const before = await page.getByRole("status").filter({ hasText: /^Simulated/ }).textContent();
    await page.getByRole("button", { name: "Simulate" }).click();
    await page.waitForFunction((b) => [...document.querySelectorAll('[role="status"]')].some((e) => /^Simulated/.test(e.textContent) && e.textContent !== b), before);
  }, rows);

  await page.getByRole("tab", { name: "Results" }).click();
  await settled(page);
  const signals = await page.locator("#results-signal option").evaluateAll((os) => os.map((o) => o.value));
  const s0 = await slices(page);
  await step(page, `switching every Results signal (${signals.length})`, async () => {
    for (const s of signals) {
      await page.selectOption("#results-signal", s);
      await settled(page);
    }
  }, rows);
  notes.results_slices = (await slices(page)) - s0;
  // Each chart's last draw (data-draw-ms: the plot built and drawn), with
  // the last signal's 5 s of data at n = 20; the 3D surface among them.
  notes.results_draw_ms = await drawTimes(page);

  // A 60 s record (twelve times the default's samples): each Results
  // chart's last draw again, to set beside the 5 s figures above (charts
  // decimate to their canvas's pixel columns, so the two should match).
  await page.getByRole("tab", { name: "Simulation" }).click();
  const duration = page.locator("#field-duration");
  const d0 = await duration.inputValue();
  await duration.fill("60");
  await step(page, "60 s record: Simulate", async () => {
    await page.getByRole("button", { name: "Simulate" }).click();
    await waitStatus(page, /^Simulated 60 s/);
  }, rows);
  await page.getByRole("tab", { name: "Results" }).click();
  await settled(page);
  // Redraw every chart once more with the last signal, as for 5 s.
  await step(page, "60 s record: switching every Results signal", async () => {
    for (const s of signals) {
      await page.selectOption("#results-signal", s);
      await settled(page);
    }
  }, rows);
  notes.results_draw_ms_60s = await drawTimes(page);
  await page.getByRole("tab", { name: "Simulation" }).click();
  await duration.fill(d0);
  await page.getByRole("button", { name: "Simulate" }).click();
  await waitStatus(page, /^Simulated 5 s/);
  await settled(page);

  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByRole("button", { name: "Generate data set" }).click();
  await waitStatus(page, /^Generated \d+ samples/);
  await settled(page);
  await step(page, "default NN training", async () => {
    await page.getByRole("button", { name: "Train network" }).click();
    await waitStatus(page, /^Trained /);
  }, rows);
  notes.nn = await page.getByText(/^Trained /).first().textContent();

  await page.getByRole("tab", { name: "GA model" }).click();
  await page.getByRole("button", { name: "Generate data set" }).click();
  await waitStatus(page, /^Generated \d+ samples/);
  await settled(page);
  await step(page, "default GA run", async () => {
    await page.getByRole("button", { name: "Run GA" }).click();
    await waitStatus(page, /^Trained GA/);
  }, rows);
  notes.ga = await page.getByText(/^Trained GA/).first().textContent();
  // A third model for the Validation step: a short GA of order 2.
  const order = page.getByLabel(/^Order of GA model/).first();
  const generations = page.getByLabel(/^Maximum number of generations/);
  const [o0, g0] = [await order.inputValue(), await generations.inputValue()];
  await order.fill("2");
  await generations.fill("20");
  await page.getByRole("button", { name: "Run GA" }).click();
  await page.waitForFunction(() => document.querySelectorAll('[aria-label="Models"] tbody tr').length >= 3, null, { timeout: 120000 });
  await settled(page);
  await order.fill(o0);
  await generations.fill(g0);

  await page.getByRole("tab", { name: "Sweep" }).click();
  await page.getByLabel(/^From/).fill("0");
  await page.getByLabel(/^To/).fill("0.1");
  await page.getByLabel(/^Steps/).fill("6");
  await step(page, "6-value payload sweep", async () => {
    await page.getByRole("button", { name: "Run sweep" }).click();
    await waitStatus(page, /^Swept 6 /);
  }, rows);

  await page.getByRole("tab", { name: "Simulation" }).click();
  await settled(page);
  const payload = page.locator("#field-payload");
  const p0 = await payload.inputValue();
  await step(page, "live mode: switch on, drag the payload slider (60 moves)", async () => {
    await page.getByRole("switch", { name: "Live" }).check();
    const box = await page.locator("#slider-payload").boundingBox();
    const y = box.y + box.height / 2;
    await page.mouse.move(box.x + 2, y);
    await page.mouse.down();
    for (let i = 1; i <= 60; i++) {
      await page.mouse.move(box.x + 2 + (box.width - 4) * (i / 60), y);
      await page.waitForTimeout(16);
    }
    await page.mouse.up();
    await page.waitForTimeout(300);
  }, rows);
  await page.getByRole("switch", { name: "Live" }).uncheck();
  await settled(page);
  // The arm of the NN and GA steps again, for the pair below.
  await payload.fill(p0);
  await settled(page);

  const v0 = await slices(page);
  await step(page, "Validation: open it, select each of three models", async () => {
    await page.getByRole("tab", { name: "Validation" }).click();
    await settled(page);
    const ids = await page.locator("#validation-model option").evaluateAll((os) => os.map((o) => o.value));
    for (const id of ids.slice(-3)) {
      await page.selectOption("#validation-model", id);
      await settled(page);
    }
  }, rows);
  notes.validation_slices = (await slices(page)) - v0;

  // Issue 25: the default NN training and GA run started together, each in
  // a worker of its own, against each alone (the steps above): the pair's
  // time over the longer one (the aim on 2 cores: under 1.6). The data set
  // is the page's one current data set, which the live mode replaced: each
  // section generates its own again first (the arm restored above, so the
  // same data as alone, and the same model: the statuses' SSE are printed
  // to compare), the NN's before the pair's clock starts, the GA's while
  // the network trains, as a student would (its time is printed apart).
  // The step ends when both sections say "Trained" and both models are
  // listed, not when one of them is done.
  const modelRows = () => page.evaluate(() => document.querySelectorAll('[aria-label="Models"] tbody tr').length);
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByRole("button", { name: "Generate data set" }).click();
  await waitStatus(page, /^Generated \d+ samples/);
  await settled(page);
  const m0 = await modelRows();
  const trained = (re) => page.evaluate((src) => [...document.querySelectorAll('[role="status"]')].map((e) => e.textContent).find((t) => new RegExp(src).test(t)) ?? null, re);
  await step(page, "default NN training and GA run together", async () => {
    await page.getByRole("button", { name: "Train network" }).click();
    await page.getByRole("tab", { name: "GA model" }).click();
    const g0 = await now(page);
    await page.getByRole("button", { name: "Generate data set" }).click();
    await waitStatus(page, /^Generated \d+ samples/);
    notes.pair_ga_data_ms = Math.round((await now(page)) - g0);
    await page.getByRole("button", { name: "Run GA" }).click();
    const running = page.getByRole("list", { name: "Running jobs" });
    await running.getByText("GA run").waitFor();
    await running.waitFor({ state: "detached", timeout: 300000 });
    await page.waitForFunction((n) => document.querySelectorAll('[aria-label="Models"] tbody tr').length >= n, m0 + 2, { timeout: 60000 });
  }, rows);
  notes.pair_models_added = (await modelRows()) - m0;
  notes.pair_ga = await trained("^Trained GA");
  await page.getByRole("tab", { name: "NN model" }).click();
  await settled(page);
  notes.pair_nn = await trained("^Trained MLP");
  // The same data and seed as alone: the same model, so the same work.
  const sse = (t) => t?.match(/validation free-run SSE ([\d.e+-]+)/)?.[1] ?? t?.match(/SSE ([\d.e+-]+)/)?.[1];
  notes.pair_same_nn_model = sse(notes.pair_nn) !== undefined && sse(notes.pair_nn) === sse(notes.nn);
  const ms = (name) => rows.find((r) => r.step === name).ms;
  const [nn, ga, pair] = [ms("default NN training"), ms("default GA run"), ms("default NN training and GA run together")];
  notes.pair = { nn_alone_ms: Math.round(nn), ga_alone_ms: Math.round(ga), pair_ms: Math.round(pair), pair_over_longer: Number((pair / Math.max(nn, ga)).toFixed(2)) };
  await context.close();
  return { rows, notes, profile };
}

/** The cold visit's main thread from a DevTools trace, navigation to the
 * result drawn: per kind of work its count, wall time and thread time
 * (ms; the thread time is the CPU the thread used, which the machine's
 * load does not stretch). Nested events are counted once, by the kind of
 * the outermost, but for the lazy compilation of wasm functions, which is
 * also counted apart ("of which": it happens inside script). */
function mainThread(events, host, endMs) {
  const nav = events.find((e) => e.name === "navigationStart" && JSON.stringify(e.args || {}).includes(host));
  if (!nav) return null;
  const end = nav.ts + endMs * 1000;
  const kinds = {
    "wasm.CompileLazy": "of which lazy wasm compile", "v8.wasm.compileConsume": "streaming wasm compile",
    "wasm.FinishStreaming": "streaming wasm compile", EvaluateScript: "script", "v8.compileModule": "script",
    FunctionCall: "script", RunMicrotasks: "script", TimerFire: "script", FireAnimationFrame: "script", EventDispatch: "script",
    UpdateLayoutTree: "style", Layout: "layout", PrePaint: "paint", Paint: "paint", Commit: "paint", Layerize: "paint",
    ParseHTML: "parse HTML", MinorGC: "GC", MajorGC: "GC",
  };
  const mine = events.filter((e) => e.pid === nav.pid && e.tid === nav.tid && e.ph === "X" && e.ts >= nav.ts && e.ts <= end);
  const sum = {};
  const add = (k, e) => {
    const r = (sum[k] ||= { n: 0, wall: 0, cpu: 0 });
    r.n += 1;
    r.wall += e.dur / 1000;
    r.cpu += (e.tdur ?? e.dur) / 1000;
  };
  // Outermost first: a kind's events inside another counted kind are skipped.
  const counted = mine.filter((e) => kinds[e.name]).sort((a, b) => a.ts - b.ts || b.dur - a.dur);
  let until = 0;
  for (const e of counted) {
    if (e.ts < until && e.name !== "wasm.CompileLazy") continue;
    if (e.name !== "wasm.CompileLazy") until = e.ts + e.dur;
    add(kinds[e.name], e);
  }
  for (const e of mine.filter((e) => e.name === "ThreadControllerImpl::RunTask")) add("all tasks", e);
  const r = (x) => Math.round(x);
  return Object.fromEntries(Object.entries(sum).map(([k, v]) => [k, { n: v.n, wall_ms: r(v.wall), cpu_ms: r(v.cpu) }]));
}

/** Self time per function of a CDP CPU profile, largest first. */
function summarise(profile, top = 18) {
  const self = new Map();
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const dt = profile.timeDeltas;
  const counts = new Map();
  profile.samples.forEach((id, i) => counts.set(id, (counts.get(id) || 0) + (dt[i] || 0)));
  for (const [id, us] of counts) {
    const f = byId.get(id).callFrame;
    const name = `${f.functionName || "(anonymous)"} ${f.url ? f.url.split("/").pop() : ""}`.trim();
    self.set(name, (self.get(name) || 0) + us);
  }
  return [...self].sort((a, b) => b[1] - a[1]).slice(0, top).map(([n, us]) => `${(us / 1000).toFixed(1).padStart(8)} ms  ${n}`);
}

const fmt = (v) => v.toFixed(0).padStart(6);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args: ARGS });
console.log(`${URL_} · Chromium ${browser.version()} · ${os.cpus().length} cores · load average before ${os.loadavg().map((l) => l.toFixed(2)).join(" ")}`);
for (const rate of RATES) {
  const { rows, notes, profile } = await run(browser, rate);
  console.log(`\nCPU throttling ${rate}×`);
  console.log("| step | time (ms) | longest task (ms) | longest frame gap (ms) |");
  console.log("|---|---:|---:|---:|");
  for (const r of rows) console.log(`| ${r.step} | ${fmt(r.ms)} | ${r.longTask ? fmt(r.longTask) : "  < 50"} | ${fmt(r.frameGap)} |`);
  console.log(JSON.stringify(notes));
  if (profile) console.log(`CPU profile of the cold first visit at ${rate}× (self time):\n${summarise(profile).join("\n")}`);
}
console.log(`\nload average after ${os.loadavg().map((l) => l.toFixed(2)).join(" ")}`);
await browser.close();
