// Issue 2 (foundation) and issue 3 (web app): the page loads with the
// Sheffield preset, validates fields beside them, simulates, keeps state,
// takes settings from the URL and works offline.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, inkFraction, BASE } from "./helpers.mjs";

after(closeBrowser);

test("the preset loads, simulates and reports its wall time", async () => {
  const { context, page, watch } = await openPage();
  assert.equal(await page.getByLabel(/^Length/).inputValue(), "0.96");
  assert.equal(await page.getByLabel(/^Hub inertia/).inputValue(), "0.00058598");
  const status = await simulate(page);
  assert.match(status, /^Simulated 5 s .* in \d+ ms$/);
  assert.ok((await inkFraction(page, "Time response")) > 0.01, "time plot drawn");
  const modes = await page.getByRole("table", { name: "Analytic natural frequencies" }).textContent();
  assert.match(modes, /11\.85/);
  assert.deepEqual(watch.errors, []);
  assert.deepEqual(watch.foreign, []);
  await context.close();
});

test("a long run goes in slices: its progress shows, Cancel stops it, a rerun completes", async () => {
  const { context, page, watch } = await openPage();
  await page.getByLabel(/^Segments/).fill("200");
  await page.getByLabel(/^Duration/).fill("30");
  await page.getByRole("button", { name: "Simulate" }).click();
  const bar = page.getByRole("progressbar", { name: "Simulation progress" });
  await bar.waitFor();
  // Δt = 2.436 µs at n = 200: some 12.3 million FD steps.
  assert.ok(Number(await bar.getAttribute("aria-valuemax")) > 12e6);
  await page.waitForFunction(() => {
    const b = document.querySelector('[aria-label="Simulation progress"]');
    return b && Number(b.getAttribute("aria-valuenow")) > 0;
  });
  await page.getByRole("button", { name: "Cancel simulation" }).click();
  const cancelled = page.getByRole("status").filter({ hasText: "Simulation cancelled after" });
  await cancelled.waitFor();
  await bar.waitFor({ state: "detached" });
  const frozen = await cancelled.textContent();
  await page.waitForTimeout(300);
  assert.equal(await page.getByRole("status").filter({ hasText: "Simulation" }).first().textContent(), frozen, "nothing runs after Cancel");

  await page.getByLabel(/^Duration/).fill("2");
  const status = await simulate(page);
  assert.match(status, /^Simulated 2 s \(200 segments, \d+ FD steps/);
  assert.ok((await inkFraction(page, "Time response")) > 0.01, "time plot drawn");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a bad field is explained beside it and blocks Simulate until fixed", async () => {
  const { context, page, watch } = await openPage();
  const length = page.getByLabel(/^Length/);
  await length.fill("abc");
  const msg = page.locator("#error-length");
  await assert.doesNotReject(msg.waitFor());
  assert.match(await msg.textContent(), /length.*\(m\).*\d/i);
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isDisabled(), true);
  await length.fill("0.8");
  assert.equal(await msg.textContent(), "");
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isDisabled(), false);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the form survives a reload", async () => {
  const { context, page } = await openPage();
  await page.getByLabel(/^Payload/).fill("0.05");
  await page.getByLabel("Excitation").selectOption({ label: "Random" });
  await page.reload();
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  assert.equal(await page.getByLabel(/^Payload/).inputValue(), "0.05");
  assert.equal(await page.getByLabel("Excitation").inputValue(), "random");
  await page.getByRole("button", { name: "Reset to preset" }).first().click();
  assert.equal(await page.getByLabel(/^Payload/).inputValue(), "0");
  await context.close();
});

test("the sections' settings outlive tab switches, reloads and session files", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "NN model" }).click();
  await page.getByLabel(/^Epochs/).fill("37");
  await page.getByLabel("Training algorithm").selectOption({ label: "Adam" });
  await page.getByRole("tab", { name: "GA model" }).click();
  await page.getByLabel(/^Maximum number of generations/).fill("55");
  await page.getByRole("tab", { name: "Control" }).click();
  await page.getByLabel(/^Kp/).fill("1.25");
  await page.getByRole("tab", { name: "Results" }).click();
  await page.getByLabel("Spectrum scale").selectOption("linear");
  await page.getByLabel("Signal", { exact: true }).selectOption("hub_velocity");
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel(/^Epochs/).inputValue(), "37", "kept over a tab switch");
  await page.reload();
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel(/^Epochs/).inputValue(), "37", "kept over a reload");
  assert.equal(await page.getByLabel("Training algorithm").inputValue(), "adam");
  await page.getByRole("tab", { name: "GA model" }).click();
  assert.equal(await page.getByLabel(/^Maximum number of generations/).inputValue(), "55");
  await page.getByRole("tab", { name: "Control" }).click();
  assert.equal(await page.getByLabel(/^Kp/).inputValue(), "1.25");
  await page.getByRole("tab", { name: "Results" }).click();
  assert.equal(await page.getByLabel("Spectrum scale").inputValue(), "linear");
  assert.equal(await page.getByLabel("Signal", { exact: true }).inputValue(), "hub_velocity");
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export session" }).click(),
  ]);
  const session = JSON.parse(await fs.readFile(await download.path(), "utf8"));
  assert.equal(session.settings["nn.epochs"], "37");
  assert.equal(session.settings["control.kp"], "1.25");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the URL query sets fields by their CLI names", async () => {
  const { context, page, watch } = await openPage("?length=0.8&payload=0.02&excitation=bang-bang");
  assert.equal(await page.getByLabel(/^Length/).inputValue(), "0.8");
  assert.equal(await page.getByLabel(/^Payload/).inputValue(), "0.02");
  assert.equal(await page.getByLabel("Excitation").inputValue(), "bang-bang");
  const status = await simulate(page);
  assert.match(status, /^Simulated 5 s/);
  assert.deepEqual(watch.errors, []);
  await context.close();

  // The Control section's settings go by `flexarm control`'s option names.
  const other = await openPage("?kp=1.5&move-time=0.8");
  await other.page.getByRole("tab", { name: "Control" }).click();
  assert.equal(await other.page.getByLabel(/^Kp/).inputValue(), "1.5");
  assert.equal(await other.page.getByLabel(/^Move time/).inputValue(), "0.8");
  await other.page.getByRole("button", { name: "Copy link" }).click();
  const link = await other.page.getByText(/^Link copied: /).textContent();
  assert.match(link, /[?&]kp=1\.5(&|$)/);
  assert.match(link, /[?&]move-time=0\.8(&|$)/);
  assert.deepEqual(other.watch.errors, []);
  await other.context.close();
});

test("embed mode hides everything but the working area", async () => {
  const { context, page } = await openPage("?embed=1");
  assert.equal(await page.getByRole("button", { name: "Export session" }).isVisible(), false);
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isVisible(), true);
  await context.close();
});

test("after the first visit the app loads and simulates offline", async () => {
  const { context, page, watch } = await openPage();
  await page.evaluate(async () => { await navigator.serviceWorker.ready; });
  // The page must be controlled before going offline.
  await page.reload();
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null);
  await context.setOffline(true);
  await page.reload();
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  const status = await simulate(page);
  assert.match(status, /^Simulated/);
  await context.setOffline(false);
  assert.deepEqual(watch.foreign, []);
  await context.close();
});
