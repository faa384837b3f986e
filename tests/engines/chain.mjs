// The whole chain a student goes through, written once for every engine
// (drivers.mjs): first visit, Simulate, NN training, GA run, Validation,
// Control. Controls are found by role and label; each step waits for what
// a person would read (a status line, a drawn chart, a listed model) and
// the run ends with no error logged by the page. Step times are printed,
// never asserted.
import assert from "node:assert/strict";

const STEP_MS = 120000;

/** The first line of the page's visible text matching `re`, once there. */
async function line(b, re, timeout = STEP_MS) {
  const until = Date.now() + timeout;
  for (;;) {
    const text = await b.run(() => document.body.innerText);
    const hit = text.split("\n").map((l) => l.trim()).find((l) => re.test(l));
    if (hit) return hit;
    if (Date.now() > until) {
      throw new Error(`${b.name}: no line matching ${re}; errors: ${JSON.stringify(await b.errors())}`);
    }
    await new Promise((r) => setTimeout(r, 200));
  }
}

/** Fraction of non-white pixels of the chart named `name`, once it has drawn
 * (src/ui/chart.rs counts draws in data-drawn). */
async function ink(b, name) {
  const until = Date.now() + STEP_MS;
  for (;;) {
    const f = await b.on("image", name, (c) => {
      if (c.getAttribute("data-drawn") === "0") return null;
      const { data } = c.getContext("2d").getImageData(0, 0, c.width, c.height);
      let dark = 0;
      for (let i = 0; i < data.length; i += 4) if (data[i] < 235 || data[i + 1] < 235 || data[i + 2] < 235) dark++;
      return dark / (data.length / 4);
    });
    if (f !== null) return f;
    if (Date.now() > until) throw new Error(`${b.name}: chart "${name}" never drew`);
    await new Promise((r) => setTimeout(r, 200));
  }
}

/** The visible text of the table named `name`. */
const tableText = (b, name) => b.on("table", name, (t) => t.innerText);

export async function chain(b, url, log = console.log) {
  // Each step returns the line it waited for, printed with its time.
  const step = async (what, fn) => {
    const start = Date.now();
    const said = await fn();
    log(`${b.name}: ${what} in ${Date.now() - start} ms: ${said}`);
  };

  await step("first visit (the preset simulated)", async () => {
    await b.goto(url);
    const said = await line(b, /^Simulated \d+ s/);
    assert.match(said, /^Simulated 5 s .* in \d+ ms$/);
    assert.ok((await ink(b, "Time response")) > 0.01, "time response drawn");
    return said;
  });

  await step("Simulate (a typed duration)", async () => {
    await b.fill("textbox", "Duration (s)", "4");
    await b.click("button", "Simulate");
    return line(b, /^Simulated 4 s .* in \d+ ms$/);
  });

  await step("NN training", async () => {
    await b.click("tab", "NN model");
    await b.click("button", "Generate data set");
    await line(b, /^Generated \d+ samples/);
    // A short training (one start, one-step epochs only): this is a smoke test.
    await b.fill("textbox", "Starts", "1");
    await b.fill("textbox", "Epochs", "20");
    await b.choose("Training", "One-step only");
    await b.click("button", "Train network");
    const said = await line(b, /^Trained /);
    assert.ok((await ink(b, "Training error")) > 0.01, "training curve drawn");
    return said;
  });

  await step("GA run", async () => {
    await b.click("tab", "GA model");
    await b.click("button", "Generate data set");
    await line(b, /^Generated \d+ samples/);
    await b.fill("textbox", "Maximum number of generations", "30");
    await b.click("button", "Run GA");
    const said = await line(b, /^Trained GA/);
    assert.ok((await ink(b, "GA fitness")) > 0.01, "GA fitness drawn");
    return said;
  });

  await step("Validation (both models listed)", async () => {
    await b.click("tab", "Validation");
    const said = await line(b, /this model (passes|is rejected)/);
    const table = await tableText(b, "Model comparison");
    assert.match(table, /MLP/, "the NN model is listed");
    assert.match(table, /GA/, "the GA model is listed");
    assert.ok((await ink(b, "φee correlation")) > 0.01, "φee drawn");
    return said;
  });

  await step("Control", async () => {
    await b.click("tab", "Control");
    await b.click("button", "Run controller");
    const said = await line(b, /^Ran .* in \d+ ms/);
    assert.match(await tableText(b, "Controller figures"), /Settling time/);
    assert.ok((await ink(b, "Hub angle and reference")) > 0.01, "hub angle drawn");
    return said;
  });

  assert.deepEqual(await b.errors(), [], `${b.name}: errors logged by the page`);
}
