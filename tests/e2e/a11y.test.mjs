// Issue 26: axe-core finds nothing, of any impact, on any section of the
// page: in normal and embed mode, with theme=projector, with the dark
// colour scheme (the browser's and theme=dark), and with the keyboard-help
// and "Embed this" dialogs open. axe-core is pinned by scripts/setup in the
// tools folder and injected into the page as a script; no rule is disabled.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import path from "node:path";
import fs from "node:fs/promises";
import { BASE, closeBrowser, openPage } from "./helpers.mjs";

after(closeBrowser);

const AXE = path.join(process.env.FLEXARM_TOOLS || `${process.env.HOME}/.cache/flexarm-tools`, "node_modules/axe-core/axe.min.js");
const SECTIONS = ["Simulation", "Results", "NN model", "GA model", "Validation", "Control", "Sweep"];

// The page's Content-Security-Policy allows scripts from its own origin
// only (no inline script): axe is handed out at a same-origin address the
// test routes, so the policy stays as it is.
const AXE_URL = new URL("__test-axe.min.js", BASE).href;

/** axe's findings on the page as it is now, one line each (rule, impact,
 * the first nodes). With `within` (a selector), a contrast axe could not
 * decide inside it counts too: a dialog's text is checked, not skipped. */
async function findings(page, within) {
  if (!(await page.evaluate(() => typeof window.axe === "object"))) {
    const body = await fs.readFile(AXE);
    await page.context().route(AXE_URL, (route) => route.fulfill({ body, contentType: "text/javascript" }));
    await page.addScriptTag({ url: AXE_URL });
  }
  const result = await page.evaluate(() => window.axe.run(document, { resultTypes: ["violations"] }));
  const undecided = within
    ? (await page.evaluate((sel) => window.axe.run(sel, { runOnly: ["color-contrast"] }), within)).incomplete
      .map((v) => ({ ...v, impact: "undecided" }))
    : [];
  return [...result.violations, ...undecided].map((v) =>
    `${v.id} (${v.impact}): ${v.help} — ${v.nodes.slice(0, 3).map((n) => `${n.target.join(" ")}: ${n.failureSummary?.split("\n").slice(1, 2).join("")}`).join(" | ")}`);
}

/** Opens each section in turn (by its tab) and collects axe's findings per section. */
async function everySection(page) {
  const found = [];
  for (const name of SECTIONS) {
    await page.getByRole("tab", { name, exact: true }).click();
    await page.waitForTimeout(400);
    for (const f of await findings(page)) found.push(`${name}: ${f}`);
  }
  return found;
}

for (const [mode, query, options] of [
  ["normal", "", {}],
  ["embed", "?embed=1", {}],
  ["projector theme", "?embed=1&theme=projector", {}],
  ["dark colour scheme", "", { colorScheme: "dark" }],
  ["theme=dark in a frame", "?embed=1&theme=dark", {}],
]) {
  test(`axe finds nothing on any section: ${mode}`, async () => {
    const { context, page, watch } = await openPage(query, options);
    await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
    const found = await everySection(page);
    assert.equal(found.length, 0, `\n${found.join("\n")}`);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });
}

for (const [theme, query, options] of [
  ["light", "", { colorScheme: "light" }],
  ["dark", "", { colorScheme: "dark" }],
  ["projector", "?theme=projector", {}],
]) {
  test(`axe finds nothing with the keyboard-help dialog open: ${theme}`, async () => {
    const { context, page, watch } = await openPage(query, options);
    await page.getByRole("button", { name: "Simulate" }).focus();
    await page.keyboard.press("?");
    await page.getByRole("dialog", { name: "Keyboard" }).waitFor();
    const found = await findings(page, "dialog[open]");
    assert.equal(found.length, 0, `${theme}:\n${found.join("\n")}`);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });

  test(`axe finds nothing with the "Embed this" dialog open: ${theme}`, async () => {
    const { context, page, watch } = await openPage(query, options);
    await page.getByRole("button", { name: "Embed this" }).click();
    const dialog = page.getByRole("dialog", { name: "Embed this in a course page" });
    await dialog.waitFor();
    // With a refusal showing too (a bad origin), as a user may leave it.
    await dialog.getByLabel("Course page origin").fill("course.example.org");
    await dialog.getByText("host-origin must be an origin").waitFor();
    const found = await findings(page, "dialog[open]");
    assert.equal(found.length, 0, `${theme}:\n${found.join("\n")}`);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });
}
