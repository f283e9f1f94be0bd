// Teacher mode: URL flags hide cells, prose and controls; large type (flag and toggle);
// bad URL values give a message naming the field and the allowed values and fall back
// to defaults; the layout fits a 1366 × 768 laptop. None of this needs Python, so the
// checks run on the page as soon as the notebook is built.
import { expect, test, type Page } from "@playwright/test";
import { seedSnapshot } from "./python-snapshot";
import { waitReady } from "./wait";
import { watch } from "./watch";
import { must } from "./must";

test.use({ viewport: { width: 1366, height: 768 } });

async function open(page: Page, search: string): Promise<void> {
  await seedSnapshot(page.context());
  await page.goto(`/${search}`);
  await expect(page.locator("section.cell").first()).toBeVisible();
}

test("?hide=water,brain&prose=0&controls=0 hides those cells, the prose and the controls", async ({ page }) => {
  await open(page, "?hide=water,brain&prose=0&controls=0");
  await expect(page.locator("#cell-water")).toHaveCount(0);
  await expect(page.locator("#cell-brain")).toHaveCount(0);
  await expect(page.locator("#cell-fish")).toBeVisible();
  // cells mount (prose, widget) as they come near the viewport
  await page.locator("#cell-springs").scrollIntoViewIfNeeded();
  await expect(page.locator("#cell-springs .widget")).toBeVisible();
  await expect(page.locator("#cell-springs .prose")).toBeHidden();
  await expect(page.locator("#cell-springs .controls")).toBeHidden();
  await expect(page.locator("nav.contents a")).not.toContainText(["Water"]);
  await expect(page.locator("#url-problems")).toBeHidden();
  // Cell numbers stay the paper's: springs is still 2, evolution still 5.
  await expect(page.locator("#cell-springs .cell-number")).toHaveText("2");
  await expect(page.locator("#cell-evolution .cell-number")).toHaveText("5");
});

test("bad URL values name the field and the allowed values, and fall back to defaults", async ({ page }) => {
  const seen = watch(page.context(), page);
  await open(page, "?large=huge&hide=water,gills&prose=maybe&colour=red");
  const box = page.locator("#url-problems");
  await expect(box).toBeVisible();
  await expect(box.locator('li[data-field="large"]')).toContainText('URL field "large" = "huge": allowed 0 or 1');
  await expect(box.locator('li[data-field="hide"]')).toContainText('unknown cell "gills"');
  await expect(box.locator('li[data-field="hide"]')).toContainText("fish, springs, water, brain");
  await expect(box.locator('li[data-field="prose"]')).toContainText("Using the default (1)");
  await expect(box.locator('li[data-field="colour"]')).toContainText("not known");
  // Defaults: nothing hidden, prose shown, normal type; the page works.
  await expect(page.locator("#cell-water")).toBeVisible();
  await page.locator("#cell-water").scrollIntoViewIfNeeded();
  await expect(page.locator("#cell-water .prose")).toBeVisible();
  await expect(page.locator("html")).not.toHaveClass(/large/);
  await waitReady(page);
  expect(seen.errors).toEqual([]);
});

test("large type: ?large=1 and the toggle (which writes the URL)", async ({ page }) => {
  await open(page, "?large=1");
  await page.locator("#cell-springs").scrollIntoViewIfNeeded();
  const size = (): Promise<number> => page.locator("#cell-springs .prose p").first().evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  await expect(page.locator("html")).toHaveClass(/large/);
  const big = await size();
  await page.locator("#large-toggle").click();
  await expect(page.locator("html")).not.toHaveClass(/large/);
  expect(await size()).toBeLessThan(big * 0.8);
  expect(page.url()).not.toContain("large=");
  await page.locator("#large-toggle").click();
  await expect(page.locator("#large-toggle")).toHaveAttribute("aria-pressed", "true");
  expect(page.url()).toContain("large=1");
});

test("the notebook fits a 1366 × 768 screen: no sideways scrolling, a cell's widget on screen with its title", async ({ page }) => {
  await open(page, "");
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  expect(overflow).toBeLessThanOrEqual(0);
  for (const id of ["fish", "springs", "water", "brain"]) {
    const cell = page.locator(`#cell-${id}`);
    await cell.locator("h2").evaluate((h) => h.scrollIntoView({ block: "start" }));
    const w = await cell.locator(".widget").boundingBox();
    expect(w, id).not.toBeNull();
    const box = must(w, `${id}: the widget's box`);
    expect(box.y + Math.min(box.height, 300), `${id}: the widget's top 300 px are on screen`).toBeLessThanOrEqual(768);
  }
});
