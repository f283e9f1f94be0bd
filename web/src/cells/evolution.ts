// Cell 5, Evolution (eqs. 8–12, Table 2): configure a run (form.ts), run / pause / one
// step / stop / reset it (session.ts, checkpointed to IndexedDB every iteration; where
// the checkpoints live and the run file's export: storage.ts), watch its progress and
// fitness chart (chart.ts; earlier and imported runs overlaid, the optimiser shoot-out and
// the statistics CSV: compare.ts) and its current best swim towards the four goals in the
// scene. If the worker dies under the run, says so and offers to resume it (resume.ts).
// Publishes the run ("run") and its best ("genome") to the notebook.
import type { Cell, CellContext, CellParts } from "../notebook/cell";
import { equation, para } from "../notebook/math";
import { cellScene } from "../notebook/scene";
import type { BestGenome, Description, EvolutionConfig } from "../protocol";
import { FitnessChart } from "../evolution/chart";
import { RunComparison } from "../evolution/compare";
import type { LoadRequest } from "../evolution/events";
import "../evolution/evolution.css";
import "../code/events";
import { ConfigForm } from "../evolution/form";
import { EvolutionSession, type SessionState } from "../evolution/session";
import { pagePool } from "../evolution/pool";
import { PoolControl } from "../evolution/poolview";
import { ProgressLine } from "../evolution/progress";
import { RunSizing } from "../evolution/sizing";
import { ReplayScene } from "../evolution/replay";
import { crashOffer, resumeOffer } from "../evolution/resume";
import { StorageNote } from "../evolution/storage";
import { exportRunFile, savedRunFile } from "../share/files";
import { storageProblem } from "../store/checkpoints";
import { el, namedButton } from "../notebook/dom";

/** Said when a link or a run file brings a fitness(trace) of its own. */
const FOREIGN_FITNESS = " It carries Python code, its own fitness(trace) (shown in the Python cell):"
  + " it runs only when you press Run or Continue here. Read it first.";

export const evolutionCell: Cell = {
  id: "evolution",
  title: "Evolution",
  covers: "eqs. 8–12, Table 2",
  mount(parts, ctx) {
    prose(parts.prose);
    return mountWidget(parts, ctx);
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para("A population of genomes (every weight, threshold and gain of the network, and, if chosen, the springs) is scored by letting each fish swim 5 s towards each of four goals 10 m away. The fitness of one goal sums, over every step, how much closer the head got and how well the bodies face the goal:"),
    equation(String.raw`f=\sum_t \left(f_D^t+f_T^t\right)`, "10"),
    equation(String.raw`f_D^t = 1-\frac{d_t}{d_0}\quad (d_t\le d_0;\ 0\ \text{otherwise})`, "11"),
    equation(String.raw`f_T^t=\frac{1}{2N}\sum_{i=1}^{N}\left(\cos\angle(\mathbf f_i,\mathbf t_i)+1\right)`, "12"),
    para("Both terms are 1 once the goal is reached; the run's fitness is the product over the four goals. Particle swarm optimisation moves each genome $x$ with a velocity $v$ pulled towards its own best and the swarm's best:"),
    equation(String.raw`v \leftarrow \varphi_w v+\varphi_1 R_1\,(x_{\mathrm{best},i}-x)+\varphi_2 R_2\,(x_{\mathrm{global}}-x)`, "8"),
    equation(String.raw`x \leftarrow x + v`, "9"),
    para("The genetic algorithm keeps the best 20 % and breeds the rest (crossover 60 %, mutation 5 %). The paper's hybrid starts with PSO and switches to the GA, and back, whenever the best and the mean fitness stop improving; the chart shades who made each iteration."),
  );
}

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<{ api: unknown; dispose(): void }> {
  const { widget, controls, status } = parts;
  const banner = el("div", "evo-resume");
  banner.hidden = true;
  const sceneBox = el("div", "evo-scene");
  sceneBox.title = "the current best swimming towards each of the four goals (seen from above)";
  const { view } = cellScene(sceneBox);
  const progress = new ProgressLine();
  const chartBox = el("div", "evo-chart");
  const storage = new StorageNote();
  widget.append(banner, sceneBox, progress.el, storage.el, chartBox);
  const chart = new FitnessChart(chartBox, ctx.plots);

  const buttons = el("div", "evo-buttons");
  const b = {
    run: namedButton("Run", "run"), pause: namedButton("Pause", "pause"), step: namedButton("One step", "step"),
    stop: namedButton("Stop", "stop"), reset: namedButton("Reset", "reset"),
  };
  buttons.append(b.run, b.pause, b.step, b.stop, b.reset);
  controls.append(buttons);

  const d: Description = await ctx.description;
  const replay = new ReplayScene(view, d, ctx.client, (e) => ctx.report(e));
  const session = new EvolutionSession(ctx.client);
  storageProblem().then((problem) => {
    if (problem) { session.writer.disable(problem); storage.off(problem); }
  }, () => {});
  const form = new ConfigForm(d, (config) => ctx.client.call("evolution_check", config));
  await form.init();
  const pool = pagePool(ctx.client);
  const workers = new PoolControl(pool);
  controls.append(form.el, workers.el);

  // "use my fitness": the Python cell's fitness, once the student ran it there
  ctx.events.on("fitnessCode", (f) => form.offerFitness(f));
  const offered = ctx.events.last("fitnessCode");
  if (offered) form.offerFitness(offered);
  /** A run with the student's fitness is marked as such (chart, labels of its genomes). */
  const custom = (): boolean => (session.config ?? form.config).fitnessCode !== undefined;
  const markChart = (): void => chart.mark(custom());
  /** A link or file that brings fitness code: the Python cell shows it (it is not run). */
  const showCode = (config: EvolutionConfig, from: string): void => {
    if (config.fitnessCode !== undefined) ctx.events.emit("showCode", { entry: "fitness", code: config.fitnessCode, from });
  };
  // beside Run: the run's time on this device and the device-sized presets (issue 13),
  // spread over the pool's workers in use
  const sizing = new RunSizing(d, (population, iterations) => { void form.setSize(population, iterations); });
  sizing.update(form.config);
  buttons.after(sizing.el);
  ctx.idle().then(() => sizing.calibrate(ctx.client)).catch((e: unknown) => ctx.report(e));
  const lanes = Math.max(1, navigator.hardwareConcurrency || 1);
  pool.onChange((s) => sizing.setParallel({ workers: s.using, lanes }));

  const say = (text: string, error = false): void => {
    status.classList.toggle("is-error", error);
    status.textContent = text;
  };
  const compare = new RunComparison(d, ctx.client, session, chart, say);
  chartBox.after(compare.el);
  const guard = (f: () => Promise<unknown>) => () => {
    f().catch((e: unknown) => say((e as Error).message, true));
  };

  // ---------------------------------------------------------------- publishing
  let shownBest: BestGenome | null = null;
  const publish = (): void => {
    ctx.events.emit("run", {
      config: session.config ?? form.config, best: session.best ?? shownBest,
      runId: session.runId, state: session.state, iteration: session.iteration,
    });
  };
  const showBest = (best: BestGenome, config: EvolutionConfig, label: string): void => {
    shownBest = best;
    replay.show(best, config);
    ctx.events.emit("genome", {
      genome: best.genome, groups: config.groups, fitness: best.fitness, perGoal: best.perGoal,
      params: config.params ?? {}, label,
      ...(config.fitnessCode === undefined ? {} : { fitnessCode: config.fitnessCode }),
    });
    publish();
  };

  const refreshButtons = (s: SessionState): void => {
    const active = session.active;
    b.run.textContent = s === "paused" ? "Continue" : "Run";
    b.run.disabled = s === "running";
    b.pause.disabled = s !== "running";
    b.step.disabled = s === "running";
    b.stop.disabled = !active;
    b.reset.disabled = s === "running" || (s === "idle" && session.iteration === 0);
    form.lock(active);
    sizing.lock(active);
    widget.dataset["state"] = s;
  };

  session.on((e) => {
    switch (e.kind) {
      case "state":
        refreshButtons(e.state);
        markChart();
        progress.state(e.state, session);
        if (e.state === "crashed") say(`The Python worker stopped under the run: ${e.message ?? "no reason given"}.`, true);
        else if (e.message) say(`Run ${e.state}: ${e.message}`, e.state === "stopped" && e.message !== "worker restarted");
        publish();
        break;
      case "progress": {
        const h = session.history;
        chart.append(h, e.record.iteration, e.record.best, e.record.mean);
        if (session.config) sizing.observe(e.record.seconds, session.config);
        progress.update(session);
        publish();
        break;
      }
      case "best":
        showBest(e.best, session.config ?? form.config,
          `evolution${custom() ? " with YOUR fitness (not the paper's)" : ""}, iteration ${session.iteration}`);
        break;
      case "reset":
        chart.show(session.history, session.bestSoFar);
        progress.update(session);
        break;
      case "checkpoint":
        progress.checkpoint(e.saved, e.off, e.iteration);
        if (e.off) storage.off(e.off);
        else storage.on();
        break;
      case "crashed":
        crashOffer(banner, session, e, restored, say);
        break;
    }
  });

  b.run.addEventListener("click", guard(async () => {
    if (session.state === "paused") return session.resume();
    say("");
    compare.keepCurrent();
    return session.start(await form.settled(), true);
  }));
  b.pause.addEventListener("click", guard(() => session.pause()));
  b.step.addEventListener("click", guard(async () => {
    if (session.state !== "paused") { compare.keepCurrent(); await session.start(await form.settled(), false); }
    await session.step();
  }));
  b.stop.addEventListener("click", guard(() => session.stop()));
  compare.buttons.shootOut.addEventListener("click", guard(async () => compare.shootOut(await form.settled())));
  b.reset.addEventListener("click", guard(async () => {
    await session.reset();
    shownBest = null;
    replay.clear();
    say("Reset: the run, its chart and its saved checkpoint are gone.");
    publish();
  }));
  form.onChange((c) => { sizing.update(c); if (!session.active) markChart(); publish(); });

  // ---------------------------------------------------------------- loading
  const load = (req: LoadRequest): void => {
    void (async () => {
      if (req.kind === "link") {
        // the saved checkpoint stays (it is offered for resume as usual)
        if (session.active) await session.stop();
        await form.set(req.run.config);
        showCode(req.run.config, "This link's run");
        markChart();
        if (req.run.best) {
          const best = { genome: req.run.best.genome, fitness: req.run.best.fitness ?? NaN, perGoal: req.run.best.perGoal ?? [] };
          showBest(best, form.config, custom() ? "shared link (evolved with YOUR fitness, not the paper's)" : "shared link");
        } else publish();
        say("Configuration taken from the link; press Run to evolve it again with the same seed."
          + (req.run.config.fitnessCode === undefined ? "" : FOREIGN_FITNESS));
      } else {
        const out = await session.restore(req.file);
        await form.set(out.config);
        showCode(out.config, `The ${req.label}`);
        markChart();
        form.lock(session.active);
        chart.show(session.history, session.bestSoFar);
        progress.update(session);
        say(`${req.label}: iteration ${out.iteration} of ${out.config.iterations}${session.active ? "; press Continue to go on" : " (finished)"}.`
          + (out.config.fitnessCode === undefined ? "" : FOREIGN_FITNESS));
        publish();
      }
    })().catch((e: unknown) => say(`Could not load it: ${(e as Error).message}. Your settings are unchanged.`, true));
  };
  ctx.events.on("load", load);
  const early = ctx.events.last("load"); // sent before this cell was listening
  if (early) load(early);

  storage.exportButton.addEventListener("click", () => {
    exportRunFile(ctx.client, ctx.events.last("run"), async () => session.lastCheckpoint?.file ?? savedRunFile())
      .then(() => say("Run file downloaded: the share cell, or python -m pysim evolve --resume FILE, continues it."),
        (e: unknown) => say(`Export failed: ${(e as Error).message}`, true));
  });

  /** After a resume from a checkpoint: the form, chart and progress show the run. */
  async function restored(): Promise<void> {
    await form.set(session.config!);
    form.lock(session.active);
    chart.show(session.history, session.bestSoFar);
    progress.update(session);
    publish();
  }
  resumeOffer(banner, session, restored, say);

  refreshButtons(session.state);
  progress.update(session);
  publish();
  return {
    api: { session, form, chart, view, replay, compare, pool, sizing },
    dispose() { view.dispose(); chart.plot.dispose(); },
  };
}
