// Course pages (issue 26, docs/interfaces.md 4.4): the app framed by a host
// page on a second origin sizes its frame, reports ready and its results to
// host-origin only, shows the link's sections and holds its locks; Tab
// leaves the frame.
import { test, after, before } from "node:test";
import assert from "node:assert/strict";
import http from "node:http";
import fs from "node:fs/promises";
import { BASE, getBrowser, closeBrowser, openPage, chooseFile } from "./helpers.mjs";

after(closeBrowser);

// The second origin: this test's own server, handing out the built host
// page (dist's embed-host.html and .js, fetched from the app's origin).
let host;
let HOST;
before(async () => {
  const files = {};
  for (const name of ["embed-host.html", "embed-host.js"]) {
    const r = await fetch(new URL(name, BASE));
    assert.equal(r.status, 200, `${name} is in the build`);
    files[name] = await r.text();
  }
  host = http.createServer((req, res) => {
    const name = new URL(req.url, "http://x").pathname.slice(1);
    if (!(name in files)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { "content-type": name.endsWith(".js") ? "text/javascript" : "text/html" });
    res.end(files[name]);
  });
  await new Promise((ok) => host.listen(0, "127.0.0.1", ok));
  // BASE is 127.0.0.1 (or localhost): the host is another port, so another origin.
  HOST = `http://127.0.0.1:${host.address().port}/`;
  assert.notEqual(new URL(HOST).origin, new URL(BASE).origin);
});
after(() => host?.close());

/** The host page framing the app with `q` (frame keys and settings) and
 * `hostOrigin` ("" for none; default the host's own origin). */
async function openHost(q, hostOrigin) {
  const b = await getBrowser();
  const context = await b.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  const params = new URLSearchParams({ app: BASE, q });
  if (hostOrigin !== undefined) params.set("host-origin", hostOrigin);
  await page.goto(`${HOST}embed-host.html?${params}`);
  const app = page.frameLocator("iframe[title='FlexArm Lab exercise']");
  await app.getByRole("tab", { name: "Simulation" }).or(app.getByRole("tab").first()).first().waitFor();
  return { context, page, app, errors };
}

const messages = (page, type) =>
  page.evaluate((t) => window.flexarmMessages.filter((m) => m.type === t), type);

/** Waits until the frame's height is the app's content height (within 2 px)
 * and returns [frame height, content height]. */
async function frameFollows(page) {
  const heights = async () => {
    const frameH = await page.evaluate(() => document.querySelector("iframe").clientHeight);
    const contentH = await page.frames()[1].evaluate(
      () => document.documentElement.getBoundingClientRect().height);
    return [frameH, contentH];
  };
  // The host's page cannot read the framed page (another origin): polled
  // from here, for up to about 15 s.
  let last;
  for (let i = 0; i < 150; i++) {
    last = await heights();
    if (Math.abs(last[0] - last[1]) <= 2) return last;
    await page.waitForTimeout(100);
  }
  assert.fail(`the frame is ${last[0]} px, its content ${last[1]} px`);
}

test("the frame sizes itself and reports ready and one result per run to host-origin", async () => {
  const { context, page, app, errors } = await openHost("sections=simulation,results&payload=0.05");
  await page.waitForFunction(() => window.flexarmMessages.some((m) => m.type === "flexarm:ready"));
  const [ready] = await messages(page, "flexarm:ready");
  assert.deepEqual(ready.sections, ["simulation", "results"]);
  assert.equal(ready.version, 1);
  // The first visit simulates at once: its result, then its chart.
  await page.waitForFunction(() => window.flexarmMessages.some((m) => m.type === "flexarm:result"));
  await app.locator("canvas[data-drawn]:not([data-drawn='0'])").first().waitFor();
  const [simH] = await frameFollows(page);
  const strings = await page.evaluate(() => window.flexarmMessages.filter((m) => m.subject === "lti.frameResize").length);
  assert.ok(strings >= 1, "the LMS string form is posted too");
  const [first] = await messages(page, "flexarm:result");
  assert.equal(first.run, "simulation");
  assert.ok(first.modes_hz.length >= 2 && first.modes_hz[0] > 0, JSON.stringify(first.modes_hz));
  assert.ok(first.peaks.length >= 1 && first.peaks[0].freq_hz > 0, JSON.stringify(first.peaks));
  // A tab switch changes the height; the frame follows.
  await app.getByRole("tab", { name: "Results" }).click();
  await app.getByRole("table", { name: "Spectral peaks" }).waitFor();
  const [resH] = await frameFollows(page);
  assert.notEqual(resH, simH, "the Results section is another height");
  // One more run: exactly one more result.
  await app.getByRole("tab", { name: "Simulation" }).click();
  await app.getByRole("button", { name: "Simulate" }).click();
  await page.waitForFunction(() => window.flexarmMessages.filter((m) => m.type === "flexarm:result").length >= 2);
  await app.getByRole("status").filter({ hasText: "Simulated" }).waitFor();
  await frameFollows(page);
  assert.equal((await messages(page, "flexarm:result")).length, 2);
  assert.deepEqual(errors, []);
  await context.close();
});

test("no message without host-origin, none to another origin", async () => {
  for (const origin of ["", "https://elsewhere.example"]) {
    const { context, page, app } = await openHost("", origin);
    await app.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
    await app.locator("canvas[data-drawn]:not([data-drawn='0'])").first().waitFor();
    // A round trip through the host's event loop after the run finished.
    await page.evaluate(() => new Promise((r) => setTimeout(r, 0)));
    assert.deepEqual(await page.evaluate(() => window.flexarmMessages), [], `host-origin '${origin}'`);
    await context.close();
  }
});

test("a GA training and a closed-loop run each post their result, typed as the contract says", async () => {
  const { context, page, app, errors } = await openHost("sections=ga,control");
  await page.waitForFunction(() => window.flexarmMessages.some((m) => m.type === "flexarm:ready"));
  await app.getByRole("button", { name: "Generate data set" }).click();
  await app.getByText(/^Generated \d+ samples/).waitFor({ timeout: 60000 });
  await app.getByRole("button", { name: "Run GA" }).click();
  await page.waitForFunction(() => window.flexarmMessages.some((m) => m.type === "flexarm:result" && m.run === "ga"),
    null, { timeout: 120000 });
  const [ga] = (await messages(page, "flexarm:result")).filter((m) => m.run === "ga");
  assert.equal(ga.version, 1);
  assert.equal(ga.method, "ga");
  assert.ok(ga.structure.length > 0 && ga.output.length > 0, JSON.stringify(ga));
  assert.ok(ga.free_run_fit_percent === null || Number.isFinite(ga.free_run_fit_percent), JSON.stringify(ga));
  assert.ok([null, "passes", "rejected"].includes(ga.verdict), JSON.stringify(ga));
  await app.getByRole("tab", { name: "Control" }).click();
  await app.getByRole("button", { name: "Run controller" }).click();
  await page.waitForFunction(() => window.flexarmMessages.some((m) => m.type === "flexarm:result" && m.run === "control"),
    null, { timeout: 60000 });
  const [control] = (await messages(page, "flexarm:result")).filter((m) => m.run === "control");
  assert.equal(control.version, 1);
  assert.equal(typeof control.saturated, "boolean");
  assert.equal(typeof control.figures, "object");
  assert.ok("rise_time" in control.figures && Number.isFinite(control.figures.residual_from), JSON.stringify(control.figures));
  assert.deepEqual(errors, []);
  await context.close();
});

test("Tab from the last control leaves the frame", async () => {
  const { context, page } = await openHost("sections=simulation");
  const frame = page.frames()[1];
  await frame.getByRole("button", { name: "Simulate" }).waitFor();
  await frame.evaluate(() => {
    const all = [...document.querySelectorAll("a[href], button, input, select, textarea, [tabindex]")]
      .filter((e) => e.tabIndex >= 0 && !e.disabled && e.getClientRects().length > 0);
    all[all.length - 1].focus();
  });
  await page.keyboard.press("Tab");
  const outside = await page.evaluate(() => document.activeElement?.textContent);
  assert.equal(outside, "Next: exercise 2");
  await context.close();
});

test("sections= shows exactly the listed tabs in order; tab= opens one; unknown ids are refused", async () => {
  const { context, page } = await openPage("?embed=1&sections=results,nn,maths&tab=nn", {}, "Generate data set");
  const tabs = await page.getByRole("tab").allTextContents();
  assert.deepEqual(tabs, ["Results", "NN model"]);
  assert.equal(await page.getByRole("tab", { name: "NN model" }).getAttribute("aria-selected"), "true");
  await page.getByRole("alert").filter({ hasText: "sections: 'maths' is no section" }).waitFor();
  await context.close();
});

test("a locked field holds against typing, a session import and Reset", async () => {
  const { context, page, watch } = await openPage("?lock=length,payload,excitation&payload=0.05");
  const length = page.getByLabel(/^Length/);
  const payload = page.getByLabel(/^Payload/);
  assert.equal(await page.getByText("Set by your instructor").count(), 3);
  assert.equal(await length.isEditable(), false);
  assert.equal(await page.getByLabel("Excitation", { exact: true }).isEnabled(), false);
  await length.focus();
  await page.keyboard.type("5");
  assert.equal(await length.inputValue(), "0.96");
  assert.equal(await payload.inputValue(), "0.05");
  // A session that sets the locked fields (and one that is not locked).
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Export session" }).click(),
  ]);
  const session = JSON.parse(await fs.readFile(await download.path(), "utf8"));
  Object.assign(session.fields, { length: "0.5", payload: "0.2", damping: "0.01" });
  session.excitation = "bang-bang";
  await chooseFile(page, "Import session", "session.json", JSON.stringify(session));
  await page.getByRole("alert").filter({ hasText: "Session imported" }).waitFor();
  assert.equal(await page.getByLabel(/^Damping/).inputValue(), "0.01", "the import applied");
  assert.equal(await length.inputValue(), "0.96");
  assert.equal(await payload.inputValue(), "0.05");
  assert.equal(await page.getByLabel("Excitation", { exact: true }).inputValue(), "prbs");
  await page.getByRole("region", { name: "Simulation" }).getByRole("button", { name: "Reset to preset" }).click();
  assert.equal(await page.getByLabel(/^Damping/).inputValue(), "0");
  assert.equal(await payload.inputValue(), "0.05");
  await page.goto(BASE + "?lock=colour");
  await page.getByRole("alert").filter({ hasText: "lock: 'colour' is no field" }).waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the first Tab stop skips to the section; ? opens the keyboard help, Escape closes it and the focus returns", async () => {
  const { context, page, watch } = await openPage();
  await page.keyboard.press("Tab");
  const skip = page.getByRole("link", { name: "Skip to the section" });
  assert.equal(await skip.evaluate((e) => e === document.activeElement), true, "the first Tab stop");
  await page.keyboard.press("Enter");
  assert.equal(await page.evaluate(() => document.activeElement?.id), "panel");
  const help = page.getByRole("dialog", { name: "Keyboard" });
  // In a text field, ? is text (and makes the field invalid: Backspace puts it back).
  const damping = page.getByLabel(/^Damping/);
  const before = await damping.inputValue();
  await damping.focus();
  await page.keyboard.press("?");
  assert.equal(await damping.inputValue(), before + "?");
  assert.equal(await help.isVisible(), false);
  await page.keyboard.press("Backspace");
  // On a focused button, ? opens the help; Escape closes it and the focus goes back.
  const simulateButton = page.getByRole("button", { name: "Simulate" });
  await expectEnabled(simulateButton);
  await simulateButton.focus();
  assert.equal(await simulateButton.evaluate((e) => e === document.activeElement), true);
  await page.keyboard.press("?");
  await help.waitFor();
  assert.ok((await help.textContent()).includes("Escape"));
  await page.keyboard.press("Escape");
  await help.waitFor({ state: "hidden" });
  assert.equal(await simulateButton.evaluate((e) => e === document.activeElement), true, "the focus returns");
  // On a focused list too, and its Close button shuts it.
  const box = page.getByRole("combobox").first();
  await box.focus();
  await page.keyboard.press("Shift+?");
  await help.waitFor();
  await help.getByRole("button", { name: "Close" }).click();
  await help.waitFor({ state: "hidden" });
  assert.equal(await box.evaluate((e) => e === document.activeElement), true, "the focus returns to the list");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

/** Waits until a button is enabled (a field's check runs as it changes). */
async function expectEnabled(button) {
  for (let i = 0; i < 50 && (await button.isDisabled()); i++) await new Promise((r) => setTimeout(r, 100));
  assert.equal(await button.isDisabled(), false, "the button is enabled");
}
