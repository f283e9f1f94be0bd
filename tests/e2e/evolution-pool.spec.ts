// The page's evaluation pool (web/src/features/evolution/pool.ts): the control lowered while a
// worker starts and raised again does not jam it; a tiny evolution at W = 2 gives the
// fitness and best genome of W = 1 bit for bit, and so does one whose second worker is
// killed in the middle of a chunk (the chunk is run again on the notebook's worker).
import type {} from "../../web/src/app";
import { expect, test, type BrowserContext, type Locator, type Page } from "@playwright/test";
import type { EvaluationPool } from "../../web/src/features/evolution/pool";
import { openSharedNotebook, showCell } from "./notebook-helpers";
import { waitAttr, waitFor } from "./wait";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;
let cell: Locator;

interface EvoApi {
  session: {
    state: string; history: { best: number[]; mean: number[]; phase: string[] }; bestSoFar: number[];
    best: { genome: number[]; fitness: number; perGoal: number[] } | null;
  };
  pool: EvaluationPool;
}
type Outcome = { best: number[]; mean: number[]; phase: string[]; bestSoFar: number[]; genome: number[]; perGoal: number[]; fitness: number };

async function setField(name: string, value: string): Promise<void> {
  const box = cell.locator(`input[name="${name}"]`);
  await box.fill(value);
  await box.press("Enter");
  await expect(box).toHaveValue(value);
}

/** Set W, wait until that many workers are in use, run the configured evolution to its end. */
async function evolve(workers: number, before?: () => Promise<void>): Promise<Outcome> {
  await setField("workers", String(workers));
  await waitAttr(cell.locator(".evo-pool"), "data-using", String(workers), `${workers} worker(s) started and ready`);
  await before?.();
  return runToEnd();
}

/** Reset (so "done" is this run's), run, wait for the end; the run's numbers. */
async function runToEnd(): Promise<Outcome> {
  const reset = cell.locator('button[name="reset"]');
  if (await reset.isEnabled()) await reset.click();
  await waitAttr(cell.locator(".widget"), "data-state", "idle", "the reset");
  await cell.locator('button[name="run"]').click();
  const state = (): Promise<string> => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.state);
  await waitFor(state, "the tiny evolution to finish").toBe("done");
  return page.evaluate(() => {
    const s = (window.fishApp.cells["evolution"] as EvoApi).session;
    if (!s.best) throw new Error("no best individual after the run");
    return {
      best: s.history.best, mean: s.history.mean, phase: s.history.phase, bestSoFar: s.bestSoFar,
      genome: s.best.genome, perGoal: s.best.perGoal, fitness: s.best.fitness,
    };
  });
}

const chunks = (): Promise<number[]> =>
  page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status.chunks);

let alone: Outcome;

test.beforeAll(async ({ browser }) => {
  ({ context, page } = await openSharedNotebook(browser, { width: 1366, height: 900 }));
  cell = page.locator("#cell-evolution");
  await showCell(cell);
  await setField("population", "4");
  await setField("iterations", "3");
  await setField("seed", "5");
});

test.afterAll(async () => { await context.close(); });

test("the jam: W = 3, then 1 while worker 2 still starts, then 2: a second worker starts and is used", async () => {
  await setField("workers", "3");
  await waitFor(() => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status.states[1]),
    "worker 2 starting").toBe("starting");
  await setField("workers", "1"); // at once: worker 2 is still loading its Pyodide
  await setField("workers", "2");
  // before the fix the pool waited for ever on the ended worker: "using 1 worker"
  await waitAttr(cell.locator(".evo-pool"), "data-using", "2", "a new worker 2 started after the control went down and up");
  await expect(cell.locator(".evo-pool-using")).toHaveText("using 2 workers");
  expect(await page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status.states)).toEqual(["ready", "ready"]);
});

test("a tiny evolution at W = 2 gives W = 1's fitness and best genome bit for bit", async () => {
  alone = await evolve(1);
  expect(alone.best).toHaveLength(3);
  await page.evaluate(() => { window.__evaluateMessages = 0; window.fishApp.client.onEvaluate(() => { window.__evaluateMessages++; }); });
  const pooled = await evolve(2);
  // the pool did the work: every iteration went out for evaluation, the second worker took chunks
  expect(await page.evaluate(() => window.__evaluateMessages)).toBe(3);
  expect((await chunks())[1]).toBeGreaterThanOrEqual(3);
  expect(pooled).toEqual(alone); // numbers compared exactly
  await expect(cell.locator(".evo-pool-using")).toHaveText("using 2 workers");
  await expect(cell.locator(".evo-pool-worker")).toHaveCount(2);
});

test("a pool worker killed in the middle of a chunk: the chunk is run again, the same bits", async () => {
  const killOnFirstChunk = (): Promise<void> => page.evaluate(() => {
    const pool = (window.fishApp.cells["evolution"] as EvoApi).pool;
    const off = pool.onChange((s) => {
      if (s.states[1] === "busy") { off(); pool.killForTest(1); }
    });
  });
  const out = await evolve(2, killOnFirstChunk);
  const status = await page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status);
  expect(status.reruns).toBeGreaterThanOrEqual(1); // the killed worker's chunk went elsewhere
  expect(out).toEqual(alone);
  // the killed worker is replaced by a fresh one, which joins the pool again
  await waitAttr(cell.locator(".evo-pool"), "data-using", "2", "the killed worker restarted");
});

test("Stop in the middle of a pooled iteration stops every worker; the busy one starts again", async () => {
  await setField("iterations", "200");
  await setField("workers", "2");
  await waitAttr(cell.locator(".evo-pool"), "data-using", "2", "2 workers ready");
  const reruns = await page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status.reruns);
  // Stop the moment the second worker takes a chunk of iteration 2
  await page.evaluate(() => {
    const { pool, session } = window.fishApp.cells["evolution"] as EvoApi;
    const off = pool.onChange((s) => {
      if (s.states[1] === "busy" && session.history.best.length >= 1) {
        off();
        document.querySelector<HTMLButtonElement>('#cell-evolution button[name="stop"]')?.click();
      }
    });
  });
  const reset = cell.locator('button[name="reset"]');
  if (await reset.isEnabled()) await reset.click();
  await waitAttr(cell.locator(".widget"), "data-state", "idle", "the reset");
  await cell.locator('button[name="run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "stopped", "Stop pressed during iteration 2");
  const progress = (): Promise<number> =>
    page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.history.best.length);
  const stoppedAt = await progress();
  expect(stoppedAt).toBeLessThan(200);
  // a worker still busy with the stopped iteration was ended and starts again (or had
  // just finished): either way every worker is idle and ready again, none busy
  await waitFor(() => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status.states),
    "both workers idle and ready after Stop").toEqual(["ready", "ready"]);
  expect(await progress()).toBe(stoppedAt); // nothing went on after Stop
  const status = await page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).pool.status);
  expect(status.reruns).toBe(reruns); // the stopped iteration's chunk was not run again
});

declare global {
  interface Window { __evaluateMessages: number }
}
