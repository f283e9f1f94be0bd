// The live fitness chart: best so far and the population's mean per iteration on a log
// axis, with the iterations made by PSO and by the GA shaded (the hybrid's phases).
import type { Plot } from "../plot/plot";
import type { PlotHub } from "../plot/hub";
import type { RunHistory } from "../protocol";

const PAPER_TITLE = "Fitness (product over the 4 goals)";
const CUSTOM_TITLE = "YOUR fitness(trace) from the Python cell (product over the 4 goals): not the paper's";

export const PHASE_COLOURS: Record<string, number> = { PSO: 0x2a9d8f, GA: 0xe9c46a };

export class FitnessChart {
  readonly plot: Plot;

  constructor(private readonly container: HTMLElement, hub: PlotHub) {
    this.plot = hub.create(container, {
      title: PAPER_TITLE,
      x: { label: "iteration", min: 0 },
      y: { label: "fitness", log: true },
      series: [
        { name: "best so far", colour: 0xffffff, width: 2.5 },
        { name: "population mean", colour: 0x8ecae6, width: 1.5 },
      ],
      height: "11rem",
    });
  }

  /** Say whose fitness the chart shows: SPEC §9's, or the student's (the Python cell). */
  mark(custom: boolean): void {
    this.container.dataset["fitness"] = custom ? "custom" : "paper";
    const title = this.container.querySelector(".plot-title");
    if (title) title.textContent = custom ? CUSTOM_TITLE : PAPER_TITLE;
  }

  /** Redraw from a whole history (after a reset, a resume or an import). */
  show(h: RunHistory, bestSoFar: number[]): void {
    this.plot.clear();
    this.plot.setData(0, h.iteration, bestSoFar);
    this.plot.setData(1, h.iteration, h.mean);
    this.plot.setBands(phaseBands(h));
  }

  /** One more iteration (streaming). */
  append(h: RunHistory, iteration: number, bestSoFar: number, mean: number): void {
    this.plot.append(0, iteration, bestSoFar);
    this.plot.append(1, iteration, mean);
    this.plot.setBands(phaseBands(h));
  }
}

/** Contiguous runs of one phase as shaded x-intervals: iteration i covers (i − 1, i]. */
export function phaseBands(h: RunHistory): { from: number; to: number; colour: number; label: string }[] {
  const out: { from: number; to: number; colour: number; label: string }[] = [];
  h.phase.forEach((p, k) => {
    const it = h.iteration[k]!;
    const last = out.at(-1);
    if (last && last.label === p && last.to === it - 1) last.to = it;
    else out.push({ from: it - 1, to: it, colour: PHASE_COLOURS[p] ?? 0x888888, label: p });
  });
  return out;
}
