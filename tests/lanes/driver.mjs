// The tiny driver interface the smoke steps (smoke.mjs) are written against, one adapter
// per engine: firefox.mjs (puppeteer-core over WebDriver BiDi), webkit.mjs (selenium-webdriver
// and WebKitWebDriver driving MiniBrowser), chromium.mjs (Playwright, for the reference bits).
// Every adapter drives one page of one browser, started once per lane.

/**
 * @typedef {object} Driver
 * @property {string} engine "firefox", "webkit" or "chromium"
 * @property {string} version the browser's own name and version
 * @property {(url: string) => Promise<void>} open navigate the lane's page to `url` (until its load event)
 * @property {<A, R>(fn: (arg: A) => R, arg?: A) => Promise<Awaited<R>>} run run `fn` in the
 *   page (serialised: it must be self-contained) with one JSON argument; its JSON result
 * @property {string[]} errors uncaught errors the page threw, where the protocol reports them (else empty)
 * @property {() => Promise<void>} close end the browser (and the driver process, if any)
 */

/** Where the machine's browsers live (Debian's packages: scripts/setup.mjs installs them). */
export const BROWSERS = {
  firefox: "/usr/bin/firefox-esr",
  webkitDriver: "/usr/bin/WebKitWebDriver",
  miniBrowser: "/usr/lib/x86_64-linux-gnu/webkit2gtk-4.1/MiniBrowser",
  chromium: "/usr/bin/chromium",
};

/** The lanes' window size: the notebook's cells and scenes at a laptop's width. */
export const VIEWPORT = { width: 1280, height: 900 };

/** Wait until `ms` milliseconds have passed. @param {number} ms */
export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/** Poll `url` until it answers (a server the lane started), at most `ms`.
 * @param {string} url @param {number} ms @param {string} what */
export async function waitForHttp(url, ms, what) {
  const end = Date.now() + ms;
  let last = "";
  while (Date.now() < end) {
    try {
      const r = await fetch(url);
      if (r.ok) return;
      last = `HTTP ${r.status}`;
    } catch (e) {
      last = e instanceof Error ? e.message : String(e);
    }
    await sleep(200);
  }
  throw new Error(`${what} did not answer at ${url} within ${ms / 1000} s (${last})`);
}
