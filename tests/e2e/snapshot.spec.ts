// Python's snapshot (web/src/worker/snapshot.ts): after one visit the page keeps Python's
// memory after start-up in Cache Storage, and the next visit restores it instead of
// starting Python from scratch. The restored Python must compute exactly what a fresh one
// does, and a snapshot that does not restore must cost nothing but the time.
import type {} from "../../web/src/app";
import { expect, test, type Page } from "@playwright/test";
import { firstVisit } from "./first-visit";
import { waitReady } from "./wait";
import { foreign, watch } from "./watch";
import { must } from "./must";

test.use({ serviceWorkers: "allow" });

/** Bits that depend on all of Python, numpy and pysim: two iterations of a small hybrid
 * run (network and springs) and a swim of the default travelling wave. */
const fingerprint = (page: Page) => page.evaluate(async () => {
  const c = window.fishApp.client;
  const { runId } = await c.call("evolution_start", { optimiser: "hybrid", groups: ["network", "springs"], population: 6, iterations: 3, seed: 11 }, { run: false });
  const records = [];
  for (let i = 0; i < 2; i++) {
    const r = await c.call("evolution_step", { runId });
    records.push([r.best, r.iterationBest, r.mean, ...r.genome, ...r.perGoal]);
  }
  await c.call("evolution_stop", { runId });
  const t = await window.fishApp.swim();
  // as text, so -0 and NaN compare as the bits they are
  return [...records.flat(), ...Array.from(t.head)].map((x) => (Object.is(x, -0) ? "-0" : String(x)));
});

const startOf = (page: Page) => page.evaluate(() => window.fishApp.client.pythonStart);
const snapshotKept = (page: Page) => page.evaluate(() => window.fishApp.snapshot);

test("a second visit restores Python's snapshot and computes the same bits; a bad snapshot is replaced", async ({ browser, baseURL }) => {
  const context = await browser.newContext({ serviceWorkers: "allow" });
  let page = await context.newPage();
  const seen = watch(context, page);
  // ready, then the service worker's control and the page's one reload into isolation
  await firstVisit(page);
  expect(await startOf(page)).toEqual({ from: "scratch", note: null });
  const fresh = await fingerprint(page);
  expect(fresh.length).toBeGreaterThan(100);
  // kept in idle time after ready, once the service worker controls the page
  const kept = await snapshotKept(page);
  expect(kept.kind).toBe("saved");
  if (kept.kind === "saved") expect(kept.bytes).toBeGreaterThan(8 * 2 ** 20); // Wasm heap after start-up: ~20 MB
  await page.close();

  // The second visit: a new tab.
  page = await context.newPage();
  await page.goto("/");
  await waitReady(page, "the second visit");
  expect(await startOf(page)).toEqual({ from: "snapshot" });
  await expect(page.locator("#status-text")).toContainText("started from this browser's snapshot");
  expect(await fingerprint(page)).toEqual(fresh);
  expect(await snapshotKept(page)).toEqual({ kind: "kept" });

  // Snapshots that will not restore: too short for Pyodide's heap (refused before Pyodide
  // sees it: it would hang), then a whole heap from another Pyodide build (refused by
  // Pyodide). Each time Python starts from scratch, says why, and a good one is made again.
  for (const [spoil, why] of [["short", /fewer than Pyodide's initial memory/], ["other build", /build id mismatch/i]] as const) {
    await page.evaluate(async (spoil) => {
      const cache = await caches.open("fish-python-snapshot");
      const [key] = await cache.keys();
      const junk = new Uint8Array(spoil === "short" ? 4096 : 64 + 320 * 65536);
      const head = new Uint32Array(junk.buffer, 0, 2);
      head[0] = 1886286592; // Pyodide's magic number
      head[1] = 64; // header length: the heap follows, whole pages; no build id
      if (key === undefined) throw new Error("no snapshot in the cache");
    await cache.put(key, new Response(junk, { headers: { "x-snapshot-bytes": String(junk.length) } }));
    }, spoil);
    await page.reload();
    await waitReady(page, `the visit after the snapshot was spoilt (${spoil})`);
    const start = await startOf(page);
    expect(start?.from, spoil).toBe("scratch");
    expect(start?.from === "scratch" ? start.note : null, spoil).toMatch(why);
    if (spoil === "short") expect(await fingerprint(page)).toEqual(fresh);
    expect((await snapshotKept(page)).kind, spoil).toBe("saved");
  }

  expect(foreign(seen.requests, new URL(must(baseURL, "baseURL")).origin)).toEqual([]);
  expect(seen.errors).toEqual([]);
  await context.close();
});
