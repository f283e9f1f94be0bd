// Vite: source in web/, static assets (incl. the generated Python assets) in public/,
// production build in dist/. The worker is an ES module worker. Two pages: the app
// (index.html) and the bare boot (bare.html, Pyodide + numpy + pysim only), which
// scripts/bench-browser.mjs times the app against.
import { resolve } from "node:path";
import { defineConfig } from "vite";
import { VitePWA } from "vite-plugin-pwa";

export default defineConfig({
  root: "web",
  // Relative: dist/ works served from any folder of any host (/, /school/science/fish/, a
  // GitHub Pages project site). Every URL the app makes at run time starts from the URL
  // of its chunk (web/src/base.ts), which is why the chunks stay in assets/, one level
  // below index.html. docs/deploy.md.
  base: "./",
  publicDir: "../public",
  build: {
    outDir: "../dist", assetsDir: "assets", emptyOutDir: true, target: "es2022", chunkSizeWarningLimit: 1024,
    rollupOptions: { input: { main: resolve(import.meta.dirname, "web/index.html"), bare: resolve(import.meta.dirname, "web/bare.html") } },
  },
  worker: { format: "es" },
  // pyodide is loaded at run time from public/pyodide/, never pre-bundled.
  optimizeDeps: { exclude: ["pyodide"] },
  preview: { port: 4173, strictPort: true, host: "127.0.0.1" },
  server: { port: 5173, host: "127.0.0.1" },
  plugins: [
    // The service worker (docs/choices.md, "Offline" and "Cross-origin isolation from the
    // service worker"): our own, web/src/worker/sw.ts, built by injectManifest with
    // Workbox's precache bundled in (no CDN). It precaches the build, Pyodide, the numpy
    // wheel, pysim.zip and the gallery, each under its content hash (file name or
    // revision), so a release re-fetches only what changed; it adds COOP/COEP to what it
    // serves; a new release waits for the page's "A new version is ready". Built only by
    // `vite build`: dev has none. main.ts registers it after the page is ready, so
    // precaching never slows a first visit.
    VitePWA({
      injectRegister: false,
      manifest: false,
      strategies: "injectManifest",
      srcDir: "src/worker",
      filename: "sw.ts",
      injectManifest: {
        // one classic script (no import statements): every engine runs it
        rollupFormat: "iife",
        globPatterns: ["**/*.{html,js,mjs,css,wasm,zip,whl,json,woff2}"],
        globIgnores: ["bare.html", "assets/bare*.js", "sw.js"],
        // Pyodide's wasm is ~10 MB and its stdlib ~2.4 MB (Workbox's default limit is 2 MiB).
        maximumFileSizeToCacheInBytes: 32 * 1024 * 1024,
      },
    }),
  ],
});
