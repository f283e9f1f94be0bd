// The live fitness chart: best so far and the population's mean per iteration on a log
// axis, with the iterations made by PSO and by the GA shaded (the hybrid's phases), and
// up to MAX_RUNS − 1 other runs overlaid (their best so far; compare.ts chooses them).
// Each run's legend entry shows its settings on hover.
import type { Plot } from "../../plot/plot";
import type { PlotHub } from "../../plot/hub";
import { OKABE_ITO } from "../../plot/palette";
import type { RunHistory } from "../../protocol";
import { must, cycle } from "../../must";
import { t } from "../../i18n";

/** The chart's title: SPEC §9's fitness, or the student's (`custom`). */
const chartTitle = (custom: boolean): string => (custom ? t("evolution.chart.titleCustom") : t("evolution.chart.title"));

export const PHASE_COLOURS: Record<string, number> = { PSO: 0x2a9d8f, GA: 0xe9c46a };

/** Runs in one chart, the current one included: more lines stop being readable. */
export const MAX_RUNS = 4;
const COMPARED_COLOURS = [OKABE_ITO.orange, OKABE_ITO.reddishPurple, OKABE_ITO.bluishGreen] as const;

/** A run overlaid on the chart. */
export interface ComparedRun {
  /** the legend's name, e.g. "PSO, seed 0" */
  label: string;
  /** its settings in words (the legend entry's hover text) */
  settings: string;
  iteration: number[];
  bestSoFar: number[];
}

export class FitnessChart {
  private p: Plot;
  private history: RunHistory = { iteration: [], phase: [], best: [], mean: [], seconds: [] };
  private bestSoFar: number[] = [];
  private compared: ComparedRun[] = [];
  private current = { label: "", settings: "" };
  private custom = false;

  constructor(private readonly container: HTMLElement, private readonly hub: PlotHub) {
    this.p = this.make();
  }

  /** The plot drawn now (a new one when the compared runs change). */
  get plot(): Plot { return this.p; }

  /** Say whose fitness the chart shows: SPEC §9's, or the student's (the Python cell). */
  mark(custom: boolean): void {
    this.custom = custom;
    this.container.dataset["fitness"] = custom ? "custom" : "paper";
    const title = this.container.querySelector(".plot-title");
    if (title) title.textContent = chartTitle(custom);
  }

  /** Redraw from a whole history (after a reset, a resume or an import). */
  show(h: RunHistory, bestSoFar: number[]): void {
    this.history = h;
    this.bestSoFar = bestSoFar;
    this.p.clear();
    this.p.setData(0, h.iteration, bestSoFar);
    this.p.setData(1, h.iteration, h.mean);
    this.p.setBands(phaseBands(h));
    this.compared.forEach((r, i) => this.p.setData(2 + i, r.iteration, r.bestSoFar));
  }

  /** One more iteration (streaming). */
  append(h: RunHistory, iteration: number, bestSoFar: number, mean: number): void {
    this.history = h;
    this.p.append(0, iteration, bestSoFar);
    this.p.append(1, iteration, mean);
    this.p.setBands(phaseBands(h));
  }

  /** Overlay `runs` (the first MAX_RUNS − 1) beside the current run, named `label` in
   * the legend when there are others, with `settings` on hover. */
  compare(runs: readonly ComparedRun[], label: string, settings: string): void {
    this.compared = runs.slice(0, MAX_RUNS - 1);
    this.current = { label, settings };
    this.p.dispose();
    this.p = this.make();
    this.show(this.history, this.bestSoFar);
  }

  /** The current run's legend name and hover text changed (a new run started). */
  describeCurrent(label: string, settings: string): void {
    this.current = { label, settings };
    const key = this.p.root.querySelector<HTMLElement>('.plot-key[data-key="run-current"]');
    if (!key) return;
    key.title = settings;
    must(key.lastChild, "the chart key's label").textContent = this.currentName();
  }

  get comparedRuns(): readonly ComparedRun[] { return this.compared; }

  private currentName(): string {
    return this.compared.length && this.current.label ? t("evolution.chart.bestOf", { label: this.current.label }) : t("evolution.chart.best");
  }

  private make(): Plot {
    return this.hub.create(this.container, {
      title: chartTitle(this.custom),
      x: { label: t("evolution.chart.x"), min: 0 },
      y: { label: t("evolution.chart.y"), log: true },
      series: [
        { name: this.currentName(), colour: 0xffffff, width: 2.5, key: "run-current", title: this.current.settings },
        { name: t("evolution.chart.mean"), colour: 0x8ecae6, width: 1.5, key: "mean" },
        ...this.compared.map((r, i) => ({
          name: r.label, colour: cycle(COMPARED_COLOURS, i), width: 2, key: `run-${i + 1}`, title: r.settings,
        })),
      ],
      height: "11rem",
    });
  }
}

/** Contiguous runs of one phase as shaded x-intervals: iteration i covers (i − 1, i]. */
export function phaseBands(h: RunHistory): { from: number; to: number; colour: number; label: string }[] {
  const out: { from: number; to: number; colour: number; label: string }[] = [];
  h.phase.forEach((p, k) => {
    const it = h.iteration[k] ?? k + 1;
    const last = out.at(-1);
    if (last && last.label === p && last.to === it - 1) last.to = it;
    else out.push({ from: it - 1, to: it, colour: PHASE_COLOURS[p] ?? 0x888888, label: p });
  });
  return out;
}
