// The Python worker: boots Pyodide + numpy + pysim in stages, then answers protocol
// requests by calling pysim.api. One request at a time: Python is single-threaded, and
// an evolution yields to the event loop between iterations so pause/stop get through.
/// <reference lib="webworker" />
import type {
  EvolutionState, LoadStage, ProgressRecord, PythonStart, Request, RequestType, ResultMap, WorkerMessage,
} from "../protocol";
import { die, holdLifeLock, isFatal } from "./alive";
import { boot, type Python } from "./boot";
import { callPysim as call, describeError, transferables } from "./call";
import { wire } from "./functions";

declare const self: DedicatedWorkerGlobalScope;

function post(msg: WorkerMessage, transfer: Transferable[] = []): void {
  self.postMessage(msg, transfer);
}

function reportStage(stage: LoadStage, progress: number, text: string, start?: PythonStart): void {
  post({ kind: "stage", stage, progress, text, ...(start ? { start } : {}) });
}

let python: Python | null = null;
// The life lock first: the page starts watching it at our first message.
const booting: Promise<Python> = holdLifeLock().then(() => boot(reportStage)).then(
  (p) => {
    python = p;
    const from = p.start.from === "snapshot" ? "; started from this browser's snapshot" : "";
    reportStage("ready", 1, `Python ready (pysim ${p.version}${from})`, p.start);
    return p;
  },
  (e: unknown) => {
    post({ kind: "error", id: null, ...describeError(python, e) });
    throw e;
  },
);

// ---------------------------------------------------------------- evolution runs

interface Run {
  state: EvolutionState;
  timer: ReturnType<typeof setTimeout> | null;
  /** the running loop asked a population and waits for the page's pool to tell it */
  awaiting: boolean;
}
const runs = new Map<string, Run>();
/** How many workers the page's pool evaluates with (evolve.pool); 1: this one, in one call. */
let poolSize = 1;

function getRun(runId: string): Run {
  const run = runs.get(runId);
  if (!run) throw new Error(`no evolution run ${runId}`);
  return run;
}

function setState(runId: string, run: Run, state: EvolutionState, message?: string): void {
  run.state = state;
  post({ kind: "evolution", runId, state, ...(message === undefined ? {} : { message }) });
}

/** One iteration in Python; posts its progress record (with the run's checkpoint). */
function stepOnce(py: Python, runId: string, run: Run, withCheckpoint = false): ProgressRecord {
  return finish(py, runId, run, call(py, "evolution_step", { runId }), withCheckpoint);
}

/** After an iteration: post its record (and the checkpoint); done when it was the last. */
function finish(py: Python, runId: string, run: Run, record: ProgressRecord, withCheckpoint: boolean): ProgressRecord {
  const checkpoint = withCheckpoint ? call(py, "evolution_checkpoint", { runId }) : undefined;
  post({ kind: "progress", runId, record, ...(checkpoint === undefined ? {} : { checkpoint }) });
  if (record.done) setState(runId, run, "done");
  return record;
}

/** Iterate while running; each iteration is its own task so messages interleave. */
function schedule(py: Python, runId: string, run: Run): void {
  if (run.timer !== null || run.awaiting) return;
  run.timer = setTimeout(() => {
    run.timer = null;
    if (run.state !== "running") return;
    try {
      if (poolSize > 1) {
        // the page's pool evaluates it, in chunks on its workers; evolve.tell continues
        const asked = call(py, "evolution_ask", { runId });
        run.awaiting = true;
        post({ kind: "evaluate", runId, asked }, transferables(asked));
        return;
      }
      stepOnce(py, runId, run, true);
    } catch (e) {
      if (isFatal(e)) { die(e); return; } // the page replaces this worker and offers the checkpoint
      const err = describeError(py, e);
      post({ kind: "error", id: null, ...err });
      setState(runId, run, "stopped", err.message);
      return;
    }
    if (run.state === "running") schedule(py, runId, run);
  }, 0);
}

function stopRun(py: Python, runId: string, run: Run): void {
  if (run.timer !== null) clearTimeout(run.timer);
  run.timer = null;
  call(py, "evolution_stop", { runId });
  setState(runId, run, "stopped");
  runs.delete(runId);
}

// ---------------------------------------------------------------- requests

type Handler<T extends RequestType> = (py: Python, req: Extract<Request, { type: T }>) => ResultMap[T];
type Handlers = { [T in RequestType]: Handler<T> };

const handlers: Handlers = {
  describe: (py, r) => call(py, "describe", r.params ?? {}),
  simulate: (py, r) => call(py, "simulate", r.req),
  "evolve.start": (py, r) => {
    const out = call(py, "evolution_start", r.config);
    const run: Run = { state: r.run ? "running" : "paused", timer: null, awaiting: false };
    runs.set(out.runId, run);
    setState(out.runId, run, run.state);
    if (r.run) schedule(py, out.runId, run);
    return out;
  },
  "evolve.step": (py, r) => {
    const run = getRun(r.runId);
    if (run.state === "running") throw new Error("pause the run before stepping it by hand");
    if (run.state !== "paused") throw new Error(`run ${r.runId} is ${run.state}`);
    if (run.awaiting) throw new Error("the last iteration is still being evaluated; step again in a moment");
    return stepOnce(py, r.runId, run);
  },
  "evolve.pool": (_py, r) => {
    poolSize = Math.max(1, Math.floor(r.size));
    return { size: poolSize };
  },
  "evolve.ask": (py, r) => {
    const run = getRun(r.runId);
    if (run.state === "running" && !run.awaiting) throw new Error("pause the run before stepping it by hand");
    return call(py, "evolution_ask", { runId: r.runId });
  },
  "evolve.evaluate": (py, r) => call(py, "evaluate_genomes", { ...r.ref, genomes: wire(r.genomes), population: r.population }),
  "evolve.tell": (py, r) => {
    const run = getRun(r.runId);
    const e = r.evaluation;
    const loop = run.awaiting; // the running loop asked it (not a step by hand)
    run.awaiting = false;
    let record: ProgressRecord;
    try {
      record = call(py, "evolution_tell", { runId: r.runId, fitness: wire(e.fitness), perGoal: wire(e.perGoal), flags: wire(e.flags) });
    } catch (err) {
      // the loop cannot go on without this iteration: stop it, saying why (as schedule does)
      if (loop && !isFatal(err)) setState(r.runId, run, "stopped", describeError(py, err).message);
      throw err;
    }
    finish(py, r.runId, run, record, loop);
    if (run.state === "running") schedule(py, r.runId, run);
    return record;
  },
  memory: (py) => {
    // the Wasm heap: Pyodide's linear memory, nearly all of a worker's footprint
    const heap = (py.py as unknown as { _module?: { HEAP8?: Int8Array } })._module?.HEAP8;
    return { wasmHeapBytes: heap?.length ?? 0 };
  },
  "evolve.pause": (_py, r) => {
    const run = getRun(r.runId);
    if (run.state === "running") setState(r.runId, run, "paused");
    return { state: run.state };
  },
  "evolve.resume": (py, r) => {
    const run = getRun(r.runId);
    if (run.state === "paused") {
      setState(r.runId, run, "running");
      schedule(py, r.runId, run);
    }
    return { state: run.state };
  },
  "evolve.stop": (py, r) => {
    const run = runs.get(r.runId);
    if (run) stopRun(py, r.runId, run);
    return { state: "stopped" };
  },
  "evolve.best": (py, r) => call(py, "evolution_best", { runId: r.runId }),
  "bench.iteration": (py, r) =>
    call(py, "bench_iteration", { population: r.population, steps: r.steps, repeats: r.repeats }),
  "evolve.check": (py, r) => call(py, "evolution_check", r.config),
  "evolve.checkpoint": (py, r) => call(py, "evolution_checkpoint", { runId: r.runId }),
  "evolve.restore": (py, r) => {
    const out = call(py, "evolution_restore", { file: r.file });
    const run: Run = { state: "paused", timer: null, awaiting: false };
    runs.set(out.runId, run);
    setState(out.runId, run, run.state);
    return out;
  },
  "file.check": (py, r) => call(py, "file_check", { file: r.file }),
  "genome.file": (py, r) => {
    const { id: _id, type: _type, ...body } = r;
    return call(py, "genome_file", body);
  },
  "genome.analyse": (py, r) => {
    const { id: _id, type: _type, ...body } = r;
    return call(py, "genome_analyse", body);
  },
  "export.statistics": (py, r) =>
    call(py, "export_statistics", { file: r.file, bestPerGoal: r.bestPerGoal, source: r.source }),
  "export.trajectory": (py, r) => {
    const { id: _id, type: _type, ...body } = r;
    return call(py, "export_trajectory", body);
  },
  "race.score": (py, r) => call(py, "race_score", r.race),
  "race.trajectory": (py, r) => call(py, "race_trajectory", r.race),
  // The Python cell. A Stop writes SIGINT (2) into the interrupt buffer: Python raises
  // KeyboardInterrupt in the student's loop. Python watches the buffer only while the
  // student's code runs, so a Stop that comes while other work is ahead of it in the queue
  // (a gallery simulation in idle time) stops nothing else; the page writes it again
  // until the code's request settles.
  "code.check": (py, r) => interruptible(py, () => call(py, "code_check", r.req)),
  "code.drive": (py, r) => interruptible(py, () => call(py, "code_drive", r.req)),
  "code.bench": (py, r) => interruptible(py, () => call(py, "code_bench", r.req)),
  "code.interrupt": (_py, r) => {
    interrupt = new Int32Array(r.buffer);
    return { installed: true };
  },
};

/** The buffer the page writes 2 into to stop student code (cross-origin isolated pages only). */
let interrupt: Int32Array | null = null;
/** Run the student's code with Python watching the interrupt buffer (cleared first, so an
 * old Stop does not stop this run; the page writes a Stop again while it waits). */
function interruptible<T>(py: Python, f: () => T): T {
  if (!interrupt) return f();
  Atomics.store(interrupt, 0, 0);
  py.py.setInterruptBuffer(interrupt);
  try {
    return f();
  } finally {
    py.py.setInterruptBuffer(undefined as unknown as Int32Array); // documented: undefined disables
    Atomics.store(interrupt, 0, 0);
  }
}

function handle<T extends RequestType>(py: Python, req: Extract<Request, { type: T }>): void {
  const value = (handlers[req.type] as Handler<T>)(py, req);
  const msg = { kind: "result", id: req.id, type: req.type, value } as WorkerMessage;
  post(msg, transferables(value));
}

self.onmessage = async (ev: MessageEvent<Request>) => {
  const req = ev.data;
  let py: Python;
  try {
    py = await booting;
  } catch (e) {
    post({ kind: "error", id: req.id, ...describeError(python, e) });
    return;
  }
  try {
    handle(py, req);
  } catch (e) {
    post({ kind: "error", id: req.id, ...describeError(py, e) });
    if (isFatal(e)) die(e);
  }
};
