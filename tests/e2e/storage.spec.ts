// Where the evolution's checkpoints live (issue 11, C.3): the evolution cell says they
// are kept in this browser only and offers the run file's export; with no IndexedDB (a
// private window: missing, or open() refused) or a full storage (QuotaExceededError on
// put) it says that checkpoints are off and why, and the run goes on without them.
import type {} from "../../web/src/app";
import { readFile } from "node:fs/promises";
import { expect, test, type Browser, type Page } from "@playwright/test";
import { openNotebook, savedIteration, showCell } from "./notebook-helpers";
import { watch, type Watch } from "./watch";

const CONFIG = { optimiser: "hybrid", groups: ["network"], population: 6, iterations: 3, seed: 2, params: { steps: 60 } };

interface EvoApi {
  session: { iteration: number; state: string };
  form: { set(c: unknown): Promise<void> };
}

async function open(browser: Browser, init: string | null): Promise<{ page: Page; seen: Watch; close: () => Promise<void> }> {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 }, acceptDownloads: true });
  if (init) await context.addInitScript({ content: init });
  const page = await context.newPage();
  const seen = watch(context, page);
  await openNotebook(page);
  await showCell(page.locator("#cell-evolution"));
  return { page, seen, close: () => context.close() };
}

/** Run CONFIG in the evolution cell to its end. */
async function runToEnd(page: Page): Promise<void> {
  const cell = page.locator("#cell-evolution");
  await page.evaluate((c) => (window.fishApp.cells["evolution"] as EvoApi).form.set(c), CONFIG);
  await expect(cell.locator('input[name="population"]')).toHaveValue("6");
  await cell.locator('button[name="run"]').click();
  await expect.poll(() => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.state),
    { message: "the run reaches its last iteration", timeout: 300_000 }).toBe("done");
  expect(await page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.iteration)).toBe(CONFIG.iterations);
}


const NO_STORAGE = {
  "indexedDB missing": `Object.defineProperty(window, "indexedDB", { value: undefined, configurable: true });`,
  "indexedDB.open() refused": `IDBFactory.prototype.open = function () { throw new DOMException("A mutation operation was attempted on a database that did not allow mutations.", "InvalidStateError"); };`,
};

for (const [what, init] of Object.entries(NO_STORAGE)) {
  test(`${what} (a private window): checkpoints are off, the run goes on, its file can be exported`, async ({ browser }) => {
    const { page, seen, close } = await open(browser, init);
    const cell = page.locator("#cell-evolution");
    const note = cell.locator(".evo-storage");
    await expect(note).toHaveAttribute("data-checkpoints", "off");
    await expect(note).toContainText("Checkpoints are off: this browser gives the page no storage");
    await expect(note).toContainText("The run goes on without them");
    await runToEnd(page);
    await expect(cell.locator(".evo-saved")).toContainText(`checkpoint of iteration ${CONFIG.iterations} kept in this page only`);
    await expect(note).toHaveAttribute("data-checkpoints", "off");
    // The export works without storage (the run is in the worker).
    const [download] = await Promise.all([page.waitForEvent("download"), note.locator('button[name="export-run"]').click()]);
    const file = JSON.parse(await readFile(await download.path(), "utf8")) as { format: string; iteration: number };
    expect(file.format).toBe("pysim-run");
    expect(file.iteration).toBe(CONFIG.iterations);
    expect(seen.errors).toEqual([]);
    await close();
  });
}

test("storage full (QuotaExceededError on put): checkpoints are off, the run goes on; and the note on where they live", async ({ browser }) => {
  const { page, seen, close } = await open(browser,
    `IDBObjectStore.prototype.put = function () { throw new DOMException("The quota has been exceeded.", "QuotaExceededError"); };`);
  const cell = page.locator("#cell-evolution");
  const note = cell.locator(".evo-storage");
  // Before a run: IndexedDB opens, so checkpoints are on, in this browser only.
  await expect(note).toHaveAttribute("data-checkpoints", "on");
  await expect(note).toContainText("Checkpoints live in this browser only");
  await expect(note).toContainText("Safari deletes a site's storage after 7 days without a visit");
  await expect(note.locator('button[name="export-run"]')).toBeVisible();
  await runToEnd(page);
  await expect(note).toHaveAttribute("data-checkpoints", "off");
  await expect(note).toContainText("Checkpoints are off: the browser's storage for this site is full (QuotaExceededError)");
  await expect(cell.locator(".evo-saved")).toContainText("kept in this page only");
  expect(await savedIteration(page)).toBeNull();
  expect(seen.errors).toEqual([]);
  await close();
});
