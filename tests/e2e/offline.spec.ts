// Offline and cross-origin isolation from the service worker (dist/sw.js, built from
// web/src/worker/sw.ts), against `vite preview`, which sends no COOP/COEP headers: the
// first visit precaches the app, Pyodide, the numpy wheel and pysim.zip, reloads once into
// cross-origin isolation (the worker adds the headers) and keeps Python's snapshot (read
// back by the page before its worker is ended); then Stop interrupts Python in place;
// then with the network off a reload reaches ready again, Python restored from the
// snapshot. With snapshot.spec.ts and release.spec.ts, the only specs that let the
// service worker run.
import type {} from "../../web/src/app";
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { firstVisit, logCacheReadsAndWorkerEnds } from "./first-visit";
import { showCell } from "./notebook-helpers";
import { waitAttr, waitFor } from "./wait";
import { foreign, watch, type Watch } from "./watch";
import { must } from "./must";

test.use({ serviceWorkers: "allow" });
test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;
let seen: Watch;
/** the main frame's navigations: the first visit and its one reload, then the offline one */
let loads = 0;

test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ serviceWorkers: "allow", viewport: { width: 1366, height: 900 } });
  await context.addInitScript(logCacheReadsAndWorkerEnds);
  page = await context.newPage();
  page.on("load", () => { loads++; });
  seen = watch(context, page);
});

test.afterAll(async () => { await context.close(); });

test("the first visit precaches, reloads once into cross-origin isolation, and keeps Python's snapshot", async ({ request }) => {
  // the server sends no COOP/COEP: isolation can only come from the service worker
  const served = await request.get("/");
  expect(served.headers()["cross-origin-opener-policy"]).toBeUndefined();
  expect(served.headers()["cross-origin-embedder-policy"]).toBeUndefined();
  await firstVisit(page);
  expect(loads, "one reload after the service worker took control").toBe(2);
  const cached = await page.evaluate(async () => {
    const urls: string[] = [];
    for (const name of await caches.keys()) for (const r of await (await caches.open(name)).keys()) urls.push(new URL(r.url).pathname);
    return urls;
  });
  for (const path of ["/index.html", "/pysim.zip", "/pyodide/pyodide.asm.wasm", "/pyodide/python_stdlib.zip", "/pyodide/pyodide-lock.json"]) {
    expect(cached.some((u) => u === path), `${path} precached`).toBe(true);
  }
  expect(cached.some((u) => /^\/pyodide\/numpy-.*\.whl$/.test(u)), "the numpy wheel precached").toBe(true);
  // then Python's snapshot (web/src/worker/snapshot.ts), which the offline visit restores;
  // the page saw it in Cache Storage before it ended the worker that wrote it (WebKit's
  // private browsing drops the write otherwise)
  const kept = await page.evaluate(() => window.fishApp.snapshot);
  expect(kept.kind).toBe("saved");
  const log = await page.evaluate(() => (window as unknown as { cacheAndWorkerLog: string[] }).cacheAndWorkerLog);
  const ended = log.indexOf("terminate python-snapshot");
  const read = log.findIndex((l) => /^match \S*\/python-snapshot\/\S+ found$/.test(l));
  expect(ended, log.join("\n")).toBeGreaterThan(-1);
  expect(read, log.join("\n")).toBeGreaterThan(-1);
  expect(read, log.join("\n")).toBeLessThan(ended);
});

test("Stop interrupts Python in place (no new worker), isolated by the service worker alone", async () => {
  expect(await page.evaluate(() => [self.crossOriginIsolated, typeof SharedArrayBuffer])).toEqual([true, "function"]);
  await waitFor(() => page.evaluate(() => window.fishApp.client.canInterrupt), "the worker to take the interrupt buffer").toBe(true);
  const cell = page.locator("#cell-code");
  await showCell(cell);
  await page.evaluate(() => (window.fishApp.cells["code"] as { editor: { setText(e: string, t: string): void } })
    .editor.setText("drive", "def drive(t, obs):\n    while True:\n        pass\n"));
  const stagesBefore = await page.evaluate(() => window.fishApp.client.stages.length);
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "running", "the endless loop started");
  await cell.locator('button[name="code-stop"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "stopped", "the loop interrupted");
  await expect(cell.locator(".code-error")).toContainText("KeyboardInterrupt");
  // the same worker goes on: no new start-up stages, no death, and a drive runs at once
  expect(await page.evaluate(() => window.fishApp.client.stages.length)).toBe(stagesBefore);
  await expect(page.locator("#worker-note"), "no worker death reported").toBeHidden();
  await page.evaluate(() => (window.fishApp.cells["code"] as { editor: { setText(e: string, t: string): void } })
    .editor.setText("drive", "def drive(t, obs):\n    return [0.5, 0, -0.5]\n"));
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "done", "a drive after the interrupt");
  expect(loads, "no further reload: the reload for isolation happens once").toBe(2);
});

test("after one visit the page reloads and reaches ready with the network off", async ({ baseURL }) => {
  await context.setOffline(true);
  await page.reload();
  await expect(page.locator("body"), "waiting for ready with the network off").toHaveAttribute("data-ready", "true", { timeout: 300_000 });
  await expect(page.locator("#status-text")).toContainText("Python ready");
  expect(await page.evaluate(() => window.fishApp.client.pythonStart)).toEqual({ from: "snapshot" });
  expect(await page.evaluate(() => self.crossOriginIsolated)).toBe(true);
  // and it still computes: a swim from the worker
  const moved = await page.evaluate(async () => {
    const t = await window.fishApp.swim();
    const last = (t.frames - 1) * t.fish;
    return (t.head[last * 2] ?? NaN) - (t.head[0] ?? NaN);
  });
  expect(moved).toBeGreaterThan(2); // metres in 5 s, as in app.spec
  expect(foreign(seen.requests, new URL(must(baseURL, "baseURL")).origin)).toEqual([]);
  expect(seen.errors).toEqual([]);
});
