// Every select of every section keeps its choice: a choice other than the
// default is made in each, then every one is read back after a tab switch
// and after a reload. Selects are found by their labels, as a person finds
// them; the sections' toggles (the NN "Network type") run in a second pass,
// since the selects they hide cannot be kept while hidden from view.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser } from "./helpers.mjs";

after(closeBrowser);

const TABS = ["Simulation", "Results", "NN model", "GA model", "Validation", "Control", "Sweep"];

/** The visible, enabled selects of the shown section: [{ name, value, options }]. */
async function selects(page) {
  return page.evaluate(() => {
    const panel = document.querySelector("section.panel") || document.body;
    return [...panel.querySelectorAll("select")]
      .filter((s) => s.offsetParent !== null && !s.disabled)
      .map((s) => {
        // A label's own text: a label that wraps its select also holds the
        // options' text.
        const label = s.labels && s.labels[0];
        const own = label
          ? [...label.childNodes].filter((n) => !n.contains(s)).map((n) => n.textContent).join("")
          : s.getAttribute("aria-label") || s.id;
        return { name: own.trim(), value: s.value, options: [...s.options].map((o) => o.value) };
      });
  });
}

/** Opens a section as a person does: clicks its tab and waits until it is
 * all there (the Simulation section mounts a fieldset a task, its buttons
 * last: docs/interfaces.md, "once Simulate shows, every field of the form
 * does"). */
async function showTab(page, tab) {
  await page.getByRole("tab", { name: tab }).click();
  if (tab === "Simulation") await page.getByRole("button", { name: "Simulate" }).waitFor();
}

/** In every tab, picks a non-default option in each select that `pick`
 * allows and that is not yet chosen; returns { tab: { name: value } }. */
async function chooseAll(page, pick, chosen = {}) {
  for (const tab of TABS) {
    await showTab(page, tab);
    chosen[tab] ??= {};
    // A choice can show further selects (more layers): the list is read
    // again after each choice, until no select is left to choose in.
    for (let guard = 0; guard < 40; guard += 1) {
      const list = await selects(page);
      const i = list.findIndex((s) => !(s.name in chosen[tab]) && pick(tab, s.name) && s.options.length > 1);
      if (i < 0) break;
      const s = list[i];
      const other = [...s.options].reverse().find((v) => v !== s.value);
      await page.locator("section.panel select:visible:enabled").nth(i).selectOption(other);
      chosen[tab][s.name] = other;
    }
  }
  return chosen;
}

/** Reads every chosen select back; returns how many were checked. */
async function checkAll(page, chosen, when) {
  let checked = 0;
  for (const tab of TABS) {
    await showTab(page, tab);
    const shown = new Map((await selects(page)).map((s) => [s.name, s.value]));
    for (const [name, value] of Object.entries(chosen[tab])) {
      assert.ok(shown.has(name), `${tab}: "${name}" is not shown ${when}`);
      assert.equal(shown.get(name), value, `${tab}: "${name}" ${when}`);
      checked += 1;
    }
  }
  return checked;
}

const TOGGLES = new Set(["Network type"]);

for (const [pass, pick] of [
  ["every select but the section toggles", (_tab, name) => !TOGGLES.has(name)],
  ["the toggles, then the selects they show", () => true],
]) {
  test(`kept choices show as kept after a tab switch and a reload: ${pass}`, async () => {
    const { context, page, watch } = await openPage();
    await page.getByRole("status").filter({ hasText: /^Simulated/ }).first().waitFor({ timeout: 60000 });
    let chosen = {};
    if (pass.startsWith("the toggles")) {
      chosen = await chooseAll(page, (_tab, name) => TOGGLES.has(name));
    }
    chosen = await chooseAll(page, pick, chosen);
    const count = Object.values(chosen).reduce((n, c) => n + Object.keys(c).length, 0);
    assert.ok(count >= (pass.startsWith("the toggles") ? 3 : 15), `${count} selects changed: ${JSON.stringify(chosen)}`);
    // Away and back: every section is mounted again from the kept settings.
    assert.equal(await checkAll(page, chosen, "after a tab switch"), count);
    await page.reload();
    await page.getByRole("button", { name: "Simulate" }).waitFor();
    assert.equal(await checkAll(page, chosen, "after a reload"), count);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });
}

// Every option of every select fits its select: a clipped option text
// ("Coefficients (classic, whi") hides what the choice is. Measured with
// the select's own font, less its padding and the arrow's room.
test("every select is wide enough for the text of each of its options", async () => {
  const { context, page, watch } = await openPage();
  const clipped = [];
  let options = 0;
  for (const tab of TABS) {
    await showTab(page, tab);
    const found = await page.evaluate(() => {
      const ctx = document.createElement("canvas").getContext("2d");
      const shown = [...document.querySelectorAll("section.panel select")].filter((s) => s.offsetParent !== null);
      return shown.flatMap((s) => {
        const cs = getComputedStyle(s);
        ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
        const room = s.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 20;
        return [...s.options].map((o) => ({ id: s.id, text: o.text, width: ctx.measureText(o.text).width, room }));
      });
    });
    options += found.length;
    for (const o of found.filter((o) => o.width > o.room)) {
      clipped.push(`${tab} ${o.id}: "${o.text}" needs ${o.width.toFixed(0)} px, has ${o.room.toFixed(0)}`);
    }
  }
  assert.ok(options > 40, `${options} options measured`);
  assert.deepEqual(clipped, []);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
