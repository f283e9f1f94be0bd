// The Firefox lane's driver: Debian's firefox-esr over WebDriver BiDi, through puppeteer-core
// (no geckodriver: puppeteer talks BiDi to Firefox's own remote agent; nothing is
// downloaded). Windowed under the lanes' Xvfb display: headless Firefox refuses WebGL on a
// machine without a GPU, so the scenes would not be drawn.
import puppeteer from "puppeteer-core";
import { BROWSERS, VIEWPORT } from "./driver.mjs";

/** Start Firefox on X display `display`; its one page.
 * @param {{ display: string }} o @returns {Promise<import("./driver.mjs").Driver>} */
export async function openFirefox({ display }) {
  const browser = await puppeteer.launch({
    browser: "firefox",
    protocol: "webDriverBiDi",
    executablePath: BROWSERS.firefox,
    headless: false,
    env: { ...process.env, DISPLAY: display },
    defaultViewport: VIEWPORT,
    args: [`--width=${String(VIEWPORT.width)}`, `--height=${String(VIEWPORT.height + 100)}`],
  });
  const page = (await browser.pages())[0] ?? (await browser.newPage());
  /** @type {string[]} */
  const errors = [];
  page.on("pageerror", (e) => { errors.push(e instanceof Error ? e.message : String(e)); });
  return {
    engine: "firefox",
    version: await browser.version(),
    errors,
    async open(url) { await page.goto(url, { waitUntil: "load", timeout: 300_000 }); },
    // puppeteer's evaluate serialises the function and awaits its promise in the page
    run: (fn, arg) => page.evaluate(fn, /** @type {never} */ (arg)),
    async close() { await browser.close(); },
  };
}
