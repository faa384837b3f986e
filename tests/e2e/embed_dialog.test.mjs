// "Embed this" (issue 26): the session tool that writes a course page's
// link and <iframe>. What it writes opens exactly that page: the sections
// chosen in the order chosen, the tab chosen, the fields ticked locked at
// the page's values, the theme; its refusals stand beside their fields.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { BASE, closeBrowser, openPage } from "./helpers.mjs";

after(closeBrowser);

async function openDialog(page) {
  await page.getByRole("button", { name: "Embed this" }).click();
  const dialog = page.getByRole("dialog", { name: "Embed this in a course page" });
  await dialog.waitFor();
  return dialog;
}

test("the link it writes opens the chosen sections, tab, locks and theme", async () => {
  const { context, page, watch } = await openPage();
  await page.getByLabel("Payload (kg)").fill("0.05");
  const length = await page.getByLabel("Length (m)", { exact: true }).inputValue();
  const dialog = await openDialog(page);
  // Shown: NN model, Simulation, Results (in that order); the rest hidden.
  for (const name of ["GA model", "Validation", "Control", "Sweep"]) {
    await dialog.getByRole("checkbox", { name, exact: true }).uncheck();
  }
  await dialog.getByRole("button", { name: "Move NN model up" }).click();
  // The focus stays on the moved section's button (its other one at the top).
  const focused = (label) => page.waitForFunction((l) => document.activeElement?.getAttribute("aria-label") === l, label);
  await focused("Move NN model up");
  await page.keyboard.press("Enter");
  await focused("Move NN model down");
  await dialog.getByLabel("Opens on").selectOption({ label: "Results" });
  for (const name of ["Length", "Payload", "Excitation"]) {
    await dialog.getByRole("checkbox", { name, exact: true }).check();
  }
  await dialog.getByLabel("Theme").selectOption({ label: "Dark" });
  await dialog.getByLabel("Course page origin").fill("https://course.example.org");
  await dialog.getByLabel("Frame title").fill("Exercise 1: payload");

  const link = await dialog.getByLabel("Link", { exact: true }).inputValue();
  const url = new URL(link);
  assert.equal(url.origin + url.pathname, new URL(BASE).href);
  const q = url.searchParams;
  assert.equal(q.get("embed"), "1");
  assert.equal(q.get("sections"), "nn,simulation,results");
  assert.equal(q.get("tab"), "results");
  assert.equal(q.get("lock"), "length,payload,excitation");
  assert.equal(q.get("theme"), "dark");
  assert.equal(q.get("host-origin"), "https://course.example.org");
  assert.equal(q.get("payload"), "0.05");

  const html = await dialog.getByLabel("HTML to paste into the course page").inputValue();
  const frame = html.match(/<iframe[^>]*><\/iframe>/)?.[0] ?? "";
  assert.match(frame, / allowfullscreen/);
  assert.match(frame, / title="Exercise 1: payload"/);
  assert.match(frame, /height:800px/);
  assert.equal(frame.match(/ src="([^"]*)"/)[1].replaceAll("&amp;", "&"), link);
  assert.match(html, /e\.origin !== "http:\/\/127\.0\.0\.1:\d+"|e\.origin !== "http:\/\/localhost:\d+"/, "the resize script checks the app's origin");

  // Escape closes it and the focus returns to the button.
  await page.keyboard.press("Escape");
  await dialog.waitFor({ state: "hidden" });
  assert.equal(await page.evaluate(() => document.activeElement?.textContent), "Embed this");
  await context.close();

  // The page the link opens.
  const opened = await openPage(link.slice(BASE.length), {}, "Export CSV");
  const p = opened.page;
  const tabs = await p.getByRole("tab").allTextContents();
  assert.deepEqual(tabs, ["NN model", "Simulation", "Results"]);
  assert.equal(await p.getByRole("tab", { selected: true }).textContent(), "Results");
  assert.ok(await p.evaluate(() => document.documentElement.classList.contains("theme-dark")));
  assert.ok(await p.evaluate(() => document.body.classList.contains("embed")));
  await p.getByRole("tab", { name: "Simulation" }).click();
  for (const [label, value] of [["Length (m)", length], ["Payload (kg)", "0.05"]]) {
    const field = p.getByLabel(label, { exact: true });
    assert.equal(await field.inputValue(), value);
    assert.equal(await field.getAttribute("readonly"), "");
    await field.pressSequentially("7");
    assert.equal(await field.inputValue(), value, `${label} cannot be typed into`);
  }
  assert.equal(await p.getByText("Set by your instructor").count(), 3);
  assert.ok(await p.getByRole("combobox", { name: "Excitation" }).isDisabled());
  assert.deepEqual(opened.watch.errors, []);
  assert.deepEqual(watch.errors, []);
  await opened.context.close();
});

test("its refusals stand beside their fields and no link is offered", async () => {
  const { context, page, watch } = await openPage();
  const dialog = await openDialog(page);
  await dialog.getByLabel("Course page origin").fill("course.example.org/moodle");
  await dialog.getByText("host-origin must be an origin such as https://course.example.org, got 'course.example.org/moodle'").waitFor();
  assert.equal(await dialog.getByLabel("Link", { exact: true }).inputValue(), "");
  assert.ok(await dialog.getByRole("button", { name: "Copy the link" }).isDisabled());
  await dialog.getByLabel("Course page origin").fill("");
  await dialog.getByLabel("Frame height (px)").fill("50");
  await dialog.getByText("frame height (px) must be a whole number in 200..=4000, got '50'").waitFor();
  assert.equal(await dialog.getByLabel("Link", { exact: true }).inputValue(), "");
  await dialog.getByLabel("Frame height (px)").fill("640");
  for (const tab of await dialog.getByRole("checkbox").all()) {
    const name = await tab.evaluate((e) => e.labels[0]?.textContent);
    if (["Simulation", "Results", "NN model", "GA model", "Validation", "Control", "Sweep"].includes(name)) await tab.uncheck();
  }
  await dialog.getByText("Choose at least one section.").waitFor();
  await dialog.getByRole("checkbox", { name: "Sweep", exact: true }).check();
  const link = await dialog.getByLabel("Link", { exact: true }).inputValue();
  assert.equal(new URL(link).searchParams.get("sections"), "sweep");
  assert.equal(new URL(link).searchParams.get("tab"), null, "the only section opens anyway");
  assert.match(await dialog.getByLabel("HTML to paste into the course page").inputValue(), /height:640px/);
  await dialog.getByRole("button", { name: "Close" }).click();
  await dialog.waitFor({ state: "hidden" });
  // Closed, it adds no control to the page (no second "Sweep" or "Length" by label).
  assert.equal(await page.getByLabel("Sweep", { exact: true }).count(), 0);
  // Opened again, it kept the choices.
  await page.getByRole("button", { name: "Embed this" }).click();
  assert.equal(new URL(await dialog.getByLabel("Link", { exact: true }).inputValue()).searchParams.get("sections"), "sweep");
  await page.keyboard.press("Escape");
  assert.deepEqual(watch.errors, []);
  await context.close();
});
