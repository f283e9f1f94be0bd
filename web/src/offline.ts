// Offline and second visits: register the service worker that vite-plugin-pwa builds
// (dist/sw.js, see vite.config.ts), once the page is ready and idle, so its precaching
// (~17 MB: Pyodide, numpy, pysim, the app) never competes with a first visit's start-up.
// Once it is registered, Python's start-up is kept too: a memory snapshot made by a
// short-lived worker (worker/snapshot-maker.ts) that the next visit restores.
// Dev mode (`vite`) has no service worker. To remove both: DevTools > Application >
// Storage > Clear site data.
import type { WorkerClient } from "./client";
import { whenIdle } from "./notebook/idle";
import type { SnapshotOutcome } from "./worker/snapshot";

/**
 * Keep the app in this browser for the next visit, from idle time after ready: register
 * the service worker, and once it has precached and controls the page (I/O first, so the
 * snapshot's 1.3-2 s of CPU does not meet the scenes' first draws), Python's snapshot,
 * unless this visit's Python started from one. Resolves with the snapshot's outcome.
 */
export async function keepForNextVisit(client: WorkerClient): Promise<SnapshotOutcome> {
  if (!(await registerServiceWorker())) return { kind: "off", why: "the service worker did not register" };
  if (client.pythonStart?.from === "snapshot") return { kind: "kept" };
  if (!navigator.serviceWorker.controller) {
    await new Promise((resolve) => navigator.serviceWorker.addEventListener("controllerchange", resolve, { once: true }));
  }
  await whenIdle();
  return keepPythonSnapshot();
}

/** Register the service worker; resolves with whether it registered (no on failure,
 * in dev mode, and under Playwright's serviceWorkers: "block"). */
async function registerServiceWorker(): Promise<boolean> {
  if (!import.meta.env.PROD || !("serviceWorker" in navigator)) return false;
  try {
    const registration = await navigator.serviceWorker.register(`${import.meta.env.BASE_URL}sw.js`, { scope: import.meta.env.BASE_URL });
    return Boolean(registration);
  } catch (e) {
    // Offline use is a bonus: the page works without it.
    console.warn(`service worker not registered: ${e instanceof Error ? e.message : String(e)}`);
    return false;
  }
}

/** Make and store Python's snapshot in a worker of its own (unless one is stored); the
 * outcome, never a rejection: a page without it only starts slower next time. */
function keepPythonSnapshot(): Promise<SnapshotOutcome> {
  return new Promise((resolve) => {
    const worker = new Worker(new URL("./worker/snapshot-maker.ts", import.meta.url), { type: "module", name: "python-snapshot" });
    const done = (outcome: SnapshotOutcome): void => {
      worker.terminate();
      if (outcome.kind === "off") console.warn(`Python snapshot not kept: ${outcome.why}`);
      resolve(outcome);
    };
    worker.onmessage = (e: MessageEvent<SnapshotOutcome>) => done(e.data);
    worker.onerror = (e) => { e.preventDefault(); done({ kind: "off", why: e.message || "its worker failed to start" }); };
  });
}
