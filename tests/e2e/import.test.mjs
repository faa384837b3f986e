// Archive-format import (docs/interfaces.md §2.3): a headerless numeric table
// in the DaISy robot-arm layout (two columns, leading spaces, a tab after each
// number, scientific notation, CRLF, no header) goes in through "Import data"
// once "Import sample period (s)" is given; without it the file is refused and
// nothing is guessed. A ';'-separated spreadsheet export with decimal commas
// is read too. With env FLEXARM_DAISY naming the real DaISy file (not in the
// repository), that file is imported as well.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import path from "node:path";
import { openPage, closeBrowser, inkFraction, chooseFile } from "./helpers.mjs";

after(closeBrowser);

/** `   2.2183165e-01` as the archive prints it (two-digit exponent). */
function daisyNumber(v) {
  const [m, e] = v.toExponential(7).split("e");
  const sign = e.startsWith("-") ? "-" : "+";
  return `${m}e${sign}${e.replace(/^[-+]/, "").padStart(2, "0")}`.padStart(15, " ");
}

function daisyTable(rows) {
  let text = "";
  for (let k = 0; k < rows; k++) {
    text += `${daisyNumber(Math.sin(k / 3))}\t${daisyNumber(0.5 * Math.cos(k / 7) - 0.1)}\t\r\n`;
  }
  return text;
}

async function importFile(page, name, content) {
  await chooseFile(page, "Import data", name, content);
  const alert = page.getByRole("alert").filter({ hasText: name });
  await alert.waitFor({ timeout: 20000 });
  return alert.textContent();
}

test("a headerless DaISy-layout table imports with the given sample period", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Results" }).click();
  const period = page.getByLabel("Import sample period (s)");
  await period.fill("");
  const table = daisyTable(1024);
  const refused = await importFile(page, "robot_arm_like.dat", table);
  assert.match(refused, /Not imported: robot_arm_like\.dat: line 1: .*sample period in seconds/);

  await period.fill("0.1");
  const done = await importFile(page, "robot_arm_like.dat", table);
  assert.match(done, /Imported 1024 rows × 2 columns from robot_arm_like\.dat \(sample period 0\.1 s\)/);
  assert.match(await page.getByText(/samples at 0\.1 s/).textContent(), /robot_arm_like\.dat/);
  const signals = await page.getByLabel("Signal", { exact: true }).locator("option").allTextContents();
  assert.deepEqual(signals, ["column1", "column2"]);
  await page.getByLabel("Signal", { exact: true }).selectOption("column2");
  assert.ok((await inkFraction(page, "Time response")) > 0.01);

  // The NN section offers the table's columns.
  await page.getByRole("tab", { name: "NN model" }).click();
  const outputs = await page.getByLabel("Model output").locator("option").allTextContents();
  assert.ok(outputs.includes("column2"), outputs.join(", "));
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("a ';' spreadsheet export with decimal commas imports; a ragged table is refused at its line", async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Results" }).click();
  let csv = "t;torque;tip\r\n";
  for (let k = 0; k < 50; k++) csv += `${(k * 0.02).toFixed(2).replace(".", ",")};${(k % 3) - 1};${Math.sin(k).toFixed(4).replace(".", ",")}\r\n`;
  assert.match(await importFile(page, "europe.csv", csv), /Imported 50 rows × 2 columns from europe\.csv \(sample period 0\.02 s\)/);

  await page.getByLabel("Import sample period (s)").fill("0.5");
  const ragged = "1 2\n".repeat(8) + "1 2 3\n" + "1 2\n".repeat(8);
  assert.match(await importFile(page, "ragged.txt", ragged), /Not imported: ragged\.txt: line 9: expected 2 fields as on line 1, found 3/);
  // The good data stay.
  assert.match(await page.getByText(/samples at 0\.02 s/).textContent(), /europe\.csv/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

const daisy = process.env.FLEXARM_DAISY;
test("the real DaISy file imports as it ships (env FLEXARM_DAISY)", { skip: !daisy && "FLEXARM_DAISY not set" }, async () => {
  const text = await fs.readFile(daisy, "utf8");
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Results" }).click();
  await page.getByLabel("Import sample period (s)").fill("1");
  const name = path.basename(daisy);
  const done = await importFile(page, name, text);
  assert.match(done, /Imported 1024 rows × 2 columns/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
