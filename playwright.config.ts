// Playwright: headless Debian Chromium (/usr/bin/chromium; never `playwright install`)
// against the production build in dist/, served by `vite preview`.
import { availableParallelism, freemem } from "node:os";
import { defineConfig } from "@playwright/test";

// PW_PORT: another port when several checkouts test on one machine at once.
const PORT = Number(process.env["PW_PORT"] ?? 4173);

// Workers, from the machine instead of a fixed number. Each worker is a Chromium page that
// boots its own Pyodide: about one core while it boots or evolves (Pyodide's worker is
// single-threaded; the page's main thread and the software WebGL take what is left) and
// about 1 GB of memory. So: one worker per core, no more than the free memory holds after
// a 1 GB reserve for the rest of the machine, and at least one. On the 2-core development
// machine that is 2. Two checkouts testing at once on the same cores both pass, only
// slower: every wait is minutes (tests/e2e/wait.ts). PW_WORKERS=n (or --workers=n) overrides.
const GB = 2 ** 30;
function chooseWorkers(): number {
  const given = process.env["PW_WORKERS"];
  if (given !== undefined && given !== "") {
    const n = Number(given);
    if (!Number.isInteger(n) || n < 1) throw new Error(`PW_WORKERS=${given}: allowed a whole number >= 1`);
    return n;
  }
  const byMemory = Math.floor((freemem() - GB) / GB);
  return Math.max(1, Math.min(availableParallelism(), byMemory));
}

export default defineConfig({
  testDir: "tests/e2e",
  // One visit first that keeps Python's snapshot for the specs that do not test start-up.
  globalSetup: "./tests/e2e/global-setup.ts",
  timeout: 600_000,
  expect: { timeout: 120_000 },
  // Tests of one file spread over the workers, except the files that share one page
  // (test.describe.configure({ mode: "serial" })), which stay together in one worker: the
  // specs with a test per fresh page (teacher mode, mounting, storage, worker crashes)
  // fill the gaps instead of queueing behind a long file.
  fullyParallel: true,
  workers: chooseWorkers(),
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
    // spec but those that test it (offline.spec.ts, snapshot.spec.ts allow it).
    serviceWorkers: "block",
  },
  webServer: {
    command: `npx vite preview --port ${PORT} --strictPort --host 127.0.0.1`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: !process.env["CI"],
    timeout: 120_000,
  },
});
