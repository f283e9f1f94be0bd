// Calling pysim.api from the worker: plain JS data in (converted with toPy), plain
// JS data out (toJs; 1-D numpy arrays arrive as typed arrays). No Python source here.
import type { PyProxy } from "pyodide/ffi";
import type { Python } from "./boot";

export interface ErrorInfo {
  message: string;
  pythonType: string | null;
  traceback: string | null;
}

/** Call pysim.api.<fn>(arg) and return its result as plain JS data. */
export function callApi(python: Python, fn: string, arg?: unknown): unknown {
  const { py, api } = python;
  const f = api[fn] as (PyProxy & ((...a: unknown[]) => unknown)) | undefined;
  if (f === undefined) throw new Error(`pysim.api has no function ${fn}`);
  const pyArg = arg === undefined ? undefined : (py.toPy(arg) as unknown);
  try {
    const out = pyArg === undefined ? f() : f(pyArg);
    return toPlain(python, out);
  } finally {
    if (pyArg instanceof py.ffi.PyProxy) pyArg.destroy();
    f.destroy();
  }
}

function toPlain(python: Python, value: unknown): unknown {
  const { py } = python;
  if (!(value instanceof py.ffi.PyProxy)) return value;
  try {
    // dict -> plain object (not Map), so results structured-clone cleanly.
    return value.toJs({ dict_converter: Object.fromEntries, create_pyproxies: false });
  } finally {
    value.destroy();
  }
}

/**
 * A Python exception becomes its last line ("ValueError: steps must be in …") plus
 * the full traceback; anything else keeps its JS message.
 */
export function describeError(python: Python | null, e: unknown): ErrorInfo {
  if (python && e instanceof python.py.ffi.PythonError) {
    const tb = e.message.trimEnd();
    const lines = tb.split("\n");
    // The exception text starts at the last line beginning with its type name
    // (earlier ones may belong to chained exceptions).
    const start = lines.findLastIndex((l) => l === e.type || l.startsWith(e.type + ":"));
    const message = start >= 0 ? lines.slice(start).join("\n") : (lines.at(-1) ?? tb);
    return { message, pythonType: e.type, traceback: tb };
  }
  const message = e instanceof Error ? e.message : String(e);
  return { message, pythonType: null, traceback: e instanceof Error ? (e.stack ?? null) : null };
}
