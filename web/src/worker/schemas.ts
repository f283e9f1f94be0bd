// The protocol's values as valibot schemas, the one source of their TypeScript types
// (../protocol.ts infers each with v.InferOutput): every value pysim.api returns is
// checked against one of these before it reaches the page, so a mismatch between engine
// and page fails in the worker, naming the function and the field, instead of drawing
// nonsense. Objects are strict: a key pysim adds must be added here first. The
// arguments' schemas (end of file) type what the page sends; pysim checks their values.
import * as v from "valibot";

/** JSON-able values as pysim returns them (after pyodide's toJs with plain objects). */
export type Json = null | boolean | number | string | Json[] | { [key: string]: Json };

// ---------------------------------------------------------------- building blocks

export const json: v.GenericSchema<Json> = v.lazy(() =>
  v.union([v.null(), v.boolean(), v.number(), v.string(), v.array(json), v.record(v.string(), json)]));
const jsonObject = v.record(v.string(), json);
const num = v.number(); // valibot refuses NaN; JSON carries no Infinity
const int = v.pipe(v.number(), v.safeInteger());
const count = v.pipe(int, v.minValue(0));
const nums = v.array(num);
const names = v.array(v.string());
const source = v.picklist(["paper", "choice"]);
const pair = v.tuple([num, num]);
export const overrides = v.record(v.string(), v.union([v.number(), v.string(), v.boolean()]));

// ---------------------------------------------------------------- describe

export const paramSpec = v.strictObject({
  name: v.string(), default: num, unit: v.string(), lo: num, hi: num, source, doc: v.string(),
  integer: v.boolean(), group: v.string(),
});

export const gene = v.strictObject({
  name: v.string(), kind: v.string(), group: v.string(), lo: num, hi: num, startLo: num, startHi: num,
  unit: v.string(),
});

const network = v.strictObject({ inputs: names, hidden: count, outputs: names, inputsDoc: v.string() });

export const genomeLayout = v.pipe(
  v.objectWithRest({
    groups: names, n: count, genes: v.array(gene), allGroups: names,
    nPairs: count, // spring pair slots: 3 (the paper's), 6 with the body plan
    network: v.strictObject({ inputs: count, hidden: count, outputs: count }), // 10-8-3, or 16-8-6 with the body plan
    experiments: v.record(v.string(), names),
  }, json),
  v.check((l) => l.genes.length === l.n, "genes: expected n genes"),
);
const layouts = v.record(v.string(), genomeLayout);

export const bodyGeometry = v.strictObject({ length: num, height: pair, width: pair, comFromFront: num, mass: num });

export const modelTable = v.objectWithRest({
  bodies: v.array(v.objectWithRest({
    name: v.string(), length: num, heightFront: num, heightBack: num, widthFront: num, widthBack: num,
    mass: num, volume: num,
  }, json)),
  units: v.record(v.string(), v.string()),
  totalMass: num,
  jointLimitDeg: num,
  springs: v.objectWithRest({ frontBody: v.array(count), backBody: v.array(count) }, json),
}, json);

export const modelDescription = v.pipe(
  v.strictObject({
    bodies: v.pipe(v.array(bodyGeometry), v.minLength(1)),
    nSprings: count, jointLimitDeg: num, goals: v.array(pair), goalRadius: num,
    restPose: nums, restSpringEnds: nums, dt: num, steps: count, raw: modelTable,
  }),
  v.check((m) => m.restPose.length === m.bodies.length * 3, "restPose: expected 3 numbers per body"),
  v.check((m) => m.restSpringEnds.length === m.nSprings * 4, "restSpringEnds: expected 4 numbers per spring"),
);

export const optimiserTable = v.strictObject({
  defaults: v.record(v.string(), jsonObject),
  sources: v.record(v.string(), source),
});

export const solverPreset = v.strictObject({
  name: v.string(), params: v.record(v.string(), num), source, doc: v.string(),
});

export const description = v.strictObject({
  pysimVersion: v.string(),
  model: modelDescription,
  params: v.array(paramSpec),
  drives: v.array(paramSpec),
  config: v.array(paramSpec),
  network: network,
  networks: v.record(v.string(), network), // by pair slots ("3", "6": a layout's nPairs)
  genomeLayouts: layouts,
  genomeLayoutsByGroups: layouts,
  optimisers: optimiserTable,
  solvers: v.array(solverPreset),
  code: v.strictObject({
    maxChars: count, maxLinkChars: count, maxOutputChars: count,
    entries: v.record(v.string(), v.strictObject({
      signature: v.string(), returns: v.string(), starter: v.string(),
      fields: v.array(v.strictObject({ name: v.string(), shape: v.string(), unit: v.string(), doc: v.string() })),
    })),
  }),
});

// ---------------------------------------------------------------- simulate (arrays)

const f64 = v.custom<Float64Array>((x) => x instanceof Float64Array, "expected a float64 array");
const f32 = v.custom<Float32Array>((x) => x instanceof Float32Array, "expected a float32 array");

/** Each array's length in values, from the trajectory's sizes (hidden/output: 0 for a drive). */
function expectedLengths(t: Sizes): Record<string, number> {
  const { frames: T, fish: F, bodies: B, springs: S, pairs: P, inputs: I } = t;
  return {
    pose: T * F * B * 3, depth: T * F, head: T * F * 2, tail: T * F * 2, springEnds: T * F * S * 4,
    springForce: T * F * S, goals: F * 2, fitness: F, springLength: T * F * S, jointAngle: T * F * (B - 1),
    z: T * F * P, obs: T * F * I, hidden: T * F * 8, output: T * F * P, springOn: F * S, springBodies: F * S * 2,
  };
}

/** The arrays laid out fish by fish (fish × ...); the others are frames × fish × .... */
const PER_FISH = new Set(["goals", "fitness", "springOn", "springBodies"]);

/**
 * Fish `f` of a trajectory as a trajectory of its own, bit for bit what simulating that fish
 * alone gives (fish in one batch never interact; pytest pins it): fish k of a 4-goal
 * trajectory is the genome swimming to goal k.
 */
export function oneFish<T extends Sizes>(t: T, f: number): T {
  const out: Record<string, unknown> = { ...t, fish: 1 };
  const arrays = t as unknown as Record<string, Float64Array | Float32Array | unknown[]>;
  for (const name of Object.keys(expectedLengths(t))) {
    const a = arrays[name];
    if (!a || a.length === 0) continue; // hidden/output of a drive: empty
    const blocks = PER_FISH.has(name) ? 1 : t.frames; // fish f's values: one block per frame
    const n = a.length / (blocks * t.fish); // values per fish in a block
    const at = (i: number): number => (i * t.fish + f) * n;
    if (Array.isArray(a)) {
      out[name] = Array.from({ length: blocks }, (_, i) => a.slice(at(i), at(i) + n)).flat();
    } else {
      const b = new (a.constructor as Float64ArrayConstructor | Float32ArrayConstructor)(blocks * n);
      for (let i = 0; i < blocks; i++) b.set(a.subarray(at(i), at(i) + n), i * n);
      out[name] = b;
    }
  }
  return out as T;
}

/** Frames 0..steps (steps + 1 states) of F fish. Flat row-major arrays:
 * pose[f][i][b][0..2] = body b's centre of mass x, y (m) and heading θ (rad). */
const trajectoryEntries = {
  dt: num, frames: count, fish: count, bodies: count,
  springs: count, // spring slots per fish: 6, or 12 with an evolved body plan (experiment 4)
  pairs: count, // spring pair slots: 3, or 6 with a body plan (one z and one network output each)
  inputs: count, // the network's inputs per frame (obs): 10, or 16 with a body plan
  springOn: v.array(v.boolean()), // fish × springs: the spring exists (a body plan's absent ones: never drawn)
  springBodies: v.array(count), // fish × springs × 2: the bodies each spring joins [front, back]
  pose: f64, // frames × fish × bodies × 3
  depth: f64, // frames × fish (m, + down)
  head: f64, // frames × fish × 2 (head tip)
  tail: f64, // frames × fish × 2 (tail tip)
  springEnds: f32, // frames × fish × springs × 4 (x0, y0, x1, y1; NaN for an absent spring)
  springForce: f32, // frames × fish × springs (N, > 0 pulls)
  goals: f64, // fish × 2: the goal each fish swims to, [x, y], or empty for a drive
  fitness: f64, // fish (NaN when the source has no goal)
  springLength: f32, // frames × fish × springs (m; NaN for an absent spring)
  jointAngle: f32, // frames × fish × (bodies − 1) (rad, φ_j = θ_j − θ_{j+1})
  z: f32, // frames × fish × pairs: the controller value acting into each frame (frame 0: 0), per spring pair
  obs: f32, // frames × fish × inputs: the network's inputs (SPEC §6: cos θ1, sin θ1, cos θ2, sin θ2, the springs)
  hidden: f32, // frames × fish × 8: a genome's hidden activations; empty for a drive
  output: f32, // frames × fish × pairs: a genome's output activations; empty for a drive
};

type Sizes = { frames: number; fish: number; bodies: number; springs: number; pairs: number; inputs: number };

/** Each array's length matches the trajectory's sizes (hidden/output may be empty). */
function lengthsMatch<T extends Sizes>() {
  return v.rawCheck<T>(({ dataset, addIssue }) => {
    if (!dataset.typed) return;
    const t = dataset.value as T & Record<string, unknown>;
    for (const [name, n] of Object.entries(expectedLengths(t))) {
      const got = (t[name] as ArrayLike<unknown>).length;
      if (got !== n && !(got === 0 && (name === "hidden" || name === "output"))) {
        addIssue({ message: `${name}: expected ${n} values, got ${got}`, path: undefined });
      }
    }
  });
}

export const trajectory = v.pipe(v.strictObject(trajectoryEntries), lengthsMatch());

// ---------------------------------------------------------------- the Python cell

const codeOutputEntries = { stdout: v.string(), stderr: v.string(), notes: names, vectorised: v.boolean() };
export const codeOutput = v.strictObject(codeOutputEntries);
export const codeEntry = v.picklist(["drive", "fitness"]);
const codeSeconds = v.strictObject({ simulate: num, trace: num, fitness: num });

export const codeCheck = v.strictObject({
  entry: codeEntry, chars: count, lines: count, line: count, linkable: v.boolean(),
  maxChars: count, maxLinkChars: count,
});
export const codeDrive = v.pipe(v.strictObject({ ...trajectoryEntries, ...codeOutputEntries }), lengthsMatch());
export const codeBench = v.strictObject({
  population: count, builtinSeconds: num, customSeconds: num, slowdown: num, vectorised: v.boolean(), parts: codeSeconds,
});
export const fitnessOutput = v.strictObject({ ...codeOutputEntries, seconds: codeSeconds });

// ---------------------------------------------------------------- evolution

export const evolutionConfig = v.strictObject({
  optimiser: v.string(), groups: names, population: count, iterations: count, seed: count,
  params: v.exactOptional(overrides), optimiserParams: v.exactOptional(jsonObject),
  fitnessCode: v.exactOptional(v.string()),
});

/** One record per iteration, as pysim.evolution writes it. */
export const progressRecord = v.strictObject({
  iteration: count, phase: v.string(),
  best: num, // best fitness so far in the run (never decreases)
  iterationBest: num, // best fitness of this iteration's population
  mean: num, seconds: num,
  done: v.boolean(), // true on the run's last iteration
  genome: nums, perGoal: nums, // the best genome so far and its fitness per goal (best is their product)
  customFitness: v.boolean(), // the run scores with the student's fitness(trace), not SPEC §9's
  codeOutput: v.exactOptional(fitnessOutput), // with a custom fitness: what it printed, notes, timings
  raw: json, // the record exactly as pysim wrote it (the notebook shows more fields)
});

export const runHistory = v.strictObject({
  iteration: v.array(count), phase: names, best: nums, mean: nums, seconds: nums,
});

export const bestGenome = v.strictObject({ genome: nums, fitness: num, perGoal: nums });
const experiment = v.nullable(int);

const runSummaryEntries = {
  kind: v.literal("run"), config: evolutionConfig, iteration: count, experiment,
  history: runHistory, best: v.nullable(bestGenome),
};

export const fileSummary = v.variant("kind", [
  v.strictObject(runSummaryEntries),
  v.strictObject({
    kind: v.literal("genome"), groups: names, experiment, params: overrides, genome: nums,
    fitness: v.nullable(num), perGoal: v.nullable(nums), fitnessCode: v.exactOptional(v.string()),
  }),
]);

export const runFile = v.objectWithRest({ format: v.literal("pysim-run"), iteration: count }, json);
export const genomeFile = v.objectWithRest({ format: v.literal("pysim-genome") }, json);

const nullableNums = v.nullable(nums);
export const claimVerdict = v.strictObject({
  key: v.string(), experiment: count, paper: v.string(), measure: v.string(), test: v.string(),
  reason: v.string(), evidence: v.string(), verdict: v.nullable(v.boolean()), indicative: v.boolean(),
});
/** One real-fish measure of a genome beside its published range (pysim.results.realfish.for_genome):
 * lo, hi null where the source gives no bound; value null: not measurable; verdict: where it lies. */
export const realFishRow = v.strictObject({
  key: v.string(), name: v.string(), lo: v.nullable(num), hi: v.nullable(num), unit: v.string(),
  source: v.string(), note: v.string(), value: v.nullable(num),
  verdict: v.nullable(v.picklist(["inside", "below", "above"])),
});
/** pysim.analysis.analyse of one genome, re-simulated towards the 4 goals (SI units; null
 * where a measure cannot be computed or a gene group is not evolved). fitnessMatches: the
 * re-simulated fitness equals the stored one to pysim.api's MATCH_RTOL, fitnessRelDiff
 * |re-simulated / stored − 1| (both null: none stored); straightness: the centre of mass's
 * straight distance / path length until goal 0; head/tailConcentration: share of each
 * tip's lateral-motion power at its dominant frequency and harmonics; speed m/s;
 * headAmplitudePerSpeed s; turnTime per goal: first time the body axis points within 45°
 * of it (s, null: never); solver: pysim.params.solver_name; experiment: SPEC §10's, null
 * for a mix of gene groups no experiment uses; claims: pysim.claims judged on it; bodyLength m;
 * strouhal f·A/U, amplitudePerLength A/L, strideLength U/(f·L) body lengths per beat,
 * headTailRatio head / tail amplitude (pysim.results.analysis); realFish: those beside
 * the published ranges for real fish. */
export const genomeAnalysis = v.strictObject({
  groups: names, fitness: num, storedFitness: v.nullable(num), fitnessMatches: v.nullable(v.boolean()),
  fitnessRelDiff: v.nullable(num), perGoal: nums, diverged: v.array(v.boolean()),
  k: nullableNums, b: nullableNums, u: v.nullable(v.array(nums)), v: v.nullable(v.array(nums)),
  reachTime: v.array(v.nullable(num)), trial: num,
  headAmplitude: v.nullable(num), tailAmplitude: v.nullable(num), frequency: v.nullable(num),
  period: v.nullable(num), amplitude: nullableNums, phaseLag: v.nullable(num),
  phaseLagCycles: v.nullable(num), amplitudeRatio: v.nullable(num),
  straightness: v.nullable(num), headConcentration: v.nullable(num), tailConcentration: v.nullable(num),
  headFrequency: v.nullable(num), tailFrequency: v.nullable(num), speed: v.nullable(num),
  headAmplitudePerSpeed: v.nullable(num), turnTime: v.array(v.nullable(num)), solver: v.string(),
  experiment: v.nullable(count),
  claims: v.array(claimVerdict),
  bodyLength: num, strouhal: v.nullable(num), amplitudePerLength: v.nullable(num), strideLength: v.nullable(num),
  headTailRatio: v.nullable(num), realFish: v.array(realFishRow),
});

/** pysim.api.genome_view: a genome's trajectory towards the 4 goals (simulate's) and its
 * analysis (genome_analyse's), both from one simulation. */
export const genomeView = v.strictObject({ trajectory, analysis: genomeAnalysis });

// ---------------------------------------------------------------- races

export const raceScore = v.strictObject({
  goal: count,
  racers: v.array(v.strictObject({
    index: count, fitness: num, perGoal: nums, reachTime: v.nullable(num), diverged: v.boolean(),
    claimed: v.nullable(num), verified: v.nullable(v.boolean()), relDiff: v.nullable(num),
  })),
  problems: v.array(v.strictObject({
    index: count, field: v.string(), allowed: v.string(), got: v.nullable(v.string()), message: v.string(),
  })),
  rank: v.array(count),
  order: v.array(count),
});

export const results = {
  evolutionStart: v.strictObject({ runId: v.string(), genomeLength: count }),
  evolutionBest: v.strictObject({ genome: nums, fitness: num, groups: names }),
  evolutionStop: v.strictObject({ state: v.literal("stopped") }),
  benchIteration: v.strictObject({ seconds: nums, fishSteps: count }),
  evolutionCheck: v.strictObject({ config: evolutionConfig, genomeLength: count, experiment }),
  evolutionRestore: v.strictObject({ ...runSummaryEntries, runId: v.string(), genomeLength: count }),
  layoutsByGroups: layouts,
  exportCsv: v.strictObject({ text: v.string(), filename: v.string(), columns: names, rows: count }),
  evolutionAsk: v.strictObject({ genomes: f64, population: count, genomeLength: count, iteration: count, config: evolutionConfig }),
  // views: each riding genome_view request's answer, or null (the worker then sends it alone)
  evaluateGenomes: v.strictObject({ fitness: f64, perGoal: f64, flags: f64, views: v.exactOptional(v.array(v.nullable(genomeView))) }),
};


// ---------------------------------------------------------------- arguments
// What the page sends each function. Types only: the values' ranges are pysim's to check
// (its FieldError names the field and the allowed range), so a number here is any number,
// NaN too (JSON carries it to pysim as null, which pysim refuses by name).

const anyNum = v.custom<number>((x) => typeof x === "number", "expected a number");
const anyNums = v.array(anyNum);
const argOverrides = v.record(v.string(), v.union([anyNum, v.string(), v.boolean()]));
const opt = v.exactOptional;

/** A float64 array on its way into pysim: numbers, and the non-finite ones as "NaN",
 * "Infinity", "-Infinity" (JSON has no literal for them; Python's float() reads these). */
export type Wire = (number | string)[];

/** A float64 array -> Wire: exact (JSON writes each double in its shortest round-trip form). */
export function wire(a: Float64Array): Wire {
  return Array.from(a, (x) => (Number.isFinite(x) ? x : String(x)));
}
/** The page sends a Float64Array; pysim gets it as Wire (the worker's parse converts it). */
const f64In = v.pipe(f64, v.transform(wire));

export const driveSpec = v.variant("kind", [
  v.strictObject({ kind: v.literal("wave"), amplitude: opt(anyNum), frequency: opt(anyNum), phaseLag: opt(anyNum) }),
  v.strictObject({ kind: v.literal("constant"), z: v.tuple([anyNum, anyNum, anyNum]) }),
  v.strictObject({ kind: v.literal("table"), z: v.array(anyNums) }), // z[step][pair]
]);

export const simSource = v.variant("kind", [
  v.strictObject({ kind: v.literal("drive"), drive: driveSpec }),
  v.strictObject({ kind: v.literal("genome"), genome: anyNums, groups: names, goals: opt(anyNums) }),
]);

export const configArgs = v.strictObject({
  optimiser: v.string(), groups: names, population: anyNum, iterations: anyNum, seed: anyNum,
  params: opt(argOverrides), optimiserParams: opt(v.record(v.string(), v.unknown())), fitnessCode: opt(v.string()),
});

const runRef = v.strictObject({ runId: v.string() });
const fileArg = v.strictObject({ file: v.unknown() });
const genomeRef = {
  groups: names, genome: anyNums, params: opt(argOverrides), fitness: opt(v.nullable(anyNum)),
};

export const racer = v.strictObject(genomeRef);
const raceArgs = v.strictObject({ racers: v.array(racer), goal: opt(anyNum) });

export const args = {
  describe: argOverrides,
  simulate: v.strictObject({ source: simSource, params: opt(argOverrides), steps: opt(anyNum) }),
  config: configArgs,
  runRef,
  evaluateGenomes: v.union([
    // views: genome_view requests riding in the batch (the worker adds them: worker.ts)
    v.strictObject({ runId: v.string(), genomes: f64In, population: anyNum, views: opt(v.array(v.strictObject(genomeRef))) }),
    v.strictObject({ config: configArgs, genomes: f64In, population: anyNum }),
  ]),
  evolutionTell: v.strictObject({ runId: v.string(), fitness: f64In, perGoal: f64In, flags: f64In }),
  benchIteration: v.strictObject({ population: anyNum, steps: anyNum, repeats: anyNum }),
  file: fileArg,
  genomeFile: v.strictObject({ ...genomeRef, perGoal: opt(v.nullable(anyNums)), fitnessCode: opt(v.string()) }),
  none: v.null(),
  genome: v.strictObject(genomeRef),
  exportStatistics: v.strictObject({ file: v.unknown(), bestPerGoal: v.nullable(v.array(v.nullable(anyNums))), source: v.string() }),
  exportTrajectory: v.strictObject({ groups: names, genome: anyNums, params: opt(argOverrides), source: v.string() }),
  race: raceArgs,
  codeCheck: v.strictObject({ entry: codeEntry, code: v.string() }),
  codeDrive: v.strictObject({ code: v.string(), goals: opt(anyNums), steps: opt(anyNum), params: opt(argOverrides) }),
  codeBench: v.strictObject({
    code: v.string(), population: opt(anyNum), steps: opt(anyNum), repeats: opt(anyNum), params: opt(argOverrides),
  }),
};
