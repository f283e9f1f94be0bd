// Offline and second visits: register the service worker that vite-plugin-pwa builds
// (dist/sw.js, see vite.config.ts), once the page is ready and idle, so its precaching
// (~17 MB: Pyodide, numpy, pysim, the app) never competes with a first visit's start-up.
// Dev mode (`vite`) has no service worker. To remove it: DevTools > Application >
// Service workers > Unregister, or navigator.serviceWorker.getRegistrations() then
// unregister() each.
export function registerServiceWorker(): void {
  if (!import.meta.env.PROD || !("serviceWorker" in navigator)) return;
  navigator.serviceWorker.register(`${import.meta.env.BASE_URL}sw.js`, { scope: import.meta.env.BASE_URL }).catch((e: unknown) => {
    // Offline use is a bonus: the page works without it.
    console.warn(`service worker not registered: ${e instanceof Error ? e.message : String(e)}`);
  });
}
