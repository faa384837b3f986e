// Issue 29: the hub's friction and drive limits in the Simulation form
// (units, ranges, the friction preset, the link keys).
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser, simulate } from "./helpers.mjs";

after(closeBrowser);

const HUB = [
  ["Coulomb friction (N·m)", "0.01", "0..=10 N·m"],
  ["Viscous friction (N·m·s)", "0.002", "0..=10 N·m·s"],
  ["Motor torque limit (N·m)", "0.04", "0..=100 N·m"],
  ["Dead zone (N·m)", "0.004", "0..=10 N·m"],
];

test("the hub's friction and drive fields have units and ranges; the friction preset fills them", async () => {
  const { context, page, watch } = await openPage();
  const hub = page.getByRole("group", { name: "Hub and drive" });
  for (const [label, , range] of HUB) {
    const field = hub.getByLabel(label, { exact: true });
    assert.equal(await field.inputValue(), "0", `${label} is off by default`);
    const title = await hub.locator("label", { hasText: label }).getAttribute("title");
    assert.ok(title.includes(`valid ${range}`), `${label}: ${title}`);
  }
  const linear = await simulate(page);
  await page.getByRole("button", { name: "Friction preset" }).click();
  for (const [label, value] of HUB) {
    assert.equal(await hub.getByLabel(label, { exact: true }).inputValue(), value, label);
  }
  assert.equal(await page.getByLabel(/^Length/).inputValue(), "0.96", "the rest is the Sheffield arm");
  const status = await simulate(page);
  assert.match(status, /^Simulated 5 s/);
  // A value out of range is refused beside its field, naming unit and range.
  await hub.getByLabel("Dead zone (N·m)", { exact: true }).fill("11");
  assert.match(await page.locator("#error-dead-zone").textContent(), /dead zone \(N·m\) must be a number in 0\.\.=10, got '11'/);
  assert.equal(await page.getByRole("button", { name: "Simulate" }).isDisabled(), true);
  await page.getByRole("button", { name: "Reset to preset" }).first().click();
  assert.equal(await hub.getByLabel("Coulomb friction (N·m)", { exact: true }).inputValue(), "0");
  assert.ok(linear.length > 0);
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("the link keys of the hub are the CLI's option names", async () => {
  const { context, page, watch } = await openPage("?coulomb-friction=0.02&motor-torque-limit=0.03");
  const hub = page.getByRole("group", { name: "Hub and drive" });
  assert.equal(await hub.getByLabel("Coulomb friction (N·m)", { exact: true }).inputValue(), "0.02");
  assert.equal(await hub.getByLabel("Motor torque limit (N·m)", { exact: true }).inputValue(), "0.03");
  assert.equal(await hub.getByLabel("Dead zone (N·m)", { exact: true }).inputValue(), "0");
  assert.match(await simulate(page), /^Simulated/);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
