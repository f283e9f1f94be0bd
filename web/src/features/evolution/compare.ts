// Compared runs in the evolution cell: the current run beside earlier runs of this visit
// and imported run files (up to MAX_RUNS in the chart, chart.ts), each with its settings
// on hover; the optimiser shoot-out (every optimiser of pysim from the form's seed,
// population and iterations, one after another through the one evolution session, the
// same number of fitness evaluations each: docs/choices.md); and the statistics CSV of
// the current run (pysim.export through the worker: docs/csv.md).
import type { WorkerClient } from "../../client";
import { experimentOf } from "../../genome/layout";
import { el, namedButton } from "../../notebook/dom";
import type { Description, EvolutionConfig, Json, RunHistory } from "../../protocol";
import { downloadText, readJsonFile } from "../share/files";
import { MAX_RUNS, type ComparedRun, type FitnessChart } from "./chart";
import type { EvolutionSession, SessionState } from "./session";
import { t, tEnglish } from "../../i18n";
import { groupNames, list, optimiserName, optimiserShort, stateWord } from "./words";

/** The shoot-out's order: PSO, GA, then the paper's hybrid (pysim's names). */
const ORDER = ["pso", "ga", "hybrid"];
const ENDED: readonly SessionState[] = ["done", "stopped", "crashed", "idle"];

export class RunComparison {
  readonly el = el("div", "evo-compare");
  readonly buttons = {
    importRun: namedButton(t("evolution.compare.importRun"), "compare-file"),
    shootOut: namedButton(t("evolution.compare.shootOut"), "shoot-out"),
    clear: namedButton(t("evolution.compare.clear"), "compare-clear"),
    statistics: namedButton(t("evolution.compare.statistics"), "statistics-csv"),
  };
  /** the runs overlaid beside the current one, oldest first */
  readonly runs: ComparedRun[] = [];
  /** per iteration of the current run: the per-goal fitness of its best genome (from
   * the progress records; run files do not store them), null where not seen */
  private perGoal: (number[] | null)[] = [];
  private readonly input = document.createElement("input");
  private shooting = false;

  constructor(
    private readonly d: Description,
    private readonly client: WorkerClient,
    private readonly session: EvolutionSession,
    private readonly chart: FitnessChart,
    private readonly say: (text: string, error?: boolean) => void,
  ) {
    this.el.setAttribute("role", "group");
    this.el.setAttribute("aria-label", t("evolution.compare.groupAria"));
    this.input.type = "file";
    this.input.accept = ".json,application/json";
    this.input.hidden = true;
    this.input.name = "compare-file-input";
    this.input.setAttribute("aria-label", t("evolution.compare.fileAria"));
    const b = this.buttons;
    b.shootOut.title = t("evolution.compare.shootOutTitle");
    this.el.append(b.importRun, this.input, b.shootOut, b.clear, b.statistics);
    b.importRun.addEventListener("click", () => this.input.click());
    this.input.addEventListener("change", () => { void this.importChosen(); });
    b.clear.addEventListener("click", () => { this.runs.length = 0; this.redraw(); this.say(t("evolution.compare.cleared")); });
    b.statistics.addEventListener("click", () => { void this.exportStatistics(); });
    session.on((e) => {
      if (e.kind === "reset") this.perGoal = [];
      else if (e.kind === "progress") {
        const raw = e.record.raw as { best_per_goal?: unknown };
        const g = raw.best_per_goal;
        this.perGoal[e.record.iteration - 1] = Array.isArray(g) && g.every((v) => typeof v === "number") ? g : null;
      } else if (e.kind === "state") this.refresh();
    });
    this.refresh();
  }

  /** Keep the session's run, if it made any iteration, as an earlier run of this visit
   * (call before a new run replaces it). */
  keepCurrent(): void {
    const s = this.session;
    if (!s.config || !s.iteration) return;
    this.add(this.describe(s.config, s.history, s.bestSoFar.slice(), t("evolution.compare.earlier")));
  }

  /** Overlay a run (the oldest goes when the chart is full). */
  add(run: ComparedRun): void {
    this.runs.push(run);
    while (this.runs.length > MAX_RUNS - 1) this.runs.shift();
    this.redraw();
  }

  /**
   * Run every optimiser pysim has (PSO, GA, hybrid) with the configuration `cfg` (the
   * form's) one after another; each earlier one is overlaid when the next starts. Stops
   * when one does not finish (Stop pressed, the worker died).
   */
  async shootOut(cfg: EvolutionConfig): Promise<void> {
    if (this.shooting) return;
    this.shooting = true;
    this.refresh();
    try {
      this.runs.length = 0; // the chart shows the shoot-out's runs only
      const names = shootOutOrder(Object.keys(this.d.optimisers.defaults));
      for (const [k, name] of names.entries()) {
        if (k > 0) this.keepCurrent();
        const config = { ...cfg, optimiser: name, optimiserParams: paramsFor(cfg, name) };
        this.say(t("evolution.compare.shootOutStep", {
          k: k + 1, n: names.length, name: optimiserShort(name), population: cfg.population,
          iterations: cfg.iterations, seed: cfg.seed, evaluations: cfg.population * cfg.iterations,
        }));
        await this.session.start(config, true);
        this.refresh();
        const end = await this.ended();
        if (end !== "done") {
          this.say(t("evolution.compare.shootOutEnded", { name: optimiserShort(name), end: stateWord(end) }), end === "crashed");
          return;
        }
      }
      this.say(t("evolution.compare.shootOutDone", {
        names: list(names.map((n) => optimiserShort(n))), seed: cfg.seed, evaluations: cfg.population * cfg.iterations,
      }));
    } finally {
      this.shooting = false;
      this.refresh();
    }
  }

  /** Buttons and the current run's legend entry follow the session. */
  refresh(): void {
    const running = this.session.state === "running" || this.shooting;
    this.buttons.shootOut.disabled = running;
    this.buttons.clear.disabled = this.runs.length === 0;
    this.buttons.statistics.disabled = this.session.iteration === 0;
    this.el.dataset["compared"] = String(this.runs.length);
    this.el.dataset["shooting"] = String(this.shooting);
    const c = this.session.config;
    if (c) this.chart.describeCurrent(label(c), settings(this.d, c, this.session.iteration, t("evolution.compare.current")));
  }

  private redraw(): void {
    const c = this.session.config;
    this.chart.compare(this.runs, c ? label(c) : "", c ? settings(this.d, c, this.session.iteration, t("evolution.compare.current")) : "");
    this.refresh();
  }

  private describe(config: EvolutionConfig, h: RunHistory, bestSoFar: number[], source: string): ComparedRun {
    return {
      label: label(config), settings: settings(this.d, config, h.iteration.length, source),
      iteration: h.iteration.slice(), bestSoFar,
    };
  }

  private ended(): Promise<SessionState> {
    return new Promise((resolve) => {
      if (ENDED.includes(this.session.state)) { resolve(this.session.state); return; }
      const off = this.session.on((e) => {
        if (e.kind === "state" && ENDED.includes(e.state)) { off(); resolve(e.state); }
      });
    });
  }

  private async importChosen(): Promise<void> {
    const f = this.input.files?.[0];
    this.input.value = "";
    if (!f) return;
    try {
      const out = await this.client.call("file_check", { file: await readJsonFile(f) });
      if (out.kind !== "run") throw new Error(t("evolution.compare.genomeFile", { name: f.name }));
      this.add(this.describe(out.config, out.history, runningMax(out.history.best), t("evolution.compare.file", { name: f.name })));
      this.say(t("evolution.compare.overlaid", { name: f.name, label: label(out.config), iterations: out.iteration }));
    } catch (e) {
      this.say(t("evolution.compare.failed", { message: (e as Error).message }), true);
    }
  }

  private async exportStatistics(): Promise<void> {
    try {
      const s = this.session;
      const file: Json | null = s.runId ? await s.runFile() : (s.lastCheckpoint?.file ?? null);
      if (!file || !s.config) throw new Error(t("evolution.compare.noRun"));
      const done = (file as { iteration?: number }).iteration ?? 0;
      const perGoal = Array.from({ length: done }, (_, i) => this.perGoal[i] ?? null);
      // the file's own words stay English, whatever the page's language (docs/csv.md)
      const source = `the page's evolution run (${label(s.config, true)})`;
      const out = await this.client.call("export_statistics", { file, bestPerGoal: perGoal, source });
      downloadText(out.filename, out.text, "text/csv");
      this.say(t("evolution.compare.csvDone", { rows: out.rows, columns: out.columns.join(", ") }));
    } catch (e) {
      this.say(t("evolution.compare.csvFailed", { message: (e as Error).message }), true);
    }
  }
}

/** "PSO, seed 0" (in English for a file's own words: `english`). */
function label(c: EvolutionConfig, english = false): string {
  const tr = english ? tEnglish : t;
  return tr("evolution.compare.label", { name: optimiserShort(c.optimiser, english), seed: c.seed });
}

/** A run's settings in words: optimiser, experiment and genes, population, iterations,
 * seed and where it comes from. */
function settings(d: Description, c: EvolutionConfig, done: number, source: string): string {
  const ex = experimentOf(d, c.groups);
  const groups = groupNames(c.groups);
  return [
    source,
    t("evolution.compare.settings.optimiser", { name: optimiserName(c.optimiser) }),
    ex === null ? t("evolution.compare.settings.genes", { groups })
      : t("evolution.compare.settings.experimentGenes", { experiment: ex, groups }),
    t("evolution.compare.settings.population", { population: c.population }),
    t("evolution.compare.settings.iterations", { done, iterations: c.iterations }),
    t("evolution.compare.settings.seed", { seed: c.seed }),
  ].join("\n");
}

/** PSO, then GA, then the hybrid (the paper's), then any other optimiser pysim has. */
function shootOutOrder(names: string[]): string[] {
  const rank = (n: string): number => { const i = ORDER.indexOf(n); return i < 0 ? 99 : i; };
  return [...names].sort((a, b) => rank(a) - rank(b));
}

/**
 * The form's optimiser parameters carried over to optimiser `name`: the hybrid's nested
 * PSO and GA parameters become those optimisers' own, a lone optimiser's become the
 * hybrid's nested ones; the rest keep pysim's defaults.
 */
export function paramsFor(cfg: EvolutionConfig, name: string): { [k: string]: Json } {
  const p = cfg.optimiserParams ?? {};
  if (cfg.optimiser === name) return p;
  if (cfg.optimiser === "hybrid") {
    const nested = p[name];
    return typeof nested === "object" && nested !== null && !Array.isArray(nested) ? nested : {};
  }
  return name === "hybrid" && Object.keys(p).length ? { [cfg.optimiser]: p } : {};
}

function runningMax(xs: number[]): number[] {
  let m = -Infinity;
  return xs.map((x) => (m = Math.max(m, x)));
}
