// The smoke lane every engine runs (scripts/lanes.mjs starts them): one page, booted once,
// through six steps, each printing its figures: ready; a scene drawn; a swim whose frames
// advance; an evolution at W = 2 and W = 1 with Chromium's bits; a share link made here
// and one made in another engine re-verified here; a second visit (the service worker
// controlling, Python restored from its snapshot where the engine keeps it).
// A step that fails throws with what it waited for and what it last saw.
import * as pg from "./page.mjs";
import { sleep } from "./driver.mjs";

/** @typedef {import("./driver.mjs").Driver} Driver */
/** @typedef {ReturnType<typeof pg.evolutionBits>} Bits */

/**
 * Chromium's reference (fixtures/chromium.json): the tiny evolution's configuration and
 * bits, and a share link made in Chromium.
 * @typedef {object} Reference
 * @property {{ population: number; iterations: number; seed: number }} evolution
 * @property {Bits} bits
 * @property {string} link the link's query (?run=...)
 */

/**
 * @typedef {object} LaneOptions
 * @property {string} base the app's origin (vite preview of dist/)
 * @property {{ population: number; iterations: number; seed: number }} evolution the tiny evolution
 * @property {Bits | null} reference Chromium's bits (null: recording them)
 * @property {(query: string) => void} madeLink hands the link made here to the other lanes
 * @property {() => Promise<{ from: string; query: string }>} linkToOpen the link the second visit opens
 * @property {boolean} snapshotKept whether this engine keeps Python's snapshot for the next visit
 * @property {(line: string) => void} log
 */

/**
 * @typedef {object} LaneResult
 * @property {Record<string, string>} figures what the steps measured, by step
 * @property {Bits} bits the W = 1 evolution's bits
 * @property {string} link the link made here (its query)
 */

const READY_MS = 5 * 60_000; // as tests/e2e/wait.ts: a loaded 2-core machine boots slowly
const WORK_MS = 5 * 60_000;

const secs = (/** @type {number} */ ms) => `${(ms / 1000).toFixed(1)} s`;

/** Fail with `message` unless `ok`. @param {unknown} ok @param {string} message @returns {asserts ok} */
function check(ok, message) {
  if (!ok) throw new Error(message);
}

/**
 * Poll `fn` in the page until `done(value)`; the value. Fails after `ms` with `what` and
 * the last value seen.
 * @template A, R
 * @param {Driver} d @param {(arg: A) => R} fn @param {A} arg
 * @param {(v: Awaited<R>) => boolean} done @param {string} what @param {number} ms
 * @returns {Promise<Awaited<R>>}
 */
async function poll(d, fn, arg, done, what, ms = WORK_MS) {
  const end = Date.now() + ms;
  /** @type {Awaited<R> | undefined} */
  let last;
  for (;;) {
    last = await d.run(fn, arg);
    if (done(last)) return last;
    if (Date.now() > end) throw new Error(`waited ${secs(ms)} for ${what}; last seen: ${JSON.stringify(last)}`);
    await sleep(300);
  }
}

/** Open `url` and wait for the page's ready state; the time it took. @param {Driver} d @param {string} url @param {string} what */
async function openReady(d, url, what) {
  const t0 = Date.now();
  await d.open(url);
  await poll(d, pg.readyState, undefined, (r) => r, `${what}: body[data-ready="true"] and window.fishApp`, READY_MS);
  return Date.now() - t0;
}

/** Set the evolution cell's box and wait until the redrawn form shows the value. @param {Driver} d @param {string} name @param {string} value */
async function setField(d, name, value) {
  await d.run(pg.setEvolutionField, { name, value });
  await poll(d, pg.evolutionField, name, (v) => v === value, `the evolution cell's ${name} box to show ${value}`, 60_000);
}

/** Run the tiny evolution at W workers to its end; its bits and time. @param {Driver} d @param {number} workers */
async function evolveAt(d, workers) {
  await setField(d, "workers", String(workers));
  const t0 = Date.now();
  await poll(d, pg.poolStatus, undefined, (s) => s.using === workers, `${String(workers)} worker(s) started and ready`);
  const started = Date.now() - t0;
  if (await d.run(pg.pressEvolution, "reset")) await poll(d, pg.evolutionState, undefined, (s) => s === "idle", "the reset");
  const t1 = Date.now();
  check(await d.run(pg.pressEvolution, "run"), "the Run button is disabled");
  await poll(d, pg.evolutionState, undefined, (s) => s === "done", `the evolution at W = ${String(workers)} to finish`);
  return { bits: await d.run(pg.evolutionBits), started, ran: Date.now() - t1 };
}

/** Where two bit records differ (the first field), or null. @param {Bits} a @param {Bits} b */
function firstDifference(a, b) {
  for (const k of /** @type {(keyof Bits)[]} */ (Object.keys(a))) {
    if (JSON.stringify(a[k]) !== JSON.stringify(b[k])) return `${k}: ${JSON.stringify(a[k]).slice(0, 120)} vs ${JSON.stringify(b[k]).slice(0, 120)}`;
  }
  return null;
}

/** The lane: every step on one page of `d`. @param {Driver} d @param {LaneOptions} o @returns {Promise<LaneResult>} */
export async function smoke(d, o) {
  /** @type {Record<string, string>} */
  const figures = {};
  const say = (/** @type {string} */ step, /** @type {string} */ text) => { figures[step] = text; o.log(`${step}: ${text}`); };

  // 1. ready: Python, numpy, pysim and the cells near the top
  const readyMs = await openReady(d, `${o.base}/`, "the first visit");
  const facts = await d.run(pg.engineFacts);
  say("ready", `${secs(readyMs)} (Python from ${facts.pythonStart?.from ?? "?"}); ${String(facts.cores)} cores reported, WebGL ${facts.webgl ? "yes" : "no"}, service worker ${facts.serviceWorker ? "yes" : "no"}, cross-origin isolated ${facts.isolated ? "yes" : "no"}`);
  await d.run(pg.touchPage);
  await d.run(pg.watchSnapshot);
  // the extra worker starts (slowly in WebKit) while the scenes draw and the fish swims
  check(await d.run(pg.showEvolution) === "done", "the evolution cell did not mount");
  await setField(d, "workers", "2");

  // 2. a scene drawn: the springs cell's canvas, on screen, is not one colour
  await d.run(pg.showSprings);
  await poll(d, pg.showSprings, undefined, (s) => s.drawn, "the springs scene's first draw");
  // Read back until a draw happened in the same task (WebKit once skipped the first:
  // its observer still had the canvas off screen); a uniform draw fails after the wait.
  const varied = (/** @type {{ drew: boolean, top: number, colours: number }} */ p) => p.drew && p.top < 0.99 && p.colours >= 8;
  let tries = 0;
  const px = await poll(d, pg.scenePixels, undefined, (p) => { tries++; return varied(p); }, "a springs scene that is not (almost) uniform", 60_000)
    .catch((/** @type {unknown} */ e) => { throw new Error(`the springs scene is (almost) uniform: ${e instanceof Error ? e.message : String(e)}`); });
  say("scene", `${String(px.width)} x ${String(px.height)}: ${String(px.colours)} colours, the commonest ${(100 * px.top).toFixed(1)} % (read ${String(tries)}x)`);

  // 3. a swim whose frames advance (and are drawn) while it plays
  const sw = await d.run(pg.swim);
  check(sw.frames === 301 && sw.moved > 2, `the swim: ${String(sw.frames)} frames (301 expected), head moved ${String(sw.moved)} m (> 2 expected)`);
  const later = await poll(d, pg.playback, undefined, (p) => p.frame >= sw.frame + 10 && p.renders >= sw.renders + 5, "the swim's playback to advance 10 frames and draw 5 times", 60_000);
  const playMs = later.at - sw.at;
  say("swim", `${String(sw.frames)} frames, head moved ${sw.moved.toFixed(2)} m; playback frame ${String(sw.frame)} -> ${String(later.frame)} and ${String(later.renders - sw.renders)} draws in ${secs(playMs)} (${(1000 * (later.renders - sw.renders) / playMs).toFixed(0)} draws/s)`);

  // 4. the tiny evolution at W = 2, then W = 1 (lowering W never meets a starting worker)
  const { population, iterations, seed } = o.evolution;
  await setField(d, "population", String(population));
  await setField(d, "iterations", String(iterations));
  await setField(d, "seed", String(seed));
  const two = await evolveAt(d, 2);
  const one = await evolveAt(d, 1);
  const pooled = firstDifference(one.bits, two.bits);
  const chromium = o.reference ? firstDifference(one.bits, o.reference) : null;
  say("evolution", `population ${String(population)}, ${String(iterations)} iterations, seed ${String(seed)}: W = 2 ${secs(two.ran)} (after waiting ${secs(two.started)} for its extra worker), W = 1 ${secs(one.ran)}; fitness ${one.bits.fitness[0] ?? "?"}; W = 2 ${pooled ? "DIFFERS" : "equals"} W = 1${o.reference ? `, ${chromium ? "DIFFERS from" : "equals"} Chromium's bits` : " (recording Chromium's bits)"}`);
  check(pooled === null, `W = 2 and W = 1 differ: ${String(pooled)}`);
  check(chromium === null, `this engine's bits differ from Chromium's (tests/lanes/fixtures/chromium.json): ${String(chromium)}`);

  // 5. a share link made here (the run's best), handed to the other lanes
  const link = await d.run(pg.copyLink);
  say("link made", `${String(link.length)} characters, fitness ${one.bits.fitness[0] ?? "?"}`);
  o.madeLink(link);

  // 6. the second visit, opening another engine's link: the service worker controls the
  // page, Python comes from the snapshot (where the engine keeps it), the genome re-verifies
  const t2 = Date.now();
  const kept = await poll(d, pg.snapshotOutcome, undefined, (s) => s !== null, "the page to keep Python's snapshot (after the service worker installed)");
  const keptMs = Date.now() - t2;
  check(kept !== null, "no snapshot outcome");
  const other = await o.linkToOpen();
  const againMs = await openReady(d, `${o.base}/${other.query}`, `the second visit (a link made in ${other.from})`);
  const again = await d.run(pg.engineFacts);
  const verified = await poll(d, pg.shareCheck, undefined, (c) => c.match !== null || c.message !== "", `the link made in ${other.from} to re-verify its fitness`);
  const snapText = kept.kind === "saved" ? `saved ${(kept.bytes / 2 ** 20).toFixed(0)} MB in ${kept.seconds.toFixed(1)} s` : kept.kind === "off" ? `off (${kept.why})` : kept.kind;
  say("second visit", `${secs(againMs)} to ready (Python from ${again.pythonStart?.from ?? "?"}); service worker controlling: ${again.controlled ? "yes" : "no"}, cross-origin isolated (COOP/COEP from the service worker): ${again.isolated ? "yes" : "no"}; snapshot ${snapText}, ${secs(keptMs)} after the link was made`);
  say("link opened", `made in ${other.from}: ${verified.text || verified.message}`);
  check(verified.match === "true", `the link made in ${other.from} did not re-verify: ${verified.text} ${verified.message}`);
  check(again.controlled, "the second visit is not controlled by the service worker");
  if (o.snapshotKept) {
    check(kept.kind === "saved" || kept.kind === "kept", `Python's snapshot was not kept: ${snapText}`);
    check(again.pythonStart?.from === "snapshot", `the second visit started Python from ${again.pythonStart?.from ?? "?"}, not from the snapshot the first kept (${snapText})`);
  }
  check(d.errors.length === 0, `uncaught errors in the page: ${d.errors.join(" | ")}`);
  return { figures, bits: one.bits, link };
}
