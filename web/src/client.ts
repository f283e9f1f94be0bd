// The page's side of the worker protocol: one promise per request id, listeners for
// start-up stages and evolution progress, a hard stop that terminates a busy worker and
// starts a fresh one, and the worker's lifecycle: a worker that dies (an uncaught error,
// a fatal Python error, a failed boot, or killed without a word, as by running out of
// memory) is noticed, reported and replaced by a new one, booted in stages again.
import * as v from "valibot";
import type {
  AskedPopulation, CodeProblem, EvolutionState, FieldProblem, Json, LoadStage, ProgressRecord, PythonStart, WorkerMessage,
} from "./protocol";
import { FieldError } from "./fields/error";
import { t } from "./i18n";

// the one FieldError and its renderer live in fields/error.ts (imported from here too)
export { FieldError, problemText } from "./fields/error";
import {
  FUNCTIONS, VERBS, type Args, type FunctionName, type Result, type VerbArgs, type VerbName, type VerbResult,
} from "./worker/functions";

/** A Python (or worker) error, with the exception's text. */
export class PythonError extends Error {
  constructor(
    message: string,
    readonly pythonType: string | null,
    readonly traceback: string | null,
  ) {
    super(message);
    this.name = pythonType ?? "WorkerError";
  }
}

/** A request lost because its worker ended (crashed, or restarted on purpose). */
export class WorkerDiedError extends PythonError {
  constructor(message: string, readonly crashed: boolean) {
    super(message, null, null);
    this.name = "WorkerDied";
  }
}

/** The student's code failed (pysim.usercode.UserCodeError): the message, its line, its kind. */
export class UserCodeError extends FieldError {
  readonly line: number | null;
  readonly kind: CodeProblem["kind"];
  readonly stdout: string;
  readonly stderr: string;
  readonly codeTraceback: string;

  constructor(message: string, pythonType: string | null, problem: FieldProblem, code: CodeProblem) {
    super(problem, { message, pythonType });
    this.line = code.line;
    this.kind = code.kind;
    this.stdout = code.stdout;
    this.stderr = code.stderr;
    this.codeTraceback = code.traceback;
  }
}

/** A start-up stage as the page saw it; `at` = performance.now() on arrival (ms). */
export interface StageEvent { stage: LoadStage; progress: number; text: string; at: number }

/** A worker that died on its own (not one the page ended on purpose). */
export interface WorkerDeath {
  /** what happened, in plain words ("no word came from it (it may have run out of memory…)") */
  reason: string;
  /** whether a new worker is starting (false: start-up failed too often; reload the page) */
  restarting: boolean;
  /** how many workers have died on their own since the page opened */
  deaths: number;
}

/** One progress record; `checkpoint` is the run as a pysim-run file just after it (the
 * worker attaches it to iterations made while running, before it starts the next). */
export interface ProgressEvent { runId: string; record: ProgressRecord; checkpoint?: Json }

interface Pending {
  /** the worker's answer, checked against the request's result schema */
  settle: (value: unknown) => void;
  reject: (e: Error) => void;
}

/** A request without its id: a pysim.api call (`run`: evolution_start only, start the
 * running loop at once) or one of the worker's verbs (worker/functions.ts). */
type Body = { fn: FunctionName; args: unknown; run?: boolean } | { verb: VerbName; args: unknown };

type Listener<T> = (v: T) => void;

/** A worker that fails to reach "ready" this many times in a row is not started again. */
const MAX_BOOT_FAILURES = 2;

interface Deferred { promise: Promise<void>; resolve(): void; reject(e: Error): void; settled: boolean }

function deferred(): Deferred {
  const d = { settled: false } as Deferred;
  d.promise = new Promise<void>((res, rej) => {
    d.resolve = () => { d.settled = true; res(); };
    d.reject = (e) => { d.settled = true; rej(e); };
  });
  // A caller that never awaits `ready` must not see an unhandled rejection.
  d.promise.catch(() => {});
  return d;
}

export class WorkerClient {
  private worker!: Worker;
  private nextId = 1;
  private pending = new Map<number, Pending>();
  private readyState: Deferred = deferred();
  /** which worker is current: messages and deaths of earlier ones are ignored */
  private generation = 0;
  private booted = false;
  private bootFailures = 0;
  private deaths = 0;
  /** no worker any more (terminate(), or start-up failed MAX_BOOT_FAILURES times) */
  private closed: WorkerDiedError | null = null;
  private stageListeners = new Set<Listener<StageEvent>>();
  private progressListeners = new Set<Listener<ProgressEvent>>();
  private evolutionListeners = new Set<Listener<{ runId: string; state: EvolutionState; message?: string }>>();
  private errorListeners = new Set<Listener<PythonError | FieldError>>();
  private deathListeners = new Set<Listener<WorkerDeath>>();
  private evaluateListeners = new Set<Listener<{ runId: string; asked: AskedPopulation }>>();
  /** every stage reported since the last (re)start, in order */
  readonly stages: StageEvent[] = [];
  /** how the current worker's Python started (set at ready; null before) */
  pythonStart: PythonStart | null = null;
  /** the current worker's interrupt buffer (cross-origin isolated pages only): 2 = SIGINT */
  private interruptBuffer: Int32Array | null = null;
  /** requests sent so far, by type (resends included): window.fishApp.requests, for tests */
  readonly sent: Partial<Record<FunctionName | VerbName, number>> = {};
  /** requests sent and not answered yet, by type (the pool counts the views that will ride
   * in its next chunk on this worker: see waiting()) */
  private readonly unanswered: Partial<Record<FunctionName | VerbName, number>> = {};

  /** `makeWorker(name)`: a new worker with that name (it holds a Web Lock of the name
   * while it lives; see worker/alive.ts). */
  constructor(private readonly makeWorker: (name: string) => Worker) {
    this.start();
  }

  /** Resolves when Python, numpy and pysim are loaded in the current worker (after a
   * death: in the new one); rejects if start-up failed for good. */
  get ready(): Promise<void> {
    return this.readyState.promise;
  }

  onStage(f: Listener<StageEvent>): () => void { return add(this.stageListeners, f); }
  onProgress(f: Listener<ProgressEvent>): () => void { return add(this.progressListeners, f); }
  onEvolution(f: Listener<{ runId: string; state: EvolutionState; message?: string }>): () => void {
    return add(this.evolutionListeners, f);
  }
  /** errors not tied to a request (the evolution loop, start-up that failed for good) */
  onError(f: Listener<PythonError | FieldError>): () => void { return add(this.errorListeners, f); }
  /** a worker died on its own; its runs are gone, a new worker is starting */
  onDeath(f: Listener<WorkerDeath>): () => void { return add(this.deathListeners, f); }
  /** the running loop asked a population for the page's pool to evaluate (evolution/pool.ts
   * answers with evolution_tell); only sent while the worker was told a pool size above 1 */
  onEvaluate(f: Listener<{ runId: string; asked: AskedPopulation }>): () => void { return add(this.evaluateListeners, f); }

  /**
   * Call pysim.api function `fn`; the promise settles with the worker's answer. If the
   * worker dies first, the promise rejects with a WorkerDiedError, except for functions
   * that need no state of the dead worker (`resendable` in worker/functions.ts): those
   * are sent once more to the new worker, so scenes, gallery and forms just wait for it.
   * `run` (evolution_start only): start the running loop at once.
   */
  call<N extends FunctionName>(fn: N, args: Args<N>, { run }: { run?: boolean } = {}): Promise<Result<N>> {
    const row = FUNCTIONS[fn];
    const body: Body = { fn, args, ...(run === undefined ? {} : { run }) };
    return this.send(body, (value) => v.parse(row.result, value), row.resendable ? 1 : 0);
  }

  /** How many requests of `fn` this worker has not answered yet. */
  waiting(fn: FunctionName | VerbName): number {
    return this.unanswered[fn] ?? 0;
  }

  /** Ask the worker itself (pause, resume, pool, memory, interrupt); never re-sent. */
  verb<N extends VerbName>(verb: N, args: VerbArgs<N>): Promise<VerbResult<N>> {
    return this.send({ verb, args }, (value) => v.parse(VERBS[verb].result, value), 0);
  }

  private send<R>(body: Body, check: (value: unknown) => R, resends: number): Promise<R> {
    if (this.closed) return Promise.reject(this.closed);
    const id = this.nextId++;
    const key = "fn" in body ? body.fn : body.verb;
    this.sent[key] = (this.sent[key] ?? 0) + 1;
    this.unanswered[key] = (this.unanswered[key] ?? 0) + 1;
    const answered = (): void => { this.unanswered[key] = Math.max(0, (this.unanswered[key] ?? 1) - 1); };
    return new Promise<R>((resolve, reject) => {
      const retry = (e: Error): void => {
        answered();
        if (e instanceof WorkerDiedError && resends > 0 && !this.closed) this.send(body, check, resends - 1).then(resolve, reject);
        else reject(e);
      };
      const settle = (value: unknown): void => {
        answered();
        try {
          resolve(check(value));
        } catch (e) {
          reject(e instanceof Error ? e : new Error(String(e)));
        }
      };
      this.pending.set(id, { settle, reject: retry });
      this.worker.postMessage({ ...body, id });
    });
  }

  /**
   * Stop an evolution. Asks the worker first; if Python is busy in a long iteration
   * and does not answer within `graceMs`, terminates the worker and starts a new one.
   */
  async stopEvolution(runId: string, graceMs = 500): Promise<"graceful" | "restarted"> {
    const polite = this.call("evolution_stop", { runId }).then(() => "graceful" as const);
    const timeout = new Promise<"timeout">((r) => setTimeout(() => r("timeout"), graceMs));
    const outcome = await Promise.race([polite.catch(() => "timeout" as const), timeout]);
    if (outcome === "graceful") return outcome;
    this.restart();
    for (const f of this.evolutionListeners) f({ runId, state: "stopped", message: "worker restarted" });
    return "restarted";
  }

  /** Terminate the worker (whatever Python is doing) and boot a fresh one. */
  restart(): void {
    this.worker.terminate();
    this.replace(new WorkerDiedError("the worker was restarted", false));
  }

  /** Whether Python can be interrupted in place (the page is cross-origin isolated). */
  get canInterrupt(): boolean {
    return this.interruptBuffer !== null;
  }

  /** Ask Python to raise KeyboardInterrupt (false: no interrupt buffer on this page). */
  interrupt(): boolean {
    if (!this.interruptBuffer) return false;
    Atomics.store(this.interruptBuffer, 0, 2);
    return true;
  }

  /**
   * End a worker that is stuck in Python (a student's endless loop, where it cannot be
   * interrupted) and start a new one. The page hears of it as of a death (onDeath, with
   * `reason`), so an evolution run in it offers its checkpoint, as after a crash.
   */
  stopPython(reason: string): void {
    this.worker.terminate();
    this.died(this.generation, reason);
  }

  /** End the worker for good (the page is going away, or the pool dropped it). A worker
   * still starting never will: `ready` rejects, so nobody waits on it for ever. */
  terminate(): void {
    this.closed = new WorkerDiedError("the worker was terminated", false);
    this.generation++;
    this.worker.terminate();
    if (!this.readyState.settled) this.readyState.reject(this.closed);
    this.failPending(this.closed);
  }

  /**
   * Tests only: kill the worker the way a crash would (no message, no clean-up here).
   * The page learns of it as of a real crash, through the worker's life lock.
   */
  killForTest(): void {
    this.worker.terminate();
  }

  // ---------------------------------------------------------------- lifecycle

  private start(): void {
    this.stages.length = 0;
    this.pythonStart = null;
    this.booted = false;
    const gen = ++this.generation;
    // A worker that died before it was ready leaves the same `ready` pending: callers
    // that wait for Python wait for the next worker.
    if (this.readyState.settled) this.readyState = deferred();
    const name = `fish-worker-${gen}-${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}`;
    const worker = this.makeWorker(name);
    this.worker = worker;
    this.interruptBuffer = null;
    // Stop for student code: with SharedArrayBuffer (cross-origin isolated) Python is
    // interrupted in place; otherwise stopPython ends the worker.
    if (typeof SharedArrayBuffer !== "undefined" && globalThis.crossOriginIsolated) {
      const buffer = new SharedArrayBuffer(4);
      const view = new Int32Array(buffer);
      this.verb("interrupt", { buffer }).then(() => {
        if (gen === this.generation) this.interruptBuffer = view;
      }, () => {});
    }
    let watching = false;
    worker.onmessage = (ev: MessageEvent<WorkerMessage>) => {
      if (gen !== this.generation) return;
      // The worker takes its life lock before it says anything (worker/alive.ts).
      if (!watching) { watching = true; this.watchLife(gen, name); }
      this.dispatch(gen, ev.data);
    };
    worker.onerror = (ev: ErrorEvent) => {
      ev.preventDefault(); // reported here, not again as a page error
      const what = ev.message ? ev.message.replace(/^Uncaught /, "") : t("loading.scriptNotLoaded");
      this.died(gen, t("loading.uncaught", { what }));
    };
  }

  /** Wait for the worker's life lock: it is granted to us when the worker is gone. */
  private watchLife(gen: number, name: string): void {
    const locks = typeof navigator === "undefined" ? undefined : navigator.locks;
    if (!locks) return; // not a secure context: only error events tell of a death
    // Only a lock the worker holds means anything (a worker without Web Locks holds none,
    // and asking for a free lock would be granted at once, as if it had died).
    locks.query().then(({ held }) => {
      if (gen !== this.generation || !held?.some((l) => l.name === name)) return;
      return locks.request(name, () => {
        this.died(gen, t("loading.noWord"));
      });
    }).catch(() => {});
  }

  /** The current worker ended on its own: report it, start a new one, settle its requests. */
  private died(gen: number, reason: string): void {
    if (gen !== this.generation || this.closed) return; // an earlier worker, replaced on purpose
    this.worker.terminate(); // an error event alone does not end a worker
    this.deaths++;
    if (!this.booted) this.bootFailures++;
    const restarting = this.bootFailures < MAX_BOOT_FAILURES;
    const err = new WorkerDiedError(t("loading.workerStopped", { reason }), true);
    for (const f of this.deathListeners) f({ reason, restarting, deaths: this.deaths });
    if (restarting) {
      this.replace(err);
      return;
    }
    this.closed = new WorkerDiedError(t("loading.couldNotStart", { reason }), true);
    this.generation++;
    this.readyState.reject(this.closed);
    this.failPending(this.closed);
    for (const f of this.errorListeners) f(this.closed);
  }

  /** A new worker first, then the old one's requests settle (resendable ones go to it). */
  private replace(err: WorkerDiedError): void {
    const lost = [...this.pending.values()];
    this.pending.clear();
    this.start();
    for (const p of lost) p.reject(err);
  }

  private failPending(err: Error): void {
    const lost = [...this.pending.values()];
    this.pending.clear();
    for (const p of lost) p.reject(err);
  }

  private dispatch(gen: number, msg: WorkerMessage): void {
    switch (msg.kind) {
      case "stage": {
        const s = { stage: msg.stage, progress: msg.progress, text: msg.text, at: performance.now() };
        this.stages.push(s);
        for (const f of this.stageListeners) f(s);
        if (msg.stage === "ready") {
          this.pythonStart = msg.start ?? null;
          this.booted = true;
          this.bootFailures = 0;
          this.readyState.resolve();
        }
        return;
      }
      case "result": {
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        p?.settle(msg.value);
        return;
      }
      case "error": {
        const e = msg.field && msg.code
          ? new UserCodeError(msg.message, msg.pythonType, msg.field, msg.code)
          : msg.field
            ? new FieldError(msg.field, { message: msg.message, pythonType: msg.pythonType })
            : new PythonError(msg.message, msg.pythonType, msg.traceback);
        if (msg.id === null) {
          // before "ready": start-up failed, this worker can do nothing
          if (!this.booted) { this.died(gen, t("loading.startFailed", { message: msg.message })); return; }
          for (const f of this.errorListeners) f(e);
          return;
        }
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        p?.reject(e);
        return;
      }
      case "progress":
        for (const f of this.progressListeners) {
          f({ runId: msg.runId, record: msg.record, ...(msg.checkpoint === undefined ? {} : { checkpoint: msg.checkpoint }) });
        }
        return;
      case "evolution":
        for (const f of this.evolutionListeners) {
          f({ runId: msg.runId, state: msg.state, ...(msg.message === undefined ? {} : { message: msg.message }) });
        }
        return;
      case "evaluate":
        for (const f of this.evaluateListeners) f({ runId: msg.runId, asked: msg.asked });
        return;
    }
  }
}

function add<T>(set: Set<T>, f: T): () => void {
  set.add(f);
  return () => set.delete(f);
}

/** The app's worker, bundled by Vite as an ES module worker. */
export function createPythonClient(): WorkerClient {
  return new WorkerClient((name) => new Worker(new URL("./worker/worker.ts", import.meta.url), { type: "module", name }));
}
