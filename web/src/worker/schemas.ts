// The protocol's result types (../protocol.ts) as valibot schemas: every value pysim.api
// returns is checked against one of these before it reaches the page, so a mismatch
// between engine and page fails in the worker, naming the function and the field,
// instead of drawing nonsense. Objects are strict: a key pysim adds must be added here
// (and to protocol.ts) first. The `Same` checks at the end make the compiler refuse a
// schema that drifts from its protocol type, in either direction.
import * as v from "valibot";
import type {
  BestGenome, BodyGeometry, CsvExport, Description, EvolutionConfig, FileSummary, Gene, GenomeAnalysis, GenomeFile,
  GenomeLayout, Json, ModelDescription, ModelTable, OptimiserTable, ParamSpec, ProgressRecord, RaceScore, ResultMap,
  RunFile, RunHistory, Trajectory, CodeBench, CodeCheck, CodeDrive,
} from "../protocol";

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
const overrides = v.record(v.string(), v.union([v.number(), v.string(), v.boolean()]));

// ---------------------------------------------------------------- describe

const paramSpec = v.strictObject({
  name: v.string(), default: num, unit: v.string(), lo: num, hi: num, source, doc: v.string(),
  integer: v.boolean(), group: v.string(),
});

const gene = v.strictObject({
  name: v.string(), kind: v.string(), group: v.string(), lo: num, hi: num, startLo: num, startHi: num,
  unit: v.string(),
});

export const genomeLayout = v.pipe(
  v.objectWithRest({
    groups: names, n: count, genes: v.array(gene), allGroups: names,
    experiments: v.record(v.string(), names),
  }, json),
  v.check((l) => l.genes.length === l.n, "genes: expected n genes"),
);
const layouts = v.record(v.string(), genomeLayout);

const bodyGeometry = v.strictObject({ length: num, height: pair, width: pair, comFromFront: num, mass: num });

const modelTable = v.objectWithRest({
  bodies: v.array(v.objectWithRest({
    name: v.string(), length: num, heightFront: num, heightBack: num, widthFront: num, widthBack: num,
    mass: num, volume: num,
  }, json)),
  units: v.record(v.string(), v.string()),
  totalMass: num,
  jointLimitDeg: num,
  springs: v.objectWithRest({ frontBody: v.array(count), backBody: v.array(count) }, json),
}, json);

const modelDescription = v.pipe(
  v.strictObject({
    bodies: v.pipe(v.array(bodyGeometry), v.minLength(1)),
    nSprings: count, jointLimitDeg: num, goals: v.array(pair), goalRadius: num,
    restPose: nums, restSpringEnds: nums, dt: num, steps: count, raw: modelTable,
  }),
  v.check((m) => m.restPose.length === m.bodies.length * 3, "restPose: expected 3 numbers per body"),
  v.check((m) => m.restSpringEnds.length === m.nSprings * 4, "restSpringEnds: expected 4 numbers per spring"),
);

const optimiserTable = v.strictObject({
  defaults: v.record(v.string(), jsonObject),
  sources: v.record(v.string(), source),
});

export const description = v.strictObject({
  pysimVersion: v.string(),
  model: modelDescription,
  params: v.array(paramSpec),
  drives: v.array(paramSpec),
  config: v.array(paramSpec),
  network: v.strictObject({ inputs: names, hidden: count, outputs: names, inputsDoc: v.string() }),
  genomeLayouts: layouts,
  genomeLayoutsByGroups: layouts,
  optimisers: optimiserTable,
  solvers: v.array(v.strictObject({
    name: v.string(), params: v.record(v.string(), num), source, doc: v.string(),
  })),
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
function expectedLengths(t: { frames: number; fish: number; bodies: number; springs: number }): Record<string, number> {
  const { frames: T, fish: F, bodies: B, springs: S } = t;
  return {
    pose: T * F * B * 3, depth: T * F, head: T * F * 2, tail: T * F * 2, springEnds: T * F * S * 4,
    springForce: T * F * S, goals: F * 2, fitness: F, springLength: T * F * S, jointAngle: T * F * (B - 1),
    z: T * F * 3, obs: T * F * 10, hidden: T * F * 8, output: T * F * 3,
  };
}

const trajectoryEntries = {
  dt: num, frames: count, fish: count, bodies: count, springs: count,
  pose: f64, depth: f64, head: f64, tail: f64, springEnds: f32, springForce: f32, goals: f64, fitness: f64,
  springLength: f32, jointAngle: f32, z: f32, obs: f32, hidden: f32, output: f32,
};

type Sizes = { frames: number; fish: number; bodies: number; springs: number };

/** Each array's length matches the trajectory's sizes (hidden/output may be empty). */
function lengthsMatch<T extends Sizes>() {
  return v.rawCheck<T>(({ dataset, addIssue }) => {
    if (!dataset.typed) return;
    const t = dataset.value as T & Record<string, unknown>;
    for (const [name, n] of Object.entries(expectedLengths(t))) {
      const got = (t[name] as Float64Array | Float32Array).length;
      if (got !== n && !(got === 0 && (name === "hidden" || name === "output"))) {
        addIssue({ message: `${name}: expected ${n} values, got ${got}`, path: undefined });
      }
    }
  });
}

export const trajectory = v.pipe(v.strictObject(trajectoryEntries), lengthsMatch());

// ---------------------------------------------------------------- the Python cell

const codeOutput = { stdout: v.string(), stderr: v.string(), notes: names, vectorised: v.boolean() };
const codeSeconds = v.strictObject({ simulate: num, trace: num, fitness: num });

export const codeCheck = v.strictObject({
  entry: v.picklist(["drive", "fitness"]), chars: count, lines: count, line: count, linkable: v.boolean(),
  maxChars: count, maxLinkChars: count,
});
export const codeDrive = v.pipe(v.strictObject({ ...trajectoryEntries, ...codeOutput }), lengthsMatch());
export const codeBench = v.strictObject({
  population: count, builtinSeconds: num, customSeconds: num, slowdown: num, vectorised: v.boolean(), parts: codeSeconds,
});
const fitnessOutput = v.strictObject({ ...codeOutput, seconds: codeSeconds });

// ---------------------------------------------------------------- evolution

const evolutionConfig = v.strictObject({
  optimiser: v.string(), groups: names, population: count, iterations: count, seed: count,
  params: v.exactOptional(overrides), optimiserParams: v.exactOptional(jsonObject),
  fitnessCode: v.exactOptional(v.string()),
});

export const progressRecord = v.strictObject({
  iteration: count, phase: v.string(), best: num, iterationBest: num, mean: num, seconds: num,
  done: v.boolean(), genome: nums, perGoal: nums, customFitness: v.boolean(),
  codeOutput: v.exactOptional(fitnessOutput), raw: json,
});

const runHistory = v.strictObject({
  iteration: v.array(count), phase: names, best: nums, mean: nums, seconds: nums,
});

const bestGenome = v.strictObject({ genome: nums, fitness: num, perGoal: nums });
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
  claims: v.array(v.strictObject({
    key: v.string(), experiment: count, paper: v.string(), measure: v.string(), test: v.string(),
    reason: v.string(), evidence: v.string(), verdict: v.nullable(v.boolean()), indicative: v.boolean(),
  })),
});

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
  evaluateGenomes: v.strictObject({ fitness: f64, perGoal: f64, flags: f64 }),
};

// ---------------------------------------------------------------- schema == protocol type

type Same<A, B> = [A] extends [B] ? ([B] extends [A] ? true : false) : false;
type Out<S extends v.GenericSchema> = v.InferOutput<S>;
// Each line fails to compile when the schema and the protocol's type disagree.
const same: {
  paramSpec: Same<Out<typeof paramSpec>, ParamSpec>;
  gene: Same<Out<typeof gene>, Gene>;
  layout: Same<Out<typeof genomeLayout>, GenomeLayout>;
  body: Same<Out<typeof bodyGeometry>, BodyGeometry>;
  modelTable: Same<Out<typeof modelTable>, ModelTable>;
  model: Same<Out<typeof modelDescription>, ModelDescription>;
  optimisers: Same<Out<typeof optimiserTable>, OptimiserTable>;
  description: Same<Out<typeof description>, Description>;
  trajectory: Same<Out<typeof trajectory>, Trajectory>;
  config: Same<Out<typeof evolutionConfig>, EvolutionConfig>;
  progress: Same<Out<typeof progressRecord>, ProgressRecord>;
  history: Same<Out<typeof runHistory>, RunHistory>;
  best: Same<Out<typeof bestGenome>, BestGenome>;
  summary: Same<Out<typeof fileSummary>, FileSummary>;
  runFile: Same<Out<typeof runFile>, RunFile>;
  genomeFile: Same<Out<typeof genomeFile>, GenomeFile>;
  analysis: Same<Out<typeof genomeAnalysis>, GenomeAnalysis>;
  race: Same<Out<typeof raceScore>, RaceScore>;
  start: Same<Out<typeof results.evolutionStart>, ResultMap["evolve.start"]>;
  bestOf: Same<Out<typeof results.evolutionBest>, ResultMap["evolve.best"]>;
  bench: Same<Out<typeof results.benchIteration>, ResultMap["bench.iteration"]>;
  check: Same<Out<typeof results.evolutionCheck>, ResultMap["evolve.check"]>;
  restore: Same<Out<typeof results.evolutionRestore>, ResultMap["evolve.restore"]>;
  csv: Same<Out<typeof results.exportCsv>, CsvExport>;
  ask: Same<Out<typeof results.evolutionAsk>, ResultMap["evolve.ask"]>;
  evaluate: Same<Out<typeof results.evaluateGenomes>, ResultMap["evolve.evaluate"]>;
  codeCheck: Same<Out<typeof codeCheck>, CodeCheck>;
  codeDrive: Same<Out<typeof codeDrive>, CodeDrive>;
  codeBench: Same<Out<typeof codeBench>, CodeBench>;
} = {
  paramSpec: true, gene: true, layout: true, body: true, modelTable: true, model: true, optimisers: true,
  description: true, trajectory: true, config: true, progress: true, history: true, best: true,
  summary: true, runFile: true, genomeFile: true, analysis: true, race: true, start: true, bestOf: true, bench: true,
  check: true, restore: true, csv: true, ask: true, evaluate: true, codeCheck: true, codeDrive: true, codeBench: true,
};
void same;
