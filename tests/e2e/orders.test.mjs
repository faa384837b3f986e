// Issue 15 (GA section): the "Order selection" chart, the least-squares ARX
// scan of orders 1…20 on the GA's data (test loss and AIC against the
// order, the AIC minimum marked), is drawn once a data set exists; clicking
// an order on it sets "Order of GA model", the AIC-minimum button sets the
// minimum, and "Use order k as NN lags" carries the order to the NN lags.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate, inkFraction, generateData } from "./helpers.mjs";

after(closeBrowser);

/** Clicks the chart `name` at the x value `x` of a plot spanning `x0..x1`
 * (the plot area's edges in canvas pixels are the canvas's data-plot-left
 * and data-plot-right: src/ui/chart.rs, scaled as drawn). */
async function clickAtX(page, name, x, x0, x1) {
  const canvas = page.getByRole("img", { name, exact: true });
  const box = await canvas.boundingBox();
  const [width, left, right] = await canvas.evaluate((c) =>
    [c.width, Number(c.dataset.plotLeft), Number(c.dataset.plotRight)]);
  const px = left + ((x - x0) / (x1 - x0)) * (width - left - right);
  await page.mouse.click(box.x + (px * box.width) / width, box.y + box.height / 2);
}

test("order selection: chart drawn, clicking an order sets the GA order and the NN lags", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await generateData(page, "GA model");
  const summary = page.getByText(/^AIC minimum at order \d+/);
  await summary.waitFor({ timeout: 30000 });
  const best = Number((await summary.textContent()).match(/order (\d+)/)[1]);
  assert.ok(best >= 1 && best <= 20, `AIC minimum ${best}`);
  assert.ok((await inkFraction(page, "Order selection")) > 0.02);
  const orderField = page.getByLabel(/^Order of GA model/).first();
  // Pick an order other than the field's and the minimum.
  const target = [3, 5, 7].find((k) => k !== best);
  assert.notEqual(await orderField.inputValue(), String(target));
  // The chart spans orders 0.5..20.5 (src/ui/panels/orders.rs).
  await clickAtX(page, "Order selection", target, 0.5, 20.5);
  assert.equal(await orderField.inputValue(), String(target));
  await page.getByRole("button", { name: `Use the AIC minimum (${best})` }).click();
  assert.equal(await orderField.inputValue(), String(best));
  await clickAtX(page, "Order selection", target, 0.5, 20.5);
  await page.getByRole("button", { name: `Use order ${target} as NN lags` }).click();
  await page.getByText(`NN lags set to ny = nu = ${target}`).waitFor();
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel("Output lags ny").inputValue(), String(target));
  assert.equal(await page.getByLabel("Input lags nu").inputValue(), String(target));
  // Back in the GA section the scan is not redone (kept), the chart at once.
  await page.getByRole("tab", { name: "GA model" }).click();
  await summary.waitFor({ timeout: 5000 });
  assert.deepEqual(watch.errors, []);
  await context.close();
});
