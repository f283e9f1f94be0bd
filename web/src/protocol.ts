// The one message protocol between the page and the Python worker.
//
// Every request carries an id; the worker answers it with exactly one `result` or
// `error` carrying the same id. Unsolicited messages (`stage`, `progress`,
// `evolution`) report start-up and long runs. Names, units, ranges, defaults and the
// genome layout are NOT typed here: they come from pysim through `describe`, so there
// is one source of truth. Large arrays travel as transferred typed arrays.

// ---------------------------------------------------------------- plain data from pysim

/** JSON-able values as pysim returns them (after pyodide's toJs with plain objects). */
export type Json = null | boolean | number | string | Json[] | { [key: string]: Json };

/** One body of the chain (SPEC Table 1), in metres, front = towards the head. */
export interface BodyGeometry {
  length: number;
  height: [number, number]; // [front, back]
  width: [number, number]; // [front, back]
  /** distance from the body's front end to its centre of mass, along its axis */
  comFromFront: number;
  mass: number;
}

/** One named parameter (pysim.params.params_json) or drive setting (pysim.api's
 * drive_fields): default, unit, range and whether the value is the paper's or our choice. */
export interface ParamSpec {
  name: string;
  default: number;
  unit: string;
  lo: number;
  hi: number;
  source: "paper" | "choice";
  doc: string;
  integer: boolean;
  group: string;
}

/** One gene of a layout (pysim.genome.layout_json): bounds and start range, SI units. */
export type Gene = {
  name: string;
  kind: string;
  group: string;
  lo: number;
  hi: number;
  startLo: number;
  startHi: number;
  unit: string;
};

/** The gene layout of a mix of gene groups (pysim.genome.layout_json, keys in camelCase). */
export interface GenomeLayout {
  groups: string[];
  n: number;
  genes: Gene[];
  /** every gene group pysim knows, in its order ("network" first, always evolved) */
  allGroups: string[];
  /** experiment ("1", "2", "3") -> its gene groups (SPEC §10) */
  experiments: { [experiment: string]: string[] };
  /** the rest of layout_json (blocks, kinds, defaults, mutateFrom) */
  [more: string]: Json;
}

/** One body as pysim.model.describe_model lists it (m, kg). */
export interface ModelTableBody {
  name: string;
  length: number;
  heightFront: number;
  heightBack: number;
  widthFront: number;
  widthBack: number;
  mass: number;
  volume: number;
  [more: string]: Json;
}

/** pysim.model.describe_model's output, keys in camelCase (pysim/api/names.py): the parts
 * the notebook's tables read are typed, the rest is kept as pysim computed it. */
export interface ModelTable {
  bodies: ModelTableBody[];
  units: { [quantity: string]: string };
  totalMass: number;
  jointLimitDeg: number;
  springs: { frontBody: number[]; backBody: number[]; [more: string]: Json };
  [more: string]: Json;
}

/** The model as the scene needs it; everything else stays in `raw`. */
export interface ModelDescription {
  bodies: BodyGeometry[];
  nSprings: number;
  jointLimitDeg: number;
  /** goal positions [x, y] in m, index = goal (SPEC §9: ahead, left, behind, right) */
  goals: [number, number][];
  /** radius within which a goal counts as reached (m) */
  goalRadius: number;
  /** the start pose, x, y, θ per body (bodies × 3), as the engine sets it up */
  restPose: number[];
  /** the springs' attachment points in that pose, x0, y0, x1, y1 per spring (springs × 4) */
  restSpringEnds: number[];
  dt: number;
  steps: number;
  /** pysim's describe_model output, for the notebook's tables */
  raw: ModelTable;
}

/** Table 2's optimiser parameters (pysim.optim.params_json). */
export interface OptimiserTable {
  /** optimiser name ("hybrid", "pso", "ga") -> its parameters (numbers, nested per phase) */
  defaults: { [optimiser: string]: { [name: string]: Json } };
  /** parameter name -> where its value comes from */
  sources: { [name: string]: "paper" | "choice" };
}

/** pysim's describe(), checked once in the worker (worker/schemas.ts); cells read it typed. */
export interface Description {
  pysimVersion: string;
  model: ModelDescription;
  /** pysim.params.params_json(): every named parameter with default, unit, range, source */
  params: ParamSpec[];
  /** pysim.api.drive_fields(): the prescribed drives' settings, in the same shape as params */
  drives: ParamSpec[];
  /** pysim.api.config_fields(): the evolution configuration's range-checked fields
   * (population, iterations, seed; pysim.evolution.RunConfig), in the same shape */
  config: ParamSpec[];
  /** the network's shape: input names (in order), hidden count, output names */
  network: { inputs: string[]; hidden: number; outputs: string[]; inputsDoc: string };
  /** pysim.genome.layout_json() per experiment ("1", "2", "3") */
  genomeLayouts: { [experiment: string]: GenomeLayout };
  /** layout_json() of every mix of gene groups, keyed by the groups joined with "," in
   * pysim's order ("network", "network,springs", "network,attachments", ...) */
  genomeLayoutsByGroups: { [groups: string]: GenomeLayout };
  optimisers: OptimiserTable;
  /** pysim.params.solvers_json(): named sets of the time parameters (substeps, integrator) */
  solvers: SolverPreset[];
  /** the Python cell's entry points, starters and limits (pysim.usercode) */
  code: CodeDescription;
}

/** A named set of the engine's time parameters (pysim.params.SOLVERS). */
export interface SolverPreset {
  name: string;
  params: { [name: string]: number };
  source: "paper" | "choice";
  doc: string;
}

// ---------------------------------------------------------------- trajectories

/**
 * What drives a simulated fish: a prescribed drive, or a genome (network + genes).
 * Omitted wave settings take pysim's defaults (pysim.drives).
 */
export type DriveSpec =
  | { kind: "wave"; amplitude?: number; frequency?: number; phaseLag?: number }
  | { kind: "constant"; z: [number, number, number] }
  | { kind: "table"; z: number[][] }; // z[step][pair]

export type SimSource =
  | { kind: "drive"; drive: DriveSpec }
  | { kind: "genome"; genome: number[]; groups: string[]; goals?: number[] };

export interface SimulateRequest {
  source: SimSource;
  /** parameter overrides by pysim name; validated by pysim (errors name the field) */
  params?: { [name: string]: number | string | boolean };
  steps?: number;
}

/**
 * Frames 0..steps (steps + 1 states) of F fish. Flat row-major arrays:
 * pose[f][i][b][0..2] = body b's centre of mass x, y (m) and heading θ (rad).
 */
export interface Trajectory {
  dt: number;
  frames: number;
  fish: number;
  bodies: number;
  springs: number;
  pose: Float64Array; // frames × fish × bodies × 3
  depth: Float64Array; // frames × fish (m, + down)
  head: Float64Array; // frames × fish × 2 (head tip)
  tail: Float64Array; // frames × fish × 2 (tail tip)
  springEnds: Float32Array; // frames × fish × springs × 4 (x0, y0, x1, y1)
  springForce: Float32Array; // frames × fish × springs (N, > 0 pulls)
  /** the goal each fish swims to, [x, y] per fish, or empty for a drive */
  goals: Float64Array; // fish × 2
  fitness: Float64Array; // fish (NaN when the source has no goal)
  springLength: Float32Array; // frames × fish × springs (m)
  jointAngle: Float32Array; // frames × fish × (bodies − 1) (rad, φ_j = θ_j − θ_{j+1})
  /** the controller value acting into each frame (frame 0: 0), per spring pair */
  z: Float32Array; // frames × fish × 3
  /** the network's inputs seen at each frame (SPEC §6: cos θ1, sin θ1, cos θ2, sin θ2, 6 springs) */
  obs: Float32Array; // frames × fish × 10
  /** a genome's hidden and output activations at each frame; empty for a drive */
  hidden: Float32Array; // frames × fish × 8, or length 0
  output: Float32Array; // frames × fish × 3, or length 0
}

// ---------------------------------------------------------------- evolution

export interface EvolutionConfig {
  optimiser: string; // a key of pysim.optim.REGISTRY ("hybrid", "pso", "ga")
  groups: string[]; // gene groups (pysim.genome.GROUPS)
  population: number;
  iterations: number;
  seed: number;
  params?: { [name: string]: number | string | boolean };
  optimiserParams?: { [name: string]: Json };
  /** the student's `fitness(trace)` source (the Python cell), in place of SPEC §9's */
  fitnessCode?: string;
}

/** One record per iteration, as pysim.evolution writes it. */
export interface ProgressRecord {
  iteration: number;
  phase: string;
  /** best fitness so far in the run (never decreases) */
  best: number;
  /** best fitness of this iteration's population */
  iterationBest: number;
  mean: number;
  seconds: number;
  /** true on the run's last iteration */
  done: boolean;
  /** the best genome so far and its fitness per goal (what `best` is the product of) */
  genome: number[];
  perGoal: number[];
  /** the run scores with the student's fitness(trace), not SPEC §9's */
  customFitness: boolean;
  /** with a custom fitness: what it printed this iteration, notes, timings */
  codeOutput?: FitnessOutput;
  /** the record exactly as pysim wrote it (the notebook shows more fields) */
  raw: Json;
}

export type EvolutionState = "running" | "paused" | "stopped" | "done";

/** A run's history, one entry per iteration done (pysim-run file `history`). */
export interface RunHistory {
  iteration: number[];
  phase: string[];
  best: number[];
  mean: number[];
  seconds: number[];
}

/** A genome with its fitness (product over the 4 goals) and per-goal fitness. */
export interface BestGenome { genome: number[]; fitness: number; perGoal: number[] }

/** What a validated pysim-run or pysim-genome file holds (pysim.api.file_check). The
 * configuration is in the protocol's names; `params` holds only non-default values. */
export type FileSummary =
  | {
      kind: "run"; config: EvolutionConfig; iteration: number; experiment: number | null;
      history: RunHistory; best: BestGenome | null;
    }
  | {
      kind: "genome"; groups: string[]; experiment: number | null;
      params: { [name: string]: number | string | boolean };
      genome: number[]; fitness: number | null; perGoal: number[] | null;
      /** evolved with a student's fitness (the Python cell): `fitness` is of this code */
      fitnessCode?: string;
    };

export type RunSummary = Extract<FileSummary, { kind: "run" }>;

/** pysim.analysis.analyse of one genome, re-simulated towards the 4 goals (SI units;
 * null where a measure cannot be computed or a gene group is not evolved). */
export interface GenomeAnalysis {
  groups: string[];
  fitness: number;
  storedFitness: number | null;
  /** re-simulated fitness equals the stored one to pysim.api's MATCH_RTOL (null: none stored) */
  fitnessMatches: boolean | null;
  /** |re-simulated / stored − 1| (null: none stored) */
  fitnessRelDiff: number | null;
  perGoal: number[];
  diverged: boolean[];
  k: number[] | null;
  b: number[] | null;
  u: number[][] | null;
  v: number[][] | null;
  reachTime: (number | null)[];
  trial: number;
  headAmplitude: number | null;
  tailAmplitude: number | null;
  frequency: number | null;
  period: number | null;
  amplitude: number[] | null;
  phaseLag: number | null;
  phaseLagCycles: number | null;
  amplitudeRatio: number | null;
  /** centre-of-mass path until goal 0: straight distance / path length (pysim.analysis) */
  straightness: number | null;
  /** share of each tip's lateral-motion power at its dominant frequency and harmonics */
  headConcentration: number | null;
  tailConcentration: number | null;
  headFrequency: number | null;
  tailFrequency: number | null;
  /** mean swimming speed, m/s */
  speed: number | null;
  /** head amplitude / speed, s */
  headAmplitudePerSpeed: number | null;
  /** per goal: first time the body axis points within 45° of it, s (null: never) */
  turnTime: (number | null)[];
  /** the solver preset the genome was simulated with ("default", "physx-like", or
   *  "substeps S, integrator I"): pysim.params.solver_name */
  solver: string;
  /** the genome's experiment (SPEC §10), null for a mix of gene groups no experiment uses */
  experiment: number | null;
  /** the paper's claims judged on this genome, defined in pysim.claims */
  claims: ClaimVerdict[];
}

/** One claim of SPEC §10 judged on one genome (pysim.claims.for_genome). */
export interface ClaimVerdict {
  key: string;
  /** the experiment the paper makes the claim for */
  experiment: number;
  paper: string;
  measure: string;
  /** the threshold, in words, and why it is that */
  test: string;
  reason: string;
  /** this genome's numbers */
  evidence: string;
  /** null: not measurable, or the genes the claim is about were not evolved */
  verdict: boolean | null;
  /** the genome is not of the claim's experiment: the verdict only indicates */
  indicative: boolean;
}

/** A pysim-run file (docs/run-file-schema.md), as checkpointed and exported; pysim.files
 * validates its contents. */
export interface RunFile { format: "pysim-run"; iteration: number; [field: string]: Json }

/** A CSV file made by pysim.export (docs/csv.md): its text, a file name for it, the
 * column names and the number of data rows. */
export interface CsvExport { text: string; filename: string; columns: string[]; rows: number }

/** A pysim-genome file, as exported. */
export interface GenomeFile { format: "pysim-genome"; [field: string]: Json }

// ---------------------------------------------------------------- the evaluation pool

/** A run's next population, flat (population x genomeLength, row-major), and the run's
 * configuration (what another worker evaluates it for). */
export interface AskedPopulation {
  genomes: Float64Array; population: number; genomeLength: number; iteration: number; config: EvolutionConfig;
}

/** What a chunk of genomes is evaluated for: a run in this worker, or a configuration
 * (any worker: it builds the model from the configuration's parameters). */
export type EvaluateRef = { runId: string } | { config: EvolutionConfig };

/** Per genome: fitness, per-goal fitness (flat, population x 4), flags (1: diverged). */
export interface ChunkEvaluation { fitness: Float64Array; perGoal: Float64Array; flags: Float64Array }

/** A worker's memory: the size of its Wasm heap (Pyodide's linear memory), bytes. */
export interface WorkerMemory { wasmHeapBytes: number }
// ---------------------------------------------------------------- races

/** One genome in a race (pysim.api.race): `fitness` is the one it claims (a link's or a
 * file's), verified by re-simulation; null claims nothing. */
export interface Racer {
  genome: number[];
  groups: string[];
  params?: { [name: string]: number | string | boolean };
  fitness?: number | null;
}

export interface RaceRequest {
  racers: Racer[];
  /** the race goal's index (SPEC §9; default 0, ahead) */
  goal?: number;
}

/** pysim.api.race_score: each racer re-simulated towards the 4 goals. Indices are the
 * request's racer positions. */
export interface RaceScore {
  goal: number;
  racers: {
    index: number;
    fitness: number;
    perGoal: number[];
    /** s towards the race goal; null: not reached in the trial */
    reachTime: number | null;
    diverged: boolean;
    claimed: number | null;
    /** re-simulated fitness equals the claimed one to MATCH_RTOL; null: none claimed */
    verified: boolean | null;
    relDiff: number | null;
  }[];
  /** racers that could not be scored: pysim's FieldError for each */
  problems: ({ index: number; message: string } & FieldProblem)[];
  /** racer indices by fitness, best first */
  rank: number[];
  /** finish order towards the race goal (those that reach it, earliest first) */
  order: number[];
}

// ---------------------------------------------------------------- the Python cell

/** The two functions a student may write (pysim.usercode). */
export type CodeEntry = "drive" | "fitness";

/** One named field of `obs` (drive) or `trace` (fitness): shape like "(T+1, 2)". */
export interface CodeField { name: string; shape: string; unit: string; doc: string }

/** What describe() says of the Python cell (pysim.api.codeinfo; docs/python-cell.md). */
export interface CodeDescription {
  /** longest code pysim accepts, characters */
  maxChars: number;
  /** longest code a share link carries, characters of the code */
  maxLinkChars: number;
  /** printed characters returned per call (stdout, stderr each) */
  maxOutputChars: number;
  /** the entry points: signature, what it must return, its starter, its argument's fields */
  entries: { [entry: string]: { signature: string; returns: string; starter: string; fields: CodeField[] } };
}

/** code_check: compile only, nothing of the code runs. */
export interface CodeCheckRequest { entry: CodeEntry; code: string }
export interface CodeCheck {
  entry: CodeEntry;
  chars: number;
  lines: number;
  /** the line of the entry point's def */
  line: number;
  /** fits in a share link (chars <= maxLinkChars) */
  linkable: boolean;
  maxChars: number;
  maxLinkChars: number;
}

/** code_drive: the student's drive(t, obs) on one fish per goal. */
export interface CodeDriveRequest {
  code: string;
  goals?: number[];
  steps?: number;
  params?: { [name: string]: number | string | boolean };
}

/** What the student's code printed, and pysim's notes on its returns (clipped values…). */
export interface CodeOutput {
  stdout: string;
  stderr: string;
  notes: string[];
  /** the function ran once over the whole batch (else once per fish) */
  vectorised: boolean;
}

/** pysim.api.code_drive: the trajectory the student's drive made, and its output. */
export type CodeDrive = Trajectory & CodeOutput;

/** code_bench: one evaluation of random genomes with SPEC §9's fitness, then the student's. */
export interface CodeBenchRequest {
  code: string;
  population?: number;
  steps?: number;
  params?: { [name: string]: number | string | boolean };
}
export interface CodeBench {
  population: number;
  builtinSeconds: number;
  customSeconds: number;
  /** customSeconds / builtinSeconds */
  slowdown: number;
  vectorised: boolean;
  /** seconds of the custom evaluation's parts */
  parts: { simulate: number; trace: number; fitness: number };
}

/** An iteration's output of the student's fitness (ProgressRecord.codeOutput). */
export interface FitnessOutput extends CodeOutput {
  seconds: { simulate: number; trace: number; fitness: number };
}

/** A student's code failed (pysim.usercode.UserCodeError): where and how. */
export interface CodeProblem {
  /** line in the student's code (1-based), null if none applies */
  line: number | null;
  kind: "syntax" | "runtime" | "return";
  /** the traceback trimmed to the student's own frames ("" if none) */
  traceback: string;
  /** what the code printed before it failed */
  stdout: string;
  stderr: string;
}

// ---------------------------------------------------------------- page -> worker

export type Request =
  | { id: number; type: "describe"; params?: { [name: string]: number | string | boolean } }
  | { id: number; type: "simulate"; req: SimulateRequest }
  | { id: number; type: "evolve.start"; config: EvolutionConfig; run: boolean }
  | { id: number; type: "evolve.step"; runId: string }
  | { id: number; type: "evolve.pause"; runId: string }
  | { id: number; type: "evolve.resume"; runId: string }
  | { id: number; type: "evolve.stop"; runId: string }
  | { id: number; type: "evolve.best"; runId: string }
  | { id: number; type: "bench.iteration"; population: number; steps: number; repeats: number }
  // the evaluation pool (web/src/evolution/pool.ts): how many workers evaluate (> 1: the
  // running loop posts each population as an "evaluate" message and waits for
  // evolve.tell), one iteration split (ask, evaluate chunks anywhere, tell), and the
  // worker's memory
  | { id: number; type: "evolve.pool"; size: number }
  | { id: number; type: "evolve.ask"; runId: string }
  | { id: number; type: "evolve.evaluate"; ref: EvaluateRef; genomes: Float64Array; population: number }
  | { id: number; type: "evolve.tell"; runId: string; evaluation: ChunkEvaluation }
  | { id: number; type: "memory" }
  // run files: validate a configuration, checkpoint a run as a pysim-run file, resume one
  // (checkpoint or imported file; the run comes back paused), validate an imported file,
  // write a pysim-genome file
  | { id: number; type: "evolve.check"; config: EvolutionConfig }
  | { id: number; type: "evolve.checkpoint"; runId: string }
  | { id: number; type: "evolve.restore"; file: Json }
  | { id: number; type: "file.check"; file: Json }
  | {
      id: number; type: "genome.file"; groups: string[]; genome: number[];
      params?: { [name: string]: number | string | boolean }; fitness?: number | null; perGoal?: number[] | null;
      /** the student's fitness the genome was evolved with (the file is marked custom_fitness) */
      fitnessCode?: string;
    }
  | {
      id: number; type: "genome.analyse"; groups: string[]; genome: number[];
      params?: { [name: string]: number | string | boolean }; fitness?: number | null;
    }
  // CSV exports (pysim.export, docs/csv.md): a run file's per-iteration statistics (with
  // the per-goal fitness of each iteration's best where the page recorded it), and a
  // genome's trajectory towards the 4 goals; `source` is named in the file's first line
  | { id: number; type: "export.statistics"; file: Json; bestPerGoal: (number[] | null)[] | null; source: string }
  | {
      id: number; type: "export.trajectory"; groups: string[]; genome: number[];
      params?: { [name: string]: number | string | boolean }; source: string;
    }
  // races (pysim.api.race): score many racers; swim up to 4 in lanes as one trajectory
  | { id: number; type: "race.score"; race: RaceRequest }
  | { id: number; type: "race.trajectory"; race: RaceRequest }
  // the Python cell: check or run student code; hand the worker the interrupt buffer
  | { id: number; type: "code.check"; req: CodeCheckRequest }
  | { id: number; type: "code.drive"; req: CodeDriveRequest }
  | { id: number; type: "code.bench"; req: CodeBenchRequest }
  | { id: number; type: "code.interrupt"; buffer: SharedArrayBuffer };

export type RequestType = Request["type"];

/** The result payload of each request type. */
export interface ResultMap {
  describe: Description;
  simulate: Trajectory;
  "evolve.start": { runId: string; genomeLength: number };
  "evolve.step": ProgressRecord;
  "evolve.pause": { state: EvolutionState };
  "evolve.resume": { state: EvolutionState };
  "evolve.stop": { state: EvolutionState };
  "evolve.best": { genome: number[]; fitness: number; groups: string[] };
  "bench.iteration": { seconds: number[]; fishSteps: number };
  "evolve.pool": { size: number };
  "evolve.ask": AskedPopulation;
  "evolve.evaluate": ChunkEvaluation;
  "evolve.tell": ProgressRecord;
  "memory": WorkerMemory;
  "evolve.check": { config: EvolutionConfig; genomeLength: number; experiment: number | null };
  "evolve.checkpoint": RunFile;
  "evolve.restore": RunSummary & { runId: string; genomeLength: number };
  "file.check": FileSummary;
  "genome.file": GenomeFile;
  "genome.analyse": GenomeAnalysis;
  "export.statistics": CsvExport;
  "export.trajectory": CsvExport;
  "race.score": RaceScore;
  "race.trajectory": Trajectory;
  "code.check": CodeCheck;
  "code.drive": CodeDrive;
  "code.bench": CodeBench;
  "code.interrupt": { installed: boolean };
}

// ---------------------------------------------------------------- worker -> page

/** pysim.errors.FieldError's fields: where the value sits ("config.population"), what is
 * allowed ("an integer in [2, 10000]") and the value given (its repr; null if missing). */
export interface FieldProblem { field: string; allowed: string; got: string | null }

export type LoadStage = "python" | "numpy" | "engine" | "ready";

/** How a worker's Python started (worker/boot.ts): restored from this browser's snapshot
 * (worker/snapshot.ts), or from scratch, with why a stored snapshot was not used. */
export type PythonStart = { from: "snapshot" } | { from: "scratch"; note: string | null };

export type WorkerMessage =
  | { kind: "stage"; stage: LoadStage; progress: number; text: string; /** on "ready" */ start?: PythonStart }
  | { [T in RequestType]: { kind: "result"; id: number; type: T; value: ResultMap[T] } }[RequestType]
  | {
      kind: "error";
      id: number | null; // null: not tied to a request (start-up failure, evolution loop)
      message: string; // "simulate.steps = 0: allowed an integer in [1, 3600]"
      pythonType: string | null; // the Python exception's type name, null for JS errors
      traceback: string | null; // null for a FieldError (bad input, not a bug)
      /** set when pysim refused an input (pysim.errors.FieldError): what the page shows */
      field: FieldProblem | null;
      /** set when the student's code failed (the Python cell) */
      code?: CodeProblem;
    }
  // checkpoint: the run as a pysim-run file right after this iteration, for iterations
  // made while running (taken before the next one starts, so a crash loses at most one)
  | { kind: "progress"; runId: string; record: ProgressRecord; checkpoint?: Json }
  | { kind: "evolution"; runId: string; state: EvolutionState; message?: string }
  // the running loop's population, for the page's pool to evaluate (answered by evolve.tell)
  | { kind: "evaluate"; runId: string; asked: AskedPopulation };

/** Request without its id, as the client's callers write it. */
export type RequestBody<T extends RequestType> = Omit<Extract<Request, { type: T }>, "id">;

/** The typed arrays of a trajectory, in the order they are listed for transfer. */
export const TRAJECTORY_ARRAYS = [
  "pose", "depth", "head", "tail", "springEnds", "springForce", "goals", "fitness",
  "springLength", "jointAngle", "z", "obs", "hidden", "output",
] as const satisfies readonly (keyof Trajectory)[];
