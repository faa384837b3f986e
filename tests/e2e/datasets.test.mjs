// Issue 15 items 2 and 7: models remember the data set they were identified
// on (every model row, the Validation selector, exported model files, and
// validation on the model's own data); the first visit simulates the preset
// at once; the peak table says "no mode near" where no analytic mode is close.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, chooseFile } from "./helpers.mjs";

after(closeBrowser);

async function trained(page) {
  await page.getByRole("button", { name: "Train network" }).click();
  await page.getByText(/^Trained /).waitFor({ timeout: 120000 });
}

test("the first visit simulates the preset at once; peaks far from every mode say so", async () => {
  const { context, page, watch } = await openPage();
  const status = page.getByRole("status").filter({ hasText: "Simulated" });
  await status.waitFor({ timeout: 30000 });
  await page.getByRole("tab", { name: "Results" }).click();
  assert.equal(await page.getByText(/No data yet/).count(), 0);
  const rows = await page.getByRole("table", { name: "Spectral peaks" }).locator("tbody tr").allTextContents();
  assert.ok(rows.length > 0);
  let far = 0;
  for (const row of await page.getByRole("table", { name: "Spectral peaks" }).locator("tbody tr").all()) {
    const cells = await row.locator("td").allTextContents();
    const freq = Number(cells[1]);
    if (cells[3] === "no mode near") {
      far++;
    } else {
      const mode = Number(cells[3]);
      assert.ok(Math.abs(mode - freq) <= Math.max(0.05 * mode, 1), `${freq} Hz called mode ${mode}`);
    }
  }
  assert.ok(far > 0, `the PRBS bumps are not modes: ${rows.join(" | ")}`);
  assert.match(await page.getByText(/within 5 % of it/).textContent(), /no mode near/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

function table(rows) {
  let text = "";
  for (let k = 0; k < rows; k++) {
    const u = Math.sin(k / 3) > 0 ? 0.3 : -0.3;
    text += `  ${u.toExponential(7)}\t  ${(0.4 * Math.sin(k / 5) + 0.1 * u).toExponential(7)}\t\r\n`;
  }
  return text;
}

test("models name their data set; validation uses each model's own", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Epochs/).fill("5");
  await trained(page);

  await page.getByRole("tab", { name: "Results" }).click();
  await page.getByLabel("Import sample period (s)").fill("0.1");
  await chooseFile(page, "Import data", "arm_like.dat", table(600));
  await page.getByText("Imported 600 rows").waitFor();
  await page.getByRole("tab", { name: "NN model" }).click();
  // The default "torque" is not in the table: the choice follows the data,
  // and the job uses what the selects show (meta.input below), unpicked.
  assert.equal(await page.getByLabel("Input column").inputValue(), "column1");
  assert.equal(await page.getByLabel("Model output").inputValue(), "column2");
  await page.getByLabel(/^Output lags ny/).fill("8");
  await page.getByLabel(/^Input lags nu/).fill("8");
  await trained(page);

  const models = await page.getByRole("table", { name: "Models" }).locator("tbody tr").allTextContents();
  assert.equal(models.length, 2);
  assert.match(models[0], /simulation \(prbs seed 1, 5 s, payload 0 kg\)/);
  assert.match(models[1], /arm_like\.dat/);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export model" }).nth(1).click(),
  ]);
  const file = JSON.parse(await fs.readFile(await download.path(), "utf8"));
  assert.equal(file.meta.data_set, "arm_like.dat");
  assert.equal(file.meta.input, "column1");

  await page.getByRole("tab", { name: "Validation" }).click();
  const options = await page.getByLabel("Model", { exact: true }).locator("option").allTextContents();
  assert.match(options[0], /· simulation \(prbs/);
  assert.match(options[1], /· arm_like\.dat/);
  // Each row is built in a task of its own (ui::scheduler::Later): wait for both.
  const rows = page.getByRole("table", { name: "Model comparison" }).locator("tbody tr");
  await rows.nth(1).waitFor();
  const comparison = await rows.allTextContents();
  assert.match(comparison[0], /simulation \(prbs/);
  assert.match(comparison[1], /arm_like\.dat/);
  // The simulation's model is validated on the simulation, not on the file now loaded.
  await page.getByLabel("Model", { exact: true }).selectOption({ index: 0 });
  await page.getByText(/^Validated on its own data set: simulation \(prbs/).waitFor();
  await page.getByLabel("Model", { exact: true }).selectOption({ index: 1 });
  await page.getByText("Validated on its own data set: arm_like.dat.").waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});
