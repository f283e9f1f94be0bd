// Run a pysim function inside Pyodide under Node and print its JSON result:
//   node scripts/pyodide_run.mjs tools.crosscheck.run      (used by tests/python/test_pyodide.py)
//   node scripts/pyodide_run.mjs tools.crosscheck.bench    (the engine's speed in Pyodide)
// Pyodide's core and the numpy wheel come from public/pyodide/ (made by `npm run setup`);
// pysim's sources are copied from pysim/ into Pyodide's file system. Nothing is fetched.
import { readdirSync, readFileSync, existsSync, statSync } from "node:fs";
import { join, dirname, relative } from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..");
// The core from node_modules (public/ sits under this package's "type": "module", where
// Node would read pyodide.asm.js as an ES module); numpy's wheel from public/pyodide/.
const INDEX = join(ROOT, "node_modules", "pyodide") + "/";
const WHEELS = join(ROOT, "public", "pyodide");
const [target = "tools.crosscheck.run", argsJson = "{}"] = process.argv.slice(2);

const wheel = existsSync(WHEELS) && readdirSync(WHEELS).find((f) => /^numpy-.*\.whl$/.test(f));
if (!existsSync(join(INDEX, "pyodide.asm.wasm")) || !wheel) {
  console.error("pyodide_run: Pyodide or its numpy wheel is missing; run `npm run setup` first");
  process.exit(2);
}
/** @type {unknown} */
const pyodideModule = await import(join(ROOT, "node_modules", "pyodide", "pyodide.mjs"));
const { loadPyodide } = /** @type {typeof import("pyodide")} */ (pyodideModule);
const py = await loadPyodide({ indexURL: INDEX, stdout: () => {}, stderr: (/** @type {string} */ s) => { console.error(s); } });
await py.loadPackage(join(WHEELS, wheel), { messageCallback: () => {} });

const site = "/lib/python3.12/site-packages/pysim";
/** Copy pysim's .py files below dir into Pyodide's file system. @param {string} dir */
function copyTree(dir) {
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (name === "__pycache__" || name.startsWith(".")) continue;
    const dest = join(site, relative(join(ROOT, "pysim"), p));
    if (statSync(p).isDirectory()) { py.FS.mkdirTree(dest); copyTree(p); }
    else if (name.endsWith(".py")) py.FS.writeFile(dest, readFileSync(p));
  }
}
py.FS.mkdirTree(site);
copyTree(join(ROOT, "pysim"));

// "tools.crosscheck.run": module pysim.tools.crosscheck, function run
const dot = target.lastIndexOf(".");
const [mod, fn] = [target.slice(0, dot), target.slice(dot + 1)];
// pyimport's modules are `any` in Pyodide's types: the parts used here, typed by the caller
/** @param {string} name @returns {unknown} */
const pyimport = (name) => py.pyimport(name);
/** @typedef {{ callKwargs(kwargs: unknown): unknown }} PyFunction */
const json = /** @type {{ dumps(value: unknown): string }} */ (pyimport("json"));
const module = /** @type {Record<string, PyFunction | undefined>} */ (pyimport(`pysim.${mod}`));
const func = module[fn];
if (!func) throw new TypeError(`pysim.${mod} has no function ${fn}`);
const result = func.callKwargs(JSON.parse(argsJson));
process.stdout.write(json.dumps(result) + "\n");
