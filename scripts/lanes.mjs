#!/usr/bin/env node
// The Firefox and WebKit smoke lanes (tests/lanes/smoke.mjs) against the built dist/:
//   node scripts/lanes.mjs                both lanes, side by side (what `npm test` runs)
//   node scripts/lanes.mjs firefox        one engine alone (firefox, webkit or chromium)
//   node scripts/lanes.mjs --record       Chromium's reference bits and link, written to
//                                         tests/lanes/fixtures/chromium.json
// Serves dist/ with `vite preview` on LANES_PORT (default: PW_PORT + 1, else 4174) and
// starts one Xvfb display for the windowed browsers. Build first (node scripts/setup.mjs
// build). Prints each step's figures, each lane's time, and "N passed, N failed".
import { spawn } from "node:child_process";
import { existsSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { ROOT } from "./lib/util.mjs";
import { servePreview } from "./lib/preview.mjs";
import { openChromium } from "../tests/lanes/chromium.mjs";
import { openFirefox } from "../tests/lanes/firefox.mjs";
import { openWebKit } from "../tests/lanes/webkit.mjs";
import { smoke } from "../tests/lanes/smoke.mjs";

/** @typedef {import("../tests/lanes/smoke.mjs").Reference} Reference */
/** @typedef {import("../tests/lanes/driver.mjs").Driver} Driver */

const FIXTURE = join(ROOT, "tests", "lanes", "fixtures", "chromium.json");
/** The tiny evolution (as tests/e2e/evolution-pool.spec.ts): seconds on any engine. */
const EVOLUTION = { population: 4, iterations: 3, seed: 5 };
const ENGINES = ["firefox", "webkit", "chromium"];
/** Which engines keep Python's snapshot for the next visit (see docs/testing.md). */
const KEEPS_SNAPSHOT = { firefox: true, webkit: true, chromium: true };

const args = process.argv.slice(2);
const record = args.includes("--record");
const named = args.filter((a) => !a.startsWith("--"));
for (const n of named) if (!ENGINES.includes(n)) { console.error(`lanes: unknown engine "${n}": allowed ${ENGINES.join(", ")}`); process.exit(2); }
const engines = record ? ["chromium"] : named.length ? named : ["firefox", "webkit"];
const port = Number(process.env["LANES_PORT"] ?? (process.env["PW_PORT"] ? Number(process.env["PW_PORT"]) + 1 : 4174));
if (!Number.isInteger(port) || port < 1024 || port > 65000) { console.error(`lanes: LANES_PORT=${String(port)}: allowed a whole number in [1024, 65000]`); process.exit(2); }
const base = `http://127.0.0.1:${String(port)}`;

const t0 = Date.now();
const secs = (/** @type {number} */ ms) => `${(ms / 1000).toFixed(1)} s`;
const say = (/** @type {string} */ who, /** @type {string} */ line) => { console.log(`[lanes:${who}] ${line}`); };

/** @type {import("node:child_process").ChildProcess[]} */
const children = [];
function stopChildren() { for (const c of children) if (c.exitCode === null) c.kill(); }
process.on("exit", stopChildren);
for (const sig of /** @type {const} */ (["SIGINT", "SIGTERM"])) process.on(sig, () => { stopChildren(); process.exit(130); });

/** Serve dist/ with vite preview on the lanes' port; resolves once it answers. */
async function preview() {
  if (!existsSync(join(ROOT, "dist", "index.html"))) throw new Error("no dist/index.html: build first (node scripts/setup.mjs build)");
  const { server } = await servePreview({ port }).catch((/** @type {unknown} */ e) => { throw new Error(`${String(e)} (LANES_PORT picks another port)`); });
  children.push(server);
}

/** Start Xvfb on a free display (it picks the number: -displayfd); the DISPLAY value. */
/** @returns {Promise<string>} */
function xvfb() {
  return new Promise((resolve, reject) => {
    const x = spawn("Xvfb", ["-displayfd", "3", "-screen", "0", "1400x1100x24", "-nolisten", "tcp"], { stdio: ["ignore", "ignore", "pipe", "pipe"] });
    children.push(x);
    let out = "";
    const fd3 = x.stdio[3];
    if (!fd3) { reject(new Error("Xvfb: no display pipe")); return; }
    fd3.on("data", (b) => {
      out += String(b);
      if (out.includes("\n")) resolve(`:${out.trim()}`);
    });
    x.on("error", (e) => { reject(new Error(`Xvfb did not start (${e.message}): node scripts/setup.mjs test installs it (apt-get install xvfb)`)); });
    x.on("exit", (code) => { reject(new Error(`Xvfb exited (${String(code)}) before it gave a display`)); });
  });
}

/** The reference the lanes compare with, unless recording it. @returns {Reference | null} */
function reference() {
  if (record) return null;
  if (!existsSync(FIXTURE)) throw new Error(`no ${FIXTURE}: record it with node scripts/lanes.mjs --record`);
  /** @type {unknown} */
  const parsed = JSON.parse(readFileSync(FIXTURE, "utf8"));
  return /** @type {Reference} */ (parsed);
}

/** Each lane's link, once made (null if its lane failed first): the other lanes open it. */
const links = new Map(/** @type {[string, { made: (q: string | null) => void; link: Promise<string | null> }][]} */ (engines.map((e) => {
  /** @type {(q: string | null) => void} */
  let made = () => {};
  /** @type {Promise<string | null>} */
  const link = new Promise((resolve) => { made = resolve; });
  return [e, { made, link }];
})));

/** The link a lane opens on its second visit: another lane's, else Chromium's recorded one.
 * @param {string} engine @param {Reference | null} ref */
async function linkFor(engine, ref) {
  for (const [other, l] of links) {
    if (other === engine) continue;
    const q = await l.link;
    if (q) return { from: other, query: q };
  }
  if (ref) return { from: "chromium (tests/lanes/fixtures/chromium.json)", query: ref.link };
  const own = await links.get(engine)?.link;
  return { from: `${engine} (this lane: recording)`, query: own ?? "" };
}

/** One engine's lane, from the browser's start to its end. @param {string} engine @param {string} display @param {Reference | null} ref */
async function lane(engine, display, ref) {
  const start = Date.now();
  /** @type {Driver | null} */
  let d = null;
  try {
    d = engine === "firefox" ? await openFirefox({ display })
      : engine === "webkit" ? await openWebKit({ display, port: port + 1 })
      : await openChromium();
    say(engine, `${d.version} started in ${secs(Date.now() - start)}`);
    const r = await smoke(d, {
      base, evolution: ref?.evolution ?? EVOLUTION, reference: ref?.bits ?? null,
      madeLink: (q) => { links.get(engine)?.made(q); },
      linkToOpen: () => linkFor(engine, ref),
      snapshotKept: KEEPS_SNAPSHOT[/** @type {keyof typeof KEEPS_SNAPSHOT} */ (engine)],
      log: (line) => { say(engine, line); },
    });
    say(engine, `passed in ${secs(Date.now() - start)}`);
    return r;
  } catch (e) {
    links.get(engine)?.made(null);
    say(engine, `FAILED after ${secs(Date.now() - start)}: ${e instanceof Error ? e.message : String(e)}`);
    throw e;
  } finally {
    await d?.close().catch(() => {});
  }
}

try {
  const ref = reference();
  const [display] = await Promise.all([xvfb(), preview()]);
  say("setup", `dist/ at ${base}, Xvfb ${display}, ${secs(Date.now() - t0)}`);
  const results = await Promise.allSettled(engines.map((e) => lane(e, display, ref)));
  if (record) {
    const r = results[0];
    if (r?.status !== "fulfilled") throw new Error("the Chromium lane failed: nothing recorded");
    writeFileSync(FIXTURE, JSON.stringify({
      made: "node scripts/lanes.mjs --record (Chromium through Playwright, against dist/)",
      evolution: EVOLUTION, bits: r.value.bits, link: r.value.link,
    }, null, 1) + "\n");
    say("record", `wrote ${FIXTURE}`);
  }
  const failed = results.filter((r) => r.status === "rejected").length;
  console.log(`[lanes] ${engines.join(" + ")} in ${secs(Date.now() - t0)}`);
  console.log(`lanes: ${String(results.length - failed)} passed, ${String(failed)} failed`);
  process.exitCode = failed ? 1 : 0;
} catch (e) {
  console.error(`[lanes] FAILED: ${e instanceof Error ? e.message : String(e)}`);
  process.exitCode = 1;
} finally {
  stopChildren();
}
