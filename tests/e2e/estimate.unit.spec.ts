// The run-time estimate (web/src/features/evolution/estimate.ts) on its own, in Node: the speed
// fitted from timed evaluations, a run's seconds with one or W workers, refinement by
// real iterations and the preset sizes for a budget. Pure arithmetic: exact numbers.
import { expect, test } from "@playwright/test";
import {
  aboutDuration, fitSpeed, iterationSeconds, iterationsFor, refine, runSeconds, type RunSize, type Speed,
} from "../../web/src/features/evolution/estimate";

// 1 ms per step plus 10 µs per fish per step
const speed: Speed = { overhead: 1e-3, perFish: 1e-5 };
const paper: RunSize = { population: 50, iterations: 500, steps: 300, goals: 4 };

test("fitSpeed recovers overhead and per-fish cost from two batches", () => {
  const s = fitSpeed([
    { batch: 8, steps: 60, seconds: 60 * (1e-3 + 8e-5) },
    { batch: 48, steps: 60, seconds: 60 * (1e-3 + 48e-5) },
  ]);
  expect(s.overhead).toBeCloseTo(1e-3, 12);
  expect(s.perFish).toBeCloseTo(1e-5, 12);
});

test("fitSpeed with one batch is proportional; a negative overhead falls back to through-zero", () => {
  expect(fitSpeed([{ batch: 200, steps: 300, seconds: 0.9 }])).toEqual({ overhead: 0, perFish: 0.9 / 300 / 200 });
  const s = fitSpeed([{ batch: 10, steps: 1, seconds: 1e-4 }, { batch: 20, steps: 1, seconds: 3e-4 }]);
  expect(s.overhead).toBe(0);
  expect(s.perFish).toBeCloseTo((10 * 1e-4 + 20 * 3e-4) / (100 + 400), 15);
  expect(() => fitSpeed([{ batch: 0, steps: 1, seconds: 1 }])).toThrow(/no usable sample/);
});

test("fitSpeed on a busy machine (the small batch as slow as the large one) still grows with the batch", () => {
  // seen in `npm test` with a second checkout testing: a flat fit made 10 and 50 genomes cost the same
  const samples = [{ batch: 8, steps: 60, seconds: 0.05 }, { batch: 48, steps: 60, seconds: 0.049 }];
  const s = fitSpeed(samples);
  expect(s.overhead).toBe(0);
  expect(s.perFish).toBeCloseTo((8 * 0.05 / 60 + 48 * 0.049 / 60) / (64 + 2304), 15);
  expect(runSeconds({ ...paper, population: 10 }, s)).toBeLessThan(runSeconds(paper, s));
});

test("one iteration is steps × (overhead + perFish × population × goals)", () => {
  expect(iterationSeconds(paper, speed)).toBeCloseTo(300 * (1e-3 + 200e-5), 12); // 0.9 s
  expect(runSeconds(paper, speed)).toBeCloseTo(450, 9);
  expect(runSeconds({ ...paper, population: 25 }, speed)).toBeCloseTo(500 * 300 * (1e-3 + 100e-5), 9); // 300 s
  expect(runSeconds({ ...paper, stepCost: 2 }, speed)).toBeCloseTo(900, 9);
});

test("W workers split the batch; fewer lanes than workers take turns; a measured speed-up wins", () => {
  // 2 workers on 2 lanes: batches of 100 -> 300 × (1e-3 + 1e-3) = 0.6 s
  expect(iterationSeconds(paper, speed, { workers: 2 })).toBeCloseTo(0.6, 12);
  // 4 workers on 1 lane: batches of 50, four in turn -> 4 × 300 × 1.5e-3 = 1.8 s
  expect(iterationSeconds(paper, speed, { workers: 4, lanes: 1 })).toBeCloseTo(1.8, 12);
  // 3 workers, 200 fish: batches of ⌈66.7⌉ = 67
  expect(iterationSeconds(paper, speed, { workers: 3 })).toBeCloseTo(300 * (1e-3 + 67e-5), 12);
  expect(iterationSeconds(paper, speed, { workers: 4, speedup: 1.5 })).toBeCloseTo(0.6, 12);
  expect(iterationSeconds(paper, speed, { workers: 1 })).toBe(iterationSeconds(paper, speed));
});

test("refine scales the speed by the median observed / predicted ratio", () => {
  const at = (seconds: number, population = 50) => ({ size: { ...paper, population }, seconds });
  // predicted 0.9 s for 50, 0.6 s for 25; observed 2×, 2× and one 10× outlier
  const r = refine(speed, [at(1.8), at(1.2, 25), at(9)]);
  expect(r.overhead).toBeCloseTo(2e-3, 12);
  expect(r.perFish).toBeCloseTo(2e-5, 12);
  // only the last `keep` count: the two 3× iterations at the end
  const r2 = refine(speed, [at(1.8), at(2.7), at(2.7)], 2);
  expect(r2.perFish).toBeCloseTo(3e-5, 12);
  expect(refine(speed, [])).toBe(speed);
  // W = 2 observed: 0.6 s predicted, 1.2 s seen -> 2×
  expect(refine(speed, [{ size: paper, seconds: 1.2, parallel: { workers: 2 } }]).overhead).toBeCloseTo(2e-3, 12);
});

test("iterationsFor fits a budget, rounded down to 10, at least 10", () => {
  // population 20: 300 × (1e-3 + 80e-5) = 0.54 s per iteration; 60 s -> 111 -> 110
  expect(iterationsFor(60, { population: 20, steps: 300, goals: 4 }, speed)).toBe(110);
  // 300 s at population 30: 300 × 2.2e-3 = 0.66 s -> 454 -> 450
  expect(iterationsFor(300, { population: 30, steps: 300, goals: 4 }, speed)).toBe(450);
  expect(iterationsFor(1, { population: 30, steps: 300, goals: 4 }, speed)).toBe(10);
  expect(iterationsFor(60, { population: 20, steps: 300, goals: 4 }, speed, { workers: 2 })).toBe(140); // batches of 40: 0.42 s -> 142 -> 140
});

test("aboutDuration", () => {
  expect(aboutDuration(10)).toBe("under 1 min");
  expect(aboutDuration(60)).toBe("about 1 min");
  expect(aboutDuration(450)).toBe("about 8 min");
  expect(aboutDuration(2 * 3600)).toBe("about 2.0 h");
  expect(aboutDuration(NaN)).toBe("unknown");
});
