// The genome service: every cell that shows a genome (share, results, brain, evolution's
// replay, the gallery) asks it, never pysim, for the genome's trajectory and analysis.
// For one (genome, groups, params, goals) it sends one request and keeps the answer, so
// a genome a link brings is simulated once however many cells show it, and every cell
// simulates it under the same engine parameters (the genome's `params`, the one place a
// request for a genome is built).
import type { WorkerClient } from "../client";
import type { GenomeAnalysis, Trajectory } from "../protocol";

/** Engine parameter overrides by pysim name (a changed k, water or solver). */
export type EngineParams = Readonly<Record<string, number | string | boolean>>;

/** What identifies a genome's simulation: its genes, their groups and the engine's parameters. */
export interface GenomeRef {
  genome: readonly number[];
  groups: readonly string[];
  /** the parameters it was evolved with (absent: pysim's defaults) */
  params?: EngineParams | undefined;
}

/** The 4 goals of SPEC §9, towards which fitness is the product (eq. 10). */
export const ALL_GOALS: readonly number[] = [0, 1, 2, 3];

/**
 * How many genomes' answers are kept: the cells show a handful at a time (a link, the
 * gallery's three, an evolution's latest best); an evolution's older bests are let go.
 */
const KEEP = 16;

export class GenomeService {
  private readonly trajectories = new Memo<Trajectory>(KEEP);
  private readonly analyses = new Memo<GenomeAnalysis>(KEEP);

  constructor(readonly client: WorkerClient) {}

  /** The genome swimming towards `goals` (fish k swims to goals[k]), simulated once. */
  trajectory(g: GenomeRef, goals: readonly number[] = ALL_GOALS): Promise<Trajectory> {
    return this.trajectories.get(keyOf(g, goals), () => this.client.call(
      "simulate",
      { source: { kind: "genome", genome: [...g.genome], groups: [...g.groups], goals: [...goals] }, params: { ...g.params } },
    ));
  }

  /**
   * pysim's measures of the genome (pysim.analysis: per-goal fitness, reach times, claims),
   * and whether its re-simulated fitness matches `fitness` (the one a link or file stores).
   */
  analysis(g: GenomeRef, fitness: number | null): Promise<GenomeAnalysis> {
    return this.analyses.get(`${keyOf(g, ALL_GOALS)}|${String(fitness)}`, () => this.client.call(
      "genome_analyse", { genome: [...g.genome], groups: [...g.groups], params: { ...g.params }, fitness },
    ));
  }
}

/** One text per simulation: parameter names sorted, so {k, b} and {b, k} are the same. */
function keyOf(g: GenomeRef, goals: readonly number[]): string {
  const params = Object.entries(g.params ?? {}).sort(([a], [b]) => (a < b ? -1 : 1));
  return JSON.stringify([g.genome, g.groups, params, goals]);
}

/** Promises by key, the latest KEEP; a request that failed is forgotten (asked again next time). */
class Memo<T> {
  private readonly kept = new Map<string, Promise<T>>();

  constructor(private readonly size: number) {}

  get(key: string, make: () => Promise<T>): Promise<T> {
    const had = this.kept.get(key);
    if (had) {
      this.kept.delete(key); // most recently used last
      this.kept.set(key, had);
      return had;
    }
    const p = make();
    this.kept.set(key, p);
    p.catch(() => { if (this.kept.get(key) === p) this.kept.delete(key); });
    for (const old of this.kept.keys()) {
      if (this.kept.size <= this.size) break;
      this.kept.delete(old); // the least recently used first
    }
    return p;
  }
}
