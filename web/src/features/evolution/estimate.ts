// How long an evolution takes on this device, and the run sizes that fit a time budget.
// Pure functions (no DOM, no worker): sizing.ts feeds them the device's measurements.
//
// The engine steps a batch of fish at once (population × goals), so one control step
// costs a fixed part (numpy's per-call overhead, ~400 calls) plus a part per fish:
//     seconds per step ≈ overhead + perFish × batch.
// One iteration is `steps` such steps of batch population × goals (evaluation dominates:
// the optimiser's own work is a few per cent, docs/benchmarks.md); refinements from real
// iterations fold everything else in.
import { t } from "../../i18n";

/** The device's speed: seconds per control step of a batch of B fish ≈ overhead + perFish · B. */
export interface Speed {
  /** s per control step, whatever the batch */
  overhead: number;
  /** s per fish per control step */
  perFish: number;
}

/** One timed evaluation: `steps` control steps of a batch of `batch` fish took `seconds`. */
export interface Sample { batch: number; steps: number; seconds: number }

/** What one iteration evaluates: population × goals fish for `steps` control steps. */
export interface RunSize {
  population: number;
  iterations: number;
  /** control steps of one trial (the model's `steps`) */
  steps: number;
  /** goals per genome (4, SPEC §9) */
  goals: number;
  /** cost of one control step relative to the calibration's (substeps / calibration substeps; 1) */
  stepCost?: number;
}

/**
 * How the evaluation is spread: `workers` W each take a batch of ⌈population × goals / W⌉,
 * running min(W, lanes) at a time (lanes: cores the workers get, default W). A measured
 * `speedup` over one worker, if given, is used instead.
 */
export interface Parallel { workers?: number; lanes?: number; speedup?: number }

/** Least-squares line through the samples' seconds per step against batch (one batch: through 0). */
export function fitSpeed(samples: readonly Sample[]): Speed {
  const pts = samples.filter((s) => s.batch > 0 && s.steps > 0 && Number.isFinite(s.seconds) && s.seconds > 0)
    .map((s) => [s.batch, s.seconds / s.steps] as const);
  if (!pts.length) throw new Error("fitSpeed: no usable sample (batch, steps and seconds must be > 0)");
  const n = pts.length;
  const mx = pts.reduce((a, [x]) => a + x, 0) / n;
  const my = pts.reduce((a, [, y]) => a + y, 0) / n;
  const sxx = pts.reduce((a, [x]) => a + (x - mx) ** 2, 0);
  if (sxx === 0) return { overhead: 0, perFish: my / mx };
  const slope = pts.reduce((a, [x, y]) => a + (x - mx) * (y - my), 0) / sxx;
  const overhead = my - slope * mx;
  // Noise (a busy machine) can tilt the line below zero at either end. Either way the
  // samples did not separate the two parts: fit a line through zero, whose cost still
  // grows with the batch (a flat line would make the estimate ignore the population).
  if (slope <= 0 || overhead < 0) return { overhead: 0, perFish: pts.reduce((a, [x, y]) => a + x * y, 0) / pts.reduce((a, [x]) => a + x * x, 0) };
  return { overhead, perFish: slope };
}

/** Seconds of one iteration of `size` at `speed`, spread as `parallel` says. */
export function iterationSeconds(size: RunSize, speed: Speed, parallel: Parallel = {}): number {
  const fish = size.population * size.goals;
  const perStep = (batch: number): number => speed.overhead + speed.perFish * batch;
  const cost = size.steps * (size.stepCost ?? 1);
  if (parallel.speedup !== undefined) return (cost * perStep(fish)) / Math.max(parallel.speedup, 1e-9);
  const w = Math.max(1, Math.floor(parallel.workers ?? 1));
  const lanes = Math.max(1, Math.min(w, Math.floor(parallel.lanes ?? w)));
  return cost * perStep(Math.ceil(fish / w)) * Math.ceil(w / lanes);
}

/** Seconds of the whole run (`size.iterations` iterations). */
export function runSeconds(size: RunSize, speed: Speed, parallel: Parallel = {}): number {
  return size.iterations * iterationSeconds(size, speed, parallel);
}

/**
 * `speed` scaled so that it predicts real iterations: by the median of observed / predicted
 * over the last `keep` of them (each with the size and spread it ran with). The median
 * keeps one slow iteration (a tab in the background, a checkpoint) from swinging it.
 */
export function refine(speed: Speed, observed: readonly { size: RunSize; seconds: number; parallel?: Parallel }[], keep = 10): Speed {
  const ratios = observed.slice(-keep)
    .map((o) => o.seconds / iterationSeconds(o.size, speed, o.parallel))
    .filter((r) => Number.isFinite(r) && r > 0)
    .sort((a, b) => a - b);
  if (!ratios.length) return speed;
  const m = ratios.length >> 1;
  const k = ratios.length % 2 ? (ratios[m] ?? NaN) : ((ratios[m - 1] ?? NaN) + (ratios[m] ?? NaN)) / 2;
  return { overhead: speed.overhead * k, perFish: speed.perFish * k };
}

/** Iterations of `population` that fit `budget` seconds: rounded down to a multiple of `round`, at least `round`. */
export function iterationsFor(budget: number, size: Omit<RunSize, "iterations">, speed: Speed, parallel: Parallel = {}, round = 10): number {
  const per = iterationSeconds({ ...size, iterations: 1 }, speed, parallel);
  return Math.max(round, Math.floor(budget / per / round) * round);
}

/** "about 4 min", "under 1 min", "about 1.5 h" (for the line beside Run). */
export function aboutDuration(seconds: number): string {
  if (!Number.isFinite(seconds) || seconds < 0) return t("evolution.duration.unknown");
  if (seconds < 45) return t("evolution.duration.underMin");
  if (seconds < 90 * 60) return t("evolution.duration.aboutMin", { n: Math.max(1, Math.round(seconds / 60)) });
  return t("evolution.duration.aboutH", { n: (seconds / 3600).toFixed(1) });
}
