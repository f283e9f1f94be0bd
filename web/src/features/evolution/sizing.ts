// Runs sized to the device, beside Run: "about N min on this device" for the chosen
// population and iterations, and two presets sized to this device's speed (a quick demo
// of about 1 minute and a 5-minute run). The speed is measured in idle time after ready
// (two short pysim evaluations, bench_iteration, of 8 and 48 fish) and refined by every
// real iteration's seconds; the arithmetic is ./estimate.ts. The presets' populations and
// budgets are our choice (docs/choices.md); what they reach was measured in CPython by
// scripts/preset_outcomes.py at the sizes they give on the 2-core development machine.
import type { WorkerClient } from "../../client";
import { el, namedButton } from "../../notebook/dom";
import type { Description, EvolutionConfig } from "../../protocol";
import {
  aboutDuration, fitSpeed, iterationSeconds, iterationsFor, refine, runSeconds, type Parallel, type RunSize, type Speed,
} from "./estimate";
import { must } from "../../must";
import { t } from "../../i18n";

/** The presets (our choice): population and the time budget the iterations fill on this device. */
export const PRESETS = [
  {
    key: "quick", population: 20, budget: 60,
    // what it reached at the reference size: scripts/preset_outcomes.py, docs/teaching.md "Runs sized to the device"
    reference: "20 × 110", measured: { seeds: 5, fitness: "1.1e9", goal0: 0 },
  },
  {
    key: "five", population: 30, budget: 300,
    reference: "30 × 450", measured: { seeds: 5, fitness: "5.8e8", goal0: 0 },
  },
] as const;

/** Calibration: `population` genomes × 4 goals for `steps` steps, best of `repeats`. */
const CALIBRATION = [{ population: 2, steps: 60 }, { population: 12, steps: 60 }] as const;
const REPEATS = 2;

export class RunSizing {
  readonly el = el("div", "evo-sizing");
  private readonly estimate = el("span", "evo-estimate");
  private readonly note = el("p", "evo-preset-note");
  private readonly buttons = new Map<string, HTMLButtonElement>();
  private calibrated: Speed | null = null;
  private readonly observed: { size: RunSize; seconds: number; parallel: Parallel }[] = [];
  private parallel: Parallel = {};
  private config: EvolutionConfig | null = null;
  private locked = false;

  constructor(private readonly d: Description, private readonly setSize: (population: number, iterations: number) => void) {
    this.estimate.setAttribute("aria-live", "polite");
    this.estimate.dataset["state"] = "measuring";
    const row = el("div", "evo-preset-buttons");
    for (const p of PRESETS) {
      const b = namedButton(t(`evolution.sizing.presets.${p.key}`), `preset-${p.key}`);
      b.dataset["preset"] = p.key;
      b.dataset["lock"] = "population iterations"; // a lesson link that fixes either fixes these (url/state.ts)
      b.disabled = true;
      b.addEventListener("click", () => {
        const n = this.presetIterations(p.population, p.budget);
        if (n !== null) this.setSize(p.population, n);
      });
      this.buttons.set(p.key, b);
      row.append(b);
    }
    this.el.append(this.estimate, row, this.note);
    this.show();
  }

  /** Measure this device (call in idle time after ready: it occupies the worker ~0.5 s). */
  async calibrate(client: WorkerClient): Promise<void> {
    const samples = [];
    for (const c of CALIBRATION) {
      const r = await client.call("bench_iteration", { population: c.population, steps: c.steps, repeats: REPEATS });
      samples.push({ batch: r.fishSteps / c.steps, steps: c.steps, seconds: Math.min(...r.seconds) });
    }
    this.calibrated = fitSpeed(samples);
    this.show();
  }

  /** A real iteration took `seconds` with `config` (its progress record). */
  observe(seconds: number, config: EvolutionConfig): void {
    this.observed.push({ size: this.size(config), seconds, parallel: this.parallel });
    if (this.observed.length > 50) this.observed.shift();
    this.show();
  }

  /** The configuration shown in the form changed. */
  update(config: EvolutionConfig): void {
    this.config = config;
    this.show();
  }

  /** How the evaluation is spread (a worker pool: W workers, or a measured speed-up). */
  setParallel(p: Parallel): void {
    this.parallel = p;
    this.show();
  }

  /** While a run is going on its size cannot change. */
  lock(on: boolean): void {
    this.locked = on;
    // a control a lesson link locked (data-locked, notebook/controls.ts) stays locked
    for (const b of this.buttons.values()) b.disabled = on || this.calibrated === null || b.dataset["locked"] !== undefined;
  }

  /** The device's speed: calibration refined by the real iterations (null before any). */
  get speed(): Speed | null {
    return this.calibrated ? refine(this.calibrated, this.observed) : null;
  }

  /** Seconds the current configuration takes here (NaN before calibration). */
  get seconds(): number {
    const s = this.speed;
    return s && this.config ? runSeconds(this.size(this.config), s, this.parallel) : NaN;
  }

  private presetIterations(population: number, budget: number): number | null {
    const s = this.speed;
    if (!s) return null;
    return iterationsFor(budget, this.size({ population, iterations: 1, params: this.config?.params ?? {} }), s, this.parallel);
  }

  private size(c: Pick<EvolutionConfig, "population" | "iterations" | "params">): RunSize {
    const num = (name: string): number => {
      const v = c.params?.[name];
      return typeof v === "number" ? v : this.d.params.find((p) => p.name === name)?.default ?? NaN;
    };
    const defaultSubsteps = this.d.params.find((p) => p.name === "substeps")?.default ?? 1;
    const steps = typeof c.params?.["steps"] === "number" ? c.params["steps"] : this.d.model.steps;
    return {
      population: c.population, iterations: c.iterations, steps, goals: this.d.model.goals.length,
      // calibration runs at the default substeps; a run with more costs more per step
      stepCost: Number.isFinite(num("substeps")) ? num("substeps") / defaultSubsteps : 1,
    };
  }

  private show(): void {
    const s = this.speed;
    const c = this.config;
    if (!s || !c) {
      this.estimate.textContent = t("evolution.sizing.measuring");
      return;
    }
    const secs = this.seconds;
    const per = iterationSeconds(this.size(c), s, this.parallel);
    const w = this.parallel.workers ?? 1;
    const real = this.observed.length;
    this.estimate.textContent = t("evolution.sizing.estimate", {
      about: aboutDuration(secs), population: c.population, iterations: c.iterations, per: per.toFixed(2),
      workers: w > 1 ? t("evolution.sizing.onWorkers", { n: w }) : "",
      basis: real ? t("evolution.sizing.measured", { count: real }) : t("evolution.sizing.calibration"),
    });
    this.estimate.dataset["state"] = this.observed.length ? "refined" : "calibrated";
    this.estimate.dataset["seconds"] = String(Math.round(secs));
    const texts: string[] = [];
    for (const p of PRESETS) {
      const n = must(this.presetIterations(p.population, p.budget), "a preset's iterations (known once calibrated)");
      const b = must(this.buttons.get(p.key), `the ${p.key} preset's button`);
      const label = t(`evolution.sizing.presets.${p.key}`);
      b.textContent = t("evolution.sizing.button", { label, population: p.population, iterations: n });
      if (b.dataset["locked"] === undefined) {
        b.title = t("evolution.sizing.buttonTitle", { population: p.population, iterations: n, about: aboutDuration(p.budget) });
      }
      b.dataset["population"] = String(p.population);
      b.dataset["iterations"] = String(n);
      const m = p.measured;
      texts.push(t("evolution.sizing.outcome", {
        label, population: p.population, iterations: n, reference: p.reference, seeds: m.seeds, fitness: m.fitness, goal0: m.goal0,
      }));
    }
    this.lock(this.locked);
    this.note.textContent = t("evolution.sizing.note", { outcomes: texts.join(t("evolution.sizing.outcomeSep")) });
  }
}
