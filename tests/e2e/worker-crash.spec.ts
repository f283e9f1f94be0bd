// A worker that dies in the middle of an evolution iteration (issue 11, C.2): the page
// says so (evolution cell and header), starts a new worker, resends the stateless
// request that was in flight and rejects the one that needed the dead run; Resume
// continues from the checkpoint taken after the last finished iteration, and the
// finished run is bit-identical to one that never crashed (history and best genome,
// indeed the whole run file but the wall-clock seconds).
//
// The worker is ended by client.killForTest(): a bare Worker.terminate(), no message and
// no clean-up, so the page learns of it the way it learns of a real crash (out of
// memory): the Web Lock the worker held is granted to the page (worker/alive.ts).
import type {} from "../../web/src/app";
import { expect, test } from "@playwright/test";
import { openNotebook, showCell } from "./notebook-helpers";
import { watch } from "./watch";

// Small and fast: 6 fish, 100 control steps per trial, 8 iterations.
const CONFIG = { optimiser: "hybrid", groups: ["network"], population: 6, iterations: 8, seed: 11, params: { steps: 100 } };

interface EvoApi {
  session: {
    iteration: number; state: string; best: { genome: number[]; fitness: number } | null;
    history: { iteration: number[]; phase: string[]; best: number[]; mean: number[] };
    lastCheckpoint: { iteration: number } | null;
    config: unknown;
    runFile(): Promise<unknown>;
  };
  form: { set(c: unknown): Promise<void> };
}

test("a worker killed mid-iteration: message, new worker, Resume, and the same run as without the crash", async ({ browser }) => {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  const page = await context.newPage();
  const seen = watch(context, page);
  await openNotebook(page);
  const cell = page.locator("#cell-evolution");
  await showCell(cell);
  await page.evaluate((c) => (window.fishApp.cells["evolution"] as EvoApi).form.set(c), CONFIG);
  await expect(cell.locator('input[name="population"]')).toHaveValue("6");
  await cell.locator('button[name="run"]').click();
  const iteration = (): Promise<number> => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.iteration);
  await expect.poll(iteration, { message: "the run reaches iteration 3", timeout: 300_000 }).toBeGreaterThanOrEqual(3);

  // Kill it while Python is inside the next iteration, with two requests in flight: a
  // simulate (needs nothing of the dead worker: resent) and evolution_best (needs its run).
  const atCrash = await page.evaluate(() => {
    const app = window.fishApp;
    const s = (app.cells["evolution"] as EvoApi).session;
    const w = window as unknown as { inflight: Record<string, Promise<unknown>> };
    w.inflight = {
      simulate: app.client.call("simulate", { source: { kind: "drive", drive: { kind: "wave" } }, steps: 10 })
        .then((t) => ({ ok: true, frames: t.frames }), (e: unknown) => ({ ok: false, name: e instanceof Error ? e.name : "?", message: String(e instanceof Error ? e.message : e) })),
      best: app.client.call("evolution_best", { runId: (s as unknown as { runId: string }).runId })
        .then(() => ({ ok: true }), (e: unknown) => ({ ok: false, name: e instanceof Error ? e.name : "?", message: String(e instanceof Error ? e.message : e) })),
    };
    const it = s.iteration;
    app.client.killForTest();
    return it;
  });
  expect(atCrash).toBeLessThan(CONFIG.iterations);

  // The page says what happened, in the evolution cell and in the header.
  const banner = cell.locator('.evo-resume[data-kind="crash"]');
  await expect(banner).toBeVisible();
  await expect(banner).toContainText(`The Python worker stopped during iteration ${atCrash + 1}`);
  await expect(banner).toContainText("no word came from it");
  await expect(cell.locator(".widget")).toHaveAttribute("data-state", "crashed");
  await expect(cell.locator(".cell-status")).toContainText("The Python worker stopped under the run");
  const note = page.locator("#worker-note");
  await expect(note).toBeVisible();
  await expect(note).toContainText("The Python worker stopped");
  await expect(note, "the new worker boots in stages and takes over").toHaveAttribute("data-state", "recovered", { timeout: 300_000 });

  // In-flight requests: the simulate was resent to the new worker, evolution_best rejected.
  const inflight = await page.evaluate(async () => {
    const w = window as unknown as { inflight: Record<string, Promise<unknown>> };
    return { simulate: await w.inflight["simulate"], best: await w.inflight["best"] };
  });
  expect(inflight.simulate).toEqual({ ok: true, frames: 11 });
  expect(inflight.best).toMatchObject({ ok: false, name: "WorkerDied" });
  expect((inflight.best as { message: string }).message).toContain("the Python worker stopped");

  // At most one iteration lost: the checkpoint holds every iteration the page had seen.
  const kept = await page.evaluate(() => {
    const c = (window.fishApp.cells["evolution"] as EvoApi).session.lastCheckpoint;
    if (!c) throw new Error("no checkpoint after the crash");
    return c.iteration;
  });
  expect(kept).toBeGreaterThanOrEqual(atCrash);
  await expect(banner).toContainText(`kept up to iteration ${kept} of ${CONFIG.iterations}`);
  console.log(`killed during iteration ${atCrash + 1}; resumed from iteration ${kept} (lost ${atCrash + 1 - kept})`);

  await banner.locator('button[name="resume"]').click();
  await expect(banner).toBeHidden();
  await expect.poll(() => page.evaluate(() => (window.fishApp.cells["evolution"] as EvoApi).session.state),
    { message: "the resumed run goes on to its last iteration", timeout: 300_000 }).toBe("done");
  const crashed = await page.evaluate(async () => {
    const s = (window.fishApp.cells["evolution"] as EvoApi).session;
    return { file: await s.runFile(), history: s.history, best: s.best, config: s.config };
  });

  // The same configuration, never interrupted, in the same (new) worker.
  const straight = await page.evaluate(async (config) => {
    const c = window.fishApp.client;
    const { runId } = await c.call("evolution_start", config as never, { run: true });
    await new Promise<void>((resolve) => {
      const off = c.onEvolution((e) => { if (e.runId === runId && e.state === "done") { off(); resolve(); } });
    });
    const file = await c.call("evolution_checkpoint", { runId });
    await c.call("evolution_stop", { runId });
    return file;
  }, crashed.config);

  type RunFile = { iteration: number; history: Record<string, unknown[]>; best: { values: number[]; fitness: number } };
  const a = crashed.file as RunFile;
  const b = straight as unknown as RunFile;
  expect(a.iteration).toBe(CONFIG.iterations);
  // bit for bit: fitness history, phases, best genome and fitness...
  expect(a.history["best"]).toEqual(b.history["best"]);
  expect(a.history["mean"]).toEqual(b.history["mean"]);
  expect(a.history["phase"]).toEqual(b.history["phase"]);
  expect(a.best.values).toEqual(b.best.values);
  expect(a.best.fitness).toBe(b.best.fitness);
  // ...what the page shows of it...
  expect(crashed.history.iteration).toEqual(Array.from({ length: CONFIG.iterations }, (_, i) => i + 1));
  expect(crashed.history.best).toEqual(b.history["best"]);
  expect(crashed.best?.genome).toEqual(b.best.values);
  // ...and the whole file, optimiser state and RNG included, but for wall-clock seconds.
  const noSeconds = (f: RunFile): unknown => ({ ...f, history: { ...f.history, seconds: null } });
  expect(noSeconds(a)).toEqual(noSeconds(b));

  expect(seen.errors).toEqual([]);
  await context.close();
});

test("a failed start-up is reported and retried once in a new worker; cells wait for it", async ({ browser }) => {
  const context = await browser.newContext();
  let fetches = 0;
  // The first worker cannot fetch the engine; the second can.
  await context.route("**/pysim.zip", (route) => (++fetches === 1 ? route.abort() : route.continue()));
  const page = await context.newPage();
  await openNotebook(page, "", { fromScratch: true }); // a start-up test: Python from scratch
  expect(fetches).toBe(2);
  const note = page.locator("#worker-note");
  await expect(note).toHaveAttribute("data-state", "recovered");
  await expect(note).toContainText("Python could not start");
  await expect(note).toContainText("A new one took over");
  // the notebook came up on the second worker: its description and a cell's scene
  expect(await page.evaluate(() => window.fishApp.description?.model.bodies.length)).toBe(6);
  await context.close();
});

test("a start-up that fails twice in a row is not retried again: the page says to reload", async ({ browser }) => {
  const context = await browser.newContext();
  let fetches = 0;
  await context.route("**/pysim.zip", (route) => { fetches++; return route.abort(); });
  const page = await context.newPage();
  await page.goto("/");
  const note = page.locator("#worker-note");
  await expect(note, "the second failed start-up ends the retries").toHaveAttribute("data-state", "gone", { timeout: 300_000 });
  await expect(note).toContainText("It could not be started again: reload the page");
  await expect(page.locator("#error")).toContainText("reload the page to try again");
  await page.waitForTimeout(1_000);
  expect(fetches).toBe(2);
  await context.close();
});
