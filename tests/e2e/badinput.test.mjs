// Issue 3: a catalogue of bad inputs across fields, URL, CSV and JSON. Each
// must be refused with a visible message that names what is wrong, leave the
// page working, and cause no console error. The count is in the README.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, chooseFile, simulate } from "./helpers.mjs";

after(closeBrowser);

// [field key, bad text, pattern the message beside the field must match]
const FIELDS = [
  ["length", "abc", /length \(m\)/i],
  ["length", "NaN", /length \(m\)/i],
  ["length", "inf", /length \(m\)/i],
  ["length", "0", /length \(m\)/i],
  ["length", "-1", /length \(m\)/i],
  ["width", "0", /width \(m\)/i],
  ["thickness", "-0.003", /thickness \(m\)/i],
  ["hub-inertia", "-1", /hub inertia \(kg·m²\)/i],
  ["payload", "-0.01", /payload \(kg\)/i],
  ["damping", "-1", /damping \(N·s\)/i],
  ["youngs-modulus", "0", /young's modulus \(Pa\)/i],
  ["density", "1e400", /density \(kg\/m³\)/i],
  ["duration", "0", /duration \(s\)/i],
  ["segments", "20.5", /segments/i],
  ["segments", "1", /segments/i],
  ["segments", "100000", /segments/i],
  ["stability", "0.3", /stab/i],
  ["stability", "-0.1", /stab/i],
  ["sample-period", "0.00001", /sample period/i],
  ["amplitude", "", /amplitude \(N·m\)/i],
  ["seed", "-5", /seed/i],
  ["seed", "1.5", /seed/i],
  ["coulomb-friction", "-0.01", /coulomb friction \(N·m\)/i],
  ["viscous-friction", "abc", /viscous friction \(N·m·s\)/i],
  ["motor-torque-limit", "200", /motor torque limit \(N·m\)/i],
  ["dead-zone", "NaN", /dead zone \(N·m\)/i],
];

test(`${FIELDS.length} bad field values are refused beside the field`, async () => {
  const { context, page, watch } = await openPage();
  const simulateButton = page.getByRole("button", { name: "Simulate" });
  for (const [key, text, pattern] of FIELDS) {
    const input = page.locator(`#field-${key}`);
    const before = await input.inputValue();
    await input.fill(text);
    const message = (await page.locator(`#error-${key}`).textContent()) ?? "";
    assert.match(message, pattern, `${key}=${JSON.stringify(text)} → ${JSON.stringify(message)}`);
    assert.match(message, /\d/, `${key}: the message gives the valid range`);
    assert.equal(await simulateButton.isDisabled(), true, `${key}=${text} blocks Simulate`);
    await input.fill(before);
    assert.equal(await page.locator(`#error-${key}`).textContent(), "", `${key} restored`);
  }
  assert.match(await simulate(page), /^Simulated/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

const URLS = [
  ["?length=abc", async (page) => assert.match(await page.locator("#error-length").textContent(), /length \(m\)/i)],
  ["?colour=red", async (page) => assert.match(await page.getByRole("alert").first().textContent(), /'colour' is not a parameter/)],
  ["?excitation=sine", async (page) => assert.match(await page.getByRole("alert").first().textContent(), /excitation must be one of prbs, random, bang-bang, chirp, log-chirp, multisine, got 'sine'/)],
  ["?hub-inertia=0&coulomb-friction=0.01", async (page) =>
    assert.match(await page.locator("#error-coulomb-friction").textContent(), /coulomb friction \(N·m\) must be 0 with hub inertia 0/)],
  ["?segments=-3&stability=9", async (page) => {
    assert.match(await page.locator("#error-segments").textContent(), /segments/i);
  }],
];

test(`${URLS.length} bad URL queries are reported`, async () => {
  for (const [query, check] of URLS) {
    const { context, page, watch } = await openPage(query);
    await check(page);
    assert.deepEqual(watch.errors, [], query);
    await context.close();
  }
});

const header = "t,torque,hub_angle\n";
const good = (n) => Array.from({ length: n }, (_, k) => `${k * 0.01},${Math.sin(k)},${k}`).join("\n") + "\n";
const CSVS = [
  ["empty.csv", "", /empty/i],
  ["header.csv", header, /row|data/i],
  ["one-column.csv", "t\n" + Array.from({ length: 20 }, (_, k) => `${k}`).join("\n"), /column/i],
  ["text.csv", header + good(5) + "0.05,abc,1\n" + good(10), /line 7/],
  ["ragged.csv", header + good(5) + "0.05,1\n" + good(10), /line 7/],
  ["nonuniform.csv", header + "0,1,1\n0.01,1,1\n0.03,1,1\n" + good(20).split("\n").slice(4).join("\n"), /line/],
  ["nan.csv", header + good(5) + "0.05,NaN,1\n", /line 7/],
  ["huge.csv", header + "0.01,1,1\n".repeat(2_300_000), /MB|limit|large/i],
];

test(`${CSVS.length} malformed CSV imports are refused with the line and reason`, async () => {
  const { context, page, watch } = await openPage();
  await page.getByRole("tab", { name: "Results" }).click();
  for (const [name, content, pattern] of CSVS) {
    await chooseFile(page, "Import data", name, content);
    const alert = page.getByRole("alert").filter({ hasText: `Not imported: ${name}` });
    await alert.waitFor({ timeout: 20000 });
    assert.match(await alert.textContent(), pattern, name);
  }
  assert.deepEqual(watch.errors, []);
  await context.close();
});

const SESSIONS = [
  ["broken.json", '{"format": "flexarm-session", "version": 1,', /line 1/],
  ["future.json", JSON.stringify({ format: "flexarm-session", version: 99, fields: {}, excitation: "prbs", data: null, models: [] }), /newer/],
  ["other.json", JSON.stringify({ format: "something-else", version: 1 }), /not a FlexArm Lab session/],
  ["badfield.json", JSON.stringify({ format: "flexarm-session", version: 1, fields: { colour: "red" }, excitation: "prbs", data: null, models: [] }), /unknown field 'colour'/],
];

test(`${SESSIONS.length} malformed session files and a bad model file are refused, state untouched`, async () => {
  const { context, page, watch } = await openPage();
  await page.getByLabel(/^Payload/).fill("0.03");
  for (const [name, content, pattern] of SESSIONS) {
    await chooseFile(page, "Import session", name, content);
    const alert = page.getByRole("alert").filter({ hasText: "Session not imported" });
    await alert.waitFor();
    assert.match(await alert.textContent(), pattern, name);
    assert.equal(await page.getByLabel(/^Payload/).inputValue(), "0.03", `${name} left the form alone`);
    await page.getByRole("button", { name: "Dismiss" }).click();
  }
  await page.getByRole("tab", { name: "NN model" }).click();
  await chooseFile(page, "Import model", "model.json", '{"format":"flexarm-model","version":1,"model":{"kind":"mlp"}}');
  await page.getByRole("alert").filter({ hasText: "Model not imported" }).waitFor();
  assert.deepEqual(watch.errors, []);
  await context.close();
});

export const CATALOGUE_SIZE = FIELDS.length + URLS.length + CSVS.length + SESSIONS.length + 1;
