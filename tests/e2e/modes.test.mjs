// Issue 27: from the models back to the arm. After an NN and a GA run on
// a generated data set, Validation shows "Error against horizon" with a
// line per model and its values as a table; every fit % names its horizon.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, inkFraction, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

test("Validation: error against horizon, a line per model; every fit % names its horizon", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  // A small network, quick to train.
  await page.getByLabel(/^Output lags ny/).fill("4");
  await page.getByLabel(/^Input lags nu/).fill("4");
  await page.getByLabel(/^Epochs/).fill("20");
  await page.getByLabel("Training", { exact: true }).selectOption({ label: "One-step only" });
  await page.getByLabel(/^Starts/).fill("1");
  await page.getByRole("button", { name: "Train network" }).click();
  await page.getByText(/^Trained /).waitFor({ timeout: 120000 });
  await page.getByRole("tab", { name: "GA model" }).click();
  await runGa(page);
  await page.getByRole("tab", { name: "Validation" }).click();

  // Error against horizon: a row (and a line) per model, 1 step … free run.
  await page.getByRole("heading", { name: "Error against horizon" }).waitFor();
  const values = page.getByRole("table", { name: "Error against horizon values" });
  await values.waitFor();
  const cols = await values.locator("thead th").allTextContents();
  assert.deepEqual(cols, ["Model", "1 step", "2 steps", "5 steps", "10 steps", "20 steps", "50 steps", "free run"]);
  await page.waitForFunction(() => document.querySelectorAll('table[aria-label="Error against horizon values"] tbody tr').length === 2);
  for (const row of await values.locator("tbody tr").all()) {
    const cells = await row.getByRole("cell").allTextContents();
    assert.equal(cells.length, 7, cells.join(" | "));
    for (const c of cells) assert.match(c, /^\d\.\d{4} \(-?\d+\.\d %\)$|^\d\.\d\de-\d \(\d+\.\d %\)$/, cells.join(" | "));
  }
  assert.ok((await inkFraction(page, "Error against horizon")) > 0.01, "horizon chart drawn");

  // Every fit % says its horizon.
  const compare = await page.getByRole("table", { name: "Model comparison" }).locator("thead").textContent();
  assert.match(compare, /Test fit % \(1 step\)/);
  assert.match(compare, /Test fit % \(free run\)/);
  assert.doesNotMatch(compare, /MPO fit|OSA fit/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("before any model, the horizon card says why it is empty", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "Validation" }).click();
  await page.getByRole("heading", { name: "Error against horizon" }).waitFor();
  await page.getByText(/^No model validated yet: each model's test error at every horizon/).waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});
