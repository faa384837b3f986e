// Issue 26, "a phone is a course device too": at 390 × 844 CSS px every
// chart of Simulation, Results, NN model, GA model and Validation draws its
// text at 11 CSS px or more (the canvas's data-text-px: the smallest text
// of its last draw, from page::chart_size, the sizes the drawing used), fits
// the screen's width and is tall enough to read; the Simulation form's
// sliders are long enough to drag. FLEXARM_SHOTS=dir saves a screenshot of
// each section there (to look at; nothing is compared).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import path from "node:path";
import { openPage, closeBrowser, simulate, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

const PHONE = { viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, isMobile: true, hasTouch: true };

/** Every chart canvas of the open section once drawn and the drawing queue
 * idle: its accessible name, its smallest text (CSS px), its box. */
async function charts(page) {
  await page.waitForFunction(() => {
    const cs = [...document.querySelectorAll("main canvas[role='img']")];
    return cs.length > 0
      && cs.every((c) => c.dataset.textPx && c.dataset.drawn !== "0")
      && document.querySelector(".work-status")?.dataset.busy === "false";
  });
  return page.locator("main canvas[role='img']").evaluateAll((cs) => cs.map((c) => {
    const r = c.getBoundingClientRect();
    return { name: c.getAttribute("aria-label"), textPx: Number(c.dataset.textPx), left: r.left, right: r.right, height: r.height };
  }));
}

async function checkSection(page, section, expected) {
  const found = await charts(page);
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(wide <= 390, `${section}: the page is ${wide} px wide (sideways scroll)`);
  // Nor is any control cut off at its card's edge (a wide table may
  // scroll inside its card; a field, a list or a button may not).
  const cut = await page.evaluate(() => [...document.querySelectorAll("main input, main select, main button, main canvas")]
    .filter((e) => {
      const card = e.closest(".card");
      const r = e.getBoundingClientRect();
      return card && r.width > 0 && !e.closest("table") && r.right > card.getBoundingClientRect().right + 0.5;
    })
    .map((e) => e.id || e.getAttribute("aria-label") || e.textContent.trim()));
  assert.deepEqual(cut, [], `${section}: controls past their card's edge`);
  const names = found.map((c) => c.name);
  for (const n of expected) assert.ok(names.includes(n), `${section}: chart ${n} among ${names}`);
  for (const c of found) {
    assert.ok(c.textPx >= 11, `${section}: ${c.name} draws text at ${c.textPx} CSS px`);
    assert.ok(c.left >= 0 && c.right <= 390 + 0.5, `${section}: ${c.name} spans ${c.left}..${c.right} px`);
    assert.ok(c.height >= 150, `${section}: ${c.name} is ${c.height} px tall`);
  }
  if (process.env.FLEXARM_SHOTS) {
    await page.screenshot({ path: path.join(process.env.FLEXARM_SHOTS, `phone-${section}.png`), fullPage: true });
  }
  console.log(`PHONE ${section}: ${found.map((c) => `${c.name} ${c.textPx} px`).join("; ")}`);
}

test("at 390 px every chart's text is 11 CSS px or more and the form's sliders can be dragged", async () => {
  const { context, page, watch } = await openPage("", PHONE);
  // The page itself is no wider than the phone.
  assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= 390), "no sideways scroll");
  for (const key of ["length", "hub-inertia", "payload", "damping"]) {
    const box = await page.locator(`#slider-${key}`).boundingBox();
    assert.ok(box.width >= 150, `the ${key} slider is ${box.width} px long`);
    const field = await page.locator(`#field-${key}`).boundingBox();
    assert.ok(field.width >= 60 && field.x + field.width <= 390, `the ${key} field: ${JSON.stringify(field)}`);
  }
  await simulate(page);
  await checkSection(page, "simulation", ["Time response", "Spectrum"]);

  await page.getByRole("tab", { name: "Results" }).click();
  await checkSection(page, "results", ["Time response", "Spectrum", "Coherence", "Frequency response", "3D motion", "Arm animation"]);

  await generateData(page, "NN model");
  await checkSection(page, "nn", ["Training error"]);

  await generateData(page, "GA model");
  await runGa(page);
  await checkSection(page, "ga", ["Order selection", "GA fitness", "GA model poles"]);

  await page.getByRole("tab", { name: "Validation" }).click();
  await checkSection(page, "validation", ["Actual and predicted", "Prediction error", "φee correlation"]);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// A desktop's charts keep their design: text at its design size in CSS px
// (11 px and more) and the nominal canvas where the chart is that wide.
test("at 1280 px the charts keep their design sizes", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  const found = await charts(page);
  for (const c of found) assert.ok(c.textPx >= 11, `${c.name} draws text at ${c.textPx} CSS px`);
  const width = await page.getByRole("img", { name: "Time response", exact: true }).evaluate((c) => c.width);
  assert.equal(width, 900, "the Simulation time plot keeps its 900-pixel canvas");
  if (process.env.FLEXARM_SHOTS) {
    await page.screenshot({ path: path.join(process.env.FLEXARM_SHOTS, "desktop-simulation.png"), fullPage: true });
    await page.getByRole("tab", { name: "Results" }).click();
    await charts(page);
    await page.screenshot({ path: path.join(process.env.FLEXARM_SHOTS, "desktop-results.png"), fullPage: true });
  }
  assert.deepEqual(watch.errors, []);
  await context.close();
});

// The header's tools at phone width: one "Tools" button, a disclosure that
// Enter opens, whose tools Tab reaches, and that Escape closes with the
// focus back on the button; a click opens and closes it too. On a
// desktop there is no such button and the tools are in line.
test("at 390 px the header folds its tools into one Tools button (keyboard: Enter, Tab, Escape)", async () => {
  const { context, page, watch } = await openPage("", PHONE);
  const tools = page.getByRole("button", { name: "Tools" });
  const exportButton = page.getByRole("button", { name: "Export session" });
  assert.equal(await tools.getAttribute("aria-expanded"), "false");
  assert.equal(await exportButton.isVisible(), false, "the tools are folded");
  const header = await page.locator("header").boundingBox();
  assert.ok(header.height <= 60, `the header is one line (${header.height} px tall)`);

  await tools.focus();
  await page.keyboard.press("Enter");
  assert.equal(await tools.getAttribute("aria-expanded"), "true");
  const controlled = await tools.getAttribute("aria-controls");
  assert.ok(await page.locator(`#${controlled}`).isVisible(), "the button controls the shown tools");
  for (const name of ["Copy link", "Export session", "Import session", "Reset to preset"]) {
    const b = await page.getByRole("navigation", { name: "Session" }).getByRole("button", { name, exact: true }).boundingBox();
    assert.ok(b && b.x >= 0 && b.x + b.width <= 390, `${name} is on the screen: ${JSON.stringify(b)}`);
  }
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.textContent.trim()), "Copy link", "Tab goes into the tools");
  if (process.env.FLEXARM_SHOTS) {
    await page.screenshot({ path: path.join(process.env.FLEXARM_SHOTS, "phone-tools-open.png") });
  }
  await page.keyboard.press("Escape");
  assert.equal(await tools.getAttribute("aria-expanded"), "false");
  assert.equal(await exportButton.isVisible(), false, "Escape folded the tools");
  assert.equal(await page.evaluate(() => document.activeElement.textContent.trim()), "Tools", "the focus is back on the button");
  // Escape closed the menu only: no keyboard-help dialog opened.
  assert.equal(await page.getByRole("dialog").count(), 0);

  await tools.click();
  assert.ok(await exportButton.isVisible());
  await tools.click();
  assert.equal(await exportButton.isVisible(), false);
  assert.deepEqual(watch.errors, []);
  await context.close();

  const desktop = await openPage();
  assert.equal(await desktop.page.getByRole("button", { name: "Tools" }).count(), 0, "no Tools button on a desktop");
  // The session tools mount after the first result (issue 24's first visit): wait for them to show.
  await desktop.page.getByRole("button", { name: "Export session" }).waitFor({ state: "visible" });
  await desktop.context.close();
});
