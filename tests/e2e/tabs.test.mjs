// Issue 25: two tabs of one browser share one stored session. Each write
// carries a revision; a tab whose stored copy another tab changed says so
// (load the newer one, or keep its own as a copy), its models are merged
// in by id and never lost, and a third tab opened afterwards has both
// tabs' models and says whose form it kept.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { BASE, getBrowser, closeBrowser, generateData, runGa } from "./helpers.mjs";

after(closeBrowser);

async function open(context, errors) {
  const page = await context.newPage();
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(BASE);
  await page.getByRole("button", { name: "Simulate" }).waitFor();
  return page;
}

const tabName = async (page) => (await page.getByText(/^This tab: /).textContent()).replace("This tab: ", "");
const modelNames = (page) => page.getByRole("table", { name: "Models" }).locator("tbody tr td:first-child").allTextContents();
/** Waits until the stored session holds `n` models (a point to sync on, not an assertion). */
const storedModels = (page, n) => page.waitForFunction((k) => {
  const s = localStorage.getItem("flexarm.session");
  return s && JSON.parse(s).models.length === k;
}, n, { timeout: 60000 });

test("two tabs each change the form and train a model; a third has both and says whose form it kept", async () => {
  const b = await getBrowser();
  const context = await b.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 900 } });
  const errors = [];
  const a = await open(context, errors);
  // The first visit simulates the preset and keeps it.
  await a.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
  await a.waitForFunction(() => localStorage.getItem("flexarm.session") !== null);
  const other = await open(context, errors);
  const [idA, idB] = [await tabName(a), await tabName(other)];
  assert.notEqual(idA, idB);

  // A changes the form: B, behind it now, says so.
  await a.getByLabel(/^Payload/).fill("0.05");
  const notice = other.getByRole("alert", { name: "Another tab" });
  await notice.waitFor({ timeout: 30000 });
  assert.match(await notice.textContent(), new RegExp(`tab ${idA}`));
  assert.equal(await notice.getByRole("button", { name: "Load the newer session" }).count(), 1);
  assert.equal(await notice.getByRole("button", { name: "Keep mine as a copy" }).count(), 1);

  // B changes its form and trains a GA model: the model is kept with A's session.
  await other.getByLabel(/^Payload/).fill("0.1");
  await generateData(other, "GA model");
  await runGa(other);
  await storedModels(a, 1);
  // A hears of it (the model is listed there too), then trains its own.
  await generateData(a, "GA model");
  await a.getByRole("table", { name: "Models" }).locator("tbody tr").first().waitFor();
  await runGa(a);
  await storedModels(a, 2);
  assert.equal((await modelNames(a)).length, 2, (await modelNames(a)).join(" | "));
  assert.equal(await a.getByRole("alert", { name: "Another tab" }).count(), 0, "A was never behind");

  // A third tab: both models, A's form, and it says so.
  const third = await open(context, errors);
  const note = third.getByRole("alert").filter({ hasText: "Restored the saved session" });
  await note.waitFor();
  const text = await note.textContent();
  assert.match(text, new RegExp(`form and settings of tab ${idA}`), text);
  assert.match(text, new RegExp(idB), text);
  assert.equal(await third.getByLabel(/^Payload/).inputValue(), "0.05");
  await third.getByRole("tab", { name: "GA model" }).click();
  const names = await modelNames(third);
  assert.equal(names.length, 2, names.join(" | "));

  // The keep-a-copy choice saves B's own state as a file; loading the
  // newer session gives B A's form and both models.
  const [download] = await Promise.all([
    other.waitForEvent("download"),
    notice.getByRole("button", { name: "Keep mine as a copy" }).click(),
  ]);
  assert.equal(download.suggestedFilename(), `flexarm-session-tab-${idB}.json`);
  await notice.getByRole("button", { name: "Load the newer session" }).click();
  await notice.waitFor({ state: "detached" });
  await other.getByRole("tab", { name: "Simulation" }).click();
  assert.equal(await other.getByLabel(/^Payload/).inputValue(), "0.05");
  await other.getByRole("tab", { name: "GA model" }).click();
  assert.equal((await modelNames(other)).length, 2);
  assert.deepEqual(errors, []);
  await context.close();
});

test("storage full: the notice says what was not kept and offers Export session beside it", async () => {
  const b = await getBrowser();
  const context = await b.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 900 } });
  const errors = [];
  const page = await open(context, errors);
  await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
  await page.waitForFunction(() => localStorage.getItem("flexarm.session") !== null);
  // Fill the origin's storage, then free 64 KB: room for the session
  // (form, settings), not for a data set of hundreds of KB.
  await page.evaluate(() => {
    let i = 0;
    for (let size = 1 << 20; size >= 1 << 16; size >>= 1) {
      const chunk = "x".repeat(size);
      for (;;) {
        try { localStorage.setItem(`filler-${i++}`, chunk); } catch { break; }
      }
    }
    localStorage.removeItem(`filler-${i - 2}`);
  });
  await generateData(page, "NN model");
  const notice = page.getByRole("alert").filter({ hasText: "not kept" });
  await notice.waitFor({ timeout: 30000 });
  const text = await notice.textContent();
  // It names the part not kept, and what was.
  assert.match(text, /The data set '.*' was not kept \(browser storage is full/, text);
  assert.match(text, /the form, settings and models were/, text);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    notice.getByRole("button", { name: "Export session" }).click(),
  ]);
  assert.equal(download.suggestedFilename(), "flexarm-session.json");
  assert.deepEqual(errors, []);
  await context.close();
});
