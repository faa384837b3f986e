// Issue 27: from the models back to the arm. After an NN and a GA run on
// a generated data set, Validation shows every model's frequency response
// over the estimate with the low-coherence band shaded, and "Error against
// horizon" with a line per model and its values as a table; every fit %
// names its horizon.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, inkFraction, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

/** Fraction of a canvas's pixels of the low-coherence shading (the band's
 * orange at 45 % over white, src/ui/plot.rs), within a few levels. */
async function shadedFraction(page, name) {
  const canvas = page.getByRole("img", { name, exact: true });
  return canvas.evaluate((c) => {
    const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] > 250 && Math.abs(data[i + 1] - 237) <= 3 && Math.abs(data[i + 2] - 209) <= 3) n++;
    }
    return n / (data.length / 4);
  });
}

test("Validation: frequency responses over the estimate, error against horizon; every fit % names its horizon", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "NN model");
  // A small network, quick to train: its line is the free run's response.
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

  // Every model's frequency response, the low-coherence band shaded and listed.
  await page.getByRole("heading", { name: "Model frequency response" }).waitFor();
  await page.getByLabel("Low-coherence bands").waitFor();
  assert.ok((await inkFraction(page, "Model frequency response")) > 0.02, "magnitude drawn");
  assert.ok((await inkFraction(page, "Model phase response")) > 0.02, "phase drawn");
  const bands = await page.getByLabel("Low-coherence bands").textContent();
  assert.match(bands, /Coherence below 0\.8 \(shaded\): \d+\.\d+–\d+\.\d+ Hz/, bands);
  assert.ok((await shadedFraction(page, "Model frequency response")) > 0.002, "band shaded");
  const legend = await page.getByLabel("Model frequency response lines").textContent();
  assert.match(legend, /its free run/, legend);
  assert.match(legend, /GA/, legend);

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

test("before any model, each card says why it is empty", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "Validation" }).click();
  await page.getByRole("heading", { name: "Error against horizon" }).waitFor();
  await page.getByText(/^No model validated yet: each model's test error at every horizon/).waitFor();
  await page.getByText(/^No model yet: each model's frequency response over the estimate/).waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});
