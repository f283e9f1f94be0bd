// Checks what pysim.api returned against the protocol's shapes, so a mismatch between
// engine and page fails loudly here (naming the field) instead of drawing nonsense.
import {
  TRAJECTORY_ARRAYS, type Description, type Json, type ModelDescription, type ProgressRecord,
  type Trajectory,
} from "../protocol";

type Obj = Record<string, unknown>;

function obj(v: unknown, what: string): Obj {
  if (typeof v !== "object" || v === null || Array.isArray(v)) throw new Error(`${what}: expected an object`);
  return v as Obj;
}

function num(o: Obj, key: string, what: string): number {
  const v = o[key];
  if (typeof v !== "number") throw new Error(`${what}.${key}: expected a number, got ${typeof v}`);
  return v;
}

function pair(o: Obj, key: string, what: string): [number, number] {
  const v = o[key];
  if (!Array.isArray(v) || v.length !== 2 || !v.every((x) => typeof x === "number")) {
    throw new Error(`${what}.${key}: expected [number, number]`);
  }
  return [v[0] as number, v[1] as number];
}

function numbers(o: Obj, key: string, n: number, what: string): number[] {
  const v = o[key];
  const list = ArrayBuffer.isView(v) ? Array.from(v as Float64Array) : v;
  if (!Array.isArray(list) || list.length !== n || !list.every((x) => typeof x === "number")) {
    throw new Error(`${what}.${key}: expected ${n} numbers`);
  }
  return list as number[];
}

function toModel(v: unknown): ModelDescription {
  const m = obj(v, "model");
  const bodies = m["bodies"];
  if (!Array.isArray(bodies) || bodies.length === 0) throw new Error("model.bodies: expected a non-empty list");
  const goals = m["goals"];
  if (!Array.isArray(goals)) throw new Error("model.goals: expected a list of [x, y]");
  return {
    bodies: bodies.map((b, i) => {
      const o = obj(b, `model.bodies[${i}]`);
      const w = `model.bodies[${i}]`;
      return {
        length: num(o, "length", w),
        height: pair(o, "height", w),
        width: pair(o, "width", w),
        comFromFront: num(o, "comFromFront", w),
        mass: num(o, "mass", w),
      };
    }),
    nSprings: num(m, "nSprings", "model"),
    jointLimitDeg: num(m, "jointLimitDeg", "model"),
    goals: goals.map((g, i) => pair({ g }, "g", `model.goals[${i}]`)),
    goalRadius: num(m, "goalRadius", "model"),
    restPose: numbers(m, "restPose", bodies.length * 3, "model"),
    restSpringEnds: numbers(m, "restSpringEnds", num(m, "nSprings", "model") * 4, "model"),
    dt: num(m, "dt", "model"),
    steps: num(m, "steps", "model"),
    raw: (m["raw"] ?? null) as Json,
  };
}

function toNetwork(v: unknown): Description["network"] {
  const n = obj(v, "network");
  const names = (k: string): string[] => {
    const a = n[k];
    if (!Array.isArray(a) || !a.every((x) => typeof x === "string")) throw new Error(`network.${k}: expected a list of names`);
    return a as string[];
  };
  return { inputs: names("inputs"), hidden: num(n, "hidden", "network"), outputs: names("outputs"), inputsDoc: String(n["inputsDoc"] ?? "") };
}

export function toDescription(v: unknown): Description {
  const d = obj(v, "describe()");
  return {
    pysimVersion: String(d["pysimVersion"] ?? "unknown"),
    model: toModel(d["model"]),
    params: (d["params"] ?? null) as Json,
    drives: (d["drives"] ?? []) as Json,
    network: toNetwork(d["network"]),
    genomeLayouts: obj(d["genomeLayouts"] ?? {}, "genomeLayouts") as Description["genomeLayouts"],
    genomeLayoutsByGroups: obj(d["genomeLayoutsByGroups"] ?? {}, "genomeLayoutsByGroups") as
      Description["genomeLayoutsByGroups"],
    optimisers: (d["optimisers"] ?? null) as Json,
    solvers: (d["solvers"] ?? null) as Json,
  };
}

export function toTrajectory(v: unknown): Trajectory {
  const t = obj(v, "simulate()");
  const dims = {
    dt: num(t, "dt", "trajectory"),
    frames: num(t, "frames", "trajectory"),
    fish: num(t, "fish", "trajectory"),
    bodies: num(t, "bodies", "trajectory"),
    springs: num(t, "springs", "trajectory"),
  };
  const { frames: T, fish: F, bodies: B, springs: S } = dims;
  const expect: Record<(typeof TRAJECTORY_ARRAYS)[number], [number, "f64" | "f32"]> = {
    pose: [T * F * B * 3, "f64"],
    depth: [T * F, "f64"],
    head: [T * F * 2, "f64"],
    tail: [T * F * 2, "f64"],
    springEnds: [T * F * S * 4, "f32"],
    springForce: [T * F * S, "f32"],
    goals: [F * 2, "f64"],
    fitness: [F, "f64"],
    springLength: [T * F * S, "f32"],
    jointAngle: [T * F * (B - 1), "f32"],
    z: [T * F * 3, "f32"],
    obs: [T * F * 10, "f32"],
    hidden: [T * F * 8, "f32"],
    output: [T * F * 3, "f32"],
  };
  const optional = new Set<string>(["hidden", "output"]); // empty for a drive
  const arrays: Partial<Trajectory> = {};
  for (const name of TRAJECTORY_ARRAYS) {
    const [len, kind] = expect[name];
    const a = t[name];
    const ok = kind === "f64" ? a instanceof Float64Array : a instanceof Float32Array;
    if (!ok) throw new Error(`trajectory.${name}: expected a ${kind === "f64" ? "float64" : "float32"} array`);
    const n = (a as Float64Array | Float32Array).length;
    if (n !== len && !(n === 0 && optional.has(name))) {
      throw new Error(`trajectory.${name}: expected ${len} values, got ${(a as Float64Array).length}`);
    }
    (arrays as Record<string, unknown>)[name] = a;
  }
  return { ...dims, ...(arrays as Omit<Trajectory, keyof typeof dims>) };
}

export function toProgress(v: unknown): ProgressRecord {
  const r = obj(v, "evolution_step()");
  return {
    iteration: num(r, "iteration", "progress"),
    phase: String(r["phase"] ?? ""),
    best: num(r, "best", "progress"),
    iterationBest: num(r, "iterationBest", "progress"),
    mean: num(r, "mean", "progress"),
    seconds: num(r, "seconds", "progress"),
    done: r["done"] === true,
    raw: (r["raw"] ?? null) as Json,
  };
}

/** The ArrayBuffers of a result, to transfer instead of copy. */
export function transferables(value: unknown): Transferable[] {
  if (typeof value !== "object" || value === null) return [];
  const out = new Set<ArrayBuffer>(); // a buffer listed twice would make postMessage throw
  for (const v of Object.values(value)) if (ArrayBuffer.isView(v) && v.buffer instanceof ArrayBuffer) out.add(v.buffer);
  return [...out];
}
