#!/usr/bin/env node
// The README's screenshot (docs/screenshot.png): the built app (dist/, `node scripts/setup.mjs
// build` first) served by vite preview, opened in headless Chromium at 1366 x 768 (a classroom
// laptop), once the page is ready (body[data-ready]) and the first cell's fish is drawn.
//   node scripts/screenshot.mjs [--port 4205] [--out docs/screenshot.png] [--cell fish]
import { join } from "node:path";
import { chromium } from "@playwright/test";
import { ROOT } from "./lib/util.mjs";
import { CHROMIUM_LAUNCH, servePreview } from "./lib/preview.mjs";

const args = process.argv.slice(2);
/** The value after `name` in the arguments, or `fallback`. @param {string} name @param {string} fallback @returns {string} */
const arg = (name, fallback) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] ?? fallback : fallback; };
const PORT = Number(arg("--port", "4205"));
const OUT = join(ROOT, arg("--out", "docs/screenshot.png"));
const CELL = arg("--cell", "fish"); // the cell scrolled into view: #cell-<id>

const { server, url } = await servePreview({ port: PORT, stdio: "ignore" });
try {
  const browser = await chromium.launch(CHROMIUM_LAUNCH);
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  await page.goto(url);
  // generous bounds: a loaded machine boots Pyodide several times slower (tests/e2e/wait.ts)
  await page.locator("body[data-ready='true']").waitFor({ timeout: 300_000 });
  const cell = page.locator(`#cell-${CELL}`);
  if (CELL !== "fish") await cell.scrollIntoViewIfNeeded();
  await page.locator(`#cell-${CELL}[data-mount='done']`).waitFor({ timeout: 300_000 });
  // scenes draw in idle time after ready: wait for a canvas in the cell with something on it
  await page.waitForFunction((id) => {
    const c = document.querySelector(`#cell-${id} canvas`);
    return c instanceof HTMLCanvasElement && c.width > 0 && c.dataset["drawn"] !== "false";
  }, CELL, { timeout: 300_000 });
  if (CELL === "fish") {
    // bend the fish (cell 1's S-bend button) so its joint-angle plot has something to show
    await page.getByRole("button", { name: /S-bend/ }).click();
    await page.waitForFunction(() => /largest joint angle/.test(document.querySelector("#cell-fish")?.textContent ?? ""), null, { timeout: 300_000 });
  }
  await page.waitForTimeout(4000); // let the first draws of the scene and plots land
  await page.screenshot({ path: OUT, type: "png" });
  await browser.close();
  console.log(`screenshot: wrote ${OUT}`);
} finally {
  server.kill();
}
