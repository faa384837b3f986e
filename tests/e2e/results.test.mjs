// Issue 4 (results): time, spectrum and 3D plots drawn; CSV export carries the
// contract header; a good measured CSV is imported and a malformed one refused.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import { openPage, closeBrowser, simulate, inkFraction, chooseFile } from "./helpers.mjs";

after(closeBrowser);

const HEADER = "t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration";

test("the three plots are drawn and CSV export downloads the contract header", async () => {
  const { context, page, watch } = await openPage();
  await simulate(page);
  await page.getByRole("tab", { name: "Results" }).click();
  for (const name of ["Time response", "Spectrum", "3D motion"]) {
    const ink = await inkFraction(page, name);
    assert.ok(ink > 0.02, `${name} has ink ${ink}`);
  }
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export CSV" }).click(),
  ]);
  const text = await fs.readFile(await download.path(), "utf8");
  assert.equal(text.split("\n")[0], HEADER);
  assert.ok(text.split("\n").length > 100);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("import accepts a good file and refuses a malformed one, keeping the data", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Results" }).click();
  let rows = "t,torque,hub_angle\n";
  for (let k = 0; k < 200; k++) rows += `${k * 0.01},${Math.sin(k / 5)},${Math.cos(k / 7)}\n`;
  await chooseFile(page, "Import data", "measured.csv", rows);
  await page.getByText("Imported 200 rows").waitFor();
  assert.ok((await inkFraction(page, "Time response")) > 0.01);
  await chooseFile(page, "Import data", "bad.csv", "t,torque,hub_angle\n0,1,2\n0.01,abc,3\n" + "0.02,1,1\n".repeat(20));
  const alert = page.getByRole("alert").filter({ hasText: "Not imported" });
  await alert.waitFor();
  assert.match(await alert.textContent(), /line 3/);
  // The good data stay.
  assert.match(await page.getByText(/samples at 0.01 s/).textContent(), /measured\.csv/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
