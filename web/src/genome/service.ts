// The genome service: every cell that shows a genome (share, results, brain, evolution's
// replay, the gallery) asks it, never pysim, for the genome's trajectory and analysis.
// For one (genome, groups, params, goals) it asks pysim to simulate once and keeps the
// answer, so a genome a link brings is simulated once however many cells show it, and
// every cell simulates it under the same engine parameters (the genome's `params`, the
// one place a request for a genome is built). Towards the 4 goals one request,
// genome_view, brings both the trajectory and the analysis (pysim measures the rollout it
// recorded); one of those goals (the brain's) is that fish of the 4-goal trajectory, and
// other goals are a trajectory only (simulate).
import type { WorkerClient } from "../client";
import type { GenomeAnalysis, GenomeView, Trajectory } from "../protocol";
import { oneFish } from "../worker/schemas";

/** Engine parameter overrides by pysim name (a changed k, water or solver). */
export type EngineParams = Readonly<Record<string, number | string | boolean>>;

/** What identifies a genome's simulation: its genes, their groups and the engine's parameters. */
export interface GenomeRef {
  genome: readonly number[];
  groups: readonly string[];
  /** the parameters it was evolved with (absent: pysim's defaults) */
  params?: EngineParams | undefined;
  /**
   * the fitness stored with it (a link's, a file's, an evolution's), if any: a 4-goal
   * trajectory asked first brings the analysis against it too, for analysis(g, fitness)
   */
  fitness?: number | null | undefined;
}

/** The 4 goals of SPEC §9, towards which fitness is the product (eq. 10). */
export const ALL_GOALS: readonly number[] = [0, 1, 2, 3];

/**
 * How many genomes' answers are kept: the cells show a handful at a time (a link, the
 * gallery's three, an evolution's latest best); an evolution's older bests are let go.
 */
const KEEP = 16;

export class GenomeService {
  /** genome_view's answers, by keyOf(g, ALL_GOALS) and the stored fitness it was judged against */
  private readonly views = new Memo<GenomeView>(KEEP);
  /** per keyOf(g, ALL_GOALS): the key of its latest view (the 4-goal trajectory is any of them) */
  private readonly latest = new Map<string, string>();
  /** simulate's answers for goals other than the 4 */
  private readonly trajectories = new Memo<Trajectory>(KEEP);

  constructor(readonly client: WorkerClient) {}

  /** Let every kept answer go: the next request for any genome simulates it again (the
   *  evolution bench, so that each repeat of one run pays its replays as a new run does). */
  forget(): void {
    this.views.clear();
    this.latest.clear();
    this.trajectories.clear();
  }

  /** The genome swimming towards `goals` (fish k swims to goals[k]), simulated once. */
  trajectory(g: GenomeRef, goals: readonly number[] = ALL_GOALS): Promise<Trajectory> {
    if (sameGoals(goals, ALL_GOALS)) {
      const had = this.views.find(this.latest.get(keyOf(g, ALL_GOALS)) ?? "");
      return (had ?? this.view(g, g.fitness ?? null)).then((v) => v.trajectory);
    }
    // One of the 4 goals: that fish of the 4-goal view, asked (or found) once for every
    // cell, not a simulation of its own. One fish costs the notebook's worker as much as
    // four (the same numpy calls per step), and an evolution's new best is asked for by
    // its replay, the results and the brain: one genome_view serves all three.
    if (goals.length === 1 && ALL_GOALS.includes(goals[0] ?? NaN)) {
      return this.trajectory(g).then((t) => oneFish(t, goals[0] ?? 0));
    }
    return this.trajectories.get(keyOf(g, goals), () => this.client.call(
      "simulate",
      { source: { kind: "genome", genome: [...g.genome], groups: [...g.groups], goals: [...goals] }, params: { ...g.params } },
    ));
  }

  /**
   * pysim's measures of the genome (pysim.analysis: per-goal fitness, reach times, claims),
   * and whether its re-simulated fitness matches `fitness` (the one a link or file stores).
   * It comes with the 4-goal trajectory (one genome_view); a genome already viewed against
   * another stored fitness is viewed again.
   */
  analysis(g: GenomeRef, fitness: number | null): Promise<GenomeAnalysis> {
    return this.view(g, fitness).then((v) => v.analysis);
  }

  /** genome_view of the genome judged against `fitness`, asked once. */
  private view(g: GenomeRef, fitness: number | null): Promise<GenomeView> {
    const genomeKey = keyOf(g, ALL_GOALS);
    const key = `${genomeKey}|${String(fitness)}`;
    const p = this.views.get(key, () => this.client.call(
      "genome_view", { genome: [...g.genome], groups: [...g.groups], params: { ...g.params }, fitness },
    ));
    this.latest.delete(genomeKey); // most recently used last, as in the memo
    this.latest.set(genomeKey, key);
    for (const old of this.latest.keys()) {
      if (this.latest.size <= KEEP) break;
      this.latest.delete(old);
    }
    return p;
  }
}

function sameGoals(a: readonly number[], b: readonly number[]): boolean {
  return a.length === b.length && a.every((x, i) => x === b[i]);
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

  /** The promise kept for `key` (now the most recently used), or undefined. */
  find(key: string): Promise<T> | undefined {
    const had = this.kept.get(key);
    if (had) {
      this.kept.delete(key); // most recently used last
      this.kept.set(key, had);
    }
    return had;
  }

  clear(): void { this.kept.clear(); }

  get(key: string, make: () => Promise<T>): Promise<T> {
    const had = this.find(key);
    if (had) return had;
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
