#!/usr/bin/env node
// Browser benchmark, on the production build (dist/) in headless Chromium. Prints medians:
// - the app's navigation -> ready (body[data-ready]) against the bare boot page's
//   (bare.html: the worker's boot only: Pyodide, numpy, pysim.zip), and their ratio,
//   each in a fresh browser context (empty cache, no service worker), interleaved;
// - per page, navigation -> the worker's first stage, each stage, and engine ready -> page
//   ready (the app's own work: describe() and mounting the cells near the viewport);
// - the longest main-thread task during the app's load (PerformanceObserver "longtask"),
//   and in the 5 s after ready (where the scenes' first draws went), and with --why, the
//   scripts of the longest animation frames;
// - a second visit (new tab, same profile, once the service worker controls the page and
//   the page has kept Python's snapshot) and a reload, against the first visit, with their
//   stages, the snapshot's size and how each second visit's Python started;
// - navigation -> first swim, and one paper-scale iteration (50 genomes x 4 goals x 300
//   steps) in the page's worker against the same call in CPython;
// - the page's evaluation pool (web/src/features/evolution/pool.ts): one paper-scale iteration's
//   population evaluated at W = 1 and W = 2 on the same page, interleaved, their ratio,
//   whether both gave the same bits, and each worker's memory (--pool-only: only this).
// --profile runs each visit in a new on-disk profile (as a user's browser) instead of an
//   off-the-record context, and --linger S keeps the first tab open S s before the second
//   visit (as a lesson would): what a returning student's second visit meets.
// --load-only times the first visits only (no swim, iteration, pool or second visit): quick.
// --write-docs also writes what it printed into its section of docs/benchmarks.md
//   (scripts/lib/benchdoc.mjs: the machine, its load, the command; no date, no commit).
//   node scripts/bench-browser.mjs [--runs N] [--no-build] [--no-iteration] [--no-pool] [--pool-only]
//                                  [--load-only] [--profile] [--linger S] [--why] [--port P] [--out DIR]
//                                  [--write-docs]
import { spawnSync } from "node:child_process";
import { existsSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "@playwright/test";
import { ROOT } from "./lib/util.mjs";
import { CHROMIUM_LAUNCH, buildUnlessNoBuild, median, servePreview } from "./lib/preview.mjs";
import { load, loadNote, machine, writeSection } from "./lib/benchdoc.mjs";

// What the page exposes that the benchmark reads (web/src/app.ts's FishApp, the parts used here;
// web/src is not in this type-check's program), and what recordLongTasks and bare.ts add.
/** @typedef {[start: number, duration: number]} LongTask a long task's start and duration, ms */
/** @typedef {{ start: number, duration: number, scripts: { d: number, src: string }[] }} LongFrame */
/** @typedef {[stage: string, progress: number, at: number]} StageRow a stage event: its name, progress, and ms since navigation */
/** @typedef {{ kind: "saved", bytes: number, seconds: number } | { kind: "kept" } | { kind: "off", why: string }} SnapshotOutcome web/src/worker/snapshot.ts */
/** @typedef {{ using: number }} PoolStatus */
/** @typedef {{ fitness: ArrayLike<number>, perGoal: ArrayLike<number> }} Evaluation */
/**
 * @typedef {{ status: PoolStatus, setTarget(w: number): void, onChange(f: (s: PoolStatus) => void): () => void,
 *   evaluate(runId: string, asked: unknown, w: number): Promise<Evaluation>, memory(): Promise<(number | null)[]> }} Pool
 */
/**
 * The page's WorkerClient (web/src/client.ts) as far as this script uses it: `call(fn, args, opts)`
 * asks pysim.api's function `fn` (its table: web/src/worker/functions.ts).
 * @typedef {{ stages: { stage: string, progress: number, at: number }[], pythonStart: { from: string } | null,
 *   call(fn: string, args: unknown, opts?: { run?: boolean }): Promise<unknown> }} Client
 */
/** @typedef {{ client: Client, swim(): Promise<unknown>, snapshot: Promise<SnapshotOutcome>, cell(id: "evolution"): Promise<{ pool: Pool }> }} FishApp */
/** @typedef {Window & typeof globalThis & { __long: { tasks: LongTask[], frames: LongFrame[] }, bareStages: StageRow[], fishApp: FishApp }} BenchWindow */
/**
 * A long animation frame (not in TypeScript's DOM types yet)
 * @typedef {PerformanceEntry & { scripts?: { duration: number, invoker: string, sourceFunctionName?: string,
 *   sourceURL?: string, sourceCharPosition: number }[] }} LoafEntry
 */
/** measureUserAgentSpecificMemory (not in TypeScript's DOM types yet)
 * @typedef {{ breakdown: { bytes: number, attribution: { scope: string }[] }[] }} UaMemory */

const args = process.argv.slice(2);
/** The number after `name` in the arguments, or `fallback`. @param {string} name @param {number} fallback @returns {number} */
const opt = (name, fallback) => { const i = args.indexOf(name); return i >= 0 ? Number(args[i + 1]) || fallback : fallback; };
const runs = opt("--runs", 3);
const PORT = opt("--port", 4174);
// --out DIR: serve another build than dist/ (e.g. to compare two builds; relative to web/,
// as vite's outDir: `npx vite build --outDir ../dist-b` then `--out ../dist-b`)
const outDir = args.includes("--out") ? String(args[args.indexOf("--out") + 1]) : undefined;
// --load-only: the first visits only (app and bare page), no swim, iteration or second visit.
const loadOnly = args.includes("--load-only");
const iteration = !args.includes("--no-iteration") && !loadOnly;
const why = args.includes("--why");
// --linger S: keep the first visit's tab open S seconds before the second visit (a lesson's
// use of the page, during which V8 optimises the wasm it may then cache)
const lingerS = opt("--linger", 0);
const poolOnly = args.includes("--pool-only");
const poolPart = poolOnly || (!args.includes("--no-pool") && !loadOnly);
const POP = 50, STEPS = 300;
const READY_WAIT_MS = 600_000; // generous: the machine may be busy
const writeDocs = args.includes("--write-docs");
const loadBefore = load();
/** The report: printed, and kept for --write-docs. @type {string[]} */
const report = [];
/** @param {string} line */
const say = (line) => { console.log(line); report.push(line); };

/** @param {number[]} xs @param {string} [unit] @param {number} [k] @returns {string} */
const fmt = (xs, unit = "s", k = 1) => `median ${(median(xs) * k).toFixed(2)} ${unit}  (runs: ${xs.map((x) => (x * k).toFixed(2)).join(", ")})`;

buildUnlessNoBuild(args);

const { server, url } = await servePreview({ port: PORT, outDir, stdio: "ignore" });
const LAUNCH = CHROMIUM_LAUNCH;
const browser = await chromium.launch(LAUNCH);
// --profile: each visit in a new on-disk profile (a user's browser) instead of an
// off-the-record context: Chromium keeps compiled wasm in the profile's code cache only
const profile = args.includes("--profile");

/** Record long tasks and long animation frames from the very start of every page. */
function recordLongTasks() {
  const w = /** @type {BenchWindow} */ (window);
  w.__long = { tasks: [], frames: [] };
  /** @param {string} type @param {(e: LoafEntry) => void} f */
  const observe = (type, f) => { try { new PerformanceObserver((l) => { l.getEntries().forEach(f); }).observe({ type, buffered: true }); } catch { /* unsupported */ } };
  observe("longtask", (e) => w.__long.tasks.push([e.startTime, e.duration]));
  observe("long-animation-frame", (e) => w.__long.frames.push({
    start: e.startTime, duration: e.duration,
    scripts: (e.scripts ?? []).map((s) => ({ d: Math.round(s.duration), src: `${s.invoker} ${s.sourceFunctionName || ""} ${(s.sourceURL || "").replace(/^.*\//, "")}:${s.sourceCharPosition}` })),
  }));
}

/** @type {string[]} */
const profiles = [];
const profileDir = () => { const d = mkdtempSync(join(tmpdir(), "bench-profile-")); profiles.push(d); return d; };

async function newContext() {
  const context = profile // fresh cache and profile either way
    ? await chromium.launchPersistentContext(profileDir(), { ...LAUNCH, serviceWorkers: "allow" })
    : await browser.newContext({ serviceWorkers: "allow" });
  await context.addInitScript(recordLongTasks);
  return context;
}

/** Navigate (or reload) and return seconds from navigation start to ready.
 * @param {import("@playwright/test").Page} page @param {() => Promise<unknown>} go @returns {Promise<number>} */
async function timeReady(page, go) {
  await go();
  await page.locator("body[data-ready=true]").waitFor({ timeout: READY_WAIT_MS });
  return page.evaluate(() => {
    const mark = performance.getEntriesByName("python-ready")[0];
    if (!mark) throw new Error("no python-ready mark");
    return mark.startTime / 1000;
  });
}

/** A new list of seconds (or ms). @returns {number[]} */
const times = () => [];
const app = times(), bare = times(), second = times(), reload = times(), longest = times(), longestAfter = times(), swim = times(), worker = times();
const AFTER_READY_S = 5;
const stageNames = ["python", "numpy", "engine"];
/** per stage, seconds from its start to its end, in the app's and in the bare page's worker */
const emptyStageTimes = () => /** @type {Record<string, number[]>} */ (Object.fromEntries(stageNames.map((n) => [n, []])));
const stageTimes = emptyStageTimes();
const bareStageTimes = emptyStageTimes();
const secondStageTimes = emptyStageTimes();
const reloadStageTimes = emptyStageTimes();
const secondStart = times(), secondTail = times(), reloadStart = times(), reloadTail = times();
/** the first visit's snapshot outcome, and how each second visit's Python started @type {SnapshotOutcome[]} */
const snapshots = [];
/** @type {string[]} */
const secondFrom = [];
/** seconds from navigation to the worker's first stage, and from the engine ready to body[data-ready] */
const appStart = times(), bareStart = times(), appTail = times(), bareTail = times();
/** the app's tail in two: engine ready -> describe() answered, and -> the cells mounted (ready) */
const describeTimes = times(), mountTimes = times();

/** Stage durations and the start / tail of the boot, from [stage, progress, at ms] rows.
 * @param {StageRow[]} stages @param {number} ready @param {Record<string, number[]>} into
 * @param {number[]} start @param {number[]} tail */
function readStages(stages, ready, into, start, tail) {
  for (const name of stageNames) {
    const s = stages.find(([n, p]) => n === name && p === 0), e = stages.find(([n, p]) => n === name && p === 1);
    if (s && e) into[name]?.push((e[2] - s[2]) / 1000);
  }
  const first = stages.find(([n, p]) => n === "python" && p === 0), engine = stages.find(([n, p]) => n === "engine" && p === 1);
  if (first) start.push(first[2] / 1000);
  if (engine) tail.push(ready - engine[2] / 1000);
}
/** @type {LongFrame[]} */
const longFrames = [];
/** @type {LongFrame[]} */
const afterFrames = [];
/** @type {LongTask[]} */
const longTasks = [];

async function runBare() {
  const context = await newContext();
  const page = await context.newPage();
  const ready = await timeReady(page, () => page.goto(url + "bare.html"));
  bare.push(ready);
  readStages(await page.evaluate(() => /** @type {BenchWindow} */ (window).bareStages), ready, bareStageTimes, bareStart, bareTail);
  await context.close();
}

async function runApp() {
  const context = await newContext();
  let page = await context.newPage();
  const ready = await timeReady(page, () => page.goto(url));
  app.push(ready);
  // A key press makes the page the user's: it does not reload itself into cross-origin
  // isolation when the service worker takes control (web/src/offline.ts), which would end
  // the measurements below. The second visit (a new tab) is isolated all the same.
  await page.keyboard.press("Shift");
  const long = await page.evaluate((t) => {
    const w = /** @type {BenchWindow} */ (window);
    return { tasks: w.__long.tasks.filter(([s]) => s <= t * 1000), frames: w.__long.frames.filter((f) => f.start <= t * 1000) };
  }, ready);
  longest.push(Math.max(0, ...long.tasks.map(([, d]) => d)) / 1000);
  longTasks.push(...long.tasks);
  longFrames.push(...long.frames);
  // The work put off until after ready (scenes' first draws, idle work) must not block either.
  await page.waitForTimeout(AFTER_READY_S * 1000);
  const after = await page.evaluate((t) => {
    const w = /** @type {BenchWindow} */ (window);
    return {
      tasks: w.__long.tasks.filter(([s]) => s > t * 1000 && s <= (t + 5) * 1000),
      frames: w.__long.frames.filter((f) => f.start > t * 1000 && f.start <= (t + 5) * 1000),
    };
  }, ready);
  longestAfter.push(Math.max(0, ...after.tasks.map(([, d]) => d)) / 1000);
  afterFrames.push(...after.frames);
  const stages = await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.client.stages.map((s) => /** @type {StageRow} */ ([s.stage, s.progress, s.at])));
  readStages(stages, ready, stageTimes, appStart, appTail);
  const described = await page.evaluate(() => { const mark = performance.getEntriesByName("described")[0]; return mark ? mark.startTime / 1000 : undefined; });
  const engine = stages.find(([n, p]) => n === "engine" && p === 1);
  if (described && engine) { describeTimes.push(described - engine[2] / 1000); mountTimes.push(ready - described); }
  if (loadOnly) { await context.close(); return; }
  await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.swim());
  swim.push(await page.evaluate(() => {
    const mark = performance.getEntriesByName("first-swim")[0];
    if (!mark) throw new Error("no first-swim mark");
    return mark.startTime / 1000;
  }));
  if (iteration) {
    const b = await page.evaluate(async ([population, steps]) => /** @type {{ seconds: number[] }} */ (await
      /** @type {BenchWindow} */ (window).fishApp.client.call("bench_iteration", { population, steps, repeats: 1 })), /** @type {[number, number]} */ ([POP, STEPS]));
    worker.push(...b.seconds);
  }
  // The service worker registers in idle time after ready and precaches; a second visit
  // is a new tab once it controls the page (the first tab closed: one Pyodide at a time).
  await page.evaluate(() => navigator.serviceWorker.ready.then(() => navigator.serviceWorker.controller ? null
    : new Promise((r) => { navigator.serviceWorker.addEventListener("controllerchange", r, { once: true }); })));
  // ... and once the page has kept Python's snapshot (web/src/offline.ts), which the
  // second visit restores instead of starting Python from scratch
  snapshots.push(await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.snapshot));
  if (lingerS > 0) await page.waitForTimeout(lingerS * 1000);
  await page.close();
  page = await context.newPage();
  const t2 = await timeReady(page, () => page.goto(url));
  second.push(t2);
  secondFrom.push(await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.client.pythonStart?.from ?? "?"));
  readStages(await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.client.stages.map((s) => /** @type {StageRow} */ ([s.stage, s.progress, s.at]))), t2, secondStageTimes, secondStart, secondTail);
  const t3 = await timeReady(page, () => page.reload());
  reload.push(t3);
  readStages(await page.evaluate(() => /** @type {BenchWindow} */ (window).fishApp.client.stages.map((s) => /** @type {StageRow} */ ([s.stage, s.progress, s.at]))), t3, reloadStageTimes, reloadStart, reloadTail);
  await context.close();
}

/**
 * The pool: W = 2 workers on one page; the same asked population (50 genomes of a default
 * run) evaluated on 1 and on 2 of them, `runs` times each, interleaved with the order
 * swapped every run. Returns seconds per W, whether every evaluation gave the same bits,
 * and each worker's memory.
 */
async function runPool() {
  const context = await newContext();
  const page = await context.newPage();
  await timeReady(page, () => page.goto(url));
  const out = await page.evaluate(async ([population, reps]) => {
    const fishApp = /** @type {BenchWindow} */ (window).fishApp;
    const pool = (await fishApp.cell("evolution")).pool;
    pool.setTarget(2);
    /** @type {Promise<void>} */
    const using2 = new Promise((resolve) => {
      if (pool.status.using === 2) resolve();
      const off = pool.onChange((s) => { if (s.using === 2) { off(); resolve(); } });
    });
    await using2;
    const client = fishApp.client;
    const config = { optimiser: "hybrid", groups: ["network"], population, iterations: 10, seed: 0 };
    const { runId } = /** @type {{ runId: string }} */ (await client.call("evolution_start", config, { run: false }));
    const asked = await client.call("evolution_ask", { runId });
    /** @type {Record<1 | 2, number[]>} */
    const seconds = { 1: [], 2: [] };
    /** @type {number[] | null} */
    let reference = null, same = true;
    for (let i = 0; i < reps; i++) {
      for (const w of i % 2 === 0 ? /** @type {const} */ ([1, 2]) : /** @type {const} */ ([2, 1])) {
        const t0 = performance.now();
        const ev = await pool.evaluate(runId, asked, w);
        seconds[w].push((performance.now() - t0) / 1000);
        const bits = Array.from(ev.fitness).concat(Array.from(ev.perGoal));
        if (reference === null) reference = bits;
        else { const ref = reference; same &&= bits.length === ref.length && bits.every((x, j) => Object.is(x, ref[j])); }
      }
    }
    await client.call("evolution_stop", { runId });
    /** @type {{ bytes: number, scope: string }[] | null} */
    let uaMemory = null;
    const perf = /** @type {Performance & { measureUserAgentSpecificMemory?: () => Promise<UaMemory> }} */ (performance);
    if (self.crossOriginIsolated && perf.measureUserAgentSpecificMemory) {
      const m = await perf.measureUserAgentSpecificMemory();
      uaMemory = m.breakdown.filter((b) => b.bytes > 0).map((b) => ({ bytes: b.bytes, scope: b.attribution.map((a) => a.scope).join(",") }));
    }
    return { seconds, same, heaps: await pool.memory(), uaMemory, cores: navigator.hardwareConcurrency };
  }, /** @type {[number, number]} */ ([POP, runs]));
  await context.close();
  return out;
}

/** @type {Awaited<ReturnType<typeof runPool>> | null} */
let pool = null;
try {
  if (poolPart) pool = await runPool();
  for (let i = 0; i < (poolOnly ? 0 : runs); i++) {
    // interleaved, and the order swapped every run, so a slow patch of the machine
    // falls on both pages alike
    if (i % 2 === 0) { await runApp(); await runBare(); } else { await runBare(); await runApp(); }
    process.stderr.write(`run ${i + 1}/${runs}: app ${(app.at(-1) ?? NaN).toFixed(2)} s, bare ${(bare.at(-1) ?? NaN).toFixed(2)} s\n`);
  }
} finally {
  await browser.close();
  server.kill();
  for (const d of profiles) rmSync(d, { recursive: true, force: true });
}

const printPool = () => {
  if (!pool) return;
  /** @param {number | null} b */
  const mb = (b) => (b === null ? "no answer" : `${(b / 2 ** 20).toFixed(0)} MB`);
  say(`\npage pool (the evolution cell's workers), one page, ${runs} run(s) interleaved, navigator.hardwareConcurrency = ${pool.cores}`);
  say(`one iteration ${POP}x4x${STEPS}, W = 1:       ${fmt(pool.seconds[1])}`);
  say(`one iteration ${POP}x4x${STEPS}, W = 2:       ${fmt(pool.seconds[2])}`);
  say(`W = 1 / W = 2:                     ${ratio(pool.seconds[1], pool.seconds[2])}   (goal >= 1.3 on 2 cores)`);
  say(`same bits at W = 1 and W = 2:      ${pool.same ? "yes" : "NO"}`);
  say(`memory per worker (Wasm heap):     ${pool.heaps.map((b, i) => `worker ${i + 1}${i === 0 ? " (notebook)" : ""} ${mb(b)}`).join(", ")}`);
  if (pool.uaMemory) say(`measureUserAgentSpecificMemory:    ${pool.uaMemory.map((m) => `${m.scope || "?"} ${mb(m.bytes)}`).join(", ")}`);
  else say("measureUserAgentSpecificMemory:    not available (the page is not cross-origin isolated): the Wasm heaps above");
};

/** @type {number[]} */
let cpython = [];
if (iteration && !poolOnly) {
  const py = existsSync(join(ROOT, ".venv", "bin", "python")) ? join(ROOT, ".venv", "bin", "python") : "python3";
  const cp = spawnSync(py, [join(ROOT, "scripts", "bench_cpython.py"), String(POP), String(STEPS), String(runs)], { cwd: ROOT, encoding: "utf8", env: { ...process.env, PYTHONPATH: ROOT } });
  if (cp.status !== 0) throw new Error(`CPython benchmark failed:\n${cp.stderr}`);
  /** @type {unknown} */
  const out = JSON.parse(cp.stdout);
  cpython = /** @type {{ seconds: number[] }} */ (out).seconds;
}

/** @param {number[]} a @param {number[]} b */
const ratio = (a, b) => `${(median(a) / median(b)).toFixed(2)}x`;
/** --write-docs: the report as its section of docs/benchmarks.md (browser, or browser-pool alone). */
const writeDoc = () => {
  if (!writeDocs) return;
  const command = ["node scripts/bench-browser.mjs", ...args.filter((a) => a !== "--no-build")].join(" ");
  const file = writeSection(poolOnly ? "browser-pool" : "browser", [
    `Measured by \`${command}\` on ${machine()}; headless Chromium (${LAUNCH.executablePath}).`,
    loadNote(loadBefore, load()),
    "",
    "```",
    ...report.join("\n").trim().split("\n"),
    "```",
  ].join("\n"));
  console.log(`\nwrote its section of ${file}`);
};
if (poolOnly) { printPool(); writeDoc(); process.exit(0); }
say(`\nbrowser benchmark, ${runs} run(s), headless Chromium, each page in a fresh ${profile ? "on-disk profile" : "context"} (empty cache), app and bare interleaved${lingerS ? `, first tab kept ${lingerS} s` : ""}`);
say(`app: navigation -> ready:          ${fmt(app)}`);
/** @param {Record<string, number[]>} times @param {number[]} start @param {number[]} tail */
const stageLines = (times, start, tail) => {
  say(`  navigation -> worker's first stage ${fmt(start)}`);
  for (const [name, xs] of Object.entries(times)) say(`  stage ${name.padEnd(7)}                   ${fmt(xs)}`);
  say(`  engine ready -> page ready       ${fmt(tail)}`);
};
stageLines(stageTimes, appStart, appTail);
say(`    of which describe() answered    ${fmt(describeTimes)}`);
say(`    then the cells mounted          ${fmt(mountTimes)}`);
say(`bare boot (bare.html) -> ready:    ${fmt(bare)}`);
stageLines(bareStageTimes, bareStart, bareTail);
say(`app / bare boot:                   ${ratio(app, bare)}   (goal <= 1.15)`);
say(`longest main-thread task in load:  ${fmt(longest, "ms", 1000)}   (goal <= 200 ms)`);
say(`longest task, ${AFTER_READY_S} s after ready:    ${fmt(longestAfter, "ms", 1000)}`);
if (!loadOnly) {
const saved = snapshots.filter((o) => o.kind === "saved");
say(`python snapshot, first visit:      ${snapshots.map((o) => o.kind).join(", ")}${saved.length ? `; ${(median(saved.map((o) => o.bytes)) / 2 ** 20).toFixed(1)} MB, its worker took ${fmt(saved.map((o) => o.seconds))}` : ""}`);
say(`second visit (service worker):     ${fmt(second)}   (python from: ${secondFrom.join(", ")})`);
stageLines(secondStageTimes, secondStart, secondTail);
say(`second visit / first:              ${ratio(second, app)}   (goal <= 0.8)`);
say(`reload -> ready:                   ${fmt(reload)}   (${ratio(reload, app)} the first visit)`);
stageLines(reloadStageTimes, reloadStart, reloadTail);
say(`navigation -> first swim:          ${fmt(swim)}`);
}
if (iteration) {
  say(`one iteration ${POP}x4x${STEPS} in the worker: ${fmt(worker)}`);
  say(`one iteration ${POP}x4x${STEPS} in CPython:    ${fmt(cpython)}`);
  say(`worker / CPython:                  ${ratio(worker, cpython)}`);
}
printPool();
if (why) {
  say(`\nlongest tasks during load (ms at s): ${longTasks.sort((a, b) => b[1] - a[1]).slice(0, 8).map(([t, d]) => `${Math.round(d)} at ${(t / 1000).toFixed(2)}`).join(", ")}`);
  say("longest animation frames during load (ms; the scripts in each):");
  /** @param {LongFrame[]} frames */
  const show = (frames) => {
    for (const f of frames.sort((a, b) => b.duration - a.duration).slice(0, 8)) {
      say(`  ${Math.round(f.duration)} ms at ${(f.start / 1000).toFixed(2)} s: ${f.scripts.sort((a, b) => b.d - a.d).slice(0, 4).map((s) => `${s.d} ${s.src}`).join(" | ")}`);
    }
  };
  show(longFrames);
  say(`longest animation frames in the ${AFTER_READY_S} s after ready:`);
  show(afterFrames);
}
writeDoc();
