#!/usr/bin/env node
// The project's commands, as steps that each check whether their output already exists:
//   node scripts/setup.mjs start   install what is missing, build, serve on localhost
//                                  (--lan: on this machine's network, with a QR code)
//   node scripts/setup.mjs test    install what is missing, lint, pytest, build, Playwright,
//                                  the Firefox and WebKit lanes
//   node scripts/setup.mjs lint    ruff (lint + format check) and mypy over the Python,
//                                  ESLint and madge (no import cycle) over the web
//   node scripts/setup.mjs build   install what is missing, type-check and build dist/
//   node scripts/setup.mjs assets  npm packages + Pyodide core + numpy wheel + pysim.zip
// Plain Node with no dependencies, because it runs before node_modules exists.
import { existsSync } from "node:fs";
import { join } from "node:path";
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

/** Lint and type checks, before any test. Python: ruff (lint, format) and mypy over
 *  pysim/ (settings in pyproject.toml). The web: ESLint over web/ and tests/
 *  (eslint.config.js) and madge, which fails on any import cycle in web/src. */
function lint() {
  const bin = (/** @type {string} */ name) => join(ROOT, ".venv", "bin", name);
  /** @type {[string, string, string[]][]} */
  const steps = [
    ["ruff check", bin("ruff"), ["check", "pysim", "scripts", "tests"]],
    ["ruff format --check", bin("ruff"), ["format", "--check", "pysim", "scripts", "tests"]],
    ["mypy", bin("mypy"), []],
    ["eslint", npx, ["eslint", "."]],
    ["madge --circular", npx, ["madge", "--circular", "--extensions", "ts", "web/src"]],
  ];
  for (const [what, cmd, args] of steps) {
    log("lint", what);
    const status = run(cmd, args);
    if (status !== 0) throw new Error(`${what} failed (exit ${status})`);
  }
}

function chromium() {
  if (existsSync("/usr/bin/chromium")) { log("chromium", "/usr/bin/chromium present"); return; }
  log("chromium", "installing Debian's chromium (apt-get)");
  mustRun("apt-get", ["update"]);
  mustRun("apt-get", ["install", "-y", "--no-install-recommends", "chromium"], {
    env: { ...process.env, DEBIAN_FRONTEND: "noninteractive" },
  });
}

/** The Firefox and WebKit lanes' browsers and display (Debian's packages), installed like
 *  chromium where missing; then the lanes against dist/ (scripts/lanes.mjs). */
function lanes() {
  /** @type {[string, string][]} */
  const needs = [["/usr/bin/firefox-esr", "firefox-esr"], ["/usr/bin/WebKitWebDriver", "webkit2gtk-driver"], ["/usr/bin/Xvfb", "xvfb"]];
  const missing = needs.filter(([path]) => !existsSync(path)).map(([, pkg]) => pkg);
  if (missing.length) {
    log("lanes", `installing Debian's ${missing.join(", ")} (apt-get)`);
    mustRun("apt-get", ["update"]);
    mustRun("apt-get", ["install", "-y", "--no-install-recommends", ...missing], {
      env: { ...process.env, DEBIAN_FRONTEND: "noninteractive" },
    });
  }
  log("lanes", "Firefox ESR and WebKit smoke lanes against the production build");
  const status = run(process.execPath, [join(ROOT, "scripts", "lanes.mjs")]);
  if (status !== 0) throw new Error(`the Firefox/WebKit lanes failed (exit ${status})`);
}

function build() {
  log("build", "type-check (tsc) and vite build -> dist/");
  mustRun(npm, ["run", "--silent", "typecheck"]);
  mustRun(npx, ["vite", "build", "--logLevel", "warn"]);
}

function pytest() {
  log("pytest", "tests/python");
  const status = run(join(ROOT, ".venv", "bin", "python"), ["-m", "pytest", "tests/python", "-q"]);
  // Exit 5 = no tests collected: a broken suite, never a pass.
  if (status === 5) throw new Error("pytest collected no tests in tests/python");
  if (status !== 0) throw new Error(`pytest failed (exit ${status})`);
}

function playwright() {
  log("playwright", "tests/e2e against the production build");
  const status = run(npx, ["playwright", "test"]);
  if (status !== 0) throw new Error(`Playwright failed (exit ${status})`);
}

/** @type {Record<string, () => void | Promise<void>>} */
const commands = {
  assets,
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
    await assets();
    venv();
    lint();
    chromium();
    pytest();
    build();
    playwright();
    lanes();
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
