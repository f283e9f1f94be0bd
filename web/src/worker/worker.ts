// The Python worker: boots Pyodide + numpy + pysim in stages, then answers protocol
// requests by calling pysim.api. One request at a time: Python is single-threaded, and
// an evolution yields to the event loop between iterations so pause/stop get through.
/// <reference lib="webworker" />
import * as v from "valibot";
import type { EvolutionState, LoadStage, ProgressRecord, PythonStart, WorkerMessage } from "../protocol";
import { die, holdLifeLock, isFatal } from "./alive";
import { boot, type Python } from "./boot";
import { callPysim as call, describeError, transferables } from "./call";
import {
  FUNCTIONS, VERBS, parseArgs, requestMessage, type FunctionName, type PysimArgs, type RequestMessage, type Result,
  type VerbArgs, type VerbName, type VerbResult,
} from "./functions";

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
/** How many workers the page's pool evaluates with (the verb pool); 1: this one, in one call. */
let poolSize = 1;

function getRun(runId: string): Run {
  const run = runs.get(runId);
  if (!run) throw new Error(`no evolution run ${runId}`);
  return run;
}

/** Read afresh: an iteration may end the run (setState in finish). */
function isRunning(run: Run): boolean {
  return run.state === "running";
}

function setState(runId: string, run: Run, state: EvolutionState, message?: string): void {
  run.state = state;
  post({ kind: "evolution", runId, state, ...(message === undefined ? {} : { message }) });
  if (python) answerRiders(python);
}

/** One iteration in Python; posts its progress record (with the run's checkpoint). With
 * views waiting to ride, the iteration is ask, evaluate (with them), tell: the same record. */
function stepOnce(py: Python, runId: string, run: Run, withCheckpoint = false): ProgressRecord {
  if (!riders.length) return finish(py, runId, run, call(py, "evolution_step", { runId }), withCheckpoint);
  const asked = call(py, "evolution_ask", { runId });
  const ev = evaluateRiding(py, parseArgs("evaluate_genomes", { runId, genomes: asked.genomes, population: asked.population }));
  const record = call(py, "evolution_tell", parseArgs("evolution_tell", { runId, fitness: ev.fitness, perGoal: ev.perGoal, flags: ev.flags }));
  return finish(py, runId, run, record, withCheckpoint);
}

// ---------------------------------------------------------------- views that ride
// An evolution's new best is asked for (genome_view) by its replay, the results and the
// brain right after its iteration. Simulated alone, its 4 fish cost this worker about what
// a 25-genome chunk does (the cost per numpy call, not the batch, dominates in Pyodide), so
// while a run of this worker is running the request waits and rides in the next
// iteration's batch (evaluate_genomes' views), where they cost little; pysim answers it
// bit for bit as genome_view would. One that cannot ride (another layout or parameters
// than the run's, a student's fitness) or is still waiting when no run is running any more
// is answered alone. The page sees only a genome_view answered a little later.

interface Rider { id: number; args: unknown }
const riders: Rider[] = [];

function someRunRunning(): boolean {
  return [...runs.values()].some((r) => r.state === "running");
}

/** Answer a waiting genome_view on its own (its result, or its error, to its id). */
function answerAlone(py: Python, r: Rider): void {
  try {
    const value = callFunction(py, "genome_view", r.args, false);
    post({ kind: "result", id: r.id, value }, transferables(value));
  } catch (e) {
    if (isFatal(e)) { die(e); return; }
    post({ kind: "error", id: r.id, ...describeError(py, e) });
  }
}

/** Once no run is running: answer every waiting view alone. */
function answerRiders(py: Python): void {
  if (riders.length && !someRunRunning()) for (const r of riders.splice(0)) answerAlone(py, r);
}

/** evaluate_genomes of a run of this worker, with the waiting views riding in its batch. */
function evaluateRiding(py: Python, args: PysimArgs<"evaluate_genomes">): Result<"evaluate_genomes"> {
  if (!("runId" in args)) return call(py, "evaluate_genomes", args); // a chunk by configuration: nothing rides
  const taken: { r: Rider; view: PysimArgs<"genome_view"> }[] = [];
  for (const r of riders.splice(0)) {
    const parsed = v.safeParse(FUNCTIONS.genome_view.args, r.args);
    if (parsed.success) taken.push({ r, view: parsed.output });
    else answerAlone(py, r); // its error, named as genome_view names it
  }
  if (!taken.length) return call(py, "evaluate_genomes", args);
  let answer: Result<"evaluate_genomes">;
  try {
    answer = call(py, "evaluate_genomes", { ...args, views: taken.map((t) => t.view) });
  } catch (e) {
    if (!isFatal(e)) for (const { r } of taken) answerAlone(py, r); // no view waits for an answer that will not come
    throw e;
  }
  const { views, ...out } = answer;
  taken.forEach(({ r }, i) => {
    const value = views?.[i];
    if (value) post({ kind: "result", id: r.id, value }, transferables(value));
    else answerAlone(py, r);
  });
  return out;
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
        // the page's pool evaluates it, in chunks on its workers; evolution_tell continues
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
    if (isRunning(run)) schedule(py, runId, run); // unless the iteration ended the run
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

/** The functions whose call the worker wraps: the running loop's bookkeeping around
 * pysim's evolution_* calls. Every other function is called as it is. */
type Wrapper<N extends FunctionName> = (py: Python, args: PysimArgs<N>, run: boolean) => Result<N>;
const wrapped: { [N in FunctionName]?: Wrapper<N> } = {
  evolution_start: (py, config, running) => {
    const out = call(py, "evolution_start", config);
    const run: Run = { state: running ? "running" : "paused", timer: null, awaiting: false };
    runs.set(out.runId, run);
    setState(out.runId, run, run.state);
    if (running) schedule(py, out.runId, run);
    return out;
  },
  evolution_step: (py, { runId }) => {
    const run = getRun(runId);
    if (run.state === "running") throw new Error("pause the run before stepping it by hand");
    if (run.state !== "paused") throw new Error(`run ${runId} is ${run.state}`);
    if (run.awaiting) throw new Error("the last iteration is still being evaluated; step again in a moment");
    return stepOnce(py, runId, run);
  },
  evolution_ask: (py, args) => {
    const run = getRun(args.runId);
    if (run.state === "running" && !run.awaiting) throw new Error("pause the run before stepping it by hand");
    return call(py, "evolution_ask", args);
  },
  // the pool's chunk of a run of this worker (the primary's): the waiting views ride in it
  evaluate_genomes: (py, args) => evaluateRiding(py, args),
  evolution_tell: (py, args) => {
    const run = getRun(args.runId);
    const loop = run.awaiting; // the running loop asked it (not a step by hand)
    run.awaiting = false;
    let record: ProgressRecord;
    try {
      record = call(py, "evolution_tell", args);
    } catch (err) {
      // the loop cannot go on without this iteration: stop it, saying why (as schedule does)
      if (loop && !isFatal(err)) setState(args.runId, run, "stopped", describeError(py, err).message);
      throw err;
    }
    finish(py, args.runId, run, record, loop);
    if (run.state === "running") schedule(py, args.runId, run);
    return record;
  },
  evolution_stop: (py, { runId }) => {
    const run = runs.get(runId);
    if (run) stopRun(py, runId, run);
    return { state: "stopped" };
  },
  evolution_restore: (py, args) => {
    const out = call(py, "evolution_restore", args);
    const run: Run = { state: "paused", timer: null, awaiting: false };
    runs.set(out.runId, run);
    setState(out.runId, run, run.state);
    return out;
  },
};

/** A pysim.api call: its argument parsed by its schema, wrapped or called as it is; student
 * code (interruptible) runs with Python watching the interrupt buffer. */
function callFunction<N extends FunctionName>(py: Python, fn: N, raw: unknown, run: boolean): Result<N> {
  const args = parseArgs(fn, raw);
  const wrapper: Wrapper<N> | undefined = wrapped[fn];
  const go = (): Result<N> => (wrapper ? wrapper(py, args, run) : call(py, fn, args));
  return FUNCTIONS[fn].interruptible ? interruptible(py, go) : go();
}

type Verb<N extends VerbName> = (py: Python, args: VerbArgs<N>) => VerbResult<N>;
const verbs: { [N in VerbName]: Verb<N> } = {
  pause: (_py, { runId }) => {
    const run = getRun(runId);
    if (run.state === "running") setState(runId, run, "paused");
    return { state: run.state };
  },
  resume: (py, { runId }) => {
    const run = getRun(runId);
    if (run.state === "paused") {
      setState(runId, run, "running");
      schedule(py, runId, run);
    }
    return { state: run.state };
  },
  pool: (_py, { size }) => {
    poolSize = Math.max(1, Math.floor(size));
    return { size: poolSize };
  },
  memory: (py) => {
    // the Wasm heap: Pyodide's linear memory, nearly all of a worker's footprint
    const heap = (py.py as unknown as { _module?: { HEAP8?: Int8Array } })._module?.HEAP8;
    return { wasmHeapBytes: heap?.length ?? 0 };
  },
  // The Python cell. A Stop writes SIGINT (2) into the interrupt buffer: Python raises
  // KeyboardInterrupt in the student's loop. Python watches the buffer only while the
  // student's code runs, so a Stop that comes while other work is ahead of it in the queue
  // (a gallery simulation in idle time) stops nothing else; the page writes it again
  // until the code's request settles.
  interrupt: (_py, { buffer }) => {
    interrupt = new Int32Array(buffer);
    return { installed: true };
  },
};

function callVerb<N extends VerbName>(py: Python, verb: N, raw: unknown): VerbResult<N> {
  const handler: Verb<N> = verbs[verb];
  return handler(py, v.parse(VERBS[verb].args, raw));
}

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

function handle(py: Python, req: RequestMessage): void {
  if ("fn" in req && req.fn === "genome_view" && someRunRunning()) {
    riders.push({ id: req.id, args: req.args }); // answered from the next iteration's batch
    return;
  }
  const value = "fn" in req ? callFunction(py, req.fn, req.args, req.run ?? false) : callVerb(py, req.verb, req.args);
  post({ kind: "result", id: req.id, value }, transferables(value));
}

self.onmessage = async (ev: MessageEvent<unknown>) => {
  const parsed = v.safeParse(requestMessage, ev.data);
  if (!parsed.success) {
    // not a request of this protocol: a bug on the page; answer its id if it has one
    const id = v.is(v.object({ id: v.number() }), ev.data) ? ev.data.id : null;
    post({ kind: "error", id, ...describeError(python, new Error(`not a worker request: ${parsed.issues[0].message}`)) });
    return;
  }
  const req = parsed.output;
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
