// The one table of pysim.api functions the worker may call, the TypeScript twin of
// pysim.api.FUNCTIONS (the worker compares the two when it starts): each function's
// transport, the type of its argument and the schema its result must pass. Arguments go
// in as JSON text; results come back as JSON text ("json") or, for trajectories, as a
// dict whose numpy arrays become typed arrays ("arrays").
import * as v from "valibot";
import type {
  CodeBenchRequest, CodeCheckRequest, CodeDriveRequest, CodeProblem, EvolutionConfig, FieldProblem, Json, RaceRequest,
  SimulateRequest,
} from "../protocol";
import * as s from "./schemas";

type Overrides = { [name: string]: number | string | boolean };
type RunRef = { runId: string };
/** A float64 array on its way into pysim: numbers, and the non-finite ones as "NaN",
 * "Infinity", "-Infinity" (JSON has no literal for them; Python's float() reads these). */
export type Wire = (number | string)[];
type GenomeRef = { groups: string[]; genome: number[]; params?: Overrides; fitness?: number | null };

export const FUNCTIONS = {
  describe: { transport: "json", result: s.description },
  simulate: { transport: "arrays", result: s.trajectory },
  evolution_start: { transport: "json", result: s.results.evolutionStart },
  evolution_step: { transport: "json", result: s.progressRecord },
  evolution_ask: { transport: "arrays", result: s.results.evolutionAsk },
  evaluate_genomes: { transport: "arrays", result: s.results.evaluateGenomes },
  evolution_tell: { transport: "json", result: s.progressRecord },
  evolution_best: { transport: "json", result: s.results.evolutionBest },
  evolution_stop: { transport: "json", result: s.results.evolutionStop },
  bench_iteration: { transport: "json", result: s.results.benchIteration },
  evolution_check: { transport: "json", result: s.results.evolutionCheck },
  evolution_checkpoint: { transport: "json", result: s.runFile },
  file_check: { transport: "json", result: s.fileSummary },
  evolution_restore: { transport: "json", result: s.results.evolutionRestore },
  genome_file: { transport: "json", result: s.genomeFile },
  layouts_by_groups: { transport: "json", result: s.results.layoutsByGroups },
  genome_analyse: { transport: "json", result: s.genomeAnalysis },
  export_statistics: { transport: "json", result: s.results.exportCsv },
  export_trajectory: { transport: "json", result: s.results.exportCsv },
  race_score: { transport: "json", result: s.raceScore },
  race_trajectory: { transport: "arrays", result: s.trajectory },
  code_check: { transport: "json", result: s.codeCheck },
  code_drive: { transport: "arrays", result: s.codeDrive },
  code_bench: { transport: "json", result: s.codeBench },
} as const satisfies Record<string, { transport: "json" | "arrays"; result: v.GenericSchema }>;

/** A float64 array -> Wire: exact (JSON writes each double in its shortest round-trip form). */
export function wire(a: Float64Array): Wire {
  return Array.from(a, (x) => (Number.isFinite(x) ? x : String(x)));
}

export type FunctionName = keyof typeof FUNCTIONS;

/** What each function takes (pysim checks every field and raises FieldError). */
export interface Args {
  describe: Overrides;
  simulate: SimulateRequest;
  evolution_start: EvolutionConfig;
  evolution_step: RunRef;
  evolution_ask: RunRef;
  // float64 arrays go in as lists (JSON text; non-finite numbers as strings, see call.ts)
  evaluate_genomes: ({ runId: string } | { config: EvolutionConfig }) & { genomes: Wire; population: number };
  evolution_tell: RunRef & { fitness: Wire; perGoal: Wire; flags: Wire };
  evolution_best: RunRef;
  evolution_stop: RunRef;
  bench_iteration: { population: number; steps: number; repeats: number };
  evolution_check: EvolutionConfig;
  evolution_checkpoint: RunRef;
  file_check: { file: Json };
  evolution_restore: { file: Json };
  genome_file: GenomeRef & { perGoal?: number[] | null; fitnessCode?: string };
  layouts_by_groups: null;
  genome_analyse: GenomeRef;
  export_statistics: { file: Json; bestPerGoal: (number[] | null)[] | null; source: string };
  export_trajectory: GenomeRef & { source: string };
  race_score: RaceRequest;
  race_trajectory: RaceRequest;
  code_check: CodeCheckRequest;
  code_drive: CodeDriveRequest;
  code_bench: CodeBenchRequest;
}

export type Result<N extends FunctionName> = v.InferOutput<(typeof FUNCTIONS)[N]["result"]>;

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

/** The result of `name` checked against its schema; ProtocolError naming the field if not. */
export function checkResult<N extends FunctionName>(name: N, value: unknown): Result<N> {
  const r = v.safeParse(FUNCTIONS[name].result, value);
  if (r.success) return r.output;
  const [first, ...rest] = r.issues;
  const path = v.getDotPath(first);
  const more = rest.length ? ` (and ${rest.length} more)` : "";
  throw new ProtocolError(
    `pysim.api.${name} returned a result the protocol does not allow: ${path ? `${path}: ` : ""}${first.message}${more}`);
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

/** Differences between this table and pysim.api.FUNCTIONS (name -> transport); [] if none. */
export function tableMismatches(python: Record<string, string>): string[] {
  const out: string[] = [];
  for (const [name, { transport }] of Object.entries(FUNCTIONS)) {
    if (!(name in python)) out.push(`${name}: in the worker's table, not in pysim.api.FUNCTIONS`);
    else if (python[name] !== transport) out.push(`${name}: transport ${transport} here, ${python[name]} in pysim`);
  }
  for (const name of Object.keys(python)) {
    if (!(name in FUNCTIONS)) out.push(`${name}: in pysim.api.FUNCTIONS, not in the worker's table`);
  }
  return out;
}
