// Offline: after one visit the service worker (dist/sw.js, vite-plugin-pwa/Workbox) has
// precached the app, Pyodide, the numpy wheel and pysim.zip, so with the network off a
// reload reaches ready again, Python restored from the snapshot the first visit kept.
// With snapshot.spec.ts, the only specs that let the service worker run.
import type {} from "../../web/src/app";
import { expect, test } from "@playwright/test";
import { foreign, watch } from "./watch";
import { must } from "./must";

test.use({ serviceWorkers: "allow" });

test("after one visit the page reloads and reaches ready with the network off", async ({ browser, baseURL }) => {
  const context = await browser.newContext({ serviceWorkers: "allow" });
  const page = await context.newPage();
  const seen = watch(context, page);
  await page.goto("/");
  await expect(page.locator("body"), "waiting for Python and the cells near the top to be ready").toHaveAttribute("data-ready", "true", { timeout: 300_000 });
  // Registered in idle time after ready; controls the page once precaching is done.
  await expect.poll(() => page.evaluate(() => navigator.serviceWorker.controller !== null), {
    message: "waiting for the service worker to install (precache) and control the page", timeout: 300_000,
  }).toBe(true);
  const cached = await page.evaluate(async () => {
    const urls: string[] = [];
    for (const name of await caches.keys()) for (const r of await (await caches.open(name)).keys()) urls.push(new URL(r.url).pathname);
    return urls;
  });
  for (const path of ["/index.html", "/pysim.zip", "/pyodide/pyodide.asm.wasm", "/pyodide/python_stdlib.zip", "/pyodide/pyodide-lock.json"]) {
    expect(cached.some((u) => u === path), `${path} precached`).toBe(true);
  }
  expect(cached.some((u) => /^\/pyodide\/numpy-.*\.whl$/.test(u)), "the numpy wheel precached").toBe(true);
  // then Python's snapshot (web/src/worker/snapshot.ts), which the offline visit restores
  expect((await page.evaluate(() => window.fishApp.snapshot)).kind).toBe("saved");

  await context.setOffline(true);
  await page.reload();
  await expect(page.locator("body"), "waiting for ready with the network off").toHaveAttribute("data-ready", "true", { timeout: 300_000 });
  await expect(page.locator("#status-text")).toContainText("Python ready");
  expect(await page.evaluate(() => window.fishApp.client.pythonStart)).toEqual({ from: "snapshot" });
  // and it still computes: a swim from the worker
  const moved = await page.evaluate(async () => {
    const t = await window.fishApp.swim();
    const last = (t.frames - 1) * t.fish;
    return (t.head[last * 2] ?? NaN) - (t.head[0] ?? NaN);
  });
  expect(moved).toBeGreaterThan(2); // metres in 5 s, as in app.spec
  expect(foreign(seen.requests, new URL(must(baseURL, "baseURL")).origin)).toEqual([]);
  expect(seen.errors).toEqual([]);
  await context.close();
});
