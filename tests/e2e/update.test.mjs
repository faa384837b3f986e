// Issue 3: a new deployment is offered as "update available", and taking it
// reloads the page onto the new build.
import { test, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs/promises";
import path from "node:path";
import { openPage, closeBrowser } from "./helpers.mjs";

after(closeBrowser);

const SW = path.resolve(process.env.FLEXARM_DIST || "dist", "sw.js");

test("a new build shows the update banner and Update now activates it", async () => {
  const original = await fs.readFile(SW, "utf8");
  const { context, page, watch } = await openPage();
  try {
    await page.evaluate(async () => { await navigator.serviceWorker.ready; });
    await page.reload();
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null);
    // "Deploy" a new build: the service worker's build id changes.
    await fs.writeFile(SW, original.replace(/const BUILD_ID = "[^"]*"/, 'const BUILD_ID = "next-build"'));
    await page.evaluate(async () => {
      const reg = await navigator.serviceWorker.getRegistration();
      await reg.update();
    });
    const banner = page.getByRole("alert").filter({ hasText: "A new version of FlexArm Lab is available" });
    await banner.waitFor({ timeout: 20000 });
    await Promise.all([
      page.waitForEvent("load"),
      page.getByRole("button", { name: "Update now" }).click(),
    ]);
    await page.getByRole("button", { name: "Simulate" }).waitFor();
    const active = await page.evaluate(async () => (await caches.keys()).join(","));
    assert.match(active, /flexarm-next-build/);
    assert.deepEqual(watch.errors, []);
  } finally {
    await fs.writeFile(SW, original);
    await context.close();
  }
});
