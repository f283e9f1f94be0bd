// How cells mount: near the viewport, not all at load; hidden cells never; a shared link
// mounts the share cell at once; the gallery is read and simulated only after ready.
import type {} from "../../web/src/app";
import { expect, test, type Page } from "@playwright/test";
import { fetchedBeforeReady, recordFetchesBeforeReady, showCell } from "./notebook-helpers";
import { seedSnapshot } from "./python-snapshot";

test.use({ viewport: { width: 1366, height: 768 } });

/** Open the page, recording the paths requested before body[data-ready] was set. */
async function openRecording(page: Page, search: string): Promise<string[]> {
  await recordFetchesBeforeReady(page);
  await seedSnapshot(page.context());
  await page.goto(`/${search}`);
  await expect(page.locator("body"), "waiting for Python and the cells near the top").toHaveAttribute("data-ready", "true", { timeout: 180_000 });
  return fetchedBeforeReady(page);
}

const mountState = (page: Page, id: string): Promise<string | null> => page.locator(`#cell-${id}`).getAttribute("data-mount");

test("at ready only the cells near the top have mounted; the others mount when scrolled to", async ({ page }) => {
  const before = await openRecording(page, "?hide=water");
  await expect(page.locator("#cell-water")).toHaveCount(0); // hidden: no frame, no mount
  expect(await mountState(page, "fish")).toBe("done");
  for (const id of ["evolution", "results", "share"]) expect(await mountState(page, id), id).toBe("waiting");
  expect(await page.evaluate(() => Object.keys(window.fishApp.cells))).not.toContain("share");
  expect(before.filter((p) => p.startsWith("/genomes/")), "gallery files read before ready").toEqual([]);
  // Scrolled to, the share cell mounts and its gallery fills (in idle time after ready).
  const share = page.locator("#cell-share");
  await showCell(share);
  await expect(share.locator(".widget"), "waiting for the gallery's 4 genomes to be simulated").toHaveAttribute("data-gallery", "4", { timeout: 180_000 });
  expect(await page.evaluate(() => Object.keys(window.fishApp.cells))).toContain("share");
  // mount on demand (what tests and the benchmark use)
  expect(await page.evaluate(async () => (await window.fishApp.cell("water")) === undefined)).toBe(true);
  expect(await page.evaluate(async () => typeof (await window.fishApp.cell("brain")))).toBe("object");
  expect(await mountState(page, "brain")).toBe("done");
});

test("a shared link mounts the share cell at once, and the gallery still waits for ready", async ({ page }) => {
  const before = await openRecording(page, "?run=1.AAAA.00000000");
  expect(await mountState(page, "share")).toBe("done");
  expect(await mountState(page, "evolution")).toBe("waiting");
  await expect(page.locator("#cell-share .share-message")).toContainText("This link could not be used");
  expect(before.filter((p) => p.startsWith("/genomes/"))).toEqual([]);
});
