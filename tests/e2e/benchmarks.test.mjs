// Timed jobs in the browser (issue targets). These print figures for the
// README; they assert only that each job completed, never a time.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, generateData, runGa, watchJob, checkJob, jobMs } from "./helpers.mjs";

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

// Issues 13, 15 and 24: the default NN training on the generated data set
// (15 s, 2933 samples, end acceleration, ny = nu = 10, every default) runs in
// the worker: no main-thread task of the job's length, its progress arriving
// while it runs (helpers' checkJob). Its wall time, the main thread's long
// tasks and the largest gap between animation frames are printed, never
// asserted: they depend on the machine's load (tests/bench/ measures them).
test("default NN training runs in the worker with progress", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  await watchJob(page, "Training progress");
  await page.getByRole("button", { name: "Train network" }).click();
  const trained = await page.getByText(/^Trained /).textContent({ timeout: 120000 });
  // A few frames after the result, so its redraw is watched too.
  await page.waitForTimeout(300);
  // The validation, the model tables, then the charts: three slices at least.
  const figures = await checkJob(page, "NN training", jobMs(trained), 3);
  console.log("NN DEFAULT FIGURES " + JSON.stringify({ trained, ...figures }, null, 1));
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// Issue 25: the default NN training and the default GA run, each alone and
// then started together (each in a worker of its own). The pair's wall
// time against the longer one alone is printed, never asserted (the aim on
// 2 cores: under 1.6×); the test asserts that both finished.
test("NN training and GA run together, against each alone", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  const running = page.getByRole("list", { name: "Running jobs" });
  const train = page.getByRole("button", { name: "Train network" });
  await train.click();
  const nnAlone = jobMs(await page.getByText(/^Trained /).textContent({ timeout: 120000 }));
  await page.getByRole("tab", { name: "GA model" }).click();
  await runGa(page);
  const gaAlone = jobMs(await page.getByText(/^Trained GA/).textContent());
  await page.getByRole("tab", { name: "NN model" }).click();
  const t0 = await page.evaluate(() => performance.now());
  await train.click();
  await page.getByRole("tab", { name: "GA model" }).click();
  await page.getByRole("button", { name: "Run GA" }).click();
  await running.getByText("GA run").waitFor();
  await running.waitFor({ state: "detached", timeout: 120000 });
  const pairMs = Math.round((await page.evaluate(() => performance.now())) - t0);
  const gaPair = jobMs(await page.getByText(/^Trained GA/).textContent());
  await page.getByRole("tab", { name: "NN model" }).click();
  const nnPair = jobMs(await page.getByText(/^Trained /).textContent());
  const longer = Math.max(nnAlone, gaAlone);
  console.log("PAIR FIGURES " + JSON.stringify({
    nn_alone_ms: nnAlone, ga_alone_ms: gaAlone, nn_in_pair_ms: nnPair, ga_in_pair_ms: gaPair,
    pair_ms: pairMs, pair_over_longer: Number((pairMs / longer).toFixed(2)),
  }, null, 1));
  assert.equal(await page.getByRole("table", { name: "Models" }).locator("tbody tr").count(), 4);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
