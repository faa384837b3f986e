// The URL query of the NN and GA sections (docs/interfaces.md §4.2): their
// settings by `flexarm identify`'s option names after `nn-` / `ga-`, found
// by their labels as a person would; an invalid number stands in its field
// with its refusal beside it; a choice that names none of its values is
// reported; "Copy link" carries the settings back.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { openPage, closeBrowser } from "./helpers.mjs";

after(closeBrowser);

const LINK = "?tab=nn&nn-epochs=50&nn-layers=4&nn-hidden-2=8&nn-activation-2=logistic"
  + "&nn-trainer=adam&nn-split=0.6&nn-ny=7&nn-output=hub_velocity"
  + "&ga-population=60&ga-coding=coefficients&ga-bounds=-2,3&ga-gray=false&ga-generations=abc";

/** The message beside a field: the element its aria-describedby names. */
async function besideOf(page, field) {
  const id = await field.getAttribute("aria-describedby");
  return (await page.locator(`[id="${id}"]`).textContent()).trim();
}

/** The NN and GA fields the link sets, as the page shows them. */
async function sections(page) {
  await page.getByRole("tab", { name: "NN model" }).click();
  const nn = {
    epochs: await page.getByLabel(/^Epochs/).inputValue(),
    layers: await page.getByLabel("Layers", { exact: true }).inputValue(),
    hidden2: await page.getByLabel(/^Neurons in hidden layer 2/).inputValue(),
    activation2: await page.getByLabel("Activation of hidden layer 2").inputValue(),
    activation1: await page.getByLabel("Activation of hidden layer 1").inputValue(),
    trainer: await page.getByLabel("Training algorithm").inputValue(),
    split: await page.getByLabel(/^Estimation fraction/).inputValue(),
    ny: await page.getByLabel(/^Output lags ny/).inputValue(),
    nu: await page.getByLabel(/^Input lags nu/).inputValue(),
    output: await page.getByLabel("Model output").inputValue(),
  };
  await page.getByRole("tab", { name: "GA model" }).click();
  const generations = page.getByLabel(/^Maximum number of generations/);
  const ga = {
    population: await page.getByLabel(/^Number of individuals/).inputValue(),
    coding: await page.getByLabel("Coding", { exact: true }).inputValue(),
    fitness: await page.getByLabel("Fitness", { exact: true }).inputValue(),
    lower: await page.getByLabel(/^Lower bound/).inputValue(),
    upper: await page.getByLabel(/^Upper bound/).inputValue(),
    gray: await page.getByLabel("Gray code").isChecked(),
    refine: await page.getByLabel("Memetic refinement").isChecked(),
    generations: await generations.inputValue(),
    generationsInvalid: await generations.getAttribute("aria-invalid"),
    generationsMessage: await besideOf(page, generations),
    split: await page.getByLabel(/^Estimation fraction/).inputValue(),
  };
  return { nn, ga };
}

test("a link sets the NN and GA sections by identify's option names, and Copy link carries them back", async () => {
  // tab=nn opens the section.
  const { context, page, watch } = await openPage(LINK, {}, "Train network");
  const first = await sections(page);
  assert.deepEqual(first.nn, {
    epochs: "50", layers: "4", hidden2: "8", activation2: "logistic", activation1: "tanh",
    trainer: "adam", split: "0.6", ny: "7", nu: "12", output: "hub_velocity",
  }, "nu: the lag recommended for hub velocity");
  assert.deepEqual(first.ga, {
    population: "60", coding: "coefficients", fitness: "osa", lower: "-2", upper: "3",
    gray: false, refine: true, generations: "abc", generationsInvalid: "true",
    generationsMessage: "maximum number of generations must be a whole number in 1..=1e7, got 'abc'",
    split: "0.5",
  }, "coefficient coding brings its fitness (osa), as --coding does; the GA's split is its own");
  assert.ok(await page.getByRole("button", { name: "Run GA" }).isDisabled(), "Run GA waits for a valid field");
  assert.equal(await page.getByText(/^Link ignored/).count(), 0);

  await page.getByRole("button", { name: "Copy link" }).click();
  const copied = (await page.getByText(/^Link copied: /).textContent()).replace(/^Link copied: /, "");
  const query = new URL(copied).searchParams;
  for (const [k, v] of new URLSearchParams(LINK)) {
    if (k !== "tab") assert.equal(query.get(k), v, k);
  }
  // Only what differs from the defaults, and what the coding brought.
  assert.equal(query.get("ga-fitness"), "osa");
  assert.equal(query.get("nn-nu"), null, "a recommended lag is a default");
  assert.equal(query.get("nn-activation-1"), null);
  assert.equal(query.get("ga-refine"), null);
  assert.deepEqual(watch.errors, []);
  await context.close();

  // The copied link, opened afresh, gives the same fields.
  const again = await openPage(copied.slice(copied.indexOf("?")));
  assert.deepEqual(await sections(again.page), first);
  assert.deepEqual(again.watch.errors, []);
  await again.context.close();
});

test("a choice a link names wrongly is reported and leaves its setting", async () => {
  const { context, page, watch } = await openPage("?nn-trainer=sgd&nn-epochs=40&ga-coding=genes&ga-refine=yes");
  const notice = (await page.getByText(/^Link ignored: /).textContent()).trim();
  assert.equal(notice, "Link ignored: nn-trainer must be one of lm, rprop, adam, got 'sgd'; "
    + "ga-coding must be one of poles (stable pole coding), coefficients (the classic ARX coefficients), got 'genes'; "
    + "ga-refine must be one of true, false, got 'yes'");
  await page.getByRole("tab", { name: "NN model" }).click();
  assert.equal(await page.getByLabel("Training algorithm").inputValue(), "lm");
  assert.equal(await page.getByLabel(/^Epochs/).inputValue(), "40", "the other settings of the link stand");
  await page.getByRole("tab", { name: "GA model" }).click();
  assert.equal(await page.getByLabel("Coding", { exact: true }).inputValue(), "poles");
  assert.equal(await page.getByLabel("Memetic refinement").isChecked(), true);
  assert.deepEqual(watch.errors, []);
  await context.close();
});
