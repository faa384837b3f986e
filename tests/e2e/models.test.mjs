// Issues 5–7: a network trained in the worker (progress bar to its maximum,
// curve drawn, Cancel stops), a GA run, and the five correlation plots with
// their bands in Validation.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, inkFraction, chooseFile, generateData } from "./helpers.mjs";

after(closeBrowser);

async function progressDone(page, name, timeout = 120000) {
  const bar = page.getByRole("progressbar", { name });
  await page.waitForFunction(
    (n) => {
      const b = [...document.querySelectorAll('[role="progressbar"]')].find((e) => e.getAttribute("aria-label") === n);
      return b && Number(b.getAttribute("aria-valuenow")) >= Number(b.getAttribute("aria-valuemax")) && Number(b.getAttribute("aria-valuemax")) > 1;
    },
    name,
    { timeout },
  );
  return [await bar.getAttribute("aria-valuenow"), await bar.getAttribute("aria-valuemax")];
}

test("train a network on the preset, then validate it", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  await page.getByLabel(/^Epochs/).fill("30");
  await page.getByRole("button", { name: "Train network" }).click();
  const status = await page.getByText(/^Trained /).textContent({ timeout: 120000 });
  // The bar ends at the epochs actually run (phases stop early), not the budget.
  const bar = page.getByRole("progressbar", { name: "Training progress" });
  const now = Number(await bar.getAttribute("aria-valuenow"));
  const max = Number(await bar.getAttribute("aria-valuemax"));
  const ran = Number(status.match(/, (\d+) epochs/)[1]);
  assert.equal(now, ran, status);
  assert.ok(now < max, `${now} of ${max}`);
  // The page says which start and training won, or that least squares was kept.
  assert.match(status, /start \d+ \(.*\) after (free-run|one-step) training|least-squares ARX kept/);
  assert.ok((await inkFraction(page, "Training error")) > 0.01);
  await page.getByRole("button", { name: "Model validation" }).click();
  for (const n of ["φee", "φue", "φu²e", "φu²e²", "φe(eu)"]) {
    assert.ok((await inkFraction(page, `${n} correlation`)) > 0.01, `${n} drawn`);
  }
  assert.ok((await inkFraction(page, "Actual and predicted")) > 0.01);
  const table = await page.getByRole("table", { name: "Model comparison" }).textContent();
  assert.match(table, /MLP/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the NN choices reach the trained model: trainer, initial weights, selection, training", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel("Training algorithm").selectOption({ label: "Adam" });
  await page.getByLabel("Initial weights").selectOption({ label: "Random (Nguyen–Widrow)" });
  await page.getByLabel(/^Keep the weights of the best/).selectOption({ label: "Free-run validation error" });
  await page.getByLabel(/^Epochs/).fill("20");
  await page.getByLabel("Training", { exact: true }).selectOption({ label: "One-step only" });
  await page.getByRole("button", { name: "Train network" }).click();
  await page.getByText(/^Trained /).waitFor({ timeout: 120000 });
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export model" }).first().click(),
  ]);
  const file = JSON.parse(await fs.readFile(await download.path(), "utf8"));
  assert.equal(file.meta.method, "mlp");
  assert.equal(file.meta.init, "random");
  assert.equal(file.meta.selection, "free-run");
  assert.equal(file.meta.trainer, "adam");
  assert.equal(file.meta.training, "one-step");
  assert.ok(file.meta.winner, "the model file says which start won");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a kept RBF centre selection shows as kept after a tab switch and a reload", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel("Network type").selectOption({ label: "Radial basis functions" });
  await page.getByLabel("Centre selection").selectOption({ label: "Orthogonal least squares" });
  await page.getByRole("tab", { name: "Simulation" }).click();
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel("Centre selection").inputValue(), "ols", "after a tab switch");
  await page.reload();
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel("Centre selection").inputValue(), "ols", "after a reload");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("picking a model output sets its recommended lags; kept lags survive a reload", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel(/^Output lags ny/).inputValue(), "10", "end acceleration");
  await page.getByLabel("Model output").selectOption("hub_velocity");
  assert.equal(await page.getByLabel(/^Output lags ny/).inputValue(), "12");
  assert.equal(await page.getByLabel(/^Input lags nu/).inputValue(), "12");
  await page.getByLabel(/^Output lags ny/).fill("7");
  await page.reload();
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel("Model output").inputValue(), "hub_velocity");
  assert.equal(await page.getByLabel(/^Output lags ny/).inputValue(), "7", "the kept value, not the recommended one");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a long controller run goes in slices and Cancel run stops it", async () => {
  const { context, page, watch } = await openPage("?segments=200&duration=30");
  await page.getByRole("tab", { name: "Control" }).click();
  await page.getByRole("button", { name: "Run controller" }).click();
  await page.getByText(/^Running the controller… \d+ %/).waitFor();
  await page.getByRole("button", { name: "Cancel run" }).click();
  await page.getByText("Controller run cancelled.").waitFor();
  await page.waitForTimeout(300);
  assert.equal(await page.getByText(/^Running the controller/).count(), 0, "nothing runs after Cancel");
  assert.equal(await page.getByRole("button", { name: "Cancel run" }).isDisabled(), true);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("Cancel stops a long training job and the page stays usable", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Epochs/).fill("100000");
  await page.getByLabel(/^Max validation failures/).fill("0");
  await page.getByLabel(/^Neurons in hidden layer 1/).fill("8");
  await page.getByRole("button", { name: "Train network" }).click();
  await page.waitForFunction(() => Number(document.querySelector('[role="progressbar"]').getAttribute("aria-valuenow")) >= 2, null, { timeout: 60000 });
  await page.getByRole("button", { name: "Cancel", exact: true }).click();
  await page.getByText(/^Cancelled after/).waitFor();
  const before = await page.getByRole("progressbar").getAttribute("aria-valuenow");
  await page.waitForTimeout(1000);
  assert.equal(await page.getByRole("progressbar").getAttribute("aria-valuenow"), before, "no progress after Cancel");
  await page.getByRole("tab", { name: "Simulation" }).click();
  assert.match(await simulate(page), /^Simulated/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("Run GA: the progress bar reaches its maximum and the curve is drawn", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByRole("button", { name: "Run GA" }).click();
  const [now, max] = await progressDone(page, "GA progress");
  assert.equal(now, "100");
  assert.equal(max, "100");
  await page.getByText(/^Trained GA/).waitFor();
  assert.ok((await inkFraction(page, "GA fitness")) > 0.01);
  const cmp = await page.getByRole("table", { name: "GA against least squares" }).textContent();
  assert.match(cmp, /Least-squares/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the Control section runs with the typed gains and refuses one out of range beside its field", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Control" }).click();
  const run = page.getByRole("button", { name: "Run controller" });
  const kp = page.getByLabel(/^Kp/);
  await kp.fill("-1");
  const field = kp.locator("xpath=ancestor::div[contains(@class,'field')][1]");
  assert.match(await field.textContent(), /kp \(N·m\/rad\) must be a number in 0\.\.=10000, got '-1'/);
  assert.equal(await run.isDisabled(), true, "a refused Kp blocks the run");
  await kp.fill("12");
  await page.getByLabel(/^Kd/).fill("0.5");
  await run.click();
  await page.getByText(/^Ran .* in \d+ ms/).waitFor();
  // The design is labelled with the gains it ran with.
  assert.match(await page.getByRole("table", { name: "Controller figures" }).textContent(), /PD 12\/0\.5/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the Control section runs a PD move, draws it and overlays a shaped design", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Control" }).click();
  await page.getByRole("button", { name: "Run controller" }).click();
  await page.getByText(/^Ran .* in \d+ ms/).waitFor();
  for (const name of ["Hub angle and reference", "End deflection", "Control torque"]) {
    assert.ok((await inkFraction(page, name)) > 0.01, `${name} drawn`);
  }
  await page.getByRole("button", { name: "Keep as reference design" }).click();
  await page.getByLabel("Shaper", { exact: true }).selectOption({ index: 1 });
  await page.getByRole("button", { name: "Run controller" }).click();
  await page.getByText(/^Ran .* in \d+ ms/).waitFor();
  const figures = await page.getByRole("table", { name: "Controller figures" }).textContent();
  assert.match(figures, /Settling time/);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export CSV" }).click(),
  ]);
  const csv = await fs.readFile(await download.path(), "utf8");
  const header = csv.split("\n").find((l) => !l.startsWith("#"));
  assert.match(header, /^t,torque,hub_angle,.*,reference$/);
  // ... and it imports again as data.
  await page.getByRole("tab", { name: "Results" }).click();
  await chooseFile(page, "Import data", "flexarm-control.csv", csv);
  await page.getByText(/^Imported \d+ rows/).waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});
