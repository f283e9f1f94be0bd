// The Python worker: boots Pyodide + numpy + pysim in stages, then answers protocol
// requests by calling pysim.api. One request at a time: Python is single-threaded, and
// an evolution yields to the event loop between iterations so pause/stop get through.
/// <reference lib="webworker" />
import type {
  EvolutionState, LoadStage, ProgressRecord, Request, RequestType, ResultMap, WorkerMessage,
} from "../protocol";
import { die, holdLifeLock, isFatal } from "./alive";
import { boot, type Python } from "./boot";
import { callPysim as call, describeError, transferables } from "./call";

declare const self: DedicatedWorkerGlobalScope;

function post(msg: WorkerMessage, transfer: Transferable[] = []): void {
  self.postMessage(msg, transfer);
}

function reportStage(stage: LoadStage, progress: number, text: string): void {
  post({ kind: "stage", stage, progress, text });
}

let python: Python | null = null;
// The life lock first: the page starts watching it at our first message.
const booting: Promise<Python> = holdLifeLock().then(() => boot(reportStage)).then(
  (p) => {
    python = p;
    reportStage("ready", 1, `Python ready (pysim ${p.version})`);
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
}
const runs = new Map<string, Run>();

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
  const record = call(py, "evolution_step", { runId });
  const checkpoint = withCheckpoint ? call(py, "evolution_checkpoint", { runId }) : undefined;
  post({ kind: "progress", runId, record, ...(checkpoint === undefined ? {} : { checkpoint }) });
  if (record.done) setState(runId, run, "done");
  return record;
}

/** Iterate while running; each iteration is its own task so messages interleave. */
function schedule(py: Python, runId: string, run: Run): void {
  if (run.timer !== null) return;
  run.timer = setTimeout(() => {
    run.timer = null;
    if (run.state !== "running") return;
    try {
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
    const run: Run = { state: r.run ? "running" : "paused", timer: null };
    runs.set(out.runId, run);
    setState(out.runId, run, run.state);
    if (r.run) schedule(py, out.runId, run);
    return out;
  },
  "evolve.step": (py, r) => {
    const run = getRun(r.runId);
    if (run.state === "running") throw new Error("pause the run before stepping it by hand");
    if (run.state !== "paused") throw new Error(`run ${r.runId} is ${run.state}`);
    return stepOnce(py, r.runId, run);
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
    const run: Run = { state: "paused", timer: null };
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
  // The Python cell. A Stop writes SIGINT (2) into the interrupt buffer: Python raises
  // KeyboardInterrupt in the student's loop. Cleared before each run so an old Stop
  // does not stop the next one.
  "code.check": (py, r) => { clearInterrupt(); return call(py, "code_check", r.req); },
  "code.drive": (py, r) => { clearInterrupt(); return call(py, "code_drive", r.req); },
  "code.bench": (py, r) => { clearInterrupt(); return call(py, "code_bench", r.req); },
  "code.interrupt": (py, r) => {
    interrupt = new Int32Array(r.buffer);
    py.py.setInterruptBuffer(interrupt);
    return { installed: true };
  },
};

/** The buffer the page writes 2 into to stop student code (cross-origin isolated pages only). */
let interrupt: Int32Array | null = null;
function clearInterrupt(): void {
  if (interrupt) Atomics.store(interrupt, 0, 0);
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
