// Python's snapshot for the contexts whose tests do not test start-up: the bytes that
// ./global-setup.ts kept, put into a new context's Cache Storage before its first visit,
// as a returning student's browser has them. The page then restores Python from it (the
// python stage in a fraction of the time) and computes the same bits
// (tests/e2e/snapshot.spec.ts checks that). Start-up itself is tested from scratch in
// app.spec.ts, snapshot.spec.ts, offline.spec.ts and worker-crash.spec.ts.
import type { BrowserContext, Page } from "@playwright/test";
import { existsSync, readFileSync } from "node:fs";
import { join } from "node:path";

/** The environment variable through which global setup tells the workers the file. */
export const SNAPSHOT_ENV = "FISH_E2E_SNAPSHOT";

/** Where global setup keeps the snapshot: one per checkout and port. */
export function snapshotFiles(root: string, baseURL: string): { dir: string; bin: string; key: string } {
  const dir = join(root, ".cache", "e2e");
  const name = `python-snapshot-${new URL(baseURL).port || "80"}`;
  return { dir, bin: join(dir, `${name}.bin`), key: join(dir, `${name}.key`) };
}

let loaded: { key: string; bytes: Buffer } | null = null;
function snapshot(): { key: string; bytes: Buffer } {
  if (loaded) return loaded;
  const bin = process.env[SNAPSHOT_ENV];
  if (bin === undefined || !existsSync(bin)) throw new Error(`${SNAPSHOT_ENV} names no snapshot file (${String(bin)}): global setup (tests/e2e/global-setup.ts) did not run`);
  loaded = { key: readFileSync(bin.replace(/\.bin$/, ".key"), "utf8"), bytes: readFileSync(bin) };
  return loaded;
}

const seeded = new WeakSet<BrowserContext>();
const SEED_PAGE = "/__e2e-seed/page.html";
const SEED_BYTES = "/__e2e-seed/snapshot.bin";

/**
 * Put the kept snapshot into `context`'s Cache Storage (once per context), from a page of
 * the app's origin that the test routes itself (no request reaches the server): a page of
 * its own, closed again, so the test's pages open as before; or `page` itself, before its
 * first visit, where the context may hold one page only (`browser.newPage()`).
 */
export async function seedSnapshot(context: BrowserContext, page?: Page): Promise<void> {
  if (seeded.has(context)) return;
  const { key, bytes } = snapshot();
  const seeder = page ?? await context.newPage();
  try {
    await seeder.route(`**${SEED_PAGE}`, (r) => r.fulfill({ contentType: "text/html", body: "<!doctype html><title>seed</title>" }));
    await seeder.route(`**${SEED_BYTES}`, (r) => r.fulfill({ contentType: "application/octet-stream", body: bytes }));
    await seeder.goto(SEED_PAGE);
    await seeder.evaluate(async ({ key, path }) => {
      const body = await (await fetch(path)).arrayBuffer();
      const cache = await caches.open("fish-python-snapshot");
      // the headers web/src/worker/snapshot.ts writes: a short read is refused
      await cache.put(key, new Response(body, { headers: { "content-type": "application/octet-stream", "x-snapshot-bytes": String(body.byteLength) } }));
    }, { key, path: SEED_BYTES });
  } finally {
    if (page) await page.unrouteAll();
    else await seeder.close();
  }
  seeded.add(context);
}
