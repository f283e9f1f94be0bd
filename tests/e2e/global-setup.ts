// Before the specs: one visit that keeps Python's snapshot (web/src/worker/snapshot.ts),
// written to .cache/ for ./python-snapshot.ts to put into the Cache Storage of the
// contexts whose tests do not test start-up. A page restored from it skips most of
// Python's start-up (the python stage), the largest part of every boot on a slow machine.
// The specs that test start-up and the snapshot itself (app, snapshot, offline, the
// failed start-ups of worker-crash) never get it and start from scratch.
import { chromium, type FullConfig } from "@playwright/test";
import { mkdirSync, writeFileSync } from "node:fs";
import { dirname } from "node:path";
import { SNAPSHOT_ENV, snapshotFiles } from "./python-snapshot";
import { READY_MS } from "./wait";

export default async function globalSetup(config: FullConfig): Promise<void> {
  const use = config.projects[0]?.use;
  const baseURL = use?.baseURL;
  if (baseURL === undefined) throw new Error("playwright.config.ts: use.baseURL is not set");
  const started = Date.now();
  const browser = await chromium.launch({ ...use?.launchOptions, headless: true });
  try {
    const context = await browser.newContext({ baseURL, serviceWorkers: "allow" });
    const page = await context.newPage();
    await page.goto("/");
    await page.locator("body").waitFor({ state: "attached" });
    await page.waitForFunction(() => document.body.dataset["ready"] === "true", null, { timeout: READY_MS, polling: 500 });
    // A key press: a touched page is not reloaded into cross-origin isolation when the
    // service worker takes control (web/src/offline.ts), so this visit makes the snapshot.
    await page.keyboard.press("Shift");
    // fishApp.snapshot settles once the service worker controls the page and the
    // snapshot's worker has stored it (or says why not)
    const outcome = await page.evaluate(() => window.fishApp.snapshot);
    if (outcome.kind !== "saved") throw new Error(`global setup: the first visit kept no Python snapshot (${JSON.stringify(outcome)})`);
    const { key, b64 } = await page.evaluate(async () => {
      const cache = await caches.open("fish-python-snapshot");
      const [req] = await cache.keys();
      const res = req && await cache.match(req);
      if (!req || !res) throw new Error("no snapshot in Cache Storage after 'saved'");
      const bytes = new Uint8Array(await res.arrayBuffer());
      let s = "";
      for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
      return { key: req.url, b64: btoa(s) };
    });
    const files = snapshotFiles(config.configFile === undefined ? process.cwd() : dirname(config.configFile), baseURL);
    mkdirSync(files.dir, { recursive: true });
    writeFileSync(files.bin, Buffer.from(b64, "base64"));
    writeFileSync(files.key, key);
    process.env[SNAPSHOT_ENV] = files.bin;
    console.log(`global setup: Python snapshot kept (${(b64.length * 0.75 / 2 ** 20).toFixed(1)} MB) in ${((Date.now() - started) / 1000).toFixed(1)} s, for the specs that do not test start-up`);
    await context.close();
  } finally {
    await browser.close();
  }
}
