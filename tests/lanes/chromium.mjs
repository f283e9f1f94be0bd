// The Chromium driver of the lanes: Debian's chromium through Playwright (as the e2e suite
// drives it, with the service worker allowed). The lanes run it only to record Chromium's
// reference bits and link (`node scripts/lanes.mjs --record`, fixtures/chromium.json), or
// when asked by name; Chromium's full suite is Playwright's (tests/e2e).
import { chromium } from "@playwright/test";
import { BROWSERS, VIEWPORT } from "./driver.mjs";

/** Start headless Chromium; its one page. @returns {Promise<import("./driver.mjs").Driver>} */
export async function openChromium() {
  const browser = await chromium.launch({
    executablePath: BROWSERS.chromium,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--no-first-run"],
  });
  const context = await browser.newContext({ viewport: VIEWPORT, serviceWorkers: "allow" });
  const page = await context.newPage();
  /** @type {string[]} */
  const errors = [];
  page.on("pageerror", (e) => { errors.push(e.message); });
  return {
    engine: "chromium",
    version: `chromium ${browser.version()}`,
    errors,
    async open(url) { await page.goto(url, { waitUntil: "load", timeout: 300_000 }); },
    // Playwright's evaluate awaits the function's promise in the page, as the interface says
    run: (fn, arg) => /** @type {Promise<never>} */ (page.evaluate(fn, /** @type {never} */ (arg))),
    async close() { await browser.close(); },
  };
}
