// Staged start-up of Python in the worker: Pyodide core, numpy, then pysim.
// Every asset comes from our own origin (public/ in the build): no CDN, ever.
import type { PyodideInterface } from "pyodide";
import type { PyProxy } from "pyodide/ffi";
import type { LoadStage } from "../protocol";

export type Report = (stage: LoadStage, progress: number, text: string) => void;

/** Where the build serves the Python assets (see scripts/lib/assets.mjs). */
function assetURL(path: string): string {
  return new URL(import.meta.env.BASE_URL + path, self.location.origin).href;
}

export interface Python {
  py: PyodideInterface;
  api: PyProxy; // the pysim.api module
  version: string;
}

// pysim is unpacked here and put first on sys.path.
const PYSIM_DIR = "/home/pyodide/app";

export async function boot(report: Report): Promise<Python> {
  report("python", 0, "loading Python…");
  const indexURL = assetURL("pyodide/");
  // Imported at run time from our origin, not bundled: pyodide.mjs locates its
  // .wasm and stdlib relative to indexURL.
  const mod = (await import(/* @vite-ignore */ indexURL + "pyodide.mjs")) as typeof import("pyodide");
  const py = await mod.loadPyodide({
    indexURL,
    lockFileURL: indexURL + "pyodide-lock.json",
    stdout: (line) => console.log(`[python] ${line}`),
    stderr: (line) => console.warn(`[python] ${line}`),
  });
  report("python", 1, "Python ready");

  report("numpy", 0, "loading numpy…");
  // The wheel sits next to pyodide-lock.json, which names it and its sha256;
  // loadPackage checks the hash before installing.
  await py.loadPackage("numpy", { messageCallback: () => {}, errorCallback: (m) => console.warn(m) });
  report("numpy", 1, "numpy ready");

  report("engine", 0, "loading engine…");
  const res = await fetch(assetURL("pysim.zip"));
  if (!res.ok) throw new Error(`could not fetch pysim.zip: HTTP ${res.status}`);
  const zip = await res.arrayBuffer();
  report("engine", 0.5, "unpacking engine…");
  py.FS.mkdirTree(PYSIM_DIR);
  py.unpackArchive(zip, "zip", { extractDir: PYSIM_DIR });
  const sys = py.pyimport("sys");
  sys.path.insert(0, PYSIM_DIR);
  sys.destroy();
  const api = py.pyimport("pysim.api");
  const version = String(api.VERSION ?? "unknown");
  report("engine", 1, "engine ready");
  return { py, api, version };
}
