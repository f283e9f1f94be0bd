#!/usr/bin/env node
// Browser benchmark: time from navigation to "Python ready" and to the first swim,
// and one paper-scale iteration (50 genomes x 4 goals x 300 steps) in the page's
// worker against the same call in CPython. Prints medians.
//   node scripts/bench-browser.mjs [--runs N] [--no-build]
import { spawn, spawnSync } from "node:child_process";
import { existsSync } from "node:fs";
import { join } from "node:path";
import { chromium } from "@playwright/test";
import { ROOT } from "./lib/util.mjs";

const args = process.argv.slice(2);
const runs = Number(args[args.indexOf("--runs") + 1] || 3) || 3;
const PORT = 4174;
const POP = 50, STEPS = 300;

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
const fmt = (xs, unit = "s", k = 1) => `median ${(median(xs) * k).toFixed(2)} ${unit}  (runs: ${xs.map((x) => (x * k).toFixed(2)).join(", ")})`;

if (!args.includes("--no-build")) {
  const r = spawnSync(process.execPath, [join(ROOT, "scripts", "setup.mjs"), "build"], { stdio: "inherit" });
  if (r.status !== 0) process.exit(r.status ?? 1);
}

const server = spawn(join(ROOT, "node_modules", ".bin", "vite"), ["preview", "--port", String(PORT), "--strictPort", "--host", "127.0.0.1"], { cwd: ROOT, stdio: "ignore" });
const url = `http://127.0.0.1:${PORT}/`;
for (let i = 0; ; i++) {
  try { if ((await fetch(url)).ok) break; } catch { /* not up yet */ }
  if (i > 100) throw new Error("vite preview did not start");
  await new Promise((r) => setTimeout(r, 100));
}

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--no-first-run", "--enable-unsafe-swiftshader"],
});
const ready = [], swim = [], worker = [];
const stageTimes = { python: [], numpy: [], engine: [] };
try {
  for (let i = 0; i < runs; i++) {
    const context = await browser.newContext(); // fresh HTTP cache: a first visit every run
    const page = await context.newPage();
    await page.goto(url);
    await page.locator("body[data-ready=true]").waitFor({ timeout: 60_000 });
    await page.evaluate(() => window.fishApp.swim());
    const marks = await page.evaluate(() => ({
      ready: performance.getEntriesByName("python-ready")[0].startTime,
      swim: performance.getEntriesByName("first-swim")[0].startTime,
    }));
    const stages = await page.evaluate(() => window.fishApp.client.stages.map((s) => [s.stage, s.progress, s.at]));
    for (const name of Object.keys(stageTimes)) {
      const start = stages.find(([s, p]) => s === name && p === 0), end = stages.find(([s, p]) => s === name && p === 1);
      if (start && end) stageTimes[name].push((end[2] - start[2]) / 1000);
    }
    ready.push(marks.ready / 1000);
    swim.push(marks.swim / 1000);
    const b = await page.evaluate(([population, steps]) =>
      window.fishApp.client.request({ type: "bench.iteration", population, steps, repeats: 1 }), [POP, STEPS]);
    worker.push(...b.seconds);
    await context.close();
  }
} finally {
  await browser.close();
  server.kill();
}

const py = existsSync(join(ROOT, ".venv", "bin", "python")) ? join(ROOT, ".venv", "bin", "python") : "python3";
const cp = spawnSync(py, [join(ROOT, "scripts", "bench_cpython.py"), String(POP), String(STEPS), String(runs)], { cwd: ROOT, encoding: "utf8", env: { ...process.env, PYTHONPATH: ROOT } });
if (cp.status !== 0) throw new Error(`CPython benchmark failed:\n${cp.stderr}`);
const cpython = JSON.parse(cp.stdout).seconds;

console.log(`\nbrowser benchmark, ${runs} run(s), headless Chromium, fresh cache each run`);
console.log(`navigation -> Python ready:        ${fmt(ready)}`);
for (const [name, xs] of Object.entries(stageTimes)) console.log(`  stage ${name.padEnd(7)}                   ${fmt(xs)}`);
console.log(`navigation -> first swim:          ${fmt(swim)}`);
console.log(`one iteration ${POP}x4x${STEPS} in the worker: ${fmt(worker)}`);
console.log(`one iteration ${POP}x4x${STEPS} in CPython:    ${fmt(cpython)}`);
console.log(`worker / CPython:                  ${(median(worker) / median(cpython)).toFixed(2)}x`);
