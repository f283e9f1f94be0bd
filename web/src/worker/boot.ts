// Staged start-up of Python in the worker: Pyodide core, numpy, then pysim.
// Every asset comes from our own origin (public/ in the build): no CDN, ever.
import type { PyodideInterface } from "pyodide";
import type { PyProxy } from "pyodide/ffi";
import { appURL } from "../base";
import type { LoadStage, PythonStart } from "../protocol";
import { pysimTableMismatches } from "./functions";
import { dropSnapshot, readSnapshot, reseedRandom, snapshotKey, snapshotProblem } from "./snapshot";

export type Report = (stage: LoadStage, progress: number, text: string) => void;

/** Where the build serves the Python assets (see scripts/lib/assets.mjs): next to the
 * page, wherever the page is (../base.ts). */
const assetURL = appURL;

/** The parts of the pysim.api module the worker uses (see ./functions.ts). */
export interface PysimApi {
  /** name, argument as JSON text -> '{"ok": result}' or '{"error": {type, field, allowed, got, message}}' */
  call(name: string, arg: string): string;
  /** the same for the "arrays" transport: a dict holding numpy arrays */
  call_arrays(name: string, arg: string): PyProxy;
  /** pysim.api.FUNCTIONS as JSON text: name -> transport, resendable, interruptible, keys */
  table_json(): string;
}

export interface Python {
  py: PyodideInterface;
  api: PysimApi;
  version: string;
  start: PythonStart;
}

// pysim is unpacked here and put first on sys.path.
const PYSIM_DIR = "/home/pyodide/app";

/** Pyodide's module, imported at run time from our origin, not bundled: pyodide.mjs
 * locates its .wasm and stdlib relative to indexURL. */
export async function importPyodide(): Promise<{ mod: typeof import("pyodide"); indexURL: string }> {
  const indexURL = assetURL("pyodide/");
  const mod = (await import(/* @vite-ignore */ indexURL + "pyodide.mjs")) as typeof import("pyodide");
  return { mod, indexURL };
}

/** loadPyodide's options: the same for a start from scratch, for making the snapshot
 * (./snapshot-maker.ts) and for restoring it (a snapshot holds what they set up). */
export function pyodideOptions(indexURL: string): Parameters<typeof import("pyodide").loadPyodide>[0] {
  return {
    indexURL,
    lockFileURL: indexURL + "pyodide-lock.json",
    stdout: (line) => console.log(`[python] ${line}`),
    stderr: (line) => console.warn(`[python] ${line}`),
  };
}

/**
 * Start Python: from this browser's snapshot when `useSnapshot` and one is stored (its
 * python stage 0.5 s instead of 2.1 s on the 2-core machine), else from scratch. A snapshot that fails to restore is
 * deleted and Python starts from scratch, saying why in `start.note`.
 */
async function startPython(useSnapshot: boolean): Promise<{ py: PyodideInterface; start: PythonStart }> {
  const { mod, indexURL } = await importPyodide();
  const key = snapshotKey(indexURL, mod.version);
  const snapshot = useSnapshot ? await readSnapshot(key).catch(() => null) : null;
  let problem = snapshot && snapshotProblem(snapshot);
  if (snapshot && !problem) {
    try {
      const py = await mod.loadPyodide({ ...pyodideOptions(indexURL), _loadSnapshot: snapshot });
      reseedRandom(py);
      return { py, start: { from: "snapshot" } };
    } catch (e) {
      problem = e instanceof Error ? e.message : String(e);
    }
  }
  const note = problem ? `the stored Python snapshot did not restore (${problem}); it was deleted` : null;
  if (note) {
    console.warn(note);
    await dropSnapshot(key);
  }
  return { py: await mod.loadPyodide(pyodideOptions(indexURL)), start: { from: "scratch", note } };
}

export async function boot(report: Report, { useSnapshot = true } = {}): Promise<Python> {
  report("python", 0, "loading Python…");
  // Fetched while Pyodide boots (the network is idle then; Python's start is CPU).
  const zip = fetch(assetURL("pysim.zip")).then(async (res) => {
    if (!res.ok) throw new Error(`could not fetch pysim.zip: HTTP ${res.status}`);
    return res.arrayBuffer();
  });
  zip.catch(() => {}); // awaited below; not an unhandled rejection meanwhile
  const { py, start } = await startPython(useSnapshot);
  report("python", 1, "Python ready"); // how it started: the "ready" stage (worker.ts)

  report("numpy", 0, "loading numpy…");
  // The wheel sits next to pyodide-lock.json, which names it and its sha256;
  // loadPackage checks the hash before installing.
  await py.loadPackage("numpy", { messageCallback: () => {}, errorCallback: (m) => console.warn(m) });
  report("numpy", 1, "numpy ready");

  report("engine", 0, "loading engine…");
  const archive = await zip;
  report("engine", 0.5, "unpacking engine…");
  py.FS.mkdirTree(PYSIM_DIR);
  py.unpackArchive(archive, "zip", { extractDir: PYSIM_DIR });
  const sys = py.pyimport("sys") as PyProxy & { path: { insert(i: number, p: string): void } };
  sys.path.insert(0, PYSIM_DIR);
  sys.destroy();
  const api = py.pyimport("pysim.api") as PyProxy & PysimApi;
  const problems = pysimTableMismatches(api.table_json());
  if (problems.length) throw new Error(`pysim.api.FUNCTIONS and the worker's table differ: ${problems.join("; ")}`);
  const pysim = py.pyimport("pysim") as PyProxy & { __version__?: string };
  const version = pysim.__version__ ?? "unknown";
  pysim.destroy();
  report("engine", 1, "engine ready");
  return { py, api, version, start };
}
