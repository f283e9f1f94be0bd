// Releases announce themselves (web/src/ui/update-note.ts, worker/sw.ts): with one release
// open, the next is deployed on the same origin; its service worker waits, the page says
// "A new version is ready" with Reload, which is off while an evolution runs; Reload
// brings the next release, and the share and lesson links the first one made open in it.
// Served by scripts/lib/static.mjs (the server of `npm start -- --lan`), its folder read at
// each request, so the files change under one origin as a host's do when a release lands.
import type {} from "../../web/src/app";
import { createHash } from "node:crypto";
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { expect, test, type Page } from "@playwright/test";
import { firstVisit } from "./first-visit";
import { showCell } from "./notebook-helpers";
import { serveStatic } from "../../scripts/lib/static.mjs";
import { READY_MS, waitAttr, waitReady } from "./wait";
import { watch } from "./watch";

test.use({ serviceWorkers: "allow" });

/**
 * The next release: a copy of dist/ whose index.html says "next" and whose sw.js carries
 * that file's new revision, which is all that tells two releases apart for a service
 * worker (a second `vite build` would cost minutes and give the same). Returns its folder.
 */
function nextRelease(dist: string): string {
  const dir = mkdtempSync(join(tmpdir(), "fish-next-release-"));
  cpSync(dist, dir, { recursive: true });
  const html = readFileSync(join(dir, "index.html"), "utf8").replace("</head>", '<meta name="fish-test-release" content="next" /></head>');
  writeFileSync(join(dir, "index.html"), html);
  const sw = readFileSync(join(dir, "sw.js"), "utf8");
  const revision = createHash("md5").update(html).digest("hex");
  const next = sw.replace(/"revision":"[0-9a-f]+","url":"index.html"/, `"revision":"${revision}","url":"index.html"`);
  if (next === sw) throw new Error("dist/sw.js lists no index.html revision to change");
  writeFileSync(join(dir, "sw.js"), next);
  return dir;
}

const release = (page: Page): Promise<string> => page.evaluate(() =>
  document.querySelector('meta[name="fish-test-release"]')?.getAttribute("content") ?? "first");

test("a new release waits and says so; Reload (never under a running evolution) brings it; the old links open in it", async ({ browser }) => {
  const next = nextRelease("dist");
  let root = resolve("dist");
  const { server: http, port } = await serveStatic({ root: () => root });
  const server = { origin: `http://127.0.0.1:${String(port)}`, close: () => new Promise<void>((done) => { http.close(() => { done(); }); http.closeAllConnections(); }) };
  const context = await browser.newContext({ serviceWorkers: "allow", baseURL: server.origin, viewport: { width: 1366, height: 900 } });
  try {
    const page = await context.newPage();
    const seen = watch(context, page);
    await firstVisit(page);
    expect(await release(page)).toBe("first");

    // a share link and a lesson link, made by this release (of the evolution cell's
    // configuration, so that cell must have mounted)
    const evo = page.locator("#cell-evolution");
    await showCell(evo);
    await expect(evo.locator(".evo-form")).toHaveAttribute("data-genome-length", /\d+/);
    const share = page.locator("#cell-share");
    await showCell(share);
    await waitAttr(share.locator(".widget"), "data-gallery", "4", "the 4 gallery genomes simulated");
    await share.locator('button[name="gallery-exp1"]').click();
    await expect(share.locator(".share-check")).toContainText("gallery: Experiment 1");
    await share.locator('button[name="copy"]').click();
    await expect(share.locator('input[name="link"]')).toHaveValue(/\?run=1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
    const link = await share.locator('input[name="link"]').inputValue();
    const search = link.slice(link.indexOf("?"));
    const lesson = `${search}&lock=population`;

    // The next release is deployed; the page's check (hourly, and on coming back to the tab) finds it.
    root = next;
    await page.evaluate(async () => { await (await navigator.serviceWorker.getRegistration())?.update(); });
    const note = page.locator("#update-note");
    await expect(note, "the next release's service worker installed and waiting").toBeVisible({ timeout: READY_MS });
    await expect(note).toContainText("A new version is ready.");
    const reload = note.getByRole("button", { name: "Reload" });
    await expect(reload).toBeEnabled();
    // it waits: the first release still serves this page
    expect(await page.evaluate(async () => {
      const r = await navigator.serviceWorker.getRegistration();
      return [r?.waiting !== null, r?.active !== null];
    })).toEqual([true, true]);
    expect(await release(page)).toBe("first");

    // while an evolution runs, Reload waits for it
    await showCell(evo);
    await evo.locator('button[name="run"]').click();
    await expect(evo.locator(".widget")).toHaveAttribute("data-state", "running");
    await expect(reload).toBeDisabled();
    await expect(note).toContainText("Reload waits for the evolution run");
    await evo.locator('button[name="pause"]').click();
    await waitAttr(evo.locator(".widget"), "data-state", "paused", "the run paused");
    await expect(reload).toBeEnabled();
    await expect(note.locator(".update-busy")).toHaveText("");

    // Reload: the waiting worker takes over, then this tab reloads, into the next release
    await Promise.all([page.waitForEvent("load", { timeout: READY_MS }), reload.click()]);
    await waitReady(page, "the next release");
    expect(await release(page)).toBe("next");
    await expect(page.locator("#update-note")).toBeHidden();
    expect(await page.evaluate(() => self.crossOriginIsolated)).toBe(true);

    // the first release's links open in the next: the genome re-simulates to its fitness
    const other = await context.newPage();
    await other.goto(`/${search}`);
    await waitReady(other, "the first release's share link in the next release");
    expect(await release(other)).toBe("next");
    await waitAttr(other.locator("#cell-share .share-check"), "data-match", "true", "the shared genome re-simulated to its fitness");
    await other.goto(`/${lesson}`);
    await waitReady(other, "the first release's lesson link in the next release");
    await expect(other.locator(".lesson-bar")).toContainText("population");
    await waitAttr(other.locator("#cell-share .share-check"), "data-match", "true", "the lesson link's genome re-simulated to its fitness");
    expect(seen.errors).toEqual([]);
  } finally {
    await context.close();
    await server.close();
    rmSync(next, { recursive: true, force: true });
  }
});
