// Calling pysim.api from the worker, through the one table (./functions.ts): the argument
// goes in as JSON text, the reply comes back as JSON text, or for the "arrays" transport
// as a dict converted with toJs (1-D numpy arrays arrive as typed arrays). Every result
// is checked against its schema before it is used. No Python source here.
import type { CodeProblem, FieldProblem } from "../protocol";
import type { Python } from "./boot";
import { FUNCTIONS, PysimFieldError, unwrapReply, type FunctionName, type PysimArgs, type Result } from "./functions";

export interface ErrorInfo {
  message: string;
  pythonType: string | null;
  traceback: string | null;
  field: FieldProblem | null;
  /** the student's code failed (the Python cell): its line and kind */
  code?: CodeProblem;
}

/** Call pysim.api function `name` with `arg`; its checked result, or a thrown error. */
export function callPysim<N extends FunctionName>(python: Python, name: N, arg: PysimArgs<N>): Result<N> {
  const text = JSON.stringify(arg);
  if (FUNCTIONS[name].transport === "json") return unwrapReply(name, JSON.parse(python.api.call(name, text)));
  const out = python.api.call_arrays(name, text);
  try {
    // dict -> plain object (not Map), so results structured-clone cleanly; None -> null
    return unwrapReply(name, nulls(out.toJs({ dict_converter: Object.fromEntries, create_pyproxies: false })));
  } finally {
    out.destroy();
  }
}

/** toJs's output with Python's None as null, as the JSON transport has it (toJs makes it
 * undefined): a result holding both arrays and JSON (genome_view's analysis) keeps its nulls. */
function nulls(x: unknown): unknown {
  if (x === undefined) return null;
  if (Array.isArray(x)) return x.map(nulls);
  if (typeof x !== "object" || x === null || ArrayBuffer.isView(x)) return x;
  return Object.fromEntries(Object.entries(x).map(([k, v]) => [k, nulls(v)]));
}

/**
 * What the page is told of an error. A FieldError (bad input) keeps its fields and no
 * traceback; another Python exception (a bug) becomes its last line ("KeyError: 'x'")
 * plus the full traceback; anything else keeps its JS message.
 */
export function describeError(python: Python | null, e: unknown): ErrorInfo {
  if (e instanceof PysimFieldError) {
    return {
      message: e.message, pythonType: e.pythonType, traceback: null, field: e.problem, ...(e.code ? { code: e.code } : {}),
    };
  }
  if (python && e instanceof python.py.ffi.PythonError) {
    const tb = e.message.trimEnd();
    const lines = tb.split("\n");
    // The exception text starts at the last line beginning with its type name
    // (earlier ones may belong to chained exceptions).
    const start = lines.findLastIndex((l) => l === e.type || l.startsWith(e.type + ":"));
    const message = start >= 0 ? lines.slice(start).join("\n") : (lines.at(-1) ?? tb);
    return { message, pythonType: e.type, traceback: tb, field: null };
  }
  const message = e instanceof Error ? e.message : String(e);
  return { message, pythonType: null, traceback: e instanceof Error ? (e.stack ?? null) : null, field: null };
}

/** The ArrayBuffers of a result (its typed arrays, and those of the objects it holds:
 * genome_view's trajectory), to transfer instead of copy. */
export function transferables(value: unknown): Transferable[] {
  const out = new Set<ArrayBuffer>(); // a buffer listed twice would make postMessage throw
  const visit = (x: unknown, depth: number): void => {
    if (typeof x !== "object" || x === null || Array.isArray(x) || depth > 2) return;
    for (const v of Object.values(x)) {
      if (ArrayBuffer.isView(v)) {
        if (v.buffer instanceof ArrayBuffer) out.add(v.buffer);
      } else {
        visit(v, depth + 1);
      }
    }
  };
  visit(value, 0);
  return [...out];
}

