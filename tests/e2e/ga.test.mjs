// Issues 12, 15 and 24 (GA section): the default GA run at order 6 (pole
// coding, free-run fitness, refinement) draws its poles in the z-plane and
// reports a stable model (max |pole| < 1) in the GA table and the model
// tables. It runs in the worker: no main-thread task of the job's length,
// progress arriving while it runs (helpers' checkJob); the frame gaps and
// long tasks are printed, never asserted (tests/bench/ measures them).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, inkFraction, chooseFile, generateData, runGa, watchJob, checkJob, jobMs } from "./helpers.mjs";

after(closeBrowser);

test("default GA run at order 6 in the worker: poles drawn, stable model", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByLabel(/^Order of GA model/).first().fill("6");
  assert.equal(await page.getByLabel("Coding", { exact: true }).inputValue(), "poles");
  assert.equal(await page.getByLabel("Fitness", { exact: true }).inputValue(), "mpo");
  assert.ok(await page.getByLabel("Memetic refinement").isChecked());
  await watchJob(page, "GA progress");
  await runGa(page);
  // A few frames after the result, so its redraw is watched too.
  await page.waitForTimeout(300);
  const status = await page.getByText(/^Trained GA/).textContent();
  // The validation, the model tables, then the charts: three slices at least.
  const figures = await checkJob(page, "GA run", jobMs(status), 3);
  console.log(`GA run: ${status}; ${JSON.stringify(figures)}`);
  assert.match(status, /ny=6 nu=6/);
  assert.ok((await inkFraction(page, "GA fitness")) > 0.01);
  assert.ok((await inkFraction(page, "GA model poles")) > 0.01);
  const cmp = await page.getByRole("table", { name: "GA against least squares" }).textContent();
  const m = cmp.match(/max \|pole\| \(GA model\)([0-9.]+)/);
  assert.ok(m, cmp);
  assert.ok(Number(m[1]) < 1, `max |pole| ${m[1]}`);
  const models = await page.getByRole("table", { name: "Models" }).textContent();
  assert.match(models, /max \|pole\|/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// The trained models are part of the kept state and of session files (their
// model files carried as they are): a model survives a reload, and a session
// exported with it brings it back after the model was removed.
test("a trained model survives a reload and a session file round trip", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByLabel(/^Order of GA model/).first().fill("2");
  await page.getByLabel(/^Maximum number of generations/).fill("5");
  await runGa(page);
  const models = page.getByRole("table", { name: "Models" });
  const row = (await models.textContent()).match(/GA [^·]*· [a-z_]+/);
  assert.ok(row, await models.textContent());
  await page.reload();
  await page.getByRole("tab", { name: "GA model" }).click();
  assert.ok((await models.textContent()).includes(row[0]), "the model after a reload");
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export session" }).click(),
  ]);
  const text = await fs.readFile(await download.path(), "utf8");
  const session = JSON.parse(text);
  assert.equal(session.models.length, 1);
  assert.equal(session.models[0].format, "flexarm-model");
  await models.getByRole("button", { name: "Remove" }).click();
  assert.ok(!(await models.textContent()).includes(row[0]), "the model after Remove");
  await chooseFile(page, "Import session", "session.json", text);
  await page.getByRole("tab", { name: "GA model" }).click();
  await page.waitForFunction(
    (name) => document.querySelector('[aria-label="Models"]')?.textContent.includes(name),
    row[0],
  );
  assert.deepEqual(watch.errors, []);
  await context.close();
});
