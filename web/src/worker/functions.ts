// The one table of pysim.api functions the page may call, the TypeScript twin of
// pysim.api.FUNCTIONS (the worker compares the two when it starts; a unit test compares
// them against CPython): per name its transport, the schema of its argument and of its
// result, whether the page may re-send it to a new worker after a crash (it asks nothing
// of the dead worker's memory) and whether Stop may interrupt it (student code). The
// schemas are the only source of the types (`Args`, `Result`). Beside it, VERBS: the
// worker's own requests, answered without pysim.api. Arguments go in as JSON text;
// results come back as JSON text ("json") or, for trajectories, as a dict whose numpy
// arrays become typed arrays ("arrays").
import * as v from "valibot";
import type { CodeProblem, FieldProblem } from "../protocol";
import * as s from "./schemas";

export { wire, type Wire } from "./schemas";

type Transport = "json" | "arrays";
interface Row {
  transport: Transport;
  args: v.GenericSchema;
  result: v.GenericSchema;
  resendable: boolean;
  interruptible: boolean;
}

const json = { transport: "json", resendable: false, interruptible: false } as const;
const arrays = { transport: "arrays", resendable: false, interruptible: false } as const;
const resend = { resendable: true } as const;
const code = { interruptible: true } as const;

export const FUNCTIONS = {
  describe: { ...json, ...resend, args: s.args.describe, result: s.description },
  simulate: { ...arrays, ...resend, args: s.args.simulate, result: s.trajectory },
  evolution_start: { ...json, args: s.args.config, result: s.results.evolutionStart },
  evolution_step: { ...json, args: s.args.runRef, result: s.progressRecord },
  evolution_ask: { ...arrays, args: s.args.runRef, result: s.results.evolutionAsk },
  evaluate_genomes: { ...arrays, args: s.args.evaluateGenomes, result: s.results.evaluateGenomes },
  evolution_tell: { ...json, args: s.args.evolutionTell, result: s.progressRecord },
  evolution_best: { ...json, args: s.args.runRef, result: s.results.evolutionBest },
  evolution_stop: { ...json, args: s.args.runRef, result: s.results.evolutionStop },
  bench_iteration: { ...json, args: s.args.benchIteration, result: s.results.benchIteration },
  evolution_check: { ...json, ...resend, args: s.args.config, result: s.results.evolutionCheck },
  evolution_checkpoint: { ...json, args: s.args.runRef, result: s.runFile },
  file_check: { ...json, ...resend, args: s.args.file, result: s.fileSummary },
  evolution_restore: { ...json, args: s.args.file, result: s.results.evolutionRestore },
  genome_file: { ...json, ...resend, args: s.args.genomeFile, result: s.genomeFile },
  layouts_by_groups: { ...json, args: s.args.none, result: s.results.layoutsByGroups },
  genome_analyse: { ...json, ...resend, args: s.args.genome, result: s.genomeAnalysis },
  genome_view: { ...arrays, ...resend, args: s.args.genome, result: s.genomeView },
  export_statistics: { ...json, ...resend, args: s.args.exportStatistics, result: s.results.exportCsv },
  export_trajectory: { ...json, ...resend, args: s.args.exportTrajectory, result: s.results.exportCsv },
  race_score: { ...json, ...resend, args: s.args.race, result: s.raceScore },
  race_trajectory: { ...arrays, ...resend, args: s.args.race, result: s.trajectory },
  code_check: { ...json, ...code, args: s.args.codeCheck, result: s.codeCheck },
  code_drive: { ...arrays, ...code, args: s.args.codeDrive, result: s.codeDrive },
  code_bench: { ...json, ...code, args: s.args.codeBench, result: s.codeBench },
  version: { ...json, ...resend, args: v.null(), result: v.strictObject({ pysim: v.string(), protocol: v.string() }) },
} as const satisfies Record<string, Row>;

export type FunctionName = keyof typeof FUNCTIONS;
/** What the page passes to function N (typed arrays as Float64Array). */
export type Args<N extends FunctionName> = v.InferInput<(typeof FUNCTIONS)[N]["args"]>;
/** What pysim gets (the worker's parse of Args: typed arrays as Wire). */
export type PysimArgs<N extends FunctionName> = v.InferOutput<(typeof FUNCTIONS)[N]["args"]>;
export type Result<N extends FunctionName> = v.InferOutput<(typeof FUNCTIONS)[N]["result"]>;

export function isFunctionName(x: unknown): x is FunctionName {
  return typeof x === "string" && Object.hasOwn(FUNCTIONS, x);
}

// ---------------------------------------------------------------- the worker's own verbs

const sharedBuffer = v.custom<SharedArrayBuffer>(
  (x) => typeof SharedArrayBuffer !== "undefined" && x instanceof SharedArrayBuffer, "expected a SharedArrayBuffer");
const runState = v.strictObject({ state: v.picklist(["running", "paused", "stopped", "done"]) });

/** Requests the worker answers itself: pause and resume its running loop, the page pool's
 * size (> 1: the loop posts each population as an "evaluate" message and waits for
 * evolution_tell), its memory, and the buffer Stop writes into to interrupt Python. */
export const VERBS = {
  pause: { args: v.strictObject({ runId: v.string() }), result: runState },
  resume: { args: v.strictObject({ runId: v.string() }), result: runState },
  pool: { args: v.strictObject({ size: v.number() }), result: v.strictObject({ size: v.number() }) },
  memory: { args: v.null(), result: v.strictObject({ wasmHeapBytes: v.number() }) },
  interrupt: { args: v.strictObject({ buffer: sharedBuffer }), result: v.strictObject({ installed: v.literal(true) }) },
} as const satisfies Record<string, { args: v.GenericSchema; result: v.GenericSchema }>;

export type VerbName = keyof typeof VERBS;
export type VerbArgs<N extends VerbName> = v.InferOutput<(typeof VERBS)[N]["args"]>;
export type VerbResult<N extends VerbName> = v.InferOutput<(typeof VERBS)[N]["result"]>;

export function isVerbName(x: unknown): x is VerbName {
  return typeof x === "string" && Object.hasOwn(VERBS, x);
}

/** page -> worker: a pysim.api call or a verb; `run` (evolution_start only) starts the
 * running loop at once. The worker parses `args` with the row's schema. */
export const requestMessage = v.union([
  v.strictObject({
    id: v.number(), fn: v.custom<FunctionName>(isFunctionName, "a pysim.api function"), args: v.unknown(),
    run: v.exactOptional(v.boolean()),
  }),
  v.strictObject({ id: v.number(), verb: v.custom<VerbName>(isVerbName, "a worker verb"), args: v.unknown() }),
]);
export type RequestMessage = v.InferOutput<typeof requestMessage>;

// ---------------------------------------------------------------- checks at the boundary

/** pysim returned something the protocol does not allow: a bug on one side, named. */
export class ProtocolError extends Error {
  override name = "ProtocolError";
}

/** pysim refused an input: its FieldError, with the fields the page shows (and, for a
 * student's code that failed, pysim.usercode.UserCodeError's line and kind). */
export class PysimFieldError extends Error {
  constructor(readonly pythonType: string, readonly problem: FieldProblem, message: string, readonly code?: CodeProblem) {
    super(message);
    this.name = pythonType;
  }
}

/** The first of valibot's issues, as one line: "path: message (and n more)". */
function firstIssue(issues: [v.BaseIssue<unknown>, ...v.BaseIssue<unknown>[]]): { path: string; text: string } {
  const [first, ...rest] = issues;
  const path = v.getDotPath(first) ?? "";
  const more = rest.length ? ` (and ${rest.length} more)` : "";
  return { path, text: `${path ? `${path}: ` : ""}${first.message}${more}` };
}

/** The result of `name` checked against its schema; ProtocolError naming the field if not. */
export function checkResult<N extends FunctionName>(name: N, value: unknown): Result<N> {
  const r = v.safeParse(FUNCTIONS[name].result, value);
  if (r.success) return r.output;
  throw new ProtocolError(`pysim.api.${name} returned a result the protocol does not allow: ${firstIssue(r.issues).text}`);
}

/** The argument the page sent `name`, parsed by its schema (typed arrays become Wire); a
 * value of the wrong type is refused as a FieldError naming the field, as pysim would. */
export function parseArgs<N extends FunctionName>(name: N, value: unknown): PysimArgs<N> {
  const r = v.safeParse(FUNCTIONS[name].args, value);
  if (r.success) return r.output;
  const { path, text } = firstIssue(r.issues);
  const got = r.issues[0].received;
  throw new PysimFieldError("FieldError", { field: path || name, allowed: r.issues[0].expected, got },
    `${name}: ${text}`);
}

const reply = v.union([
  v.strictObject({ ok: v.unknown() }),
  v.strictObject({
    error: v.strictObject({
      // got: null when the value was missing (undefined through the arrays transport's toJs)
      type: v.string(), field: v.string(), allowed: v.string(), got: v.nullish(v.string()), message: v.string(),
      // a UserCodeError (the Python cell) adds where the student's code failed, and how
      line: v.exactOptional(v.nullable(v.pipe(v.number(), v.safeInteger()))),
      kind: v.exactOptional(v.picklist(["syntax", "runtime", "return"])),
      traceback: v.exactOptional(v.string()), stdout: v.exactOptional(v.string()), stderr: v.exactOptional(v.string()),
    }),
  }),
]);

/** pysim.api.call's reply ({ok} or {error}) -> the checked result, or PysimFieldError. */
export function unwrapReply<N extends FunctionName>(name: N, value: unknown): Result<N> {
  const r = v.safeParse(reply, value);
  if (!r.success) {
    throw new ProtocolError(`pysim.api.call("${name}") answered neither {ok} nor {error}: ${r.issues[0].message}`);
  }
  if ("error" in r.output) {
    const { type, field, allowed, got, message, line, kind, traceback, stdout, stderr } = r.output.error;
    const code = kind === undefined
      ? undefined : { line: line ?? null, kind, traceback: traceback ?? "", stdout: stdout ?? "", stderr: stderr ?? "" };
    throw new PysimFieldError(type, { field, allowed, got: got ?? null }, message, code);
  }
  return checkResult(name, r.output.ok);
}

/** pysim.api.table_json(): per name its flags and the keys of its argument and result
 * (empty: not an object of fixed keys). */
const pysimTable = v.record(v.string(), v.strictObject({
  transport: v.string(), resendable: v.boolean(), interruptible: v.boolean(), args: v.array(v.string()),
  result: v.array(v.string()),
}));
export type PysimTable = v.InferOutput<typeof pysimTable>;

/** An object schema's keys, sorted (a union's: every option's; [] for anything else). */
export function schemaKeys(schema: v.GenericSchema): string[] {
  const keys = new Set<string>();
  const visit = (x: unknown): void => {
    if (typeof x !== "object" || x === null) return;
    if ("entries" in x && typeof x.entries === "object" && x.entries !== null) {
      for (const k of Object.keys(x.entries)) keys.add(k);
    } else if ("options" in x && Array.isArray(x.options)) {
      for (const o of x.options) visit(o);
    } else if ("pipe" in x && Array.isArray(x.pipe)) {
      visit(x.pipe[0]);
    }
  };
  visit(schema);
  return [...keys].sort();
}

/** Differences between this table and pysim.api's (pysim.api.table_json()); [] if none. */
export function tableMismatches(python: PysimTable): string[] {
  const out: string[] = [];
  for (const [name, row] of Object.entries(FUNCTIONS)) {
    const py = python[name];
    if (!py) {
      out.push(`${name}: in the worker's table, not in pysim.api.FUNCTIONS`);
      continue;
    }
    for (const key of ["transport", "resendable", "interruptible"] as const) {
      if (py[key] !== row[key]) out.push(`${name}: ${key} ${String(row[key])} here, ${String(py[key])} in pysim`);
    }
    for (const key of ["args", "result"] as const) {
      const here = schemaKeys(row[key]).join(", ");
      const there = [...py[key]].sort().join(", ");
      // pysim lists no keys for a value that is not an object of fixed keys (a list, a dict by name)
      if (there && here !== there) out.push(`${name}: ${key} keys [${here}] here, [${there}] in pysim`);
    }
  }
  for (const name of Object.keys(python)) {
    if (!isFunctionName(name)) out.push(`${name}: in pysim.api.FUNCTIONS, not in the worker's table`);
  }
  return out;
}

/** tableMismatches of pysim.api.table_json()'s text (a table of another shape: one problem). */
export function pysimTableMismatches(text: string): string[] {
  const r = v.safeParse(pysimTable, JSON.parse(text));
  return r.success ? tableMismatches(r.output) : [`pysim.api.table_json(): ${firstIssue(r.issues).text}`];
}
