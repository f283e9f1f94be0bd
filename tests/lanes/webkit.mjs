// The WebKit lane's driver: Debian's WebKitWebDriver (webkit2gtk-driver), started here on
// its own port, driving MiniBrowser (WebKitGTK, Safari's engine) through selenium-webdriver
// pointed at it (usingServer: Selenium Manager never runs, nothing is downloaded).
// MiniBrowser of WebKitGTK 2.50 has no headless mode: it runs under the lanes' Xvfb.
import { spawn } from "node:child_process";
import { Builder } from "selenium-webdriver";
import { BROWSERS, waitForHttp } from "./driver.mjs";

/** Start WebKitWebDriver on `port` and a MiniBrowser session on X display `display`.
 * @param {{ display: string; port: number }} o @returns {Promise<import("./driver.mjs").Driver>} */
export async function openWebKit({ display, port }) {
  const server = spawn(BROWSERS.webkitDriver, [`--port=${String(port)}`], {
    env: { ...process.env, DISPLAY: display }, stdio: ["ignore", "ignore", "pipe"],
  });
  /** @type {string[]} */
  const serverLog = [];
  server.stderr.on("data", (b) => { serverLog.push(String(b)); });
  const url = `http://127.0.0.1:${String(port)}`;
  try {
    await waitForHttp(`${url}/status`, 30_000, "WebKitWebDriver");
  } catch (e) {
    server.kill();
    throw new Error(`${e instanceof Error ? e.message : String(e)}; its log: ${serverLog.join("").slice(-500)}`, { cause: e });
  }
  // MiniBrowser in automation mode (what WebKitWebDriver expects of a browser it drives)
  /** @type {import("selenium-webdriver").WebDriver} */
  let driver;
  /** @type {import("selenium-webdriver").Capabilities} */
  let caps;
  try {
    driver = await new Builder().usingServer(url).withCapabilities({
      browserName: "MiniBrowser",
      "webkitgtk:browserOptions": { binary: BROWSERS.miniBrowser, args: ["--automation"] },
    }).build();
    await driver.manage().setTimeouts({ script: 120_000, pageLoad: 300_000 });
    await driver.manage().window().setRect({ width: 1280, height: 1000 });
    caps = await driver.getCapabilities();
  } catch (e) {
    server.kill(); // no session: the driver process would outlive the lane
    throw e;
  }
  return {
    engine: "webkit",
    version: `${String(caps.get("browserName"))} ${String(caps.get("browserVersion"))}`,
    errors: [], // WebDriver classic has no channel for the page's errors
    async open(u) { await driver.get(u); },
    async run(fn, arg) {
      // an async script: the function's promise settles the call, its failure with its text
      /** @type {{ ok: true; value: never } | { ok: false; error: string }} */
      const r = await driver.executeAsyncScript(`
        const arg = arguments[0], done = arguments[arguments.length - 1];
        Promise.resolve().then(() => (${fn.toString()})(arg)).then(
          (value) => done({ ok: true, value: value === undefined ? null : value }),
          (e) => done({ ok: false, error: e instanceof Error ? e.message : String(e) }));`, arg ?? null);
      if (!r.ok) throw new Error(r.error);
      return r.value;
    },
    async close() {
      try { await driver.quit(); } finally { server.kill(); }
    },
  };
}
