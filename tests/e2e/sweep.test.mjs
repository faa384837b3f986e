// Issue 16: the Sweep section. A payload sweep runs across the workers with
// a progress bar while the page keeps painting; bad settings are refused
// beside their field with nothing run; the settings and the result are
// kept across reloads, settable from the URL and exported as CSV. The last
// test prints the speed-up figures for the README (it asserts no time).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, inkFraction, colourCount, watchJob, checkJob, jobMs } from "./helpers.mjs";

after(closeBrowser);

/** Runs the sweep and returns its status once this run (not an earlier one) is done. */
async function runSweep(page) {
  const sel = 'p[role="status"][data-started]';
  const before = await page.locator(sel).getAttribute("data-started");
  await page.getByRole("button", { name: "Run sweep" }).click();
  await page.waitForFunction(([sel, before]) => {
    const p = document.querySelector(sel);
    return p && p.getAttribute("data-started") !== before && /^Swept \d+/.test(p.textContent);
  }, [sel, before], { timeout: 120000 });
  return page.locator(sel).textContent();
}

test("a 6-value payload sweep completes in the workers with progress and its chart", async () => {
  const { context, page, watch } = await openPage("?segments=40");
  await page.getByRole("tab", { name: "Sweep" }).click();
  assert.equal(await page.getByLabel("Parameter", { exact: true }).inputValue(), "payload");
  assert.deepEqual(
    await page.getByLabel("Parameter", { exact: true }).locator("option").allTextContents(),
    ["Payload", "Hub inertia", "Length", "Thickness", "Damping"],
  );
  await page.getByLabel(/^From/).fill("0");
  await page.getByLabel(/^To/).fill("0.1");
  await page.getByLabel(/^Steps/).fill("6");
  await watchJob(page, "Sweep progress");
  const status = await runSweep(page);
  assert.match(status, /^Swept 6 payload values \(n = 40, 5 s each\) in \d+ ms on \d+ workers?$/);
  // In the workers (no main-thread task of the sweep's length), progress
  // while it ran; the frame gaps are printed, never asserted (tests/bench/).
  const figures = await checkJob(page, "sweep", jobMs(status));
  console.log(`SWEEP FIGURES ${JSON.stringify(figures)}`);
  assert.deepEqual(figures.progress_totals, [6]);
  assert.ok((await inkFraction(page, "Modes against parameter")) > 0.01, "chart drawn");
  assert.ok((await colourCount(page, "Modes against parameter")) > 6, "lines and points in colour");
  const table = page.getByRole("table", { name: "Sweep modes" });
  assert.equal(await table.locator("tbody tr").count(), 6);
  // Payload 0: analytic 11.85 Hz; the FD mode beside it within 1.5 %.
  const first = await table.locator("tbody tr").first().locator("td").allTextContents();
  assert.equal(first[1], "11.85");
  assert.ok(Math.abs(Number(first[2]) / 11.85 - 1) < 0.015, first.join(" "));
  assert.deepEqual(watch.errors, []);
  assert.deepEqual(watch.foreign, []);
  await context.close();
});

test("bad sweep settings are refused beside the field and nothing runs", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Sweep" }).click();
  const run = page.getByRole("button", { name: "Run sweep" });
  const cases = [
    ["#sweep-to", "-0.1", "#sweep-to-error", /^to \(kg\) must be a number in 0\.\.=10/],
    ["#sweep-to", "0", "#sweep-to-error", /^to \(kg\) must be greater than from \(0\), got 0$/],
    ["#sweep-steps", "1", "#sweep-steps-error", /^steps must be a whole number in 2\.\.=100, got '1'$/],
    ["#sweep-steps", "500", "#sweep-steps-error", /^steps must be a whole number in 2\.\.=100/],
    ["#sweep-from", "abc", "#sweep-from-error", /^from \(kg\) must be a number in 0\.\.=10, got 'abc'$/],
  ];
  for (const [input, text, error, pattern] of cases) {
    const field = page.locator(input);
    const before = await field.inputValue();
    await field.fill(text);
    assert.match(await page.locator(error).textContent(), pattern, `${input} = ${text}`);
    assert.equal(await field.getAttribute("aria-invalid"), "true");
    assert.ok(await run.isDisabled(), `Run sweep disabled for ${input} = ${text}`);
    await field.fill(before);
    assert.equal(await page.locator(error).textContent(), "");
  }
  // Over the point-update cap: n = 200, 100 values of 5 s.
  await page.getByRole("tab", { name: "Simulation" }).click();
  await page.getByLabel(/^Segments/).fill("200");
  await page.getByRole("tab", { name: "Sweep" }).click();
  await page.locator("#sweep-steps").fill("100");
  assert.match(await page.locator("#sweep-steps-error").textContent(), /the sweep would cost 4\.\d+e10 FD point updates, at most 5e9/);
  assert.ok(await run.isDisabled());
  // Submitting the form (Enter) runs nothing either.
  await page.locator("#sweep-steps").press("Enter");
  await page.waitForTimeout(200);
  assert.equal(await page.getByRole("progressbar", { name: "Sweep progress" }).count(), 0);
  assert.equal(await page.getByRole("status").filter({ hasText: /Swept/ }).count(), 0);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("sweep settings come from the URL; settings and result survive a reload; CSV export", async () => {
  const { context, page, watch } = await openPage("?sweep-param=hub-inertia&sweep-from=0.001&sweep-to=0.004&sweep-steps=3");
  await page.getByRole("tab", { name: "Sweep" }).click();
  assert.equal(await page.getByLabel("Parameter", { exact: true }).inputValue(), "hub-inertia");
  assert.equal(await page.getByLabel(/^From \(kg·m²\)/).inputValue(), "0.001");
  assert.equal(await page.getByLabel(/^Steps/).inputValue(), "3");
  await runSweep(page);
  assert.equal(await page.getByRole("table", { name: "Sweep modes" }).locator("tbody tr").count(), 3);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export sweep CSV" }).click(),
  ]);
  const csv = await fs.readFile(await download.path(), "utf8");
  assert.match(csv, /^hub-inertia \(kg·m²\),analytic_1_hz,analytic_2_hz,analytic_3_hz,fd_1_hz,fd_2_hz,fd_3_hz\n0\.001,/);
  assert.equal(csv.trim().split("\n").length, 4);

  await page.goto(page.url().split("?")[0] + "?tab=sweep");
  await page.getByRole("button", { name: "Run sweep" }).waitFor();
  assert.equal(await page.getByLabel("Parameter", { exact: true }).inputValue(), "hub-inertia");
  assert.equal(await page.getByLabel(/^To/).inputValue(), "0.004");
  assert.equal(await page.getByRole("table", { name: "Sweep modes" }).locator("tbody tr").count(), 3, "result kept");
  // The session file carries the result.
  const [session] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export session" }).click(),
  ]);
  const json = JSON.parse(await fs.readFile(await session.path(), "utf8"));
  assert.equal(json.sweep.param, "hub-inertia");
  assert.equal(json.sweep.values.length, 3);
  assert.equal(json.settings["sweep.steps"], "3");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("benchmark: a 16-value payload sweep (n = 40, 5 s each) on W workers against one", async () => {
  const { context, page } = await openPage("?segments=40&sweep-steps=16");
  await page.getByRole("tab", { name: "Sweep" }).click();
  const figures = { cores: await page.evaluate(() => navigator.hardwareConcurrency) };
  const timed = async (workers) => {
    await page.getByLabel(/^Workers/).fill(workers);
    const cold = await runSweep(page); // starts the workers
    const warm = await runSweep(page); // reuses them
    const ms = (s) => Number(s.match(/in (\d+) ms/)[1]);
    return { cold_ms: ms(cold), warm_ms: ms(warm), status: warm };
  };
  figures.one = await timed("1");
  figures.all = await timed("");
  figures.speedup_warm = (figures.one.warm_ms / figures.all.warm_ms).toFixed(2);
  figures.speedup_cold = (figures.one.cold_ms / figures.all.cold_ms).toFixed(2);
  console.log("SWEEP FIGURES " + JSON.stringify(figures, null, 1));
  assert.match(figures.all.status, /^Swept 16 payload values/);
  await context.close();
});
