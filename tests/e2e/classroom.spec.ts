// Issue 13, items 1 and 2: a fish swimming at first sight (the results cell shows the
// gallery's experiment-3 genome, marked as such, loaded only after ready, until another
// is picked) and runs sized to the device (the estimate beside Run follows the
// population; the presets set population and iterations from this device's speed).
import type {} from "../../web/src/app";
import { expect, test, type BrowserContext, type Locator, type Page } from "@playwright/test";
import { fetchedBeforeReady, openNotebook, recordFetchesBeforeReady, showCell } from "./notebook-helpers";
import { waitAttr, waitFor, WORK_MS } from "./wait";
import { must } from "./must";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;
/** gallery paths requested before body[data-ready] */
const beforeReady: string[] = [];

test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  page = await context.newPage();
  await recordFetchesBeforeReady(page);
  await openNotebook(page);
  beforeReady.push(...(await fetchedBeforeReady(page)).filter((p) => p.startsWith("/genomes/")));
});

test.afterAll(async () => { await context.close(); });

test("first sight: after ready the results cell shows the gallery's experiment 3, marked, until another is picked", async () => {
  expect(beforeReady, "gallery files read before ready").toEqual([]);
  // the header leads to it
  await expect(page.locator('#gallery-link a[href="#cell-results"]')).toBeVisible();
  const results = page.locator("#cell-results");
  await showCell(results);
  const widget = results.locator(".widget");
  await waitAttr(widget, "data-shown", "gallery: Experiment 3", "the first-sight fish (gallery experiment 3)");
  const source = widget.locator(".res-source");
  await expect(source).toHaveAttribute("data-first-sight", "true");
  await expect(source).toContainText("Gallery: experiment 3, the best of the paper's reproduction");
  await expect(source).toContainText("Pick another genome");
  // it swims: the results have the 4-goal trajectory and pysim's analysis of it
  const fish = await page.evaluate(() => (window.fishApp.cells["results"] as { trajectory: { fish: number } | null }).trajectory?.fish);
  expect(fish).toBe(4);
  await expect(widget.locator("table.values tbody tr")).toHaveCount(5);
  // the strip at the top picks another genome, which replaces it
  const strip = widget.locator(".res-gallery");
  await expect(strip.locator("button")).toHaveCount(4); // experiments 1-4
  await strip.locator('button[name="results-gallery-exp1"]').click();
  await waitAttr(widget, "data-shown", "gallery: Experiment 1", "the results cell showing experiment 1 picked in its strip");
  await expect(source).not.toHaveAttribute("data-first-sight", "true");
  await expect(source).toContainText("Showing: gallery: Experiment 1");
});

async function setField(cell: Locator, name: string, value: string): Promise<void> {
  const box = cell.locator(`input[name="${name}"]`);
  await box.fill(value);
  await box.press("Enter");
}

test("the estimate beside Run is measured on this device and follows the population; the presets set the size", async () => {
  const cell = page.locator("#cell-evolution");
  await showCell(cell);
  const estimate = cell.locator(".evo-estimate");
  await expect(estimate, `waited ${WORK_MS / 60_000} min for the device's calibration`).toHaveAttribute("data-state", "calibrated", { timeout: WORK_MS });
  await expect(estimate).toContainText("on this device for 50 × 500 iterations");
  const seconds = async (): Promise<number> => Number(await estimate.getAttribute("data-seconds"));
  const at50 = await seconds();
  expect(at50).toBeGreaterThan(0);
  await setField(cell, "population", "10");
  await expect(estimate).toContainText("for 10 × 500 iterations");
  const at10 = await seconds();
  // a fifth of the fish: less time, but more than a fifth (a fixed cost per step)
  expect(at10).toBeLessThan(at50);
  expect(at10).toBeGreaterThan(at50 / 5 - 1);
  await setField(cell, "iterations", "1000");
  await expect(estimate).toContainText("for 10 × 1000 iterations");
  expect(Math.abs(await seconds() - 2 * at10)).toBeLessThanOrEqual(1);

  // the quick-demo preset: population 20 and the iterations its button shows
  const quick = cell.locator('button[name="preset-quick"]');
  await expect(quick).toBeEnabled();
  await expect(quick).toHaveAttribute("data-population", "20");
  const n = await quick.getAttribute("data-iterations");
  expect(Number(n) % 10).toBe(0);
  await expect(quick).toHaveText(`Quick demo: 20 × ${n}`);
  await quick.click();
  await expect(cell.locator('input[name="population"]')).toHaveValue("20");
  await expect(cell.locator('input[name="iterations"]')).toHaveValue(must(n, "the iterations the link set"));
  await expect(estimate).toContainText(`for 20 × ${n} iterations`);
  await expect(cell.locator(".evo-preset-note")).toContainText("our choice");
  await expect(cell.locator(".evo-preset-note")).toContainText("over 5 seeds");
  const five = cell.locator('button[name="preset-five"]');
  await expect(five).toHaveAttribute("data-population", "30");
  expect(Number(await five.getAttribute("data-iterations"))).toBeGreaterThanOrEqual(Number(n));

  // a real iteration refines it (population 4: the step is short)
  await setField(cell, "population", "4");
  await expect(estimate).toContainText("for 4 ×");
  await cell.locator('button[name="step"]').click();
  await waitFor(() => estimate.getAttribute("data-state"), "the estimate refined by a real iteration").toBe("refined");
  await expect(estimate).toContainText("measured on 1 real iteration");
  await cell.locator('button[name="stop"]').click();
});
