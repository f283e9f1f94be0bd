// Issue 24, item 2: the build works from any folder of any static host. dist/ is served
// by a plain static server (scripts/serve.mjs) under /school/science/fish/, as a
// school's web server would: the page reaches ready, every request it makes stays in
// that folder, the service worker registers with the folder as its scope, and a share
// link made there carries the folder's path and opens there with its fitness re-verified.
// The first test lets the page reload itself once into cross-origin isolation when the
// worker takes control (web/src/offline.ts), as a first visit does; the second touches the
// page first (a key press), so it keeps its page, as a student who has started does.
import type {} from "../../web/src/app";
import { expect, test, type Browser } from "@playwright/test";
import { firstVisit } from "./first-visit";
import { showCell } from "./notebook-helpers";
import { serveDist, type Served } from "./serve";
import { waitAttr, waitReady, WORK_MS } from "./wait";
import { watch } from "./watch";

test.describe.configure({ mode: "serial" });

const FOLDER = "/school/science/fish/";
let served: Served;

test.beforeAll(async () => { served = await serveDist(FOLDER); });
test.afterAll(() => { served.close(); });

/** A context allowing service workers and its page on the app in the folder: a first visit
 * (reloaded once into isolation), or a page touched at once (kept). */
async function open(browser: Browser, how: "first visit" | "touched") {
  const context = await browser.newContext({ serviceWorkers: "allow", viewport: { width: 1366, height: 900 } });
  const page = await context.newPage();
  const seen = watch(context, page);
  if (how === "first visit") {
    await firstVisit(page, served.url);
  } else {
    await page.goto(served.url);
    await waitReady(page, `the notebook at ${FOLDER}`);
    await page.keyboard.press("Shift");
  }
  return { context, page, seen };
}

test("served from a folder: ready, every request inside the folder, the service worker scoped to it, isolated", async ({ browser }) => {
  const { context, page, seen } = await open(browser, "first visit");
  expect(served.url).toMatch(/\/school\/science\/fish\/$/);
  // the gallery (genomes/) is read in idle time after ready: the results cell shows it
  await page.evaluate(() => window.fishApp.cell("results"));
  await waitAttr(page.locator("#cell-results .widget"), "data-shown", "gallery: Experiment 3", "the gallery's genome in the results cell");
  await expect.poll(() => page.evaluate(() => navigator.serviceWorker.controller !== null), {
    message: "waiting for the service worker to install (precache) and control the page", timeout: WORK_MS,
  }).toBe(true);
  const scope = await page.evaluate(async () => (await navigator.serviceWorker.getRegistration())?.scope);
  expect(scope).toBe(served.url);
  const outside = seen.requests.filter((u) => !u.startsWith(served.url) && !u.startsWith("data:") && !u.startsWith("blob:"));
  expect(outside, "requests outside the folder").toEqual([]);
  expect(seen.errors).toEqual([]);
  await context.close();
});

test("a share link made in the folder keeps its path and opens there, its fitness re-verified", async ({ browser }) => {
  const { context, page, seen } = await open(browser, "touched");
  await page.evaluate(() => window.fishApp.cell("evolution"));
  const share = page.locator("#cell-share");
  await showCell(share);
  await waitAttr(share.locator(".widget"), "data-gallery", "4", "the 4 gallery genomes simulated");
  await share.locator('button[name="gallery-exp1"]').click();
  await share.locator('button[name="copy"]').click();
  const link = await share.locator('input[name="link"]').inputValue();
  expect(link.startsWith(`${served.url}?`), `the link ${link.slice(0, 60)}… starts with the page's own URL`).toBe(true);
  expect(link).toMatch(/[?&]run=1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
  const other = await context.newPage();
  const seen2 = watch(context, other);
  await other.goto(link);
  await waitReady(other, "the shared link's notebook");
  const check = other.locator("#cell-share .share-check");
  await waitAttr(check, "data-match", "true", "the shared genome re-simulated to its fitness");
  await expect(check).toContainText("matches");
  expect([...seen.errors, ...seen2.errors]).toEqual([]);
  await context.close();
});
