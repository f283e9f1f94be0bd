#!/usr/bin/env node
// The pool's gain where the user sees it (issue 24, item 6): on the production build in
// headless Chromium, press Run in the evolution cell (population 50, 6 iterations; the
// chart, the scene, the other cells and the checkpoints live, the cell in view) at W = 1
// and W = 2, interleaved on one page (the order swapped every pair), then the same run
// five times more on the same page at W = 2. Before the timed runs, one run at each W
// that is not counted: the page's lower cells (the gallery's files and replays) settle and
// every worker has run the engine once. Before each run the page's genome service forgets
// what it kept, so every run pays its best's replays as a new run does (otherwise only the
// first run of the seed would, and it would be the slowest for that alone). Prints the medians, W = 1 / W = 2, the
// repeats' spread ((max - min) / median), whether every run gave the same bits, and where
// each iteration's time went: per iteration, from the worker's "evaluate" message (ask
// done) to the last chunk back, each worker's chunk, the tell, the gap to the next ask,
// and every other call the notebook's worker answered during the run (the best's replay,
// checkpoints...), timed by wrapping WorkerClient.call in the page.
//   node scripts/bench-evolution.mjs [--pairs N] [--repeats N] [--no-build] [--port P] [--out DIR] [--write-docs]
import { chromium } from "@playwright/test";
import { CHROMIUM_LAUNCH, buildUnlessNoBuild, median, servePreview } from "./lib/preview.mjs";
import { load, loadNote, machine, writeSection } from "./lib/benchdoc.mjs";

/**
 * One call a worker answered during a run: which worker (0: the notebook's), the function,
 * and ms since the run's click.
 * @typedef {{ w: number, fn: string, t0: number, t1: number }} CallRow
 */
/** @typedef {{ iteration: number, seconds: number, at: number }} RecordRow a progress record's arrival, ms since the click */
/** @typedef {{ ms: number, calls: CallRow[], asks: number[], records: RecordRow[], bits: string, longTasks: number[] }} RunOut */

const args = process.argv.slice(2);
/** @param {string} name @param {number} fallback @returns {number} */
const opt = (name, fallback) => { const i = args.indexOf(name); return i >= 0 ? Number(args[i + 1]) || fallback : fallback; };
const pairs = opt("--pairs", 3);
const repeats = opt("--repeats", 5);
const PORT = opt("--port", 4175);
const outDir = args.includes("--out") ? String(args[args.indexOf("--out") + 1]) : undefined;
const writeDocs = args.includes("--write-docs");
const POPULATION = 50, ITERATIONS = 6, SEED = 7;
const loadBefore = load();
/** @type {string[]} */
const report = [];
/** @param {string} line */
const say = (line) => { console.log(line); report.push(line); };
/** @param {number[]} xs @returns {string} */
const fmt = (xs) => `median ${median(xs).toFixed(2)} s  (runs: ${xs.map((x) => x.toFixed(2)).join(", ")})`;
/** @param {number[]} xs @returns {number} */
const spread = (xs) => (Math.max(...xs) - Math.min(...xs)) / median(xs);

buildUnlessNoBuild(args);
const { server, url } = await servePreview({ port: PORT, outDir, stdio: "ignore" });
const LAUNCH = CHROMIUM_LAUNCH;
const browser = await chromium.launch(LAUNCH);
const WAIT = 20 * 60_000;

/**
 * What the page exposes that this script uses (web/src/app.ts's FishApp; web/src is not in
 * this type-check's program), and what instrument() adds.
 * @typedef {{ call(fn: string, ...rest: unknown[]): Promise<unknown>,
 *   onEvaluate(f: () => void): unknown, onProgress(f: (e: { record: { iteration: number, seconds: number } }) => void): unknown }} Client
 * @typedef {{ forget(): void }} Genomes
 * @typedef {{ history: { best: number[], mean: number[] }, best: { genome: number[] } | null }} Session
 * @typedef {{ calls: CallRow[], asks: number[], records: RecordRow[], longTasks: number[], t0: number, clients: unknown[] }} Bench
 * @typedef {Window & typeof globalThis & { fishApp: { client: Client, genomes: Genomes, cells: { evolution?: { session: Session } } }, __bench: Bench }} BenchWindow
 */

/** In the page: wrap every WorkerClient's call() (one prototype) to time each call, by worker. */
function instrument() {
  const w = /** @type {BenchWindow} */ (window);
  /** @type {Bench} */
  const b = { calls: [], asks: [], records: [], longTasks: [], t0: 0, clients: [w.fishApp.client] }; // 0: the notebook's worker
  w.__bench = b;
  /** @type {unknown} */
  const found = Object.getPrototypeOf(w.fishApp.client);
  const proto = /** @type {Client} */ (found);
  /** @type {Client["call"]} */
  const call = Reflect.get(proto, "call");
  /** @this {Client} @param {string} fn @param {unknown[]} rest */
  proto.call = function (fn, ...rest) {
    let id = b.clients.indexOf(this);
    if (id < 0) { id = b.clients.length; b.clients.push(this); }
    const t0 = performance.now() - b.t0;
    const out = /** @type {Promise<unknown>} */ (Reflect.apply(call, this, [fn, ...rest]));
    const done = () => { b.calls.push({ w: id, fn, t0, t1: performance.now() - b.t0 }); };
    out.then(done, done);
    return out;
  };
  w.fishApp.client.onEvaluate(() => { b.asks.push(performance.now() - b.t0); });
  w.fishApp.client.onProgress(({ record }) => {
    b.records.push({ iteration: record.iteration, seconds: record.seconds, at: performance.now() - b.t0 });
  });
  new PerformanceObserver((l) => { for (const e of l.getEntries()) if (b.t0 && e.startTime > b.t0) b.longTasks.push(e.duration); })
    .observe({ type: "longtask" });
}

/** @param {import("@playwright/test").Page} page @param {import("@playwright/test").Locator} cell @param {string} name @param {string} value */
async function setField(page, cell, name, value) {
  const box = cell.locator(`input[name="${name}"]`);
  await box.fill(value);
  await box.press("Enter");
}

/** One Run at W: reset, click, wait for done; its time (click to the last record) and its numbers.
 * @param {import("@playwright/test").Page} page @param {import("@playwright/test").Locator} cell @param {number} w @returns {Promise<RunOut>} */
async function run(page, cell, w) {
  await setField(page, cell, "workers", String(w));
  await page.locator(`#cell-evolution .evo-pool[data-using="${w}"]`).waitFor({ timeout: WAIT });
  const reset = cell.locator('button[name="reset"]');
  if (await reset.isEnabled()) await reset.click();
  await page.locator('#cell-evolution .widget[data-state="idle"]').waitFor({ timeout: WAIT });
  await page.evaluate(() => {
    const w = /** @type {BenchWindow} */ (window), b = w.__bench;
    w.fishApp.genomes.forget();
    Object.assign(b, { calls: [], asks: [], records: [], longTasks: [], t0: performance.now() });
  });
  await cell.locator('button[name="run"]').click();
  await page.locator('#cell-evolution .widget[data-state="done"]').waitFor({ timeout: WAIT });
  return page.evaluate(() => {
    const w = /** @type {BenchWindow} */ (window);
    const b = w.__bench, s = w.fishApp.cells.evolution?.session;
    if (!s) throw new Error("no evolution cell");
    const last = b.records.at(-1)?.at ?? NaN;
    return {
      ms: last, calls: b.calls, asks: b.asks, records: b.records, longTasks: b.longTasks,
      bits: JSON.stringify([s.history.best, s.history.mean, s.best?.genome ?? null]),
    };
  });
}

/** Where a W = 2 run's iterations went (ms, medians over iterations) @param {RunOut[]} outs @param {number} w */
function phases(outs, w) {
  /** @type {Record<string, number[]>} */
  const p = {};
  /** @param {string} k @param {number} v */
  const put = (k, v) => { (p[k] ??= []).push(v); };
  /** @type {Record<string, number>} */
  const other = {};
  for (const o of outs) {
    const ends = o.records.map((r) => r.at);
    for (let i = 0; i < o.records.length; i++) {
      const from = i === 0 ? 0 : ends[i - 1] ?? 0, to = ends[i] ?? 0;
      put("iteration (record to record)", to - from);
      put("pysim's ask -> tell", (o.records[i]?.seconds ?? NaN) * 1000);
      if (w > 1) {
        const ask = o.asks[i] ?? NaN;
        // the pool sends the chunks from its own "evaluate" listener, just before ours notes the time
        const chunks = o.calls.filter((c) => c.fn === "evaluate_genomes" && c.t0 >= from && c.t0 < to);
        for (const c of chunks) put(c.w === 0 ? "chunk on the notebook's worker" : "chunk on an extra worker", c.t1 - c.t0);
        const sizes = chunks.map((c) => c.t1 - c.t0);
        if (sizes.length > 1) put("chunks' end: latest - earliest", Math.max(...chunks.map((c) => c.t1)) - Math.min(...chunks.map((c) => c.t1)));
        put("previous record -> evaluate message", ask - from);
        put("evaluate message -> last chunk back", Math.max(...chunks.map((c) => c.t1)) - ask);
        const tell = o.calls.find((c) => c.fn === "evolution_tell" && c.t0 >= ask && c.t0 < to);
        if (tell) put("tell (send -> answer)", tell.t1 - tell.t0);
      }
    }
    for (const c of o.calls) {
      // sent before the click (t0 < 0), or before the run's clock was reset (its t0 is on the old clock: t1 < t0)
      if (["evaluate_genomes", "evolution_tell"].includes(c.fn) || c.t0 < 0 || c.t1 < c.t0) continue;
      const k = `${c.fn} on worker ${c.w + 1}`;
      other[k] = (other[k] ?? 0) + (c.t1 - c.t0) / outs.length;
    }
    put("main-thread long tasks, total per run", o.longTasks.reduce((a, b) => a + b, 0));
  }
  for (const [k, xs] of Object.entries(p)) say(`  ${k.padEnd(40)} ${median(xs).toFixed(0).padStart(6)} ms  (max ${Math.max(...xs).toFixed(0)})`);
  for (const [k, ms] of Object.entries(other)) say(`  other call ${k.padEnd(29)} ${ms.toFixed(0).padStart(6)} ms per run (send -> answer)`);
}

/** @type {Record<1 | 2, RunOut[]>} */
const byW = { 1: [], 2: [] };
/** @type {RunOut[]} */
const repeated = [];
/** @type {number} */
let cores;
try {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 }, serviceWorkers: "block" });
  const page = await context.newPage();
  await page.goto(url);
  await page.locator("body[data-ready=true]").waitFor({ timeout: WAIT });
  const cell = page.locator("#cell-evolution");
  await cell.scrollIntoViewIfNeeded();
  await page.locator("#cell-evolution[data-mount=done]").waitFor({ timeout: WAIT });
  cores = await page.evaluate(() => navigator.hardwareConcurrency);
  await page.evaluate(instrument);
  await setField(page, cell, "population", String(POPULATION));
  await setField(page, cell, "iterations", String(ITERATIONS));
  await setField(page, cell, "seed", String(SEED));
  await cell.scrollIntoViewIfNeeded();
  for (const w of /** @type {(1 | 2)[]} */ ([1, 2])) {
    const o = await run(page, cell, w);
    process.stderr.write(`warm-up (not counted): W = ${w} ${(o.ms / 1000).toFixed(2)} s\n`);
  }
  for (let i = 0; i < pairs; i++) {
    for (const w of /** @type {(1 | 2)[]} */ (i % 2 === 0 ? [1, 2] : [2, 1])) {
      const o = await run(page, cell, w);
      byW[w].push(o);
      process.stderr.write(`pair ${i + 1}/${pairs}: W = ${w} ${(o.ms / 1000).toFixed(2)} s\n`);
    }
  }
  for (let i = 0; i < repeats; i++) {
    const o = await run(page, cell, 2);
    repeated.push(o);
    process.stderr.write(`repeat ${i + 1}/${repeats}: W = 2 ${(o.ms / 1000).toFixed(2)} s\n`);
  }
  await context.close();
} finally {
  await browser.close();
  server.kill();
}

const s = (/** @type {RunOut[]} */ xs) => xs.map((o) => o.ms / 1000);
const all = [...byW[1], ...byW[2], ...repeated];
say(`evolution cell, Run pressed: population ${POPULATION}, ${ITERATIONS} iterations, seed ${SEED}, hybrid; one page (1366x900, the cell in view), navigator.hardwareConcurrency = ${cores}; after one uncounted run at each W, every run with its replays (the genome service emptied before it)`);
say(`W = 1, ${pairs} run(s) interleaved:      ${fmt(s(byW[1]))}`);
say(`W = 2, ${pairs} run(s) interleaved:      ${fmt(s(byW[2]))}`);
say(`W = 1 / W = 2 (medians):              ${(median(s(byW[1])) / median(s(byW[2]))).toFixed(2)}x   (goal >= 1.4 on 2 cores)`);
say(`W = 1 / W = 2, pair by pair:          ${byW[1].map((o, i) => (o.ms / (byW[2][i]?.ms ?? NaN)).toFixed(2)).join(", ")}`);
say(`W = 2 repeated ${repeats} times, one page:   ${fmt(s(repeated))}`);
say(`  spread (max - min) / median:        ${(100 * spread(s(repeated))).toFixed(0)} %   (goal <= 15 %)`);
say(`same bits in every run:               ${all.every((o) => o.bits === all[0]?.bits) ? "yes" : "NO"}`);
say("where a W = 1 iteration went (medians over iterations):");
phases(byW[1], 1);
say("where a W = 2 iteration went (medians over iterations, the interleaved and repeated runs):");
phases([...byW[2], ...repeated], 2);

if (writeDocs) {
  const command = ["node scripts/bench-evolution.mjs", ...args.filter((a) => a !== "--no-build" && a !== "--write-docs")].join(" ");
  const file = writeSection("browser-evolution", [
    `Measured by \`${command}\` on ${machine()}; headless Chromium (${LAUNCH.executablePath}).`,
    loadNote(loadBefore, load()),
    "", "```", ...report, "```",
  ].join("\n"));
  console.log(`\nwrote its section of ${file}`);
}
