// Issues 12 and 15 (GA section): the default GA run at order 6 (pole coding,
// free-run fitness, refinement) draws its poles in the z-plane and reports a
// stable model (max |pole| < 1) in the GA table and the model tables. The
// requestAnimationFrame gaps during the run and just after its result are
// measured and the bar (no gap over 50 ms) asserted: 17-33 ms on this
// 2-core machine at load 2 (2026-12-17, after the result was split into
// tasks, the stored data set kept apart and the job worker started ahead).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, inkFraction, chooseFile, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

test("default GA run at order 6: poles drawn, stable model, rAF gaps measured", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  await page.getByLabel(/^Order of GA model/).first().fill("6");
  assert.equal(await page.getByLabel("Coding", { exact: true }).inputValue(), "poles");
  assert.equal(await page.getByLabel("Fitness", { exact: true }).inputValue(), "mpo");
  assert.ok(await page.getByLabel("Memetic refinement").isChecked());
  await page.evaluate(() => {
    window.__gaps = [];
    window.__rafOn = true;
    let last = performance.now();
    const tick = (t) => {
      window.__gaps.push(t - last);
      window.__at = window.__at || [];
      window.__at.push([Math.round(t - (window.__click || t)), document.querySelector('[aria-label="GA progress"]')?.getAttribute("aria-valuenow")]);
      last = t;
      if (window.__rafOn) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await page.evaluate(() => { window.__click = performance.now(); });
  await runGa(page);
  // A few frames after the result, so its redraw is measured too.
  await page.waitForTimeout(300);
  const gaps = await page.evaluate(() => {
    window.__rafOn = false;
    return window.__gaps;
  });
  const worst = Math.max(...gaps);
  const at = await page.evaluate(() => window.__at);
  console.log(JSON.stringify(gaps.map((g, i) => [Math.round(g), ...at[i]]).filter((x) => x[0] > 25)));
  const status = await page.getByText(/^Trained GA/).textContent();
  console.log(`GA run: ${gaps.length} frames, largest rAF gap ${worst.toFixed(1)} ms; ${status}`);
  assert.ok(gaps.length > 10, `only ${gaps.length} frames measured`);
  assert.ok(worst <= 50, `rAF gap of ${worst.toFixed(1)} ms during the GA run`);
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
