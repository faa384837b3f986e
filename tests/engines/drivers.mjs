// The two engines behind one small interface, so the chain (chain.mjs) is
// written once: Debian's Firefox ESR through WebDriver BiDi (puppeteer-core,
// which downloads no browser), and WebKitGTK's MiniBrowser through
// WebKitWebDriver (classic W3C WebDriver over HTTP, spoken here with
// fetch) under xvfb-run. Elements are found by role and exact accessible
// name as each engine computes them: BiDi's accessibility locator in
// Firefox, WebDriver's computed role and label in WebKit.
//
// Interface: name, goto(url), click(role, name), fill(role, name, text),
// choose(name, option) (the option of the combobox by its label),
// run(fn, ...args) (fn evaluated in the page, its JSON result returned),
// on(role, name, fn) (fn evaluated on that element), errors() (what the
// page logged as errors), close().
import { spawn } from "node:child_process";
import puppeteer from "puppeteer-core";

const FIND_MS = 30000;
const VIEWPORT = { width: 1280, height: 900 };

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// CSS that narrows the candidates for a role before the engine is asked
// which of them has that role and name (in WebKit every question is one
// HTTP round trip). A control outside these is not found: the test fails.
const CANDIDATES = {
  button: 'button, [role="button"], input[type="button"], input[type="submit"]',
  tab: '[role="tab"]',
  textbox: 'input, textarea, [role="textbox"]',
  combobox: 'select, [role="combobox"]',
  table: 'table, [role="table"], [role="grid"]',
  image: 'img, canvas, svg, [role="img"]',
};
const candidates = (role) => CANDIDATES[role] || `[role="${role}"]`;

export async function firefox() {
  const browser = await puppeteer.launch({
    browser: "firefox",
    executablePath: process.env.FIREFOX || "/usr/bin/firefox-esr",
    headless: true,
    // Puppeteer's viewport emulation needs a BiDi command Firefox ESR 140
    // lacks (emulation.setScreenOrientationOverride): size the window instead.
    defaultViewport: null,
    args: [`--width=${VIEWPORT.width}`, `--height=${VIEWPORT.height}`],
    // No update checks, telemetry or remote settings on a machine without network.
    extraPrefsFirefox: { "network.connectivity-service.enabled": false, "app.update.disabledForTesting": true },
  });
  const page = await browser.newPage();
  const logged = [];
  page.on("console", (m) => { if (m.type() === "error") logged.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => logged.push(`page error: ${e}`));
  // BiDi's accessibility locator over the candidates for the role only:
  // puppeteer's own ::-p-aria() searches the whole tree on every poll, some
  // 2 s a query on a busy 2-core machine. browsingContext is puppeteer's
  // (pinned) internal handle on the BiDi context.
  const context = page.mainFrame().browsingContext;
  async function find(role, name) {
    const until = Date.now() + FIND_MS;
    for (;;) {
      const elements = await page.$$(candidates(role));
      const refs = elements.map((c) => ({ sharedId: c.remoteValue().sharedId }));
      const found = refs.length
        ? new Set((await context.locateNodes({ type: "accessibility", value: { role, name } }, refs)).map((n) => n.sharedId))
        : new Set();
      for (const c of elements) if (found.has(c.remoteValue().sharedId) && (await c.isVisible())) return c;
      if (Date.now() > until) throw new Error(`Firefox: no visible ${role} named "${name}"`);
      await sleep(200);
    }
  }
  return {
    name: `Firefox ${(await browser.version()).replace(/^firefox\//, "")}`,
    goto: (url) => page.goto(url),
    click: async (role, name) => (await find(role, name)).click(),
    async fill(role, name, text) {
      const field = await find(role, name);
      await field.click();
      await page.keyboard.down("Control");
      await page.keyboard.press("a");
      await page.keyboard.up("Control");
      await page.keyboard.type(text);
    },
    async choose(name, option) {
      const select = await find("combobox", name);
      const value = await select.evaluate((s, l) => [...s.options].find((o) => o.label === l)?.value, option);
      if (value === undefined) throw new Error(`Firefox: "${name}" has no option "${option}"`);
      await select.select(value);
    },
    run: (fn, ...args) => page.evaluate(fn, ...args),
    on: async (role, name, fn) => (await find(role, name)).evaluate(fn),
    async errors() {
      return [...logged, ...(await page.evaluate(() => window.__engineErrors || ["the error probe did not load"]))];
    },
    close: () => browser.close(),
  };
}

// WebKitGTK computes a <select>'s role as its popup button's, "button"
// (only <select> and role=combobox are a combobox's candidates).
const ROLES_IN_WEBKIT = { combobox: ["combobox", "button"] };

export async function webkit({ port }) {
  // Its own process group, so close() ends xvfb-run, Xvfb, the driver and the browser together.
  const driver = spawn("xvfb-run", ["-a", "-s", "-screen 0 1280x1024x24", "WebKitWebDriver", `--port=${port}`], {
    detached: true,
    stdio: ["ignore", "ignore", "inherit"],
  });
  const base = `http://127.0.0.1:${port}`;
  const end = () => {
    try { process.kill(-driver.pid, "SIGTERM"); } catch { /* already gone */ }
  };
  // Even when the test process dies early, leave no Xvfb or browser behind.
  process.once("exit", end);
  async function call(method, path, body) {
    const r = await fetch(base + path, {
      method,
      headers: { "content-type": "application/json" },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const { value } = await r.json();
    if (value && value.error) throw new Error(`WebDriver ${method} ${path}: ${value.error}: ${value.message}`);
    return value;
  }
  try {
    for (let i = 0; ; i++) {
      const ready = await call("GET", "/status").then((v) => v.ready, () => false);
      if (ready) break;
      if (i === 100 || driver.exitCode !== null) throw new Error("WebKitWebDriver did not start under xvfb-run");
      await sleep(100);
    }
    const session = await call("POST", "/session", {
      capabilities: {
        alwaysMatch: {
          browserName: "MiniBrowser",
          "webkitgtk:browserOptions": {
            binary: process.env.MINIBROWSER || "/usr/lib/x86_64-linux-gnu/webkit2gtk-4.1/MiniBrowser",
            args: ["--automation"],
          },
        },
      },
    });
    const s = `/session/${session.sessionId}`;
    await call("POST", `${s}/window/rect`, VIEWPORT);
    const KEY = "element-6066-11e4-a52e-4f735466cecf";
    async function find(role, name) {
      const css = candidates(role);
      const until = Date.now() + FIND_MS;
      for (;;) {
        for (const e of await call("POST", `${s}/elements`, { using: "css selector", value: css })) {
          const id = e[KEY];
          try {
            // The label first: most candidates differ there, one round trip each.
            if ((await call("GET", `${s}/element/${id}/computedlabel`)) !== name) continue;
            if (!(ROLES_IN_WEBKIT[role] || [role]).includes(await call("GET", `${s}/element/${id}/computedrole`))) continue;
            if (await call("GET", `${s}/element/${id}/displayed`)) return id;
          } catch (err) {
            // The page re-rendered under us: look again.
            if (!/stale element/.test(err.message)) throw err;
          }
        }
        if (Date.now() > until) throw new Error(`WebKit: no visible ${role} named "${name}"`);
        await sleep(200);
      }
    }
    // Elements go into a script as W3C element references.
    const run = async (fn, ...args) => {
      const script = `const done = arguments[arguments.length - 1];
        Promise.resolve((${fn}).apply(null, Array.prototype.slice.call(arguments, 0, -1)))
          .then((v) => done({ ok: v === undefined ? null : v }), (e) => done({ err: String(e) }));`;
      const out = await call("POST", `${s}/execute/async`, { script, args });
      if ("err" in out) throw new Error(out.err);
      return out.ok;
    };
    return {
      name: `WebKitGTK ${session.capabilities.browserVersion}`,
      goto: (url) => call("POST", `${s}/url`, { url }),
      click: async (role, name) => call("POST", `${s}/element/${await find(role, name)}/click`, {}),
      async fill(role, name, text) {
        const id = await find(role, name);
        await call("POST", `${s}/element/${id}/click`, {});
        // Control+A selects what is there, then the new text is typed over it
        // (Element Send Keys ignores a Control+A in WebKitGTK; key actions do not).
        const key = (k) => [{ type: "keyDown", value: k }, { type: "keyUp", value: k }];
        const keys = [{ type: "keyDown", value: "\uE009" }, ...key("a"), { type: "keyUp", value: "\uE009" }];
        for (const c of text) keys.push(...key(c));
        await call("POST", `${s}/actions`, { actions: [{ type: "key", id: "keyboard", actions: keys }] });
      },
      async choose(name, option) {
        const select = await find("combobox", name);
        // Element Click on an <option> selects it, as a person picking it from the list.
        for (const o of await call("POST", `${s}/element/${select}/elements`, { using: "css selector", value: "option" })) {
          if ((await call("GET", `${s}/element/${o[KEY]}/property/label`)) === option) {
            return call("POST", `${s}/element/${o[KEY]}/click`, {});
          }
        }
        throw new Error(`WebKit: "${name}" has no option "${option}"`);
      },
      run,
      on: async (role, name, fn) => run(fn, { [KEY]: await find(role, name) }),
      errors: () => run(() => window.__engineErrors || ["the error probe did not load"]),
      async close() {
        await call("DELETE", s).catch(() => {});
        end();
      },
    };
  } catch (err) {
    end();
    throw err;
  }
}
