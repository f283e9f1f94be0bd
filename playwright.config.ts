// Playwright: headless Debian Chromium (/usr/bin/chromium; never `playwright install`)
// against the production build in dist/, served by `vite preview`.
import { defineConfig } from "@playwright/test";

// PW_PORT: another port when several checkouts test on one machine at once.
const PORT = Number(process.env["PW_PORT"] ?? 4173);

export default defineConfig({
  testDir: "tests/e2e",
  timeout: 600_000,
  expect: { timeout: 120_000 },
  fullyParallel: false,
  // Each page boots its own Pyodide (CPU-heavy); CI has 2 cores.
  workers: 2,
  retries: 0,
  reporter: [["list"]],
  use: {
    baseURL: `http://127.0.0.1:${PORT}`,
    browserName: "chromium",
    headless: true,
    launchOptions: {
      executablePath: "/usr/bin/chromium",
      args: [
        "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run",
        // WebGL on the CPU (SwiftShader) when there is no GPU, as in CI.
        "--enable-unsafe-swiftshader",
      ],
    },
    viewport: { width: 960, height: 640 },
    // The service worker (dist/sw.js) precaches ~17 MB after ready: blocked in every
    // spec but the one that tests it (offline.spec.ts allows it).
    serviceWorkers: "block",
  },
  webServer: {
    command: `npx vite preview --port ${PORT} --strictPort --host 127.0.0.1`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: !process.env["CI"],
    timeout: 120_000,
  },
});
