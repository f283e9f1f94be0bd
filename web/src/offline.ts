// Offline and second visits: register the service worker that vite-plugin-pwa builds
// (dist/sw.js, see vite.config.ts), once the page is ready and idle, so its precaching
// (~17 MB: Pyodide, numpy, pysim, the app) never competes with a first visit's start-up.
// Once it is registered, Python's start-up is kept too: a memory snapshot made by a
// short-lived worker (worker/snapshot-maker.ts) that the next visit restores.
// The service worker also makes the page cross-origin isolated (worker/sw.ts adds
// COOP/COEP), from the first page it serves: the first visit reloads once for it, if the
// student has not touched the page yet. Dev mode (`vite`) has no service worker. To remove
// both: DevTools > Application > Storage > Clear site data.
import type { WorkerClient } from "./client";
import { whenIdle } from "./notebook/idle";
import { hasSnapshot, type SnapshotOutcome } from "./worker/snapshot";

/** What keepForNextVisit needs from the page. */
export interface Keeping {
  /** whether a reload now would end the student's work (an evolution running) */
  busy: () => boolean;
  /** told of the registration once there is one (to announce new releases) */
  registered: (registration: ServiceWorkerRegistration) => void;
}

// A page the student has touched (pressed, typed, or scrolled by wheel or finger: a reload
// would move what they are reading) is not reloaded for isolation (see reloadForIsolation).
let touched = false;
for (const type of ["pointerdown", "keydown", "wheel", "touchstart"]) {
  addEventListener(type, () => { touched = true; }, { capture: true, once: true, passive: true });
}

/**
 * Keep the app in this browser for the next visit, from idle time after ready: register
 * the service worker, and once it has precached and controls the page (I/O first, so the
 * snapshot's 1.3-2 s of CPU does not meet the scenes' first draws), Python's snapshot,
 * unless this visit's Python started from one. Resolves with the snapshot's outcome.
 */
export async function keepForNextVisit(client: WorkerClient, page: Keeping): Promise<SnapshotOutcome> {
  const registration = await registerServiceWorker();
  if (!registration) return { kind: "off", why: "the service worker did not register" };
  page.registered(registration);
  if (!navigator.serviceWorker.controller) {
    await new Promise((resolve) => navigator.serviceWorker.addEventListener("controllerchange", resolve, { once: true }));
    if (reloadForIsolation(page.busy)) return new Promise(() => { /* the page is going away */ });
  }
  if (client.pythonStart?.from === "snapshot") return { kind: "kept" };
  await whenIdle();
  return keepPythonSnapshot();
}

/** Register the service worker; resolves with its registration, or null on failure, in
 * dev mode, and under Playwright's serviceWorkers: "block". */
async function registerServiceWorker(): Promise<ServiceWorkerRegistration | null> {
  if (!import.meta.env.PROD || !("serviceWorker" in navigator)) return null;
  try {
    return await navigator.serviceWorker.register(`${import.meta.env.BASE_URL}sw.js`, { scope: import.meta.env.BASE_URL });
  } catch (e) {
    // Offline use is a bonus: the page works without it.
    console.warn(`service worker not registered: ${e instanceof Error ? e.message : String(e)}`);
    return null;
  }
}

/** Session storage's mark of the one reload for isolation (so it can never loop). */
const RELOADED = "fish-isolation-reload";

/**
 * The service worker first took control of this page, which loaded without COOP/COEP:
 * reload it once, so it comes back cross-origin isolated (Stop interrupts Python instead
 * of restarting it), but only if the student has not touched it and nothing runs, and
 * only once per tab. Returns whether it reloads.
 */
function reloadForIsolation(busy: () => boolean): boolean {
  if (globalThis.crossOriginIsolated || touched || busy()) return false;
  try {
    if (sessionStorage.getItem(RELOADED) !== null) return false;
    sessionStorage.setItem(RELOADED, String(Date.now()));
  } catch {
    return false; // no session storage: no guard against a loop, so no reload
  }
  location.reload();
  return true;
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
    // WebKit's private browsing drops a Cache Storage write made in a worker that is ended
    // right after the write resolved: the page reads the entry back before ending it.
    worker.onmessage = (e: MessageEvent<SnapshotOutcome>) => {
      const outcome = e.data;
      if (outcome.kind !== "saved") { done(outcome); return; }
      hasSnapshot(outcome.key).then(
        (kept) => { done(kept ? outcome : { kind: "off", why: "the browser did not keep it in Cache Storage" }); },
        (err: unknown) => { done({ kind: "off", why: `it could not be read back (${String(err)})` }); },
      );
    };
    worker.onerror = (e) => { e.preventDefault(); done({ kind: "off", why: e.message || "its worker failed to start" }); };
  });
}
