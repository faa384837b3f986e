// Timed jobs in the browser (issue targets). These print figures for the
// README; they assert only that each job completed, never a time.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

async function watchLongTasks(page) {
  await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push(e.duration);
    }).observe({ type: "longtask" });
  });
}
const longTasks = (page) => page.evaluate(() => window.__longTasks.splice(0));

test("page timings", async () => {
  const { context, page } = await openPage();
  const figures = {};
  figures.simulate = await simulate(page);
  await page.getByRole("button", { name: "Measure FD speed" }).click();
  figures.fd_speed = await page.getByText(/point-updates\/s/).textContent();

  await page.getByRole("tab", { name: "Results" }).click();
  await page.getByRole("img", { name: "3D motion" }).waitFor();
  figures.surface = await page.getByText(/^Drawn in/).textContent();
  // Switching the signal: time from the change to the next painted frame.
  figures.switch_ms = await page.evaluate(async () => {
    const select = document.getElementById("results-signal");
    const t0 = performance.now();
    select.value = "hub_velocity";
    select.dispatchEvent(new Event("change", { bubbles: true }));
    await new Promise((r) => requestAnimationFrame(() => r()));
    return (performance.now() - t0).toFixed(1);
  });

  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Data duration/).fill("15");
  await page.getByRole("button", { name: "Generate data set" }).click();
  figures.data = await page.getByText(/^Generated \d+ samples/).textContent();
  // The benchmark: LM, 5 hidden neurons, ny = nu = 4, ~3000 samples, 100 epochs.
  await page.getByLabel(/^Output lags ny/).fill("4");
  await page.getByLabel(/^Input lags nu/).fill("4");
  await page.getByLabel(/^Neurons in hidden layer 1/).fill("5");
  await page.getByLabel(/^Max validation failures/).fill("0");
  await page.getByLabel(/^Epochs/).fill("100");
  await page.getByLabel("Training", { exact: true }).selectOption({ label: "One-step only" });
  await page.getByLabel(/^Starts/).fill("1");
  await watchLongTasks(page);
  await page.getByRole("button", { name: "Train network" }).click();
  figures.train = await page.getByText(/^Trained /).textContent({ timeout: 120000 });
  figures.train_epochs = await page.getByRole("progressbar").getAttribute("aria-valuenow");
  figures.train_long_tasks = await longTasks(page);
  await page.getByLabel("Training", { exact: true }).selectOption({ label: "One-step, then free-run" });
  await page.getByLabel(/^Starts/).fill("3");
  await page.getByLabel(/^Max validation failures/).fill("6");

  await page.getByRole("tab", { name: "GA model" }).click();
  await watchLongTasks(page);
  await runGa(page);
  figures.ga = await page.getByText(/^Trained GA/).textContent();
  figures.ga_long_tasks = await longTasks(page);
  console.log("PAGE FIGURES " + JSON.stringify(figures, null, 1));
  assert.ok(figures.train.startsWith("Trained"));
  await context.close();
});

// Issues 13 and 15: the default NN training on the generated data set (15 s,
// 2933 samples, end acceleration, ny = nu = 10, every default) in the worker:
// its wall time with the worker's start, the main thread's long tasks and
// the largest gap between animation frames while it runs (no frame dropped:
// every gap ≤ 50 ms, asserted; the time is only printed).
test("default NN training: no dropped frame", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  await watchLongTasks(page);
  await page.evaluate(() => {
    window.__gaps = [];
    let last = performance.now();
    const tick = (t) => {
      window.__gaps.push(t - last);
      last = t;
      if (!window.__stopFrames) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await page.getByRole("button", { name: "Train network" }).click();
  const trained = await page.getByText(/^Trained /).textContent({ timeout: 120000 });
  // A few frames after the result, so its redraw is measured too.
  await page.waitForTimeout(300);
  const gaps = await page.evaluate(() => {
    window.__stopFrames = true;
    return window.__gaps.slice(1);
  });
  const figures = {
    trained,
    frames: gaps.length,
    max_frame_gap_ms: Math.max(...gaps).toFixed(1),
    long_tasks: await longTasks(page),
  };
  console.log("NN DEFAULT FIGURES " + JSON.stringify(figures, null, 1));
  assert.ok(gaps.length > 5, "frames were drawn while training");
  // The 50 ms bar: 17 ms here at load 2 (2026-12-17), asserted. The
  // worker's time (in `trained`): 3.4-4.0 s at load 5-6, 1.7-2.1x native
  // `flexarm identify` on the same data (README, NN section); not asserted.
  assert.ok(Math.max(...gaps) <= 50, `largest rAF gap ${Math.max(...gaps)} ms`);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
