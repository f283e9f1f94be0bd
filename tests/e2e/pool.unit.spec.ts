// The page pool in Node: the default number of workers from the device, the chunks of
// whole genomes (the same as pysim.parallel.chunks), and with fake workers its starts:
// lowered while one starts (the jam), one that never starts, one start at a time.
import { expect, test } from "@playwright/test";
import type { WorkerClient } from "../../web/src/client";
import { balanced, chunks, defaultWorkers, EvaluationPool } from "../../web/src/features/evolution/pool";
import { must } from "../../web/src/must";

const SAFARI = "Mozilla/5.0 (Macintosh; Intel Mac OS X 10_15_7) AppleWebKit/605.1.15 (KHTML, like Gecko) Version/18.1 Safari/605.1.15";
const EPIPHANY = "Mozilla/5.0 (X11; Linux x86_64) AppleWebKit/605.1.15 (KHTML, like Gecko) Version/18.0 Safari/605.1.15";
const IOS_CHROME = "Mozilla/5.0 (iPad; CPU OS 17_0 like Mac OS X) AppleWebKit/605.1.15 (KHTML, like Gecko) CriOS/120.0 Mobile/15E148 Safari/604.1";
const CHROMIUM = "Mozilla/5.0 (X11; Linux x86_64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/140.0.0.0 Safari/537.36";
const HEADLESS = "Mozilla/5.0 (X11; Linux x86_64) AppleWebKit/537.36 (KHTML, like Gecko) HeadlessChrome/140.0.0.0 Safari/537.36";
const FIREFOX = "Mozilla/5.0 (X11; Linux x86_64; rv:140.0) Gecko/20100101 Firefox/140.0";

test("default W: min(cores - 1, 4), at least 1; 1 below 4 GB of device memory", () => {
  const w = (hardwareConcurrency?: number, deviceMemory?: number): number =>
    defaultWorkers({ ...(hardwareConcurrency === undefined ? {} : { hardwareConcurrency }), ...(deviceMemory === undefined ? {} : { deviceMemory }) });
  expect([w(1), w(2), w(4), w(5), w(16), w(undefined)]).toEqual([1, 1, 3, 4, 4, 1]);
  expect([w(8, 2), w(8, 0.5), w(8, 4), w(8, 8), w(8)]).toEqual([1, 1, 4, 4, 4]);
});

test("default W in WebKit, whose count says 4 below 8 cores (4 on a 2-core machine): at most 2", () => {
  const w = (userAgent: string, hardwareConcurrency: number): number => defaultWorkers({ userAgent, hardwareConcurrency });
  expect([SAFARI, EPIPHANY, IOS_CHROME].map((ua) => w(ua, 4))).toEqual([2, 2, 2]);
  expect([w(SAFARI, 2), w(SAFARI, 8), w(SAFARI, 16)]).toEqual([1, 4, 4]); // 8: at least 8 cores
  // the engines that tell the cores keep min(cores - 1, 4)
  expect([CHROMIUM, HEADLESS, FIREFOX].map((ua) => w(ua, 4))).toEqual([3, 3, 3]);
  expect([CHROMIUM, HEADLESS, FIREFOX].map((ua) => w(ua, 2))).toEqual([1, 1, 1]);
});

test("chunks: near-equal, whole genomes, in order, the first ones one larger", () => {
  expect(chunks(50, 2)).toEqual([[0, 25], [25, 50]]);
  expect(chunks(50, 3)).toEqual([[0, 17], [17, 34], [34, 50]]);
  expect(chunks(5, 8)).toEqual([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5]]); // no empty chunk
  expect(chunks(4, 1)).toEqual([[0, 4]]);
});

test("balanced chunks: by each worker's pace, within half and 1.5 equal shares, whole, in order", () => {
  const sizes = (n: number, paces: (number | null)[]): number[] => balanced(n, paces).map(([a, b]) => b - a);
  expect(balanced(50, [null, 0.1])).toEqual(chunks(50, 2)); // a pace unknown: equal
  expect(sizes(50, [0.1, 0.1])).toEqual([25, 25]);
  expect(sizes(50, [0.15, 0.1])).toEqual([20, 30]); // the notebook's worker slower (its queue): a smaller chunk
  expect(sizes(50, [1, 0.1])).toEqual([13, 37]); // bounded: at least half an equal share (12.5)
  expect(sizes(50, [0.1, 0.1, 0.2])).toEqual([20, 20, 10]);
  // views riding on the notebook's worker (a genome each): its chunk that much smaller
  const ride = (n: number, paces: number[], extra: number[]): number[] => balanced(n, paces, extra).map(([a, b]) => b - a);
  expect(ride(50, [0.1, 0.1], [2, 0])).toEqual([24, 26]); // 52 genomes' work, 26 each
  expect(ride(50, [0.1, 0.1], [0, 0])).toEqual([25, 25]);
  expect(ride(50, [0.1, 0.1], [40, 0])).toEqual([13, 37]); // bounded as before
  expect(balanced(50, [null, 0.1], [3, 0])).toEqual(chunks(50, 2)); // a pace unknown: equal still
  for (const [n, paces] of [[7, [0.3, 0.1, 0.2]], [3, [0.5, 0.1, 0.1]], [50, [0.11, 0.13, 0.17, 0.19]]] as const) {
    const parts = balanced(n, paces);
    expect(parts[0]?.[0]).toBe(0);
    expect(parts.at(-1)?.[1]).toBe(n);
    parts.forEach(([a, b], i) => { expect(b).toBeGreaterThan(a); if (i) expect(a).toBe(parts[i - 1]?.[1]); });
  }
});

// ---------------------------------------------------------------- the pool with fake workers

/** A stand-in for WorkerClient: `ready` settles when the test says, terminate() as the real
 * one (since the jam fix: a start not yet over rejects `ready`). */
class FakeClient {
  static made: FakeClient[] = [];
  ready: Promise<void>;
  terminated = false;
  private settle!: { resolve(): void; reject(e: Error): void; done: boolean };
  private readonly stage = new Set<(s: { stage: string }) => void>();
  constructor(readyNow = false) {
    this.ready = new Promise<void>((resolve, reject) => { this.settle = { resolve, reject, done: false }; });
    this.ready.catch(() => {});
    if (readyNow) this.becomeReady();
    FakeClient.made.push(this);
  }
  get starting(): boolean { return !this.settle.done && !this.terminated; }
  becomeReady(): void {
    this.settle.done = true;
    this.settle.resolve();
    for (const f of this.stage) f({ stage: "ready" });
  }
  fail(message: string): void { this.settle.done = true; this.settle.reject(new Error(message)); }
  terminate(): void {
    this.terminated = true;
    if (!this.settle.done) { this.settle.done = true; this.settle.reject(new Error("the worker was terminated")); }
  }
  restart(): void {}
  killForTest(): void {}
  onStage(f: (s: { stage: string }) => void): () => void { this.stage.add(f); return () => this.stage.delete(f); }
  onDeath(): () => void { return () => {}; }
  onEvaluate(): () => void { return () => {}; }
  onProgress(): () => void { return () => {}; }
  onEvolution(): () => void { return () => {}; }
  verb(): Promise<null> { return Promise.resolve(null); }
  waiting(): number { return 0; }
  call(): Promise<never> { return Promise.reject(new Error("not in this test")); }
}

/** Settle every pending promise callback (the pool's awaits), no timers involved. */
const settle = async (): Promise<void> => { for (let i = 0; i < 20; i++) await Promise.resolve(); };

/** A pool around a ready fake primary; `extras` the fake extra workers in order. A clock
 * the test advances by hand stands in for setTimeout. */
function fakePool(target: number, startLimitMs = 1_000): {
  pool: EvaluationPool; extras: () => FakeClient[]; advance: (ms: number) => void;
} {
  FakeClient.made = [];
  const primary = new FakeClient(true);
  let now = 0;
  const timers: { at: number; f: () => void }[] = [];
  const timer = (f: () => void, ms: number): (() => void) => {
    const t = { at: now + ms, f };
    timers.push(t);
    return () => { timers.splice(timers.indexOf(t), 1); };
  };
  const pool = new EvaluationPool(primary as unknown as WorkerClient, () => new FakeClient() as unknown as WorkerClient, target,
    { startLimitMs, timer });
  return {
    pool,
    extras: () => FakeClient.made.filter((c) => c !== primary),
    advance(ms) {
      now += ms;
      for (const t of timers.filter((x) => x.at <= now)) { timers.splice(timers.indexOf(t), 1); t.f(); }
    },
  };
}

test("the jam: W lowered while an extra worker starts, then raised: the pool starts another", async () => {
  const { pool, extras } = fakePool(3);
  pool.start();
  await settle();
  expect(extras()).toHaveLength(1); // worker 2 starting
  pool.setTarget(1); // at once, while worker 2 still starts
  await settle();
  expect(extras()[0]?.terminated).toBe(true);
  pool.setTarget(2);
  await settle();
  // before the fix grow() still waited on the ended worker's ready: no new worker, ever
  expect(extras()).toHaveLength(2);
  extras()[1]?.becomeReady();
  await settle();
  expect(pool.status.using).toBe(2);
  expect(pool.status.states).toEqual(["ready", "ready"]);
  expect(pool.status.note).toBeNull();
});

test("the jam, with a client whose ready never settles on terminate: grow() still goes on", async () => {
  const { pool, extras } = fakePool(3);
  pool.start();
  await settle();
  const first = must(extras()[0], "worker 2");
  first.terminate = (): void => { first.terminated = true; }; // the old client: ready left pending
  pool.setTarget(1);
  pool.setTarget(2);
  await settle();
  expect(extras()).toHaveLength(2);
  extras()[1]?.becomeReady();
  await settle();
  expect(pool.status.using).toBe(2);
});

test("a worker still starting after the limit is ended and marked failed, with a note; the pool goes on", async () => {
  const { pool, extras, advance } = fakePool(3, 5_000);
  pool.start();
  await settle();
  extras()[0]?.becomeReady();
  await settle();
  expect(extras()).toHaveLength(2); // worker 3 starting, and it never will be ready
  advance(4_999);
  await settle();
  expect(pool.status.states).toEqual(["ready", "ready", "starting"]);
  advance(1);
  await settle();
  expect(extras()[1]?.terminated).toBe(true);
  expect(pool.status.states).toEqual(["ready", "ready", "failed"]);
  expect(pool.status.using).toBe(2);
  expect(pool.status.note).toBe("worker 3 did not start within 5 s; using 2 workers");
  // setting the control again tries anew
  pool.setTarget(3);
  await settle();
  expect(extras()).toHaveLength(3);
  expect(pool.status.states).toEqual(["ready", "ready", "starting"]);
  extras()[2]?.becomeReady();
  await settle();
  expect(pool.status.using).toBe(3);
});

test("a worker that fails to start is marked failed with a note", async () => {
  const { pool, extras } = fakePool(2);
  pool.start();
  await settle();
  extras()[0]?.fail("no memory");
  await settle();
  expect(pool.status.states).toEqual(["ready", "failed"]);
  expect(pool.status.note).toBe("worker 2 could not start (no memory); using 1 worker");
});

test("extra workers start one after another, never two at once (pyodide#5044)", async () => {
  const { pool, extras } = fakePool(5);
  let most = 0;
  const watch = (): void => { most = Math.max(most, extras().filter((c) => c.starting).length); };
  pool.onChange(watch);
  pool.start();
  for (let round = 0; round < 10 && pool.status.using < 5; round++) {
    await settle();
    watch();
    if (round === 1) { pool.setTarget(2); pool.setTarget(5); await settle(); watch(); } // down and up meanwhile
    for (const c of extras().filter((x) => x.starting)) c.becomeReady();
  }
  await settle();
  watch();
  expect(pool.status.using).toBe(5);
  expect(extras().filter((c) => !c.terminated)).toHaveLength(4);
  expect(most).toBe(1); // at no moment two extra workers starting
});
