// The gene layout as pysim describes it (pysim.genome.layout_json, read via describe):
// names, bounds and units of every gene for a mix of gene groups. Nothing here repeats
// a range; this module only gives the JSON a type and checks a genome against it.
import type { Description, Json } from "../protocol";

export interface Gene {
  name: string;
  kind: string;
  group: string;
  lo: number;
  hi: number;
  start_lo: number;
  start_hi: number;
  unit: string;
}

export interface GenomeLayout {
  groups: string[];
  n: number;
  genes: Gene[];
  /** every gene group pysim knows, in its order ("network" first, always evolved) */
  all_groups: string[];
  /** experiment ("1", "2", "3") -> its gene groups (SPEC §10) */
  experiments: { [experiment: string]: string[] };
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => typeof v === "object" && v !== null && !Array.isArray(v);

/** The layout JSON from describe, checked just enough to be used safely. */
export function asLayout(v: Json | undefined, what = "layout"): GenomeLayout {
  if (!isObj(v) || !Array.isArray(v["genes"]) || typeof v["n"] !== "number" || !Array.isArray(v["groups"])) {
    throw new Error(`${what}: expected pysim.genome.layout_json() (groups, n, genes)`);
  }
  const genes = v["genes"] as unknown[];
  if (genes.length !== v["n"] || !genes.every((g) => isObj(g) && typeof g["name"] === "string"
    && typeof g["lo"] === "number" && typeof g["hi"] === "number")) {
    throw new Error(`${what}.genes: expected ${String(v["n"])} genes with name, lo, hi`);
  }
  return v as unknown as GenomeLayout;
}

/** Canonical groups (pysim's order, network always included); null if one is unknown. */
export function canonicalGroups(d: Description, groups: readonly string[]): string[] | null {
  const all = allGroups(d);
  if (!groups.every((g) => all.includes(g))) return null;
  return all.filter((g) => g === "network" || groups.includes(g));
}

export function allGroups(d: Description): string[] {
  return asLayout(d.genomeLayouts["1"], "genomeLayouts.1").all_groups;
}

/** The layout of a mix of groups, from describe's genomeLayoutsByGroups. */
export function layoutFor(d: Description, groups: readonly string[]): GenomeLayout {
  const canon = canonicalGroups(d, groups);
  if (canon === null) throw new Error(`groups: ${JSON.stringify(groups)}; allowed: ${JSON.stringify(allGroups(d))}`);
  const key = canon.join(",");
  return asLayout(d.genomeLayoutsByGroups[key], `genomeLayoutsByGroups.${key}`);
}

/** The experiment (1, 2, 3) whose groups are exactly these, or null for another mix. */
export function experimentOf(d: Description, groups: readonly string[]): number | null {
  const canon = canonicalGroups(d, groups)?.join(",");
  const ex = asLayout(d.genomeLayouts["1"]).experiments;
  const hit = Object.entries(ex).find(([, g]) => g.join(",") === canon);
  return hit ? Number(hit[0]) : null;
}

/**
 * The first gene of `genome` outside its bounds: its field and a message naming it, e.g.
 * "best.genome[130] (k2, N/m) = 25000: allowed a number in [1000, 20000]"; null if all fit.
 */
export function genomeProblem(layout: GenomeLayout, genome: unknown, where: string): { field: string; message: string } | null {
  if (!Array.isArray(genome) || genome.length !== layout.n) {
    const got = Array.isArray(genome) ? `${genome.length} values` : typeof genome;
    return { field: where, message: `${where}: expected ${layout.n} numbers for groups ${layout.groups.join(", ")}, got ${got}` };
  }
  for (let i = 0; i < layout.n; i++) {
    const v: unknown = genome[i];
    const g = layout.genes[i]!;
    if (typeof v !== "number" || !Number.isFinite(v) || v < g.lo || v > g.hi) {
      // never String() of a list or object: a deeply nested one would overflow the stack
      const shown = typeof v === "number" || typeof v === "boolean" || v === null ? String(v)
        : typeof v === "string" ? JSON.stringify(v.slice(0, 40)) : Array.isArray(v) ? "a list" : typeof v;
      return { field: `${where}[${i}]`, message: `${where}[${i}] (${g.name}, ${g.unit}) = ${shown}: allowed a number in [${g.lo}, ${g.hi}]` };
    }
  }
  return null;
}
