// Vite: source in web/, static assets (incl. the generated Python assets) in public/,
// production build in dist/. The worker is an ES module worker.
import { defineConfig } from "vite";

export default defineConfig({
  root: "web",
  publicDir: "../public",
  build: { outDir: "../dist", emptyOutDir: true, target: "es2022", chunkSizeWarningLimit: 1024 },
  worker: { format: "es" },
  // pyodide is loaded at run time from public/pyodide/, never pre-bundled.
  optimizeDeps: { exclude: ["pyodide"] },
  preview: { port: 4173, strictPort: true, host: "127.0.0.1" },
  server: { port: 5173, host: "127.0.0.1" },
});
