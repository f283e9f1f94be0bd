// The worker's boundary (web/src/worker/functions.ts) on its own, in Node: the table
// matches pysim.api.FUNCTIONS (names, transports, re-sendability, interruptibility, the
// keys of arguments and results), every function's real result (from CPython's pysim.api.call)
// passes its schema, and a malformed result is refused with an error naming the function
// and the field.
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { expect, test } from "@playwright/test";
import {
  FUNCTIONS, ProtocolError, PysimFieldError, checkResult, parseArgs, schemaKeys, tableMismatches, unwrapReply,
  type FunctionName, type PysimTable,
} from "../../web/src/worker/functions";
import { FieldError, PythonError, problemText } from "../../web/src/client";
import { fieldText } from "../../web/src/fields/error";

const PY = [".venv/bin/python", "/tmp/venv-dev/bin/python"].find((p) => existsSync(p)) ?? "python3";

// One real call of every function, answered by pysim.api.call / call_arrays (a 5-step
// simulation; numpy arrays sent as {dtype, values}).
const SCRIPT = String.raw`
import json
import numpy as np
from pysim import api

def call(name, arg):
    return json.loads(api.call(name, json.dumps(arg)))["ok"]

out = {}
out["describe"] = d = call("describe", {})
genome = [(g["startLo"] + g["startHi"]) / 2 for g in d["genomeLayouts"]["1"]["genes"]]
cfg = {"optimiser": "hybrid", "groups": ["network"], "population": 4, "iterations": 3, "seed": 1}
out["evolution_check"] = call("evolution_check", cfg)
out["evolution_start"] = start = call("evolution_start", cfg)
ref = {"runId": start["runId"]}
out["evolution_step"] = call("evolution_step", ref)
# the pool's split of an iteration (arrays: {dtype, values}, as for simulate)
arrays = lambda name, arg: {k: {"dtype": str(v.dtype), "values": v.tolist()} if isinstance(v, np.ndarray) else v
                            for k, v in api.call_arrays(name, json.dumps(arg))["ok"].items()}
out["evolution_ask"] = asked = arrays("evolution_ask", ref)
out["evaluate_genomes"] = ev = arrays("evaluate_genomes", {"config": cfg, "genomes": asked["genomes"]["values"], "population": 4})
out["evolution_tell"] = call("evolution_tell", {**ref, **{k: ev[k]["values"] for k in ("fitness", "perGoal", "flags")}})
out["evolution_best"] = call("evolution_best", ref)
out["evolution_checkpoint"] = cp = call("evolution_checkpoint", ref)
out["file_check"] = call("file_check", {"file": cp})
out["evolution_restore"] = call("evolution_restore", {"file": cp})
out["export_statistics"] = call("export_statistics", {"file": cp, "bestPerGoal": None, "source": "a test"})
out["evolution_stop"] = call("evolution_stop", ref)
out["bench_iteration"] = call("bench_iteration", {"population": 2, "steps": 5, "repeats": 1})
out["genome_file"] = gf = call("genome_file", {"groups": ["network"], "genome": genome})
out["file_check genome"] = call("file_check", {"file": gf})
out["layouts_by_groups"] = call("layouts_by_groups", None)
out["genome_analyse"] = call("genome_analyse", {"groups": ["network"], "genome": genome, "fitness": None})
# the same genome's trajectory and analysis from one simulation (arrays inside, nulls kept as JSON)
gv = api.call_arrays("genome_view", json.dumps({"groups": ["network"], "genome": genome, "fitness": None}))["ok"]
out["genome_view"] = {"trajectory": {k: {"dtype": str(v.dtype), "values": v.tolist()} if isinstance(v, np.ndarray) else v
                                     for k, v in gv["trajectory"].items()}, "analysis": gv["analysis"]}
out["export_trajectory"] = call("export_trajectory", {"groups": ["network"], "genome": genome, "source": "a test"})
sim = api.call_arrays("simulate", json.dumps(
    {"steps": 5, "source": {"kind": "genome", "genome": genome, "groups": ["network"]}}))["ok"]
out["simulate"] = {k: {"dtype": str(v.dtype), "values": v.tolist()} if isinstance(v, np.ndarray) else v
                   for k, v in sim.items()}
racer = {"genome": genome, "groups": ["network"], "fitness": None}
out["race_score"] = call("race_score", {"racers": [racer, {"groups": ["gills"]}]})
race = api.call_arrays("race_trajectory", json.dumps({"racers": [racer, racer]}))["ok"]
out["race_trajectory"] = {k: {"dtype": str(v.dtype), "values": v.tolist()} if isinstance(v, np.ndarray) else v
                          for k, v in race.items()}
drive = "def drive(t, obs):\n    print('hi')\n    return [2.0, 0.0, 0.0]\n"
out["code_check"] = call("code_check", {"entry": "drive", "code": drive})
cd = api.call_arrays("code_drive", json.dumps({"steps": 5, "code": drive}))["ok"]
out["code_drive"] = {k: {"dtype": str(v.dtype), "values": v.tolist()} if isinstance(v, np.ndarray) else v
                     for k, v in cd.items()}
out["code_bench"] = call("code_bench", {"code": "def fitness(trace):\n    return trace.builtin\n", "population": 1, "steps": 5})
out["code_error"] = json.loads(api.call("code_check", json.dumps({"entry": "drive", "code": "def drive(t, obs)\n"})))
out["refused"] = json.loads(api.call("evolution_check", json.dumps({**cfg, "population": 1})))
out["table"] = json.loads(api.table_json())
out["version"] = call("version", None)
print(json.dumps(out))
`;

type Sample = Record<string, unknown>;
let real: Sample;

/** The arrays transport's typed arrays, as toJs makes them from numpy. */
function typed(sim: Sample): Sample {
  return Object.fromEntries(Object.entries(sim).map(([k, v]) => {
    if (typeof v !== "object" || v === null || !("dtype" in v)) return [k, v];
    const a = v as { dtype: string; values: number[] };
    return [k, a.dtype === "float32" ? Float32Array.from(a.values) : Float64Array.from(a.values)];
  }));
}

test.beforeAll(() => {
  real = JSON.parse(execFileSync(PY, ["-c", SCRIPT], { maxBuffer: 64 << 20 }).toString()) as Sample;
  for (const name of ["simulate", "evolution_ask", "evaluate_genomes", "race_trajectory", "code_drive"]) real[name] = typed(real[name] as Sample);
  const view = real["genome_view"] as Sample;
  real["genome_view"] = { ...view, trajectory: typed(view["trajectory"] as Sample) };
});

const copy = (name: string): Sample => structuredClone(real[name]) as Sample;
const refusal = (name: FunctionName, value: unknown): string => {
  try {
    checkResult(name, value);
  } catch (e) {
    expect(e).toBeInstanceOf(ProtocolError);
    return (e as Error).message;
  }
  throw new Error(`${name}: a malformed result was accepted`);
};

test("the worker's table is pysim.api.FUNCTIONS: same names, transports, flags and keys", () => {
  const table = real["table"] as PysimTable;
  expect(tableMismatches(table)).toEqual([]);
  const row = (name: string): PysimTable[string] => {
    const r = table[name];
    if (!r) throw new Error(`${name}: not in pysim's table`);
    return r;
  };
  const { describe: _describe, ...rest } = table;
  const changed: PysimTable = {
    ...rest,
    simulate: { ...row("simulate"), transport: "json", resendable: false },
    code_drive: { ...row("code_drive"), interruptible: false },
    race_score: { ...row("race_score"), args: ["racers", "goals"] },
    extra: { ...row("simulate"), args: [], result: [] },
  };
  expect(tableMismatches(changed)).toEqual([
    "describe: in the worker's table, not in pysim.api.FUNCTIONS",
    "simulate: transport arrays here, json in pysim",
    "simulate: resendable true here, false in pysim",
    "race_score: args keys [goal, racers] here, [goals, racers] in pysim",
    "code_drive: interruptible true here, false in pysim",
    "extra: in pysim.api.FUNCTIONS, not in the worker's table",
  ]);
  // pysim lists the keys of every argument that is an object (describe's is a dict by name)
  const keyed = Object.entries(table).filter(([, row]) => row.args.length).map(([name]) => name);
  expect(keyed.length).toBeGreaterThan(18);
  expect(schemaKeys(FUNCTIONS.evaluate_genomes.args)).toEqual(["config", "genomes", "population", "runId", "views"]);
});

test("the worker parses what the page sends: typed arrays become Wire, a wrong type names the field", () => {
  const tell = parseArgs("evolution_tell", {
    runId: "r", fitness: Float64Array.of(1.5, NaN), perGoal: Float64Array.of(-Infinity), flags: new Float64Array(0),
  });
  expect(tell).toEqual({ runId: "r", fitness: [1.5, "NaN"], perGoal: ["-Infinity"], flags: [] });
  let err: unknown;
  try {
    parseArgs("race_score", { racers: [{ genome: [1, "2"], groups: ["network"] }] });
  } catch (e) {
    err = e;
  }
  expect(err).toBeInstanceOf(PysimFieldError);
  expect((err as PysimFieldError).problem.field).toBe("racers.0.genome.1");
  // ranges are pysim's to check: any number passes here, NaN too
  expect(parseArgs("evolution_check", { optimiser: "pso", groups: ["network"], population: NaN, iterations: 1, seed: 1 }))
    .toMatchObject({ optimiser: "pso" });
});

test("every function's real result passes its schema", () => {
  for (const name of Object.keys(FUNCTIONS) as FunctionName[]) {
    expect(() => checkResult(name, real[name]), name).not.toThrow();
  }
  expect(checkResult("file_check", real["file_check genome"]).kind).toBe("genome");
  const t = checkResult("simulate", real["simulate"]);
  expect([t.frames, t.fish, t.pose.length]).toEqual([6, 4, 6 * 4 * 6 * 3]);
  expect(checkResult("evolution_step", real["evolution_step"]).perGoal).toHaveLength(4);
  // genome_view: simulate's trajectory towards the 4 goals and genome_analyse's analysis, at once
  const view = checkResult("genome_view", real["genome_view"]);
  expect(view.analysis).toEqual(checkResult("genome_analyse", real["genome_analyse"]));
  expect([view.trajectory.frames, view.trajectory.fish]).toEqual([301, 4]);
  expect(Array.from(view.trajectory.fitness)).toEqual(view.analysis.perGoal);
  const d = checkResult("code_drive", real["code_drive"]);
  expect([d.frames, d.fish, d.stdout.startsWith("hi"), d.notes.some((n) => n.includes("clipped"))]).toEqual([6, 1, true, true]);
});

test("version: pysim's version and the protocol's (a fingerprint of the table)", () => {
  const got = checkResult("version", real["version"]);
  expect(got.pysim).toBe(checkResult("describe", real["describe"]).pysimVersion);
  expect(got.protocol).toMatch(/^[0-9a-f]{12}$/);
});

test("a student's code error (UserCodeError) keeps its line and kind across the boundary", () => {
  let err: unknown;
  try {
    unwrapReply("code_check", real["code_error"]);
  } catch (e) {
    err = e;
  }
  expect(err).toBeInstanceOf(PysimFieldError);
  const f = err as PysimFieldError;
  expect([f.pythonType, f.problem.field, f.code?.kind, f.code?.line]).toEqual(["UserCodeError", "code", "syntax", 1]);
});

test("a malformed result is refused, naming the function and the field", () => {
  const step = copy("evolution_step");
  step["best"] = "1.5e8";
  expect(refusal("evolution_step", step)).toMatch(/^pysim\.api\.evolution_step returned a result the protocol does not allow: best: /);

  const d = copy("describe") as { params: Sample[] };
  const param = d.params[3] ?? {};
  delete param["lo"];
  expect(refusal("describe", d)).toContain("params.3.lo");

  const a = copy("genome_analyse");
  a["per_goal"] = a["perGoal"]; // the engine's name leaking through: a key the protocol lacks
  expect(refusal("genome_analyse", a)).toContain("per_goal");

  const t = { ...(real["simulate"] as Sample), pose: new Float64Array(5) };
  expect(refusal("simulate", t)).toContain("pose: expected 432 values, got 5");
  expect(refusal("simulate", { ...(real["simulate"] as Sample), z: new Float64Array(72) })).toContain("z: expected a float32 array");

  const s = copy("file_check");
  s["kind"] = "film";
  expect(refusal("file_check", s)).toContain("kind");
  expect(refusal("evolution_checkpoint", { ...copy("evolution_checkpoint"), format: "pysim-genome" })).toContain("format");
  expect(refusal("evolution_stop", null)).toContain("evolution_stop");
});

test("pysim's FieldError reply becomes an error carrying field, allowed and got", () => {
  let err: unknown;
  try {
    unwrapReply("evolution_check", real["refused"]);
  } catch (e) {
    err = e;
  }
  expect(err).toBeInstanceOf(PysimFieldError);
  const f = err as PysimFieldError;
  expect(f.problem.field).toBe("config.population");
  expect(f.problem.got).toBe("1");
  expect(f.problem.allowed).toContain("[2, 10000]");
  expect(() => unwrapReply("describe", { result: 1 })).toThrow(/answered neither \{ok\} nor \{error\}/);
  expect(unwrapReply("evolution_stop", { ok: { state: "stopped" } })).toEqual({ state: "stopped" });
});

test("a FieldError's line is pysim's, in the page's words (fieldText); pysim's own wording when it says more", () => {
  const r = (real["refused"] as { error: { field: string; allowed: string; got: string | null; message: string } }).error;
  const e = new FieldError(r, { message: r.message, pythonType: "FieldError" });
  expect(problemText(e)).toBe("config.population = 1: allowed an integer in [2, 10000]");
  expect(fieldText(r)).toBe(r.message); // pysim.errors.field_text and the page's fieldText say the same
  const file = new FieldError({ field: "file", allowed: "a valid pysim-run or pysim-genome file", got: null },
    { message: "values[130] (k2, N/m) = 25000: allowed [1000.0, 20000.0]", pythonType: "FieldError" });
  expect(problemText(file)).toBe("values[130] (k2, N/m) = 25000: allowed [1000.0, 20000.0]");
  expect(problemText(new PythonError("KeyError: 'x'", "KeyError", "Traceback ..."))).toBe("KeyError: 'x'");
});
