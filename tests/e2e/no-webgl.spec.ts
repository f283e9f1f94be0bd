// Issue 24, item 1: a browser without WebGL (a blocklisted GPU, headless Firefox; here
// Chromium started with --disable-webgl). The page reaches ready, says once that the 3D
// views are off (and in each view's box), keeps every number and plot (the plots draw
// with a 2D canvas), and throws nothing: before, three.js threw two uncaught
// "Error creating WebGL context" errors and the boxes stayed blank.
import type {} from "../../web/src/app";
import type { CellId } from "../../web/src/registry";
import { expect, test } from "@playwright/test";
import config from "../../playwright.config";
import { NOTICES, VIEW_OFF } from "../../web/src/ui/notice";
import { waitReady } from "./wait";
import { watch } from "./watch";

const launch = config.use?.launchOptions ?? {};
test.use({ launchOptions: { ...launch, args: [...(launch.args ?? []), "--disable-webgl"] } });

test("without WebGL: ready, the 3D views say they are off, numbers and plots work, no uncaught error", async ({ page, context }) => {
  await page.setViewportSize({ width: 1366, height: 900 });
  const seen = watch(context, page);
  await page.goto("/");
  await waitReady(page, "the notebook without WebGL");
  expect(await page.evaluate(() => document.createElement("canvas").getContext("webgl2") === null), "WebGL is off in this browser").toBe(true);

  // said once at the top, and in the box of each view that would have drawn
  const notice = page.locator('#notices [data-notice="webgl"]');
  await expect(notice).toHaveText(NOTICES.webgl);
  const fish = page.locator("#cell-fish");
  await expect(fish.locator(".scene-off")).toHaveText(VIEW_OFF);
  // the view's words are still there for a screen reader
  await expect(fish.locator(".scene canvas")).toHaveAttribute("aria-label", /^3D view/);

  // numbers: a swim from the worker
  const moved = await page.evaluate(async () => {
    const t = await window.fishApp.swim();
    const last = (t.frames - 1) * t.fish;
    return (t.head[last * 2] ?? NaN) - (t.head[0] ?? NaN);
  });
  expect(moved).toBeGreaterThan(2); // metres in 5 s, as in app.spec

  // plots: drawn with a 2D canvas (the springs cell's, once its first swim is in: lines
  // over the background and the grid)
  const springsPlot = page.locator("#cell-springs .plot canvas").first();
  await springsPlot.scrollIntoViewIfNeeded();
  await expect.poll(() => springsPlot.evaluate((c: HTMLCanvasElement) => {
    const px = (c.getContext("2d") as CanvasRenderingContext2D).getImageData(0, 0, c.width, c.height).data;
    const colours = new Set<number>();
    for (let i = 0; i < px.length; i += 4) colours.add(((px[i] ?? 0) << 16) | ((px[i + 1] ?? 0) << 8) | (px[i + 2] ?? 0));
    return colours.size;
  }), { message: "waiting for the springs cell's plot to draw its lines" }).toBeGreaterThan(8);

  // every cell mounted and scrolled past: still one notice, and nothing thrown
  const ids = await page.locator("section[data-cell]").evaluateAll((s) => s.map((x) => (x as HTMLElement).dataset["cell"] as CellId));
  for (const id of ids) {
    await page.evaluate((c) => window.fishApp.cell(c), id);
    await page.locator(`section[data-cell="${id}"]`).scrollIntoViewIfNeeded();
  }
  await expect(page.locator("section[data-cell][data-mount='done']")).toHaveCount(ids.length);
  await expect(page.locator(".scene-off").first()).toBeVisible();
  await expect(page.locator("#notices .notice")).toHaveCount(1);
  expect(seen.errors).toEqual([]);
});
