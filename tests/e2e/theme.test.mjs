// The dark theme (issue 26): it follows the browser's prefers-color-scheme,
// theme=dark and theme=light force it either way, and the canvas charts
// are drawn in its colours (they read style.css's --chart-* properties),
// redrawn when the browser's scheme changes while the page is open.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import { closeBrowser, openPage } from "./helpers.mjs";

after(closeBrowser);

/** The page's ground and a chart's, as [r, g, b]: the root element's
 * computed background and the top-left pixel of the canvas named `chart`. */
async function grounds(page, chart = "Time response") {
  const canvas = page.getByRole("img", { name: chart, exact: true });
  await canvas.waitFor();
  await page.waitForFunction((n) => {
    const c = [...document.querySelectorAll('canvas[role="img"]')].find((e) => e.getAttribute("aria-label") === n);
    return c && c.getAttribute("data-drawn") !== "0";
  }, chart);
  const pixel = await canvas.evaluate((c) => [...c.getContext("2d").getImageData(2, 2, 1, 1).data.slice(0, 3)]);
  const rgb = (await page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor))
    .match(/\d+/g).slice(0, 3).map(Number);
  return { page: rgb, chart: pixel };
}

const luminance = ([r, g, b]) => (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255;

/** Waits until the chart's top-left pixel is dark (`dark`) or light. */
async function chartGround(page, dark, chart = "Time response") {
  await page.waitForFunction(([n, dark]) => {
    const c = [...document.querySelectorAll('canvas[role="img"]')].find((e) => e.getAttribute("aria-label") === n);
    if (!c || c.getAttribute("data-drawn") === "0") return false;
    const [r, g, b] = c.getContext("2d").getImageData(2, 2, 1, 1).data;
    const l = (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255;
    return dark ? l < 0.2 : l > 0.8;
  }, [chart, dark], { timeout: 15000 });
}

for (const [what, query, colorScheme, dark] of [
  ["the browser's light scheme", "", "light", false],
  ["the browser's dark scheme", "", "dark", true],
  ["theme=light over a dark scheme", "?theme=light", "dark", false],
  ["theme=dark over a light scheme", "?theme=dark", "light", true],
  ["theme=projector over a dark scheme", "?theme=projector", "dark", false],
]) {
  test(`${what}: the page and its charts are ${dark ? "dark" : "light"}`, async () => {
    const { context, page, watch } = await openPage(query, { colorScheme });
    await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
    const g = await grounds(page);
    assert.equal(await page.evaluate(() => document.documentElement.classList.contains("theme-dark")), dark);
    if (dark) {
      assert.ok(luminance(g.page) < 0.2, `page ground ${g.page}`);
      assert.ok(luminance(g.chart) < 0.2, `chart ground ${g.chart}`);
    } else {
      assert.ok(luminance(g.page) > 0.8, `page ground ${g.page}`);
      assert.ok(luminance(g.chart) > 0.8, `chart ground ${g.chart}`);
    }
    // The chart's ground is the page's palette's, not a colour of its own.
    const chartBg = await page.evaluate(() => getComputedStyle(document.body).getPropertyValue("--chart-bg").trim());
    const hex = "#" + g.chart.map((v) => v.toString(16).padStart(2, "0")).join("");
    assert.equal(hex, chartBg);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });
}

test("a change of the browser's scheme while the page is open re-colours it and redraws the charts", async () => {
  const { context, page, watch } = await openPage("", { colorScheme: "light" });
  await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
  await chartGround(page, false);
  await page.emulateMedia({ colorScheme: "dark" });
  await chartGround(page, true);
  assert.ok(await page.evaluate(() => document.documentElement.classList.contains("theme-dark")));
  // Another section's charts, drawn after the change, are dark too.
  await page.getByRole("tab", { name: "Results" }).click();
  await chartGround(page, true, "Time response");
  await page.emulateMedia({ colorScheme: "light" });
  await chartGround(page, false, "Time response");
  assert.deepEqual(watch.errors, []);
  await context.close();
});

test("theme=dark is not undone by the browser's scheme", async () => {
  const { context, page, watch } = await openPage("?theme=dark", { colorScheme: "dark" });
  await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
  await chartGround(page, true);
  await page.emulateMedia({ colorScheme: "light" });
  await page.getByRole("tab", { name: "Results" }).click();
  await chartGround(page, true, "Time response");
  assert.ok(await page.evaluate(() => document.documentElement.classList.contains("theme-dark")));
  assert.deepEqual(watch.errors, []);
  await context.close();
});

/** WCAG's contrast ratio of two [r, g, b] colours. */
function contrast(a, b) {
  const lin = (v) => { v /= 255; return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; };
  const lum = ([r, g, b]) => 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
  const [hi, lo] = [lum(a), lum(b)].sort((x, y) => y - x);
  return (hi + 0.05) / (lo + 0.05);
}

const hexRgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.trim().slice(i, i + 2), 16));

for (const [scheme, blue] of [["dark", "#238cdc"], ["light", "#0072b2"]]) {
  test(`the charts' first (blue) line is drawn in the ${scheme} theme's blue, at 4.5:1 or more on the chart's ground`, async () => {
    const { context, page, watch } = await openPage(`?theme=${scheme}`);
    await page.getByRole("status").filter({ hasText: "Simulated" }).waitFor({ timeout: 30000 });
    await chartGround(page, scheme === "dark");
    const css = await page.evaluate(() => {
      const s = getComputedStyle(document.body);
      return { blue: s.getPropertyValue("--chart-blue"), bg: s.getPropertyValue("--chart-bg") };
    });
    assert.equal(css.blue.trim(), blue);
    const ratio = contrast(hexRgb(css.blue), hexRgb(css.bg));
    assert.ok(ratio >= 4.5, `blue ${css.blue} on ${css.bg}: ${ratio.toFixed(2)}:1`);
    // The Time response's hub-angle line: its pixels are the theme's blue
    // (near it, the canvas smooths edges), none the other theme's.
    const other = scheme === "dark" ? "#0072b2" : "#238cdc";
    const near = await page.getByRole("img", { name: "Time response", exact: true }).evaluate((c, colours) => {
      const data = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      const counts = colours.map(() => 0);
      for (let i = 0; i < data.length; i += 4) {
        colours.forEach(([r, g, b], k) => {
          if (Math.hypot(data[i] - r, data[i + 1] - g, data[i + 2] - b) < 12) counts[k] += 1;
        });
      }
      return counts;
    }, [hexRgb(blue), hexRgb(other)]);
    assert.ok(near[0] > 100, `pixels of ${blue}: ${near[0]}`);
    assert.equal(near[1], 0, `pixels of ${other}`);
    assert.deepEqual(watch.errors, []);
    await context.close();
  });
}
