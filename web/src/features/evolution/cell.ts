// Cell 5, Evolution (eqs. 8–12, Table 2): configure a run (form.ts), run / pause / one
// step / stop / reset it (session.ts, checkpointed to IndexedDB every iteration; where
// the checkpoints live and the run file's export: storage.ts), watch its progress and
// fitness chart (chart.ts; earlier and imported runs overlaid, the optimiser shoot-out and
// the statistics CSV: compare.ts) and its current best swim towards the four goals in the
// scene. If the worker dies under the run, says so and offers to resume it (resume.ts).
// Publishes the run ("run") and its best ("genome") to the notebook.
import type { Cell, CellContext, CellParts, MountedCell } from "../../notebook/cell";
import { equation, para } from "../../notebook/math";
import { cellScene, spareTheWorkers } from "../../notebook/scene";
import type { BestGenome, Description, EvolutionConfig } from "../../protocol";
import type { FishView } from "../../render/view";
import { FitnessChart } from "./chart";
import { RunComparison } from "./compare";
import type { LoadRequest } from "./events";
import "./evolution.css";
import { ConfigForm } from "./form";
import { EvolutionSession, type SessionEvent, type SessionState } from "./session";
import { pagePool, type EvaluationPool } from "./pool";
import { PoolControl } from "./poolview";
import { ProgressLine } from "./progress";
import { RunSizing } from "./sizing";
import { ReplayScene } from "./replay";
import { crashOffer, resumeOffer } from "./resume";
import { StorageNote } from "./storage";
import { exportRunFile, savedRunFile } from "../share/files";
import { storageProblem } from "../../store/checkpoints";
import { el, namedButton } from "../../notebook/dom";
import { must } from "../../must";
import { t } from "../../i18n";
import { stateWord } from "./words";

/** Said when a link or a run file brings a fitness(trace) of its own ("" when it does not). */
const foreignFitness = (c: EvolutionConfig): string => (c.fitnessCode === undefined ? "" : t("evolution.say.foreignFitness"));

/** What the evolution cell exposes (window.fishApp.cells.evolution). */
export interface EvolutionApi {
  session: EvolutionSession;
  form: ConfigForm;
  chart: FitnessChart;
  view: FishView;
  replay: ReplayScene;
  compare: RunComparison;
  pool: EvaluationPool;
  sizing: RunSizing;
}

export const evolutionCell: Cell<EvolutionApi> = {
  id: "evolution",
  get title() { return t("evolution.title"); },
  get covers() { return t("evolution.covers"); },
  mount(parts, ctx) {
    prose(parts.prose);
    return mountWidget(parts, ctx);
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para(t("evolution.prose.fitness")),
    equation(String.raw`f=\sum_t \left(f_D^t+f_T^t\right)`, "10"),
    equation(String.raw`f_D^t = 1-\frac{d_t}{d_0}\quad (d_t\le d_0;\ 0\ \text{otherwise})`, "11"),
    equation(String.raw`f_T^t=\frac{1}{2N}\sum_{i=1}^{N}\left(\cos\angle(\mathbf f_i,\mathbf t_i)+1\right)`, "12"),
    para(t("evolution.prose.pso")),
    equation(String.raw`v \leftarrow \varphi_w v+\varphi_1 R_1\,(x_{\mathrm{best},i}-x)+\varphi_2 R_2\,(x_{\mathrm{global}}-x)`, "8"),
    equation(String.raw`x \leftarrow x + v`, "9"),
    para(t("evolution.prose.ga")),
  );
}

/** The widget's parts and the run buttons. */
interface EvolutionUi {
  widget: HTMLElement; banner: HTMLElement; view: FishView; progress: ProgressLine; storage: StorageNote;
  chartBox: HTMLElement; chart: FitnessChart; buttons: HTMLElement;
  b: { run: HTMLButtonElement; pause: HTMLButtonElement; step: HTMLButtonElement; stop: HTMLButtonElement; reset: HTMLButtonElement };
}

function frame({ widget, controls }: CellParts, ctx: CellContext): EvolutionUi {
  const banner = el("div", "evo-resume");
  banner.hidden = true;
  const sceneBox = el("div", "evo-scene");
  sceneBox.title = t("evolution.sceneTitle");
  const { view } = cellScene(sceneBox);
  const progress = new ProgressLine();
  const chartBox = el("div", "evo-chart");
  const storage = new StorageNote();
  widget.append(banner, sceneBox, progress.el, storage.el, chartBox);
  const chart = new FitnessChart(chartBox, ctx.plots);
  const buttons = el("div", "evo-buttons");
  const b = {
    run: namedButton(t("evolution.buttons.run"), "run"), pause: namedButton(t("evolution.buttons.pause"), "pause"),
    step: namedButton(t("evolution.buttons.step"), "step"), stop: namedButton(t("evolution.buttons.stop"), "stop"),
    reset: namedButton(t("evolution.buttons.reset"), "reset"),
  };
  buttons.append(b.run, b.pause, b.step, b.stop, b.reset);
  controls.append(buttons);
  return { widget, banner, view, progress, storage, chartBox, chart, buttons, b };
}

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<MountedCell<EvolutionApi>> {
  const ui = frame(parts, ctx);
  const d: Description = await ctx.description;
  const replay = new ReplayScene(ui.view, d, ctx.genomes, (e) => ctx.report(e));
  const session = new EvolutionSession(ctx.client);
  storageProblem().then((problem) => {
    if (problem) { session.writer.disable(problem); ui.storage.off(problem); }
  }, () => {});
  const form = new ConfigForm(d, (config) => ctx.client.call("evolution_check", config));
  await form.init();
  const pool = pagePool(ctx.client);
  // The pool's extra workers (each a Python of its own: a core for seconds, and memory)
  // start once this cell has mounted and the page is idle, not for a reader who never
  // comes near the evolution (docs/choices.md).
  void ctx.idle().then(() => { pool.start(); });
  parts.controls.append(form.el, new PoolControl(pool).el);
  // beside Run: the run's time on this device and the device-sized presets (issue 13),
  // spread over the pool's workers in use
  const sizing = new RunSizing(d, (population, iterations) => { void form.setSize(population, iterations); });
  sizing.update(form.config);
  ui.buttons.after(sizing.el);
  ctx.idle().then(() => sizing.calibrate(ctx.client)).catch((e: unknown) => ctx.report(e));
  const lanes = Math.max(1, navigator.hardwareConcurrency || 1);
  pool.onChange((s) => sizing.setParallel({ workers: s.using, lanes }));
  const say = (text: string, error = false): void => {
    parts.status.classList.toggle("is-error", error);
    parts.status.textContent = text;
  };
  const compare = new RunComparison(d, ctx.client, session, ui.chart, say);
  ui.chartBox.after(compare.el);
  const evo = new Evolution(ui, ctx, { replay, session, form, sizing, compare }, say);
  evo.fitnessOffers();
  session.on((e) => evo.onSession(e));
  evo.wireButtons();
  evo.loads();
  resumeOffer(ui.banner, session, evo.restored, say);
  evo.refreshButtons(session.state);
  ui.progress.update(session);
  evo.publish();
  const { view } = ui;
  return {
    api: { session, form, chart: ui.chart, view, replay, compare, pool, sizing },
    dispose() { view.dispose(); ui.chart.plot.dispose(); },
  };
}

type Say = (text: string, error?: boolean) => void;

/** The evolution cell's parts at work: the run's buttons, its events, what it publishes, what it loads. */
class Evolution {
  private shownBest: BestGenome | null = null;
  private readonly replay: ReplayScene;
  private readonly session: EvolutionSession;
  private readonly form: ConfigForm;
  private readonly sizing: RunSizing;
  private readonly compare: RunComparison;

  constructor(private readonly ui: EvolutionUi, private readonly ctx: CellContext,
    parts: { replay: ReplayScene; session: EvolutionSession; form: ConfigForm; sizing: RunSizing; compare: RunComparison },
    private readonly say: Say) {
    ({ replay: this.replay, session: this.session, form: this.form, sizing: this.sizing, compare: this.compare } = parts);
  }

  /** "use my fitness": the Python cell's fitness, once the student ran it there. */
  fitnessOffers(): void {
    this.ctx.events.on("fitnessCode", (f) => this.form.offerFitness(f));
    const offered = this.ctx.events.last("fitnessCode");
    if (offered) this.form.offerFitness(offered);
    this.form.onChange((c) => { this.sizing.update(c); if (!this.session.active) this.markChart(); this.publish(); });
  }

  /** A run with the student's fitness is marked as such (chart, labels of its genomes). */
  private custom(): boolean { return (this.session.config ?? this.form.config).fitnessCode !== undefined; }

  private markChart(): void { this.ui.chart.mark(this.custom()); }

  /** A link or file that brings fitness code: the Python cell shows it (it is not run). */
  private showCode(config: EvolutionConfig, from: string): void {
    if (config.fitnessCode !== undefined) this.ctx.events.emit("showCode", { entry: "fitness", code: config.fitnessCode, from });
  }

  readonly publish = (): void => {
    const { session } = this;
    this.ctx.events.emit("run", {
      config: session.config ?? this.form.config, best: session.best ?? this.shownBest,
      runId: session.runId, state: session.state, iteration: session.iteration,
    });
  };

  private showBest(best: BestGenome, config: EvolutionConfig, label: string): void {
    this.shownBest = best;
    this.replay.show(best, config);
    this.ctx.events.emit("genome", {
      genome: best.genome, groups: config.groups, fitness: best.fitness, perGoal: best.perGoal,
      params: config.params ?? {}, label,
      ...(config.fitnessCode === undefined ? {} : { fitnessCode: config.fitnessCode }),
    });
    this.publish();
  }

  refreshButtons(s: SessionState): void {
    const { b } = this.ui;
    const active = this.session.active;
    b.run.textContent = s === "paused" ? t("evolution.buttons.continue") : t("evolution.buttons.run");
    b.run.disabled = s === "running";
    b.pause.disabled = s !== "running";
    b.step.disabled = s === "running";
    b.stop.disabled = !active;
    b.reset.disabled = s === "running" || (s === "idle" && this.session.iteration === 0);
    this.form.lock(active);
    this.sizing.lock(active);
    this.ui.widget.dataset["state"] = s;
  }

  onSession(e: SessionEvent): void {
    const { session, ui } = this;
    switch (e.kind) {
      case "state":
        spareTheWorkers(e.state === "running"); // the scenes draw less while the workers evolve
        this.refreshButtons(e.state);
        this.markChart();
        ui.progress.state(e.state, session);
        if (e.state === "crashed") this.say(t("evolution.say.crashed", { reason: e.message ?? t("evolution.say.noReason") }), true);
        else if (e.message) {
          // "worker restarted": client.ts's word for a Stop that had to end the worker
          const restarted = e.message === "worker restarted";
          const message = restarted ? t("evolution.say.workerRestarted") : e.message;
          this.say(t("evolution.say.runState", { state: stateWord(e.state), message }), e.state === "stopped" && !restarted);
        }
        this.publish();
        break;
      case "progress": {
        const h = session.history;
        ui.chart.append(h, e.record.iteration, e.record.best, e.record.mean);
        if (session.config) this.sizing.observe(e.record.seconds, session.config);
        ui.progress.update(session);
        this.publish();
        break;
      }
      case "best":
        this.showBest(e.best, session.config ?? this.form.config,
          this.custom() ? t("evolution.best.evolvedCustom", { iteration: session.iteration })
            : t("evolution.best.evolved", { iteration: session.iteration }));
        break;
      case "reset":
        ui.chart.show(session.history, session.bestSoFar);
        ui.progress.update(session);
        break;
      case "checkpoint":
        ui.progress.checkpoint(e.saved, e.off, e.iteration);
        if (e.off) ui.storage.off(e.off);
        else ui.storage.on();
        break;
      case "crashed":
        crashOffer(ui.banner, session, e, this.restored, this.say);
        break;
    }
  }

  wireButtons(): void {
    const { b } = this.ui;
    const { session, form, compare } = this;
    const guard = (f: () => Promise<unknown>) => () => {
      f().catch((e: unknown) => this.say((e as Error).message, true));
    };
    b.run.addEventListener("click", guard(async () => {
      if (session.state === "paused") return session.resume();
      this.say("");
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
      this.shownBest = null;
      this.replay.clear();
      this.say(t("evolution.say.reset"));
      this.publish();
    }));
    this.ui.storage.exportButton.addEventListener("click", () => {
      exportRunFile(this.ctx.client, this.ctx.events.last("run"), async () => session.lastCheckpoint?.file ?? savedRunFile())
        .then(() => this.say(t("evolution.say.exported")),
          (e: unknown) => this.say(t("evolution.say.exportFailed", { message: (e as Error).message }), true));
    });
  }

  /** Loading: a link's configuration (and its best) or an imported run file, via the "load" event. */
  loads(): void {
    const load = (req: LoadRequest): void => {
      (req.kind === "link" ? this.loadLink(req.run) : this.loadRunFile(req)).then(() => req.done?.(), (e: unknown) => {
        this.say(t("evolution.say.loadFailed", { message: (e as Error).message }), true);
        req.done?.(e as Error);
      });
    };
    this.ctx.events.on("load", load);
    const early = this.ctx.events.last("load"); // sent before this cell was listening
    if (early) load(early);
  }

  private async loadLink(run: Extract<LoadRequest, { kind: "link" }>["run"]): Promise<void> {
    const { session, form } = this;
    // the saved checkpoint stays (it is offered for resume as usual)
    if (session.active) await session.stop();
    await form.set(run.config);
    this.showCode(run.config, t("evolution.from.link"));
    this.markChart();
    if (run.best) {
      const best = { genome: run.best.genome, fitness: run.best.fitness ?? NaN, perGoal: run.best.perGoal ?? [] };
      this.showBest(best, form.config, this.custom() ? t("evolution.best.linkCustom") : t("evolution.best.link"));
    } else this.publish();
    this.say(t("evolution.say.linkLoaded") + foreignFitness(run.config));
  }

  private async loadRunFile(req: Extract<LoadRequest, { kind: "runFile" }>): Promise<void> {
    const { session, form, ui } = this;
    const out = await session.restore(req.file);
    await form.set(out.config);
    this.showCode(out.config, t("evolution.from.file", { label: req.label }));
    this.markChart();
    form.lock(session.active);
    ui.chart.show(session.history, session.bestSoFar);
    ui.progress.update(session);
    const at = { label: req.label, iteration: out.iteration, iterations: out.config.iterations };
    this.say((session.active ? t("evolution.say.fileLoaded", at) : t("evolution.say.fileLoadedDone", at)) + foreignFitness(out.config));
    this.publish();
  }

  /** After a resume from a checkpoint: the form, chart and progress show the run. */
  readonly restored = async (): Promise<void> => {
    const { session, form, ui } = this;
    await form.set(must(session.config, "the resumed run's configuration"));
    form.lock(session.active);
    ui.chart.show(session.history, session.bestSoFar);
    ui.progress.update(session);
    this.publish();
  };
}
