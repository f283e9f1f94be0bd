// Shared helpers for the notebook's Playwright tests.
import { expect, type Browser, type BrowserContext, type Locator, type Page } from "@playwright/test";
import { seedSnapshot } from "./python-snapshot";
import { waitReady } from "./wait";
import { watch, type Watch } from "./watch";

/** Open the page (with a query string) and wait until Python and every cell are ready.
 * Python is restored from the snapshot global setup kept (./python-snapshot.ts), as on a
 * returning student's visit, unless `fromScratch` (the tests of start-up itself). */
export async function openNotebook(page: Page, search = "", { fromScratch = false } = {}): Promise<void> {
  if (!fromScratch) await seedSnapshot(page.context());
  await page.goto(`/${search}`);
  await waitReady(page, `the notebook at /${search}`);
}

/** A context shared by a spec file's tests: a page on the ready notebook, its requests watched. */
export async function openSharedNotebook(
  browser: Browser,
  viewport: { width: number; height: number },
): Promise<{ context: BrowserContext; page: Page; seen: Watch }> {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const seen = watch(context, page);
  await openNotebook(page);
  return { context, page, seen };
}

/**
 * Screenshot an element and count its pixels that differ from `background` (a CSS
 * colour): the image is decoded by the browser itself (no PNG library needed).
 */
export async function contentFraction(page: Page, el: Locator, background: string): Promise<number> {
  const png = await el.screenshot();
  return page.evaluate(async ({ b64, bg }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    ctx.fillStyle = bg;
    ctx.fillRect(0, 0, 1, 1);
    const [r = NaN, g = NaN, b = NaN] = ctx.getImageData(0, 0, 1, 1).data;
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let differ = 0;
    for (let i = 0; i < px.length; i += 4) {
      const [pr = NaN, pg = NaN, pb = NaN] = px.subarray(i, i + 3);
      if (Math.abs(pr - r) + Math.abs(pg - g) + Math.abs(pb - b) > 30) differ++;
    }
    return differ / (px.length / 4);
  }, { b64: png.toString("base64"), bg: background });
}

/** Type a value into a control's number box (by pysim parameter name) and commit it. */
export async function typeInto(cell: Locator, param: string, value: string): Promise<void> {
  const box = cell.locator(`.control[data-param="${param}"] input.number`);
  await box.fill(value);
  await box.press("Enter");
}

/**
 * Scroll a cell (section#cell-ID) into view and wait until it has mounted: cells mount
 * as they come near the viewport (web/src/notebook/layout.ts), not all at load.
 */
export async function showCell(cell: Locator): Promise<void> {
  await cell.scrollIntoViewIfNeeded();
  await expect(cell, "waiting for the cell to mount once it is near the viewport").toHaveAttribute("data-mount", "done", { timeout: 180_000 });
}

/** The evolution cell's checkpoint in IndexedDB (its iteration), null if there is none. */
export const savedIteration = (page: Page): Promise<number | null> => page.evaluate(() => new Promise<number | null>((resolve) => {
  const req = indexedDB.open("fish-swim", 1);
  req.onupgradeneeded = () => req.result.createObjectStore("checkpoints");
  req.onsuccess = () => {
    const g = req.result.transaction("checkpoints").objectStore("checkpoints").get("current");
    g.onsuccess = () => resolve((g.result as { iteration?: number } | undefined)?.iteration ?? null);
    g.onerror = () => resolve(null);
  };
  req.onerror = () => resolve(null);
}));

/**
 * Record, in the page, the paths it fetches before body[data-ready] is set: judged at the
 * moment of each fetch. (A flag the test flips when Playwright sees data-ready comes late
 * on a busy machine, after the page's own idle-time work after ready has begun.) Call
 * before the page opens; read with fetchedBeforeReady.
 */
export async function recordFetchesBeforeReady(page: Page): Promise<void> {
  await page.addInitScript(() => {
    const early: string[] = [];
    (window as unknown as { __fetchedBeforeReady: string[] }).__fetchedBeforeReady = early;
    const original = window.fetch.bind(window);
    window.fetch = (input: RequestInfo | URL, init?: RequestInit) => {
      const url = new URL(input instanceof Request ? input.url : String(input), location.href);
      if (document.body.dataset["ready"] === undefined) early.push(url.pathname);
      return original(input, init);
    };
  });
}

export const fetchedBeforeReady = (page: Page): Promise<string[]> =>
  page.evaluate(() => (window as unknown as { __fetchedBeforeReady: string[] }).__fetchedBeforeReady);
