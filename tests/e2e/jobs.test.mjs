// Issue 25: jobs that never lose work. A network trains while the GA runs
// (each section's job in its own worker), the running-jobs line in the
// header shows both from any section, a second job of the same section
// asks before it replaces the first, and a worker that dies mid-job is
// reported in its section with Retry, the curve so far and the earlier
// models kept.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, generateData, inkFraction } from "./helpers.mjs";

after(closeBrowser);

const running = (page) => page.getByRole("list", { name: "Running jobs" });
const models = (page) => page.getByRole("table", { name: "Models" });

/** The progress bar `name`'s value (done) as a number. */
async function done(page, name) {
  return Number(await page.getByRole("progressbar", { name }).getAttribute("aria-valuenow"));
}

test("a network and a GA started together both finish, and both models are listed", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  // The defaults: several seconds of training, so the GA starts while it runs.
  await page.getByRole("button", { name: "Train network" }).click();
  await running(page).getByText("NN training").waitFor();
  await page.getByRole("tab", { name: "GA model" }).click();
  // Seen from another section: the training's line and its Cancel.
  assert.equal(await running(page).getByRole("button", { name: "Cancel NN training" }).count(), 1);
  await page.getByRole("button", { name: "Run GA" }).click();
  await page.getByText(/^Trained GA/).waitFor({ timeout: 120000 });
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByText(/^Trained /).waitFor({ timeout: 120000 });
  const names = await models(page).locator("tbody tr td:first-child").allTextContents();
  assert.equal(names.length, 2, names.join(" | "));
  assert.equal(names.filter((n) => n.startsWith("GA ")).length, 1, names.join(" | "));
  // Nothing runs any more: the line is gone.
  await running(page).waitFor({ state: "detached" });
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a second training asks before it replaces the running one", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Epochs/).fill("100000");
  await page.getByLabel(/^Max validation failures/).fill("0");
  const train = page.getByRole("button", { name: "Train network" });
  await train.click();
  await page.waitForFunction(() => Number(document.querySelector('[aria-label="Training progress"]').getAttribute("aria-valuenow")) >= 3, null, { timeout: 60000 });
  await train.click();
  const dialog = page.getByRole("alertdialog", { name: "Replace the running training?" });
  await dialog.waitFor();
  // The safe choice has the focus; keeping it leaves the training running.
  assert.equal(await dialog.getByRole("button", { name: "Keep training" }).evaluate((b) => b === document.activeElement), true);
  const before = await done(page, "Training progress");
  await dialog.getByRole("button", { name: "Keep training" }).click();
  await dialog.waitFor({ state: "detached" });
  await page.waitForFunction((n) => Number(document.querySelector('[aria-label="Training progress"]').getAttribute("aria-valuenow")) > n, before, { timeout: 60000 });
  // Escape keeps it too.
  await train.click();
  await dialog.waitFor();
  await page.keyboard.press("Escape");
  await dialog.waitFor({ state: "detached" });
  assert.equal(await running(page).getByText("NN training").count(), 1);
  // Replace: a new training starts from its first epoch.
  const reached = await done(page, "Training progress");
  await train.click();
  await dialog.getByRole("button", { name: "Replace" }).click();
  await page.waitForFunction((n) => {
    const v = Number(document.querySelector('[aria-label="Training progress"]').getAttribute("aria-valuenow"));
    return v >= 1 && v < n;
  }, reached, { timeout: 60000 });
  await running(page).getByRole("button", { name: "Cancel NN training" }).click();
  await page.getByText(/^Cancelled after/).waitFor();
  await running(page).waitFor({ state: "detached" });
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a worker that dies mid-job is reported with Retry; the curve so far and the earlier models stay", async () => {
  // The test hook: the next NN job's worker traps (a wasm `unreachable`,
  // what an out-of-memory abort is) after 12 epochs.
  const { context, page, watch } = await openPage("?test-trap=nn:12");
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByRole("button", { name: "Run GA" }).click();
  await page.getByText(/^Trained GA/).waitFor({ timeout: 120000 });
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Epochs/).fill("40");
  await page.getByRole("button", { name: "Train network" }).click();
  const status = page.getByRole("status").filter({ hasText: "background worker stopped" });
  await status.waitFor({ timeout: 60000 });
  const text = await status.textContent();
  assert.match(text, /settings and models are kept/, text);
  assert.match(text, /Retry/, text);
  // What was received stays: the bar at the epochs done, the curve drawn.
  assert.ok((await done(page, "Training progress")) >= 1, text);
  assert.ok((await inkFraction(page, "Training error")) > 0.01, "the curve so far stays");
  // The settings are kept, and so is the earlier model.
  assert.equal(await page.getByLabel(/^Epochs/).inputValue(), "40");
  assert.match(await models(page).textContent(), /GA ARX/);
  assert.equal(await running(page).count(), 0, "nothing left running");
  await page.getByRole("button", { name: "Retry" }).click();
  await page.getByText(/^Trained /).waitFor({ timeout: 120000 });
  assert.equal(await models(page).locator("tbody tr").count(), 2, await models(page).textContent());
  assert.equal(await page.getByRole("button", { name: "Retry" }).count(), 0);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// Issue 25: the GA's best model so far travels with its progress; a worker
// that dies mid-run leaves it among the models, marked, and Retry runs the
// same request again.
test("a GA whose worker dies keeps its best model so far, marked; Retry succeeds", async () => {
  const { context, page, watch } = await openPage("?test-trap=ga:15");
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByRole("button", { name: "Run GA" }).click();
  const status = page.getByRole("status").filter({ hasText: "background worker stopped" });
  await status.waitFor({ timeout: 60000 });
  // Kept: listed as a model marked as the best so far of a stopped run.
  const kept = models(page).locator("tbody tr").filter({ hasText: "(best so far, run stopped)" });
  await kept.waitFor({ timeout: 30000 });
  assert.match(await kept.textContent(), /GA ARX ny=\d+ nu=\d+/);
  await page.getByText(/is kept: GA ARX .*\(best so far, run stopped\)\./).waitFor();
  assert.match(await page.getByText(/^Best model so far: GA ARX/).textContent(), /at generation \d+$/);
  await page.getByRole("button", { name: "Retry" }).click();
  await page.getByText(/^Trained GA/).waitFor({ timeout: 120000 });
  assert.equal(await models(page).locator("tbody tr").count(), 2, await models(page).textContent());
  assert.equal(await page.getByText(/^Best model so far/).count(), 0, "not shown once the run finished");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// Issue 25: a worker the browser stops without a word (no error event) is
// found by its silence: the section says it stopped answering, with Retry.
// The hook makes the worker stop posting mid-job, as a frozen one does.
test("a worker that goes silent mid-job is reported as not answering, with Retry", async () => {
  const { context, page, watch } = await openPage("?test-silence=ga:10");
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByRole("button", { name: "Run GA" }).click();
  // Progress arrived before the silence.
  await page.getByText(/^Best model so far: GA ARX/).waitFor({ timeout: 60000 });
  const status = page.getByRole("status").filter({ hasText: "worker stopped answering" });
  await status.waitFor({ timeout: 90000 });
  const text = await status.textContent();
  assert.match(text, /after \d+ of \d+/, text);
  assert.match(text, /settings and models are kept/, text);
  assert.equal(await running(page).count(), 0, "nothing left running");
  await models(page).locator("tbody tr").filter({ hasText: "(best so far, run stopped)" }).waitFor({ timeout: 30000 });
  await page.getByRole("button", { name: "Retry" }).click();
  await page.getByText(/^Trained GA/).waitFor({ timeout: 120000 });
  assert.deepEqual(watch.errors, []);
  await context.close();
});
