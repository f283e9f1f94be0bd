#!/usr/bin/env node
// The project's commands, as steps that each check whether their output already exists:
//   node scripts/setup.mjs start   install what is missing, build, serve on localhost
//                                  (--lan: on this machine's network, with a QR code)
//   node scripts/setup.mjs test    install what is missing, lint, pytest, build, Playwright,
//                                  the Firefox and WebKit lanes; the installs at once, then
//                                  lint, pytest, tsc and the build at once, then Playwright
//                                  and the lanes; ends with a table of each stage's seconds
//                                  (docs/testing.md)
//   node scripts/setup.mjs lint    ruff (lint + format check) and mypy over the Python,
//                                  ESLint and madge (no import cycle) over the web
//   node scripts/setup.mjs build   install what is missing, type-check and build dist/
//   node scripts/setup.mjs assets  npm packages + Pyodide core + numpy wheel + pysim.zip
//   node scripts/setup.mjs venv | browsers   the Python venv; Debian's chromium, firefox-esr, WebKit, Xvfb
// Plain Node with no dependencies, because it runs before node_modules exists.
import { existsSync } from "node:fs";
import { availableParallelism } from "node:os";
import { join } from "node:path";
import { parallel, runHeld, stage, stageTable } from "./lib/stages.mjs";
import { ROOT, log, mustRun, run, sha256, sha256File, stampMatches, writeStamp } from "./lib/util.mjs";

const isWin = process.platform === "win32";
const npm = isWin ? "npm.cmd" : "npm";
const npx = isWin ? "npx.cmd" : "npx";

function npmPackages() {
  const lockHash = sha256File(join(ROOT, "package-lock.json"));
  const stamp = join(ROOT, "node_modules", ".fish-swim-lock.sha256");
  if (stampMatches(stamp, lockHash)) { log("npm", "node_modules matches package-lock.json"); return; }
  log("npm", "node_modules missing or stale: npm ci");
  mustRun(npm, ["ci", "--no-audit", "--no-fund"]);
  writeStamp(stamp, lockHash);
}

async function assets() {
  npmPackages();
  // Imported only now: assets.mjs pulls in fflate from node_modules.
  const a = await import("./lib/assets.mjs");
  a.copyPyodideCore();
  await a.provideNumpyWheel();
  await a.packPysim();
}

function venv() {
  const req = join(ROOT, "requirements-dev.txt");
  const py = join(ROOT, ".venv", "bin", "python");
  const stamp = join(ROOT, ".venv", ".fish-swim-req.sha256");
  // requirements-dev.txt pulls in constraints-figures.txt and constraints-sweep.txt (-r), and
  // pyproject.toml defines the editable pysim package: a change to any of them reinstalls
  const reqHash = sha256(["requirements-dev.txt", "constraints-figures.txt", "constraints-sweep.txt", "pyproject.toml"]
    .map((f) => sha256File(join(ROOT, f))).join(""));
  if (existsSync(py) && stampMatches(stamp, reqHash)) { log("venv", ".venv matches requirements-dev.txt (with the figures and sweep pins)"); return; }
  if (!existsSync(py)) {
    log("venv", "creating .venv");
    mustRun("python3", ["-m", "venv", join(ROOT, ".venv")]);
  }
  log("venv", "installing requirements-dev.txt (exact pins)");
  const pip = ["-m", "pip", "install", "--disable-pip-version-check", "-q"];
  mustRun(py, [...pip, "-r", req]);
  // pysim itself, editable: tests and scripts import it without sys.path edits. No build
  // isolation: the build uses the setuptools pinned in requirements-dev.txt, nothing else.
  log("venv", "installing pysim editable (pip install -e .)");
  mustRun(py, [...pip, "--no-deps", "--no-build-isolation", "-e", ROOT]);
  writeStamp(stamp, reqHash);
}

/** @returns {[string, string, string[]][]} each lint step: its name, command and arguments */
function lintSteps() {
  const bin = (/** @type {string} */ name) => join(ROOT, ".venv", "bin", name);
  return [
    ["ruff check", bin("ruff"), ["check", "pysim", "scripts", "tests"]],
    ["ruff format --check", bin("ruff"), ["format", "--check", "pysim", "scripts", "tests"]],
    ["mypy", bin("mypy"), []],
    ["eslint", npx, ["eslint", "."]],
    ["madge --circular", npx, ["madge", "--circular", "--extensions", "ts", "web/src"]],
  ];
}

/** Lint and type checks, before any test. Python: ruff (lint, format) and mypy over
 *  pysim/ (settings in pyproject.toml). The web: ESLint over web/ and tests/
 *  (eslint.config.js) and madge, which fails on any import cycle in web/src. */
function lint() {
  for (const [what, cmd, args] of lintSteps()) {
    log("lint", what);
    const status = run(cmd, args);
    if (status !== 0) throw new Error(`${what} failed (exit ${status})`);
  }
}

/** The browsers, from Debian's packages, where missing: chromium for Playwright, and for the
 *  Firefox and WebKit lanes firefox-esr, webkit2gtk-driver (WebKitWebDriver + MiniBrowser)
 *  and Xvfb. One apt-get for all (two at once would fight over dpkg's lock). */
function browsers() {
  /** @type {[string, string][]} */
  const needs = [["/usr/bin/chromium", "chromium"], ["/usr/bin/firefox-esr", "firefox-esr"],
    ["/usr/bin/WebKitWebDriver", "webkit2gtk-driver"], ["/usr/bin/Xvfb", "xvfb"]];
  const missing = needs.filter(([path]) => !existsSync(path)).map(([, pkg]) => pkg);
  if (!missing.length) { log("browsers", "chromium, firefox-esr, WebKitWebDriver and Xvfb present"); return; }
  log("browsers", `installing Debian's ${missing.join(", ")} (apt-get)`);
  mustRun("apt-get", ["update"]);
  mustRun("apt-get", ["install", "-y", "--no-install-recommends", ...missing], {
    env: { ...process.env, DEBIAN_FRONTEND: "noninteractive" },
  });
}

/** The Firefox ESR and WebKit smoke lanes against dist/ (scripts/lanes.mjs). */
function lanes() {
  log("lanes", "Firefox ESR and WebKit smoke lanes against the production build");
  const status = run(process.execPath, [join(ROOT, "scripts", "lanes.mjs")]);
  if (status !== 0) throw new Error(`the Firefox/WebKit lanes failed (exit ${status})`);
}

function build() {
  log("build", "type-check (tsc) and vite build -> dist/");
  mustRun(npm, ["run", "--silent", "typecheck"]);
  mustRun(npx, ["vite", "build", "--logLevel", "warn"]);
}

/** Where `name` stands in `order` (the end if it is not there). @param {string[]} order @param {string} name */
const rank = (order, name) => (order.includes(name) ? order.indexOf(name) : order.length);

/** The type checks `npm run typecheck` runs, one tsc each (run at once by `test`). */
const TSCONFIGS = ["tsconfig.json", "web/src/worker/tsconfig.json", "tsconfig.node.json", "tsconfig.scripts.json"];

// -p no:cacheprovider: no .pytest_cache written while other checks read the tree.
// -n: pytest-xdist, one process per core (at most 4: ~400 tests, a few seconds each at
// most): alone it took 220 s of one core on the 2-core machine, the checks' critical path;
// with -n 2, 105 s. Each test's result does not depend on the process it ran in.
const pytestArgs = ["-m", "pytest", "tests/python", "-q", "-p", "no:cacheprovider", "-n", String(Math.min(4, availableParallelism()))];

/** The checks that need the installs but not each other, at once: lint, pytest, the type
 * checks and the production build. Each is one process (but pytest's workers and vite's
 * build), so they run cores + 1 at a time (one may be waiting on the disk), the longest
 * (pytest) first. */
async function checks() {
  /** @type {Map<string, () => Promise<void>>} */
  const tasks = new Map([
    ["pytest", () => runHeld("pytest", join(ROOT, ".venv", "bin", "python"), pytestArgs).catch((/** @type {unknown} */ e) => {
      // Exit 5 = no tests collected: a broken suite, never a pass.
      if (e instanceof Error && e.message.includes("(exit 5)")) throw new Error("pytest collected no tests in tests/python");
      throw e;
    })],
    ["vite build", () => runHeld("vite build", npx, ["vite", "build", "--logLevel", "warn"])],
    ...lintSteps().map(([what, cmd, args]) => /** @type {[string, () => Promise<void>]} */ ([what, () => runHeld(what, cmd, args)])),
    ...TSCONFIGS.map((p) => /** @type {[string, () => Promise<void>]} */ ([`tsc -p ${p}`, () => runHeld(`tsc -p ${p}`, npx, ["tsc", "-p", p])])),
  ]);
  // the longest first (as measured on the 2-core machine), so the short ones fill the end
  const order = ["pytest", "eslint", "vite build", "tsc -p tsconfig.json", "mypy", "tsc -p tsconfig.node.json",
    "tsc -p web/src/worker/tsconfig.json", "tsc -p tsconfig.scripts.json", "madge --circular", "ruff check", "ruff format --check"];
  const sorted = [...tasks].sort(([a], [b]) => rank(order, a) - rank(order, b));
  await parallel("checks", availableParallelism() + 1, sorted);
}

function playwright() {
  log("playwright", "tests/e2e against the production build");
  const status = run(npx, ["playwright", "test"]);
  if (status !== 0) throw new Error(`Playwright failed (exit ${status})`);
}

/** The installs, at once: each is mostly download and unpacking (npm, pip and apt wait on
 * the network and the disk more than on the cores), and none needs another's output.
 * Each is this script's own command in a child process. */
async function installs() {
  const self = (/** @type {string} */ command) => () => runHeld(command, process.execPath, [join(ROOT, "scripts", "setup.mjs"), command]);
  await parallel("installs", 3, [
    ["venv (pip)", self("venv")],
    ["assets (npm ci, Pyodide, pysim.zip)", self("assets")],
    ["browsers (apt)", self("browsers")],
  ]);
}

/** @type {Record<string, () => void | Promise<void>>} */
const commands = {
  assets,
  venv,
  browsers,
  lint() { venv(); lint(); },
  async build() { await assets(); build(); },
  async start() {
    await assets();
    build();
    const port = process.env.PORT || "4173";
    // npm start -- --lan: a classroom's own network (scripts/lib/lan.mjs)
    if (process.argv.includes("--lan")) { await (await import("./lib/lan.mjs")).startLan({ root: join(ROOT, "dist"), port: Number(port) }); return; }
    log("serve", `serving dist/ at http://127.0.0.1:${port}/ (Ctrl-C to stop)`);
    mustRun(npx, ["vite", "preview", "--port", port, "--strictPort", "--host", "127.0.0.1"]);
  },
  async test() {
    const t0 = Date.now();
    try {
      await installs();
      await checks();
      await stage("playwright", playwright);
      await stage("lanes (Firefox, WebKit)", lanes);
    } finally {
      console.log(stageTable());
    }
    log("test", `all green in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
  },
};

const name = process.argv[2] ?? "assets";
const cmd = commands[name];
if (!cmd) {
  console.error(`usage: node scripts/setup.mjs ${Object.keys(commands).join("|")}`);
  process.exit(2);
}
try {
  await cmd();
} catch (e) {
  console.error(`\n[setup:${name}] FAILED: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
}
