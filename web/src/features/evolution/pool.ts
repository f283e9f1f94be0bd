// The page's evaluation pool: W Pyodide workers evaluating each iteration's population in
// chunks of whole genomes. The primary worker (the notebook's, web/src/client.ts) keeps
// the run: its optimiser, RNG and checkpoints; it asks a population, the pool splits it
// (the primary evaluates the first chunk itself), joins the chunks in order and tells
// the primary, which makes the same progress record evolution_step would have: a genome
// scores the same bits alone as in its population, so the results do not depend on W.
// The extra workers start one after another (pyodide#5044: several loadPyodide at once
// can hang), each loading its own Pyodide, only once the page is ready; one that is
// removed while it starts (the control went down) or takes longer than START_LIMIT_MS is
// ended and the next one may start. A chunk whose worker fails or is ended is run again
// on another; Stop ends every busy worker.
import { WorkerClient, WorkerDiedError, createPythonClient } from "../../client";
import type { AskedPopulation, ChunkEvaluation, EvaluateRef, EvolutionConfig, ProgressRecord } from "../../protocol";
import { must } from "../../must";
import { t } from "../../i18n";

/** The control's range (the page's hardware, not the model's: pysim has no say in it). */
export const MAX_WORKERS = 8;

/** How long an extra worker may stay "starting" before the pool ends it and goes on
 * without it (a start takes 5–60 s; WebKit once kept one starting for over 600 s). */
export const START_LIMIT_MS = 300_000;

export interface PoolOptions {
  /** ms an extra worker may take to start (START_LIMIT_MS) */
  startLimitMs?: number;
  /** calls `f` after `ms` (setTimeout; tests pass their own clock); returns a cancel */
  timer?: (f: () => void, ms: number) => () => void;
}

/** The words the pool shows (its note; the control's "using N workers"), in one place. */
export const poolText = {
  worker: (n: number): string => t("evolution.pool.worker", { n }),
  using: (n: number): string => t("evolution.pool.using", { count: n }),
};

const realTimer = (f: () => void, ms: number): (() => void) => {
  const t = setTimeout(f, ms);
  return () => { clearTimeout(t); };
};

export type MemberState = "starting" | "ready" | "busy" | "failed";

export interface PoolStatus {
  /** the number of workers asked for (the control) */
  target: number;
  /** how many evaluate the next iteration: the primary and the extra workers ready */
  using: number;
  /** each worker's state, the primary first */
  states: MemberState[];
  /** chunks each worker has evaluated since it joined */
  chunks: number[];
  /** chunks run again on another worker because theirs died or was ended */
  reruns: number;
  /** why fewer workers are used than asked for, or null */
  note: string | null;
  /** seconds of the last iteration (ask to tell, as pysim measured it), or null */
  iterationSeconds: number | null;
}

/** min(cores − 1, 4), at least 1; 1 where the device reports less than 4 GB (each worker
 * holds its own Pyodide, a few hundred MB). WebKit (Safari, and every iOS browser) does not
 * tell the cores: it says 4 below 8 cores (4 on a 2-core machine), so there at most 2,
 * which pays on 2 cores and costs nothing anywhere (docs/choices.md). */
export function defaultWorkers(
  nav: { hardwareConcurrency?: number; deviceMemory?: number; userAgent?: string } = navigator,
): number {
  if (nav.deviceMemory !== undefined && nav.deviceMemory < 4) return 1;
  const w = Math.max(1, Math.min((nav.hardwareConcurrency ?? 1) - 1, 4));
  return isWebKit(nav.userAgent ?? "") && (nav.hardwareConcurrency ?? 0) < 8 ? Math.min(w, 2) : w;
}

/** WebKit's engine: AppleWebKit without Chromium's "Chrome/" (Chromium's UA names both). */
function isWebKit(ua: string): boolean {
  return /AppleWebKit\//.test(ua) && !/(Chrome|Chromium|Edg|HeadlessChrome)\//.test(ua);
}

/** [start, stop) of `parts` near-equal chunks of range(n), the first ones one larger
 * (the same rule as pysim.parallel.chunks). */
export function chunks(n: number, parts: number): [number, number][] {
  const p = Math.max(1, Math.min(parts, n));
  const q = Math.floor(n / p), r = n % p;
  const out: [number, number][] = [];
  let start = 0;
  for (let i = 0; i < p; i++) {
    const stop = start + q + (i < r ? 1 : 0);
    out.push([start, stop]);
    start = stop;
  }
  return out;
}

/**
 * [start, stop) chunks of range(n), one per worker, sized so that all finish together:
 * each worker's share in proportion to its speed (1 / its pace, seconds per genome), kept
 * within half and one and a half times an equal share (a small chunk pays Python's fixed
 * cost per call, so its pace looks worse than it is: unbounded, a slow moment would shrink
 * a worker's chunk for good); equal chunks (chunks()) while any pace is unknown. `extra`:
 * work already bound for a worker, in genomes (the views that will ride in the notebook's
 * worker's chunk, about a genome each: one genome towards the 4 goals), which its chunk is
 * that much smaller for. The bits do not depend on it: a genome scores the same in any chunk.
 */
export function balanced(n: number, paces: readonly (number | null)[], extra: readonly number[] = []): [number, number][] {
  const k = Math.max(1, Math.min(paces.length, n));
  if (paces.length !== k || paces.some((p) => p === null || !(p > 0))) return chunks(n, k);
  const speed = paces.map((p) => 1 / (p ?? 1));
  const total = speed.reduce((a, b) => a + b, 0);
  const even = n / k;
  const work = n + extra.reduce((a, b) => a + b, 0);
  const want = speed.map((v, i) => Math.min(1.5 * even, Math.max(0.5 * even, (work * v) / total - (extra[i] ?? 0))));
  // whole genomes, at least 1 each, summing to n: floor, then the largest remainders
  const sizes = want.map((w) => Math.max(1, Math.floor(w)));
  const order = want.map((w, i) => [w - Math.floor(w), i] as const).sort((a, b) => b[0] - a[0]).map(([, i]) => i);
  for (let left = n - sizes.reduce((a, b) => a + b, 0), j = 0; left !== 0; j++) {
    const i = must(order[j % k], "a chunk");
    const step = left > 0 ? 1 : -1;
    if (step < 0 && (sizes[i] ?? 1) <= 1) continue;
    sizes[i] = (sizes[i] ?? 0) + step;
    left -= step;
  }
  const out: [number, number][] = [];
  let start = 0;
  for (const size of sizes) { out.push([start, start + size]); start += size; }
  return out;
}

/** The views that will ride in a worker's next chunk, about a genome each: the genome_view
 * requests the notebook's worker holds back while its run runs (worker.ts). */
function riding(m: Member): number {
  return m.primary ? m.client.waiting("genome_view") : 0;
}

interface Member {
  client: WorkerClient;
  /** seconds per genome of its recent chunks, as the page saw them (send to answer: its
   * queue included), smoothed; null before its first chunk */
  pace: number | null;
  primary: boolean;
  state: MemberState;
  /** chunks in flight on it, and evaluated */
  busy: number;
  done: number;
  /** removed from the pool (the control went down): its client is terminated */
  gone: boolean;
  /** resolves when it is removed (a start waited on ends there) */
  removed: Promise<void>;
  remove(): void;
}

function member(client: WorkerClient, primary: boolean): Member {
  let remove = (): void => {};
  const removed = new Promise<void>((r) => { remove = r; });
  return { client, primary, state: "starting", busy: 0, done: 0, gone: false, removed, remove, pace: null };
}

/** An iteration the pool gave up (Stop, or the primary died): nothing to tell. */
class Cancelled extends Error {}

export class EvaluationPool {
  private readonly members: Member[];
  private target: number;
  private started = false;
  private growing = false;
  private note: string | null = null;
  private iterationSeconds: number | null = null;
  /** bumped by Stop and by the primary's death: chunks of older iterations are not re-run */
  private epoch = 0;
  private toldSize = 1;
  private reruns = 0;
  private readonly listeners = new Set<(s: PoolStatus) => void>();
  private readonly startLimitMs: number;
  private readonly timer: (f: () => void, ms: number) => () => void;

  constructor(
    private readonly primary: WorkerClient,
    private readonly makeClient: () => WorkerClient = createPythonClient,
    target = defaultWorkers(),
    options: PoolOptions = {},
  ) {
    this.target = clampWorkers(target);
    this.startLimitMs = options.startLimitMs ?? START_LIMIT_MS;
    this.timer = options.timer ?? realTimer;
    const p = member(primary, true);
    this.members = [p];
    primary.ready.then(() => { p.state = "ready"; this.changed(); }, () => { p.state = "failed"; this.changed(); });
    primary.onDeath((d) => {
      p.state = d.restarting ? "starting" : "failed";
      this.epoch++;
      this.toldSize = 1; // the new primary starts with a pool size of 1
      this.changed();
    });
    primary.onStage((s) => { if (s.stage === "ready") { p.state = "ready"; this.changed(); } });
    primary.onEvaluate(({ runId, asked }) => { void this.iterate(runId, asked); });
    primary.onProgress(({ record }) => { this.iterationSeconds = record.seconds; this.changed(); });
    primary.onEvolution(({ state }) => { if (state === "stopped") this.stopAll(); });
  }

  get status(): PoolStatus {
    const live = this.members.filter((m) => !m.gone);
    return {
      target: this.target, using: this.usable().length, states: live.map((m) => m.state), chunks: live.map((m) => m.done), reruns: this.reruns,
      note: this.note, iterationSeconds: this.iterationSeconds,
    };
  }

  onChange(f: (s: PoolStatus) => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  /** Start the extra workers (once the page is ready: they must not delay it). */
  start(): void {
    this.started = true;
    void this.grow();
  }

  /** Ask for W workers (1..8): extra workers start one after another, or end. Failed
   * ones are dropped, so setting the control again tries them anew. */
  setTarget(w: number): void {
    this.target = clampWorkers(w);
    this.note = null;
    const extras = this.members.filter((m) => !m.primary && !m.gone);
    const keep = extras.filter((m) => m.state !== "failed").slice(0, this.target - 1);
    for (const m of extras) if (!keep.includes(m)) this.drop(m); // a chunk in flight on it is re-run elsewhere
    this.changed();
    void this.grow();
  }

  /**
   * Evaluate a population (flat, population x genomeLength) on up to `limit` workers:
   * one chunk of whole genomes per worker, joined in order. A chunk whose worker dies is
   * run again on another one.
   */
  async evaluate(runId: string, asked: AskedPopulation, limit = MAX_WORKERS): Promise<ChunkEvaluation> {
    const epoch = this.epoch;
    const members = this.usable().slice(0, Math.max(1, limit));
    const n = asked.genomeLength;
    const parts = balanced(asked.population, members.map((m) => m.pace), members.map(riding));
    const results = await Promise.all(parts.map(([a, b], i) =>
      this.chunk(members[i] ?? this.first, runId, asked.config, asked.genomes.slice(a * n, b * n), b - a, epoch)));
    return join(results);
  }

  /** One iteration by hand: ask the primary, evaluate on up to `limit` workers, tell. */
  async step(runId: string, limit = MAX_WORKERS): Promise<ProgressRecord> {
    const asked = await this.primary.call("evolution_ask", { runId });
    const evaluation = await this.evaluate(runId, asked, limit);
    return this.primary.call("evolution_tell", { runId, ...evaluation });
  }

  /** Each worker's Wasm heap, bytes, the primary first (null: no answer). */
  memory(): Promise<(number | null)[]> {
    return Promise.all(this.members.filter((m) => !m.gone).map((m) =>
      m.state === "failed" ? Promise.resolve(null)
        : m.client.verb("memory", null).then((r) => r.wasmHeapBytes, () => null)));
  }

  /** Tests only: kill an extra worker (1 = the first extra) the way a crash would. */
  killForTest(index: number): void {
    this.members.filter((m) => !m.gone)[index]?.client.killForTest();
  }

  // ---------------------------------------------------------------- internals

  /** The running loop's population: evaluate it and tell the primary. */
  private async iterate(runId: string, asked: AskedPopulation): Promise<void> {
    let evaluation: ChunkEvaluation;
    try {
      evaluation = await this.evaluate(runId, asked);
    } catch (e) {
      if (e instanceof Cancelled || e instanceof WorkerDiedError) return; // Stop, or the primary died
      this.note = t("evolution.pool.evaluationFailed", { message: (e as Error).message });
      this.changed();
      void this.primary.stopEvolution(runId).catch(() => {});
      return;
    }
    await this.primary.call("evolution_tell", { runId, ...evaluation }).catch(() => {}); // stopped meanwhile
  }

  private async chunk(
    first: Member, runId: string, config: EvolutionConfig, genomes: Float64Array, population: number, epoch: number,
  ): Promise<ChunkEvaluation> {
    for (let m = first; ;) {
      if (epoch !== this.epoch) throw new Cancelled("the iteration was stopped");
      const ref: EvaluateRef = m.primary ? { runId } : { config };
      const on = m;
      on.busy++;
      if (on.state === "ready") on.state = "busy";
      this.changed();
      try {
        const t0 = performance.now();
        const views = riding(on);
        const out = await on.client.call("evaluate_genomes", { ...ref, genomes, population });
        const pace = (performance.now() - t0) / 1000 / (population + views);
        on.pace = on.pace === null ? pace : (on.pace + pace) / 2;
        on.done++;
        return out;
      } catch (e) {
        // An extra worker that died (or was ended): its chunk goes to another worker.
        if (on.primary || !(e instanceof WorkerDiedError)) throw e;
        if (epoch !== this.epoch) throw new Cancelled("the iteration was stopped");
        m = this.replacement(on);
        this.reruns++;
      } finally {
        on.busy = Math.max(0, on.busy - 1);
        if (on.state === "busy" && on.busy === 0) on.state = "ready";
        this.changed();
      }
    }
  }

  /** The notebook's own worker, members[0]: always there (the pool never removes it). */
  private get first(): Member {
    return must(this.members[0], "the pool's primary worker");
  }

  /** Another worker for a chunk whose worker died: the least busy ready one. */
  private replacement(dead: Member): Member {
    const others = this.usable().filter((m) => m !== dead);
    return others.reduce((a, b) => (b.busy < a.busy ? b : a), others[0] ?? this.first);
  }

  /** The primary and the extra workers able to take a chunk now, within the target. */
  private usable(): Member[] {
    return this.members.filter((m) => !m.gone && (m.primary || m.state === "ready" || m.state === "busy")).slice(0, this.target);
  }

  /**
   * Start missing extra workers, one at a time, each once the one before is ready (or was
   * removed meanwhile: the control went down). One that fails to start, or is still
   * starting after startLimitMs, is ended and marked failed, with a note; growing stops.
   */
  private async grow(): Promise<void> {
    if (!this.started || this.growing) return;
    this.growing = true;
    try {
      await this.primary.ready.catch(() => {});
      for (;;) {
        const live = this.members.filter((m) => !m.primary && !m.gone);
        if (live.length >= this.target - 1) break;
        const m = this.add();
        const outcome = await this.whenStarted(m);
        if (m.gone || outcome === "ready" || outcome === "removed") continue; // removed meanwhile: its start is over too
        m.state = "failed";
        m.client.terminate();
        const ok = this.usable().length;
        const n = live.length + 2, using = poolText.using(ok);
        this.note = outcome === "late" ? t("evolution.pool.late", { n, seconds: Math.round(this.startLimitMs / 1000), using })
          : t("evolution.pool.startFailed", { n, message: outcome.message, using });
        this.changed();
        break;
      }
    } finally {
      this.growing = false;
    }
  }

  /** How a member's start ended: ready, removed, too late, or the error it failed with. */
  private async whenStarted(m: Member): Promise<"ready" | "removed" | "late" | Error> {
    let cancel = (): void => {};
    const late = new Promise<"late">((r) => { cancel = this.timer(() => { r("late"); }, this.startLimitMs); });
    try {
      return await Promise.race([
        m.client.ready.then(() => "ready" as const, (e: unknown) => (e instanceof Error ? e : new Error(String(e)))),
        m.removed.then(() => "removed" as const),
        late,
      ]);
    } finally {
      cancel();
    }
  }

  /** Remove an extra worker: end its client (its `ready` rejects; its chunks run elsewhere). */
  private drop(m: Member): void {
    m.gone = true;
    m.remove();
    m.client.terminate();
  }

  private add(): Member {
    const client = this.makeClient();
    const m = member(client, false);
    this.members.push(m);
    client.onStage((s) => { if (s.stage === "ready" && !m.gone) { m.state = m.busy ? "busy" : "ready"; this.changed(); } });
    client.onDeath((d) => { if (!m.gone) { m.state = d.restarting ? "starting" : "failed"; this.changed(); } });
    this.changed();
    return m;
  }

  /** Stop: the iteration in flight is dropped and every busy extra worker is ended and
   * started again (its Python may be deep in a chunk). */
  private stopAll(): void {
    this.epoch++;
    for (const m of this.members) {
      if (!m.primary && !m.gone && m.busy > 0) { m.state = "starting"; m.client.restart(); }
    }
    this.changed();
  }

  private changed(): void {
    // forget the ended ones; tell the primary how many evaluate (1: it steps alone, as ever)
    for (let i = this.members.length - 1; i > 0; i--) {
      const m = this.members[i];
      if (m?.gone && m.busy === 0) this.members.splice(i, 1);
    }
    const size = this.usable().length;
    if (size !== this.toldSize) {
      this.toldSize = size;
      this.primary.ready.then(() => this.primary.verb("pool", { size })).catch(() => {});
    }
    const s = this.status;
    for (const f of this.listeners) f(s);
  }
}

function clampWorkers(w: number): number {
  return Math.max(1, Math.min(MAX_WORKERS, Math.round(Number.isFinite(w) ? w : 1)));
}

function join(parts: ChunkEvaluation[]): ChunkEvaluation {
  const cat = (key: "fitness" | "perGoal" | "flags"): Float64Array => {
    const out = new Float64Array(parts.reduce((n, p) => n + p[key].length, 0));
    let at = 0;
    for (const p of parts) { out.set(p[key], at); at += p[key].length; }
    return out;
  };
  return { fitness: cat("fitness"), perGoal: cat("perGoal"), flags: cat("flags") };
}

const pools = new WeakMap<WorkerClient, EvaluationPool>();

/** The page's pool around its primary worker (one per client). */
export function pagePool(primary: WorkerClient): EvaluationPool {
  let p = pools.get(primary);
  if (!p) { p = new EvaluationPool(primary); pools.set(primary, p); }
  return p;
}
