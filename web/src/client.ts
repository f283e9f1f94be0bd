// The page's side of the worker protocol: one promise per request id, listeners for
// start-up stages and evolution progress, and a hard stop that terminates a busy
// worker and starts a fresh one.
import type {
  EvolutionState, FieldProblem, LoadStage, ProgressRecord, RequestBody, RequestType, ResultMap, WorkerMessage,
} from "./protocol";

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

/** pysim refused an input (pysim.errors.FieldError): the field, what is allowed, what came. */
export class FieldError extends PythonError implements FieldProblem {
  readonly field: string;
  readonly allowed: string;
  readonly got: string | null;

  constructor(message: string, pythonType: string | null, problem: FieldProblem) {
    super(message, pythonType, null);
    this.field = problem.field;
    this.allowed = problem.allowed;
    this.got = problem.got;
  }
}

/**
 * One line for the user about an error: a refused input from its fields ("config.population
 * = 1: allowed an integer in [2, 10000]"), anything else by its message. A FieldError whose
 * message pysim wrote itself (not the one FieldError builds from the fields, e.g. a file's
 * "values[130] (k2, N/m) = 25000: ...", on field "file") shows that message: it says more.
 */
export function problemText(e: unknown): string {
  if (e instanceof FieldError) {
    // pysim.errors.FieldError's own message for these fields, word for word
    const built = `${e.field}: ${e.got ?? "missing"} is not allowed; allowed: ${e.allowed}`;
    if (e.message !== built) return e.message;
    return e.got === null ? `${e.field} is missing; allowed ${e.allowed}` : `${e.field} = ${e.got}: allowed ${e.allowed}`;
  }
  return e instanceof Error ? e.message : String(e);
}

/** A start-up stage as the page saw it; `at` = performance.now() on arrival (ms). */
export interface StageEvent { stage: LoadStage; progress: number; text: string; at: number }

interface Pending {
  resolve: (v: never) => void;
  reject: (e: Error) => void;
}

type Listener<T> = (v: T) => void;

export class WorkerClient {
  private worker!: Worker;
  private nextId = 1;
  private pending = new Map<number, Pending>();
  private readyPromise!: Promise<void>;
  private stageListeners = new Set<Listener<StageEvent>>();
  private progressListeners = new Set<Listener<{ runId: string; record: ProgressRecord }>>();
  private evolutionListeners = new Set<Listener<{ runId: string; state: EvolutionState; message?: string }>>();
  private errorListeners = new Set<Listener<PythonError>>();
  /** every stage reported since the last (re)start, in order */
  readonly stages: StageEvent[] = [];

  constructor(private readonly makeWorker: () => Worker) {
    this.start();
  }

  /** Resolves when Python, numpy and pysim are loaded; rejects if start-up failed. */
  get ready(): Promise<void> {
    return this.readyPromise;
  }

  onStage(f: Listener<StageEvent>): () => void { return add(this.stageListeners, f); }
  onProgress(f: Listener<{ runId: string; record: ProgressRecord }>): () => void { return add(this.progressListeners, f); }
  onEvolution(f: Listener<{ runId: string; state: EvolutionState; message?: string }>): () => void {
    return add(this.evolutionListeners, f);
  }
  /** errors not tied to a request (start-up, the evolution loop) */
  onError(f: Listener<PythonError>): () => void { return add(this.errorListeners, f); }

  request<T extends RequestType>(body: RequestBody<T> & { type: T }): Promise<ResultMap[T]> {
    const id = this.nextId++;
    return new Promise<ResultMap[T]>((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...body, id });
    });
  }

  /**
   * Stop an evolution. Asks the worker first; if Python is busy in a long iteration
   * and does not answer within `graceMs`, terminates the worker and starts a new one.
   */
  async stopEvolution(runId: string, graceMs = 500): Promise<"graceful" | "restarted"> {
    const polite = this.request({ type: "evolve.stop", runId }).then(() => "graceful" as const);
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
    const err = new PythonError("the worker was restarted", null, null);
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
    this.start();
  }

  terminate(): void {
    this.worker.terminate();
  }

  private start(): void {
    this.stages.length = 0;
    this.worker = this.makeWorker();
    let readyResolve!: () => void;
    let readyReject!: (e: Error) => void;
    this.readyPromise = new Promise<void>((res, rej) => { readyResolve = res; readyReject = rej; });
    // A caller that never awaits `ready` must not see an unhandled rejection.
    this.readyPromise.catch(() => {});
    this.worker.onmessage = (ev: MessageEvent<WorkerMessage>) => this.dispatch(ev.data, readyResolve, readyReject);
    this.worker.onerror = (ev: ErrorEvent) => {
      const e = new PythonError(`worker failed: ${ev.message}`, null, null);
      readyReject(e);
      for (const f of this.errorListeners) f(e);
    };
  }

  private dispatch(msg: WorkerMessage, readyResolve: () => void, readyReject: (e: Error) => void): void {
    switch (msg.kind) {
      case "stage": {
        const s = { stage: msg.stage, progress: msg.progress, text: msg.text, at: performance.now() };
        this.stages.push(s);
        for (const f of this.stageListeners) f(s);
        if (msg.stage === "ready") readyResolve();
        return;
      }
      case "result": {
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        p?.resolve(msg.value as never);
        return;
      }
      case "error": {
        const e = msg.field
          ? new FieldError(msg.message, msg.pythonType, msg.field)
          : new PythonError(msg.message, msg.pythonType, msg.traceback);
        if (msg.id === null) {
          readyReject(e);
          for (const f of this.errorListeners) f(e);
          return;
        }
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        p?.reject(e);
        return;
      }
      case "progress":
        for (const f of this.progressListeners) f({ runId: msg.runId, record: msg.record });
        return;
      case "evolution":
        for (const f of this.evolutionListeners) {
          f({ runId: msg.runId, state: msg.state, ...(msg.message === undefined ? {} : { message: msg.message }) });
        }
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
  return new WorkerClient(() => new Worker(new URL("./worker/worker.ts", import.meta.url), { type: "module" }));
}
