// Issue 29: the hub's friction and drive limits in the Simulation form
// (units, ranges, the friction preset, the link keys) and the polynomial
// NARX model (FROLS) in the NN section: its terms table, equation and
// criterion curve.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, generateData, inkFraction } from "./helpers.mjs";

after(closeBrowser);

const HUB = [
  ["Coulomb friction (N·m)", "0.01", "0..=10 N·m"],
  ["Viscous friction (N·m·s)", "0.002", "0..=10 N·m·s"],
  ["Motor torque limit (N·m)", "0.04", "0..=100 N·m"],
  ["Dead zone (N·m)", "0.004", "0..=10 N·m"],
];

test("the hub's friction and drive fields have units and ranges; the friction preset fills them", async () => {
  const { context, page, watch } = await openPage();
  const hub = page.getByRole("group", { name: "Hub and drive" });
  for (const [label, , range] of HUB) {
    const field = hub.getByLabel(label, { exact: true });
    assert.equal(await field.inputValue(), "0", `${label} is off by default`);
    const title = await hub.locator("label", { hasText: label }).getAttribute("title");
    assert.ok(title.includes(`valid ${range}`), `${label}: ${title}`);
  }
  const linear = await simulate(page);
  await page.getByRole("button", { name: "Friction preset" }).click();
  for (const [label, value] of HUB) {
    assert.equal(await hub.getByLabel(label, { exact: true }).inputValue(), value, label);
  }
  assert.equal(await page.getByLabel(/^Length/).inputValue(), "0.96", "the rest is the Sheffield arm");
  const status = await simulate(page);
  assert.match(status, /^Simulated 5 s/);
  // A value out of range is refused beside its field, naming unit and range.
  await hub.getByLabel("Dead zone (N·m)", { exact: true }).fill("11");
  assert.match(await page.locator("#error-dead-zone").textContent(), /dead zone \(N·m\) must be a number in 0\.\.=10, got '11'/);
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isDisabled(), true);
  await page.getByRole("button", { name: "Reset to preset" }).first().click();
  assert.equal(await hub.getByLabel("Coulomb friction (N·m)", { exact: true }).inputValue(), "0");
  assert.ok(linear.length > 0);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the link keys of the hub are the CLI's option names", async () => {
  const { context, page, watch } = await openPage("?coulomb-friction=0.02&motor-torque-limit=0.03");
  const hub = page.getByRole("group", { name: "Hub and drive" });
  assert.equal(await hub.getByLabel("Coulomb friction (N·m)", { exact: true }).inputValue(), "0.02");
  assert.equal(await hub.getByLabel("Motor torque limit (N·m)", { exact: true }).inputValue(), "0.03");
  assert.equal(await hub.getByLabel("Dead zone (N·m)", { exact: true }).inputValue(), "0");
  assert.match(await simulate(page), /^Simulated/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a polynomial NARX model: terms table, equation, criterion curve, validation and model file", async () => {
  const { context, page, watch } = await openPage("?coulomb-friction=0.01&dead-zone=0.004");
  await simulate(page);
  await generateData(page, "NN model");
  await page.getByLabel("Network type").selectOption({ label: "Polynomial NARX (FROLS)" });
  await page.getByLabel(/^Output lags ny/).fill("4");
  await page.getByLabel(/^Input lags nu/).fill("4");
  // A refused degree is explained with its range and blocks training.
  await page.getByLabel(/^Polynomial degree/).fill("4");
  assert.match(await page.getByRole("alert").filter({ hasText: "polynomial degree" }).textContent(),
    /polynomial degree must be a whole number in 1\.\.=3, got '4'/);
  assert.equal(await page.getByRole("button", { name: "Train network" }).isDisabled(), true);
  await page.getByLabel(/^Polynomial degree/).fill("2");
  await page.getByLabel("Information criterion").selectOption("bic");
  await page.getByRole("button", { name: "Train network" }).click();
  const trained = await page.getByText(/^Trained Polynomial NARX degree 2/).textContent({ timeout: 120000 });
  assert.match(trained, /terms/);
  const table = page.getByRole("table", { name: "Polynomial NARX terms" });
  const rows = await table.locator("tbody tr").count();
  assert.ok(rows >= 1 && rows <= 20, `${rows} terms`);
  const first = await table.locator("tbody tr").first().locator("td").allTextContents();
  assert.match(first[1], /^(1|[yu]\(k(-\d+)?\)(\^\d)?)+$/, first.join("|"));
  assert.match(first[2], /^-?\d\.\d{6}e-?\d+$/);
  const sum = Number((await table.locator("tfoot td").last().textContent()).trim());
  assert.ok(sum > 0.5 && sum <= 1, `Σ ERR ${sum}`);
  const equation = await page.getByLabel("Model equation").textContent();
  assert.match(equation, /^y\(k\) = /);
  assert.ok((await inkFraction(page, "Criterion per number of terms")) > 0.01, "criterion curve drawn");
  // Validated like every model.
  await page.getByRole("button", { name: "Model validation" }).click();
  const comparison = await page.getByRole("table", { name: "Model comparison" }).textContent();
  assert.match(comparison, /Polynomial NARX degree 2/);
  assert.match(await page.getByLabel("Correlation verdict").textContent(), /this model (passes|is rejected)/);
  // The model file carries the terms.
  await page.getByRole("tab", { name: "NN model" }).click();
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export model" }).first().click(),
  ]);
  const file = JSON.parse(await fs.readFile(await download.path(), "utf8"));
  assert.equal(file.model.kind, "poly");
  assert.equal(file.meta.method, "frols");
  assert.equal(file.model.terms.length, rows);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
