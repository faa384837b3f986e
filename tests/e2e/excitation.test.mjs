// Issue 28: the designed excitations on the Simulation form. A chirp's
// spectrum preview, before any run, shows the analytic modes its band
// covers, and the excitation check names them; the band is refused beside
// its field when the sample period cannot carry it; a multisine runs, its
// settings go into the copied link, and after the run the output check says
// whether the output drifts.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, inkFraction } from "./helpers.mjs";

after(closeBrowser);

const check = (page) => page.getByLabel("Experiment check");

test("a chirp's spectrum preview shows the modes it covers", async () => {
  const { context, page, watch } = await openPage();
  const excitation = page.getByLabel("Excitation", { exact: true });
  await excitation.selectOption({ label: "Chirp (linear)" });
  // A band instead of a pulse width.
  assert.equal(await page.getByLabel(/^Pulse width|clock period/).count(), 0);
  const low = page.getByLabel(/^Low frequency \(Hz\)/);
  const high = page.getByLabel(/^High frequency \(Hz\)/);
  assert.equal(await low.inputValue(), "0.5");
  await high.fill("20");
  // Mode 1 of the preset is 11.85 Hz (the analytic table), mode 2 above 20 Hz.
  await page.waitForFunction(() => /Excites mode 1 \(11\.85 Hz\); misses modes 2, 3, 4, 5/.test(
    document.querySelector('[aria-label="Experiment check"]')?.textContent ?? ""));
  assert.match(await check(page).textContent(), /crest factor 1\.4\d/);
  assert.ok((await inkFraction(page, "Torque spectrum (preview)")) > 0.01, "preview drawn");
  const before = await inkFraction(page, "Torque spectrum (preview)");
  await high.fill("90");
  await page.waitForFunction(() => /Excites modes 1, 2, 3 /.test(
    document.querySelector('[aria-label="Experiment check"]')?.textContent ?? ""));
  assert.notEqual(await inkFraction(page, "Torque spectrum (preview)"), before, "the preview follows the band");
  // Above the Nyquist frequency of the 5 ms sample period: refused beside the field.
  await high.fill("150");
  assert.match(await page.locator("#error-freq-high").textContent(), /high frequency \(Hz\) must be below the Nyquist frequency 97\.\d+ Hz/);
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isDisabled(), true);
  await high.fill("20");
  assert.match(await simulate(page), /^Simulated/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a multisine simulates, keeps its lines in the link, and the output check finds the hub's drift", async () => {
  const { context, page, watch } = await openPage();
  await page.getByLabel("Excitation", { exact: true }).selectOption({ label: "Multisine" });
  const lines = page.getByLabel(/^Lines/);
  await lines.fill("5000");
  assert.match(await page.locator("#error-lines").textContent(), /lines must be a whole number in 1\.\.=1000/);
  await lines.fill("300");
  assert.match(await page.locator("#error-lines").textContent(), /lines must be at most \d+: the band 0\.5–40 Hz holds/);
  await lines.fill("25");
  await page.getByLabel(/^Periods/).fill("4");
  await page.waitForFunction(() => /crest factor 1\.[4-7]\d/.test(
    document.querySelector('[aria-label="Experiment check"]')?.textContent ?? ""));
  assert.match(await simulate(page), /^Simulated/);
  await page.getByRole("button", { name: "Copy link" }).click();
  const copied = (await page.getByText(/^Link copied: /).textContent()).replace(/^Link copied: /, "");
  const url = new URL(copied);
  assert.equal(url.searchParams.get("excitation"), "multisine");
  assert.equal(url.searchParams.get("lines"), "25");
  assert.equal(url.searchParams.get("periods"), "4");
  await page.getByLabel("Output", { exact: true }).selectOption({ label: "Hub angle (rad)" });
  assert.match(await page.getByLabel("Trend check").textContent(), /Hub angle.* has a trend: its least-squares line explains \d+ %/);
  // The link opens the same form.
  const again = await openPage(url.search);
  assert.equal(await again.page.getByLabel(/^Lines/).inputValue(), "25");
  await again.context.close();
  assert.deepEqual(watch.errors, []);
  await context.close();
});
