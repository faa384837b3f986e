// Issue 24, "every engine": the whole chain (chain.mjs) in Debian's Firefox
// ESR and in WebKitGTK's MiniBrowser (Safari's engine), against the built
// page served by serve.mjs. Chromium runs everything else (tests/e2e/).
import { test, before, after } from "node:test";
import { serve } from "./serve.mjs";
import { chain } from "./chain.mjs";
import { firefox, webkit } from "./drivers.mjs";

const port = Number(process.env.ENGINES_PORT || 8766);
const url = `http://127.0.0.1:${port}/`;
let server;

before(async () => {
  server = await serve(process.env.FLEXARM_DIST || "dist", port);
});
after(() => server?.close());

async function inEngine(open) {
  const b = await open();
  try {
    await chain(b, url);
  } finally {
    await b.close();
  }
}

test("Firefox ESR (WebDriver BiDi): first visit, Simulate, NN, GA, Validation, Control", () => inEngine(firefox));

test("WebKitGTK MiniBrowser (WebKitWebDriver, Xvfb): first visit, Simulate, NN, GA, Validation, Control", () =>
  inEngine(() => webkit({ port: port + 1 })));
