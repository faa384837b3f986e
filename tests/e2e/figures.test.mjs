// Issue 26, "every chart has a text alternative (its figures) for a screen
// reader": each chart canvas is an image with its short name and an
// accessible description stating what it shows. The description is read
// as a screen reader gets it: from Chromium's accessibility tree (CDP
// Accessibility.getFullAXTree: the image's computed name and
// description), and checked against the figures the page prints in its
// tables (the Results statistics and spectral peaks, the Validation
// model comparison).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

/** Every image of the page's accessibility tree: name → description. */
async function imageDescriptions(page) {
  const cdp = await page.context().newCDPSession(page);
  const { nodes } = await cdp.send("Accessibility.getFullAXTree");
  await cdp.detach();
  const out = new Map();
  for (const n of nodes) {
    if (n.ignored || n.role?.value !== "image") continue;
    out.set(n.name?.value, n.description?.value || "");
  }
  return out;
}

/** Waits for the charts `names` of the open section, every chart drawn
 * (its description written) and the drawing queue idle. */
async function drawn(page, names) {
  await page.waitForFunction((names) => {
    const cs = [...document.querySelectorAll("canvas[role='img']")];
    const shown = new Set(cs.map((c) => c.getAttribute("aria-label")));
    return names.every((n) => shown.has(n))
      && cs.every((c) => c.dataset.drawn !== "0"
        && document.getElementById(c.getAttribute("aria-describedby"))?.textContent)
      && document.querySelector(".work-status")?.dataset.busy === "false";
  }, names);
}

/** The number after `label` in `text` ("highest 0.0123 at 1.5" → 0.0123). */
function numberAfter(text, label) {
  const m = text.match(new RegExp(`${label} ?(-?[0-9.]+(?:e-?[0-9]+)?)`));
  assert.ok(m, `"${label} <number>" in: ${text}`);
  return Number(m[1]);
}

/** Asserts that `value` (from a description, four significant digits)
 * is the number a table shows as `shown`: within half a unit of the
 * table's last digit, plus the description's own rounding. */
function sameAsShown(value, shown, what) {
  const text = shown.trim();
  const [mantissa, exp] = text.split("e");
  const decimals = (mantissa.split(".")[1] || "").length;
  const unit = 10 ** ((exp ? Number(exp) : 0) - decimals);
  const tol = unit / 2 + 5e-4 * Math.abs(value);
  assert.ok(Math.abs(value - Number(text)) <= tol, `${what}: ${value} against the table's ${text}`);
}

test("every chart is an image with its figures as its description, as the tables state them", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await drawn(page, ["Time response", "Spectrum"]);
  let d = await imageDescriptions(page);
  for (const name of ["Time response", "Spectrum"]) {
    assert.ok(d.has(name), `an image named ${name} among ${[...d.keys()]}`);
    assert.match(d.get(name), /from -?[0-9.e-]+ to [0-9.e-]+\./, `${name}: ${d.get(name)}`);
  }
  assert.match(d.get("Spectrum"), /^Power spectral density of .*Frequency \(Hz\) from 0 to/);
  assert.match(d.get("Spectrum"), /Marked: mode 1 at [0-9.]+, mode 2 at [0-9.]+/);
  assert.match(d.get("Spectrum"), /Peaks: [0-9.]+ Hz \(-?[0-9.]+ dB\)/);

  // Results: the time response's extremes are the statistics table's Min
  // and Max; the spectrum's first peak is the peaks table's first row.
  await page.getByRole("tab", { name: "Results" }).click();
  const results = ["Time response", "Spectrum", "Coherence", "Frequency response", "3D motion", "Arm animation"];
  await drawn(page, results);
  d = await imageDescriptions(page);
  const time = d.get("Time response");
  const stats = page.getByRole("table", { name: "Signal statistics" }).getByRole("row").nth(1).getByRole("cell");
  sameAsShown(numberAfter(time, "lowest"), await stats.nth(4).textContent(), "lowest of the time response against Min");
  sameAsShown(numberAfter(time, "highest"), await stats.nth(5).textContent(), "highest of the time response against Max");
  const peak = page.getByRole("table", { name: "Spectral peaks" }).getByRole("row").nth(1).getByRole("cell");
  sameAsShown(numberAfter(d.get("Spectrum"), "Peaks:"), await peak.nth(1).textContent(), "the first peak's frequency");
  sameAsShown(numberAfter(d.get("Spectrum"), "Hz \\("), await peak.nth(2).textContent(), "the first peak's level (dB)");
  for (const name of results) {
    assert.ok(d.get(name)?.length > 20, `${name} has a description: ${d.get(name)}`);
  }
  assert.match(d.get("3D motion"), /Position x from 0 to [0-9.]+ m, time t from 0 to [0-9.]+ s\. .*lowest -?[0-9.e-]+ at x = [0-9.]+ m, t = [0-9.]+ s; highest/);
  assert.match(d.get("Arm animation"), /^Top view at t = [0-9.]+ s\. Hub angle -?[0-9.e-]+ rad/);

  // Another signal: the descriptions follow (a screen reader is never
  // left with the last signal's figures).
  const before = d.get("Time response");
  const other = await page.locator("#results-signal option").nth(0).getAttribute("value");
  await page.selectOption("#results-signal", other);
  await page.waitForFunction((b) => {
    const c = [...document.querySelectorAll("canvas[role='img']")].find((e) => e.getAttribute("aria-label") === "Time response");
    return document.getElementById(c.getAttribute("aria-describedby")).textContent !== b;
  }, before);
  await drawn(page, results);
  d = await imageDescriptions(page);
  assert.notEqual(d.get("Time response"), before);
  const label = (await page.locator("#results-signal option").nth(0).textContent()).trim();
  assert.ok(d.get("Time response").toLowerCase().includes(label.toLowerCase().split(" (")[0]), `${label} in: ${d.get("Time response")}`);

  // Validation: the prediction's fit is the model table's test fit.
  await generateData(page, "GA model");
  await runGa(page);
  await page.getByRole("tab", { name: "Validation" }).click();
  await drawn(page, ["Actual and predicted", "φee correlation"]);
  d = await imageDescriptions(page);
  const actual = d.get("Actual and predicted");
  assert.match(actual, /Marked: test part → at [0-9.]+\./, actual);
  const fit = numberAfter(actual, "Fit of the model predicted output on the test part:");
  const header = await page.getByRole("table", { name: "Model comparison" }).getByRole("columnheader").allTextContents();
  const cells = page.getByRole("table", { name: "Model comparison" }).getByRole("row").nth(1).getByRole("cell");
  sameAsShown(fit, await cells.nth(header.indexOf("Test fit % (free run)")).textContent(), "the fit against the table's test fit (free run)");
  assert.match(d.get("φee correlation"), /95 % confidence band ±[0-9.]+\./);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
