// Issue 16: live mode. With the "Live" switch on, dragging a slider or
// typing in a field re-simulates and redraws the response and spectrum
// without pressing Simulate. The drag prints the redraw rate for the README
// (asserting that redraws happened, never the rate: a timing).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser } from "./helpers.mjs";

after(closeBrowser);

const drawn = (page, name) => page.getByRole("img", { name, exact: true }).getAttribute("data-drawn").then(Number);

test("live mode: a dragged slider and a typed value re-simulate and redraw", async () => {
  const { context, page, watch } = await openPage();
  const live = page.getByRole("switch", { name: "Live" });
  assert.equal(await live.isChecked(), false);
  await live.check();
  // Switching it on simulates the form as it is.
  await page.getByRole("status").filter({ hasText: /^Simulated 5 s/ }).waitFor();
  await page.waitForFunction(() => {
    const c = document.querySelector('canvas[aria-label="Spectrum"]');
    return c && Number(c.getAttribute("data-drawn")) > 0;
  });

  // Drag the payload slider across, back and across again: 180 pointer
  // moves, one every 16 ms as a mouse sends them (60 Hz) when the page takes
  // them that fast (each move waits for the page to handle it), every move
  // a new value (0 … 0.2 kg in 100 steps; 60 moves per crossing).
  const slider = page.locator("#slider-payload");
  // Checking "Live" may have scrolled the page (it centres the switch):
  // the mouse moves in the viewport, so bring the slider back into it.
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  const y = box.y + box.height / 2;
  const before = { time: await drawn(page, "Time response"), spectrum: await drawn(page, "Spectrum") };
  await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__longTasks.push(Math.round(e.duration)); })
      .observe({ type: "longtask" });
    window.__t0 = performance.now();
  });
  await page.mouse.move(box.x + 2, y);
  await page.mouse.down();
  const moves = 180;
  const t0 = Date.now();
  for (let i = 1; i <= moves; i++) {
    const k = i % 120; // 0 … 60 across, 60 … 120 back
    const f = k <= 60 ? k / 60 : 2 - k / 60;
    await page.mouse.move(box.x + 2 + (box.width - 4) * (i === moves ? 1 : f), y);
    const ahead = t0 + 16 * i - Date.now();
    if (ahead > 0) await page.waitForTimeout(ahead);
  }
  await page.mouse.up();
  const seconds = await page.evaluate(() => (performance.now() - window.__t0) / 1000);
  // Let the last change land.
  await page.waitForTimeout(300);
  const after = { time: await drawn(page, "Time response"), spectrum: await drawn(page, "Spectrum") };
  const longTasks = await page.evaluate(() => window.__longTasks);
  const redraws = Math.min(after.time - before.time, after.spectrum - before.spectrum);
  const rate = redraws / seconds;
  console.log(`LIVE FIGURES ${redraws} redraws of both charts in ${seconds.toFixed(2)} s of dragging (${(moves / seconds).toFixed(1)} pointer moves/s): ${rate.toFixed(1)} updates/s; main-thread long tasks ${JSON.stringify(longTasks)}`);
  assert.ok(redraws >= 2, `redraws: ${JSON.stringify({ before, after })}`);
  // The rate is a timing: printed, never asserted (tests/bench/ measures it).
  // The field follows the slider to its end, and the last run is of that value.
  assert.equal(await page.getByLabel(/^Payload/).inputValue(), "0.2");
  const table = await page.getByRole("table", { name: "Analytic natural frequencies" }).textContent();
  assert.match(table, /8\.28/, table); // mode 1 at 0.2 kg (11.85 at 0)

  // Typing in any field re-simulates too.
  const t = await drawn(page, "Time response");
  await page.getByLabel(/^Duration/).fill("2");
  await page.getByRole("status").filter({ hasText: /^Simulated 2 s/ }).waitFor();
  assert.ok((await drawn(page, "Time response")) > t);
  // Off again: a change does nothing until Simulate.
  await live.uncheck();
  await page.getByLabel(/^Duration/).fill("3");
  await page.waitForTimeout(300);
  assert.match(await page.getByRole("status").filter({ hasText: /^Simulated/ }).textContent(), /^Simulated 2 s/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
