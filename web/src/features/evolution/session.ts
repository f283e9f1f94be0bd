// One evolution run as the page sees it: start, run, pause, one step, stop, reset and
// resume from a pysim-run file, over the worker protocol. After every iteration the run
// is checkpointed (the worker's pysim-run file -> memory and IndexedDB) so a reload, or
// a worker that died, can resume it. Holds the run's history (for the chart) and its
// best (for the scene, results and share link).
import type { WorkerClient, WorkerDeath } from "../../client";
import type {
  BestGenome, EvolutionConfig, EvolutionState, Json, ProgressRecord, RunHistory, RunSummary,
} from "../../protocol";
import { CheckpointWriter, clearCheckpoint, type Checkpoint } from "../../store/checkpoints";
import { t } from "../../i18n";

/** "crashed": the worker died under the run; resume it from `lastCheckpoint`. */
export type SessionState = EvolutionState | "idle" | "crashed";

export type SessionEvent =
  | { kind: "state"; state: SessionState; message?: string }
  | { kind: "progress"; record: ProgressRecord }
  | { kind: "best"; best: BestGenome }
  | { kind: "reset" }
  /** a checkpoint was taken: `saved` in IndexedDB so far, `off` why they are not saved */
  | { kind: "checkpoint"; saved: number; off: string | null; iteration: number }
  /** the worker died under the run at `iteration` (done); `wasRunning`: it was running */
  | { kind: "crashed"; death: WorkerDeath; iteration: number; wasRunning: boolean; checkpoint: Checkpoint | null };

const emptyHistory = (): RunHistory => ({ iteration: [], phase: [], best: [], mean: [], seconds: [] });

export class EvolutionSession {
  runId: string | null = null;
  state: SessionState = "idle";
  /** the configuration of the current run (null before the first start) */
  config: EvolutionConfig | null = null;
  history: RunHistory = emptyHistory();
  best: BestGenome | null = null;
  /** best fitness so far per iteration (never decreasing; the chart's "best") */
  bestSoFar: number[] = [];
  readonly writer = new CheckpointWriter();
  /** the newest checkpoint of this run, kept in memory too (resume after a worker death
   * works even when the browser stores nothing) */
  lastCheckpoint: Checkpoint | null = null;
  private readonly listeners = new Set<(e: SessionEvent) => void>();

  constructor(private readonly client: WorkerClient, private readonly checkpoints = true) {
    client.onProgress(({ runId, record, checkpoint }) => { if (runId === this.runId) this.onRecord(record, checkpoint); });
    client.onEvolution(({ runId, state, message }) => {
      if (runId !== this.runId) return;
      this.setState(state, message);
      if (state === "stopped") this.runId = null;
    });
    client.onDeath((death) => { void this.onDeath(death); });
  }

  on(f: (e: SessionEvent) => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  get iteration(): number { return this.history.iteration.length; }
  get active(): boolean { return this.runId !== null && (this.state === "running" || this.state === "paused"); }

  /** A new run with `config` (the previous one is stopped and forgotten). */
  async start(config: EvolutionConfig, run: boolean): Promise<void> {
    await this.stopWorkerRun();
    this.clearResults();
    this.config = config;
    this.lastCheckpoint = null;
    this.writer.restart();
    const out = await this.client.call("evolution_start", config, { run });
    this.runId = out.runId;
    this.setState(run ? "running" : "paused");
  }

  async pause(): Promise<void> {
    if (this.runId && this.state === "running") await this.client.verb("pause", { runId: this.runId });
  }

  async resume(): Promise<void> {
    if (this.runId && this.state === "paused") await this.client.verb("resume", { runId: this.runId });
  }

  /** One iteration by hand (the run must be paused). */
  async step(): Promise<ProgressRecord | null> {
    if (!this.runId || this.state !== "paused") return null;
    return this.client.call("evolution_step", { runId: this.runId });
  }

  /** End the run; its history, best and checkpoint stay (export, share, resume later). */
  async stop(): Promise<void> {
    await this.stopWorkerRun();
    this.setState("stopped");
  }

  /** Forget the run: history, best and the saved checkpoint. */
  async reset(): Promise<void> {
    await this.stopWorkerRun();
    this.clearResults();
    this.config = null;
    this.lastCheckpoint = null;
    this.setState("idle");
    await this.writer.flush();
    if (this.checkpoints) await clearCheckpoint().catch(() => {});
  }

  /**
   * Continue a run from a pysim-run file (a checkpoint or an imported file): pysim
   * validates it first; if it is refused, nothing here changes and the error is thrown.
   */
  async restore(file: Json): Promise<RunSummary> {
    const out = await this.client.call("evolution_restore", { file });
    await this.stopWorkerRun();
    this.clearResults();
    this.config = out.config;
    this.history = out.history;
    this.bestSoFar = runningMax(out.history.best);
    this.best = out.best;
    this.runId = out.runId;
    this.lastCheckpoint = { savedAt: Date.now(), iteration: out.iteration, iterations: out.config.iterations, file };
    this.writer.restart();
    const done = out.iteration >= out.config.iterations;
    if (done) {
      await this.client.call("evolution_stop", { runId: out.runId }).catch(() => {});
      this.runId = null;
    }
    this.setState(done ? "done" : "paused");
    if (out.best) this.emit({ kind: "best", best: out.best });
    return out;
  }

  /** The run as a pysim-run file (export). */
  async runFile(): Promise<Json> {
    if (!this.runId) throw new Error(t("evolution.storage.noRun"));
    return this.client.call("evolution_checkpoint", { runId: this.runId });
  }

  // ---------------------------------------------------------------- internals

  private async stopWorkerRun(): Promise<void> {
    const id = this.runId;
    this.runId = null;
    if (id) await this.client.stopEvolution(id, 1_000).catch(() => {});
  }

  private clearResults(): void {
    this.history = emptyHistory();
    this.bestSoFar = [];
    this.best = null;
    this.emit({ kind: "reset" });
  }

  /** The worker died: the run in it is gone; what the page holds stays, to resume. */
  private async onDeath(death: WorkerDeath): Promise<void> {
    if (!this.runId || (this.state !== "running" && this.state !== "paused")) return;
    const wasRunning = this.state === "running";
    this.runId = null;
    await this.writer.flush();
    this.setState("crashed", death.reason);
    this.emit({ kind: "crashed", death, iteration: this.iteration, wasRunning, checkpoint: this.lastCheckpoint });
  }

  private onRecord(r: ProgressRecord, file?: Json): void {
    const h = this.history;
    h.iteration.push(r.iteration);
    h.phase.push(r.phase);
    h.best.push(r.iterationBest);
    h.mean.push(r.mean);
    h.seconds.push(r.seconds);
    const prev = this.bestSoFar.at(-1) ?? -Infinity;
    this.bestSoFar.push(r.best);
    this.emit({ kind: "progress", record: r });
    if (r.best > prev && r.genome.length) {
      this.best = { genome: r.genome, fitness: r.best, perGoal: r.perGoal };
      this.emit({ kind: "best", best: this.best });
    }
    void this.checkpoint(r, file);
  }

  /** Keep the run's file after an iteration (the worker's, or asked for after a step). */
  private async checkpoint(r: ProgressRecord, given?: Json): Promise<void> {
    const runId = this.runId;
    if (!runId || !this.config) return;
    let file: Json;
    try {
      file = given ?? await this.client.call("evolution_checkpoint", { runId });
    } catch {
      return; // the run ended meanwhile (stopped, or its worker died): nothing to keep
    }
    if (this.runId !== runId) return;
    const it = typeof file === "object" && !Array.isArray(file) ? Number(file["iteration"]) : r.iteration;
    const cp: Checkpoint = { savedAt: Date.now(), iteration: it, iterations: this.config.iterations, file };
    this.lastCheckpoint = cp;
    if (this.checkpoints) await this.writer.save(cp);
    this.emit({ kind: "checkpoint", saved: this.writer.saved, off: this.checkpoints ? this.writer.off : t("evolution.storage.turnedOff"), iteration: it });
  }

  private setState(state: SessionState, message?: string): void {
    this.state = state;
    this.emit({ kind: "state", state, ...(message === undefined ? {} : { message }) });
  }

  private emit(e: SessionEvent): void {
    for (const f of this.listeners) f(e);
  }
}

function runningMax(xs: number[]): number[] {
  let m = -Infinity;
  return xs.map((x) => (m = Math.max(m, x)));
}
