// Issue 17: the Validation section states its rule and level in one line,
// gives each correlation test its p-value, and shows an ARX model's
// coefficients with their standard errors in the model table.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, inkFraction, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

test("a GA ARX model: the calibrated verdict, p-values and coefficient standard errors", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  await runGa(page);
  await page.getByRole("tab", { name: "Validation" }).click();
  const rule = await page.getByLabel("Correlation verdict").textContent();
  assert.match(rule, /portmanteau χ² per test/);
  assert.match(rule, /Holm/);
  assert.match(rule, /family-wise level 5 %: this model (passes|is rejected)/);
  for (const n of ["φee", "φue", "φe(eu)"]) {
    assert.ok((await inkFraction(page, `${n} correlation`)) > 0.01, `${n} drawn`);
  }
  const table = page.getByRole("table", { name: "Model comparison" });
  const text = await table.textContent();
  assert.match(text, /(pass|fail) p=\d/);
  assert.match(text, /ARX coefficients ± SE/);
  const summary = table.locator("summary").first();
  assert.match(await summary.textContent(), /^\d+ ± SE$/);
  await summary.click();
  const lines = (await table.locator("details pre").first().textContent()).split("\n");
  assert.ok(lines.length >= 2, lines.join("|"));
  for (const l of lines) assert.match(l, /^[ab]\d+ -?\d\.\d{4}e-?\d+ ± \d\.\de-?\d+$/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// Issue 15 items 3 and 4: coherence and frequency response in Results; the
// k-steps-ahead prediction and a model's frequency response in Validation.
test("Results draws Coherence and Frequency response; Validation offers k steps ahead", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "Results" }).click();
  for (const n of ["Coherence", "Frequency response"]) {
    assert.ok((await inkFraction(page, n)) > 0.02, `${n} drawn`);
  }
  await generateData(page, "GA model");
  await runGa(page);
  await page.getByRole("tab", { name: "Validation" }).click();
  const kind = page.getByLabel("Prediction", { exact: true });
  assert.equal(await page.getByLabel("Horizon (samples)").count(), 0, "no horizon field for MPO");
  await kind.selectOption({ label: "k steps ahead" });
  const horizon = page.getByLabel("Horizon (samples)");
  await horizon.fill("0");
  await page.getByText(/horizon \(samples\) must be a whole number in 1\.\.=1000, got '0'/).waitFor();
  await horizon.fill("5");
  assert.ok((await inkFraction(page, "Actual and predicted")) > 0.02);
  assert.ok((await inkFraction(page, "Model frequency response")) > 0.02);
  // Kept across a reload, like the other Validation choices.
  await page.reload();
  await page.getByRole("tab", { name: "Validation" }).click();
  assert.equal(await page.getByLabel("Horizon (samples)").inputValue(), "5");
  assert.deepEqual(watch.errors, []);
  await context.close();
});
