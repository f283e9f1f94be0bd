// The service worker (built into dist/sw.js by vite-plugin-pwa's injectManifest, which
// writes the release's file list into self.__WB_MANIFEST; docs/choices.md, "Offline" and
// "Cross-origin isolation from the service worker"). Three jobs:
// - keep the release: Workbox's precache stores every file under its revision, answers
//   navigations with index.html and files from the cache (the network for the rest);
// - add COOP/COEP to every same-origin response it gives, so the page and its workers are
//   cross-origin isolated (SharedArrayBuffer: Stop interrupts Python) on hosts that send
//   no such headers (the technique of coi-serviceworker, in a few lines here);
// - a new release waits until the page asks it to take over (the page's "A new version
//   is ready", web/src/ui/update-note.ts); the very first install takes control at once.
/// <reference lib="webworker" />
import { cleanupOutdatedCaches, matchPrecache, precache, type PrecacheEntry } from "workbox-precaching";

declare const self: ServiceWorkerGlobalScope & { __WB_MANIFEST: (PrecacheEntry | string)[] };

precache(self.__WB_MANIFEST);
cleanupOutdatedCaches();

// The first install has no page to wait for: it controls the open page at once (offline.ts
// waits for that to keep Python's snapshot). A later release activates only when the page
// sends Workbox's usual message, or once every tab of the old release is closed.
self.addEventListener("activate", (event) => { event.waitUntil(self.clients.claim()); });
self.addEventListener("message", (event) => {
  if ((event.data as { type?: unknown } | null)?.type === "SKIP_WAITING") void self.skipWaiting();
});

self.addEventListener("fetch", (event) => {
  const { request } = event;
  // Only what this origin serves (the app is all same-origin); a DevTools quirk asks
  // only-if-cached outside same-origin mode, which fetch() would refuse.
  if (request.method !== "GET" || new URL(request.url).origin !== self.location.origin) return;
  if (request.cache === "only-if-cached" && request.mode !== "same-origin") return;
  event.respondWith(answer(request).then(isolated));
});

/** The precached file for `request` (index.html for any navigation but the benchmark's
 * bare page), else the network's answer. */
async function answer(request: Request): Promise<Response> {
  const url = new URL(request.url);
  const page = request.mode === "navigate" && !url.pathname.endsWith("/bare.html");
  const key = page ? new URL("index.html", self.registration.scope).href : url.href;
  return (await matchPrecache(key)) ?? fetch(request);
}

/** `response` with the headers that make a page cross-origin isolated, where the host did
 * not send its own. require-corp, not credentialless: WebKit knows only the former, and
 * nothing here is cross-origin. Opaque answers cannot be rebuilt, and need not be. */
function isolated(response: Response): Response {
  if (response.status === 0) return response;
  const headers = new Headers(response.headers);
  if (!headers.has("cross-origin-embedder-policy")) headers.set("cross-origin-embedder-policy", "require-corp");
  if (!headers.has("cross-origin-opener-policy")) headers.set("cross-origin-opener-policy", "same-origin");
  return new Response(response.body, { status: response.status, statusText: response.statusText, headers });
}
