// The first visit of a page with its service worker allowed (offline, snapshot and release
// specs): ready, then the worker precaches and takes control, and the page reloads itself
// once to come back cross-origin isolated (web/src/offline.ts, worker/sw.ts's COOP/COEP).
import { expect, type Page } from "@playwright/test";
import { READY_MS, waitReady } from "./wait";

/** Whether the page is controlled by the service worker and cross-origin isolated (false
 * while it is between two documents). */
export const isolatedUnderWorker = (page: Page): Promise<boolean> =>
  page.evaluate(() => navigator.serviceWorker.controller !== null && self.crossOriginIsolated).catch(() => false);

/** Open `url`, wait for ready, for the service worker's control and the one reload into
 * isolation, then for the reloaded page's ready. */
export async function firstVisit(page: Page, url = "/"): Promise<void> {
  await page.goto(url);
  await waitReady(page, "the first visit");
  await expect.poll(() => isolatedUnderWorker(page), {
    message: "waiting for the service worker to precache, take control, and the page to reload once into cross-origin isolation",
    timeout: READY_MS,
  }).toBe(true);
  await waitReady(page, "the first visit, reloaded once into cross-origin isolation");
}

/** An init script that logs, in order, the page's Cache Storage reads (`match URL found`)
 * and the ends of its workers (`terminate NAME`): window.cacheAndWorkerLog. */
export function logCacheReadsAndWorkerEnds(): void {
  const log: string[] = [];
  (window as unknown as { cacheAndWorkerLog: string[] }).cacheAndWorkerLog = log;
  const names = new WeakMap<Worker, string>();
  const Base = window.Worker;
  window.Worker = class extends Base {
    constructor(url: string | URL, options?: WorkerOptions) {
      super(url, options);
      names.set(this, options?.name ?? "");
    }
  };
  const terminate = Object.getOwnPropertyDescriptor(Base.prototype, "terminate")?.value as (this: Worker) => void;
  Base.prototype.terminate = function (this: Worker) {
    log.push(`terminate ${names.get(this) ?? "?"}`);
    terminate.call(this);
  };
  type Match = (this: Cache, request: RequestInfo | URL, options?: CacheQueryOptions) => Promise<Response | undefined>;
  const match = Object.getOwnPropertyDescriptor(Cache.prototype, "match")?.value as Match;
  Cache.prototype.match = function (this: Cache, request: RequestInfo | URL, options?: CacheQueryOptions) {
    return match.call(this, request, options).then((r) => {
      log.push(`match ${request instanceof Request ? request.url : String(request)} ${r ? "found" : "none"}`);
      return r;
    });
  };
}
