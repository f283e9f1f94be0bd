// The gene layout as pysim describes it (pysim.genome.layout_json, read via describe and
// checked in the worker): names, bounds and units of every gene for a mix of gene
// groups. Nothing here repeats a range; this module finds a layout and checks a genome
// against it.
import { allowedText, checkNumber } from "../fields/check";
import { t } from "../i18n";
import { FieldError } from "../fields/error";
import type { Description, Gene, GenomeLayout } from "../protocol";

export type { Gene, GenomeLayout };

/** Canonical groups (pysim's order, network always included); null if one is unknown. */
export function canonicalGroups(d: Description, groups: readonly string[]): string[] | null {
  const all = allGroups(d);
  if (!groups.every((g) => all.includes(g))) return null;
  return all.filter((g) => g === "network" || groups.includes(g));
}

export function allGroups(d: Description): string[] {
  return layoutOf(d.genomeLayouts, "1", "genomeLayouts").allGroups;
}

function layoutOf(table: Description["genomeLayouts"], key: string, what: string): GenomeLayout {
  const l = table[key];
  if (!l) throw new Error(`describe().${what} has no "${key}"; known: ${Object.keys(table).join(", ")}`);
  return l;
}

/** The layout of a mix of groups, from describe's genomeLayoutsByGroups. */
export function layoutFor(d: Description, groups: readonly string[]): GenomeLayout {
  const canon = canonicalGroups(d, groups);
  if (canon === null) throw new Error(`groups: ${JSON.stringify(groups)}; allowed: ${JSON.stringify(allGroups(d))}`);
  const key = canon.join(",");
  return layoutOf(d.genomeLayoutsByGroups, key, "genomeLayoutsByGroups");
}

/** The experiment (1, 2, 3) whose groups are exactly these, or null for another mix. */
export function experimentOf(d: Description, groups: readonly string[]): number | null {
  const canon = canonicalGroups(d, groups)?.join(",");
  const ex = layoutOf(d.genomeLayouts, "1", "genomeLayouts").experiments;
  const hit = Object.entries(ex).find(([, g]) => g.join(",") === canon);
  return hit ? Number(hit[0]) : null;
}

/**
 * The first gene of `genome` outside its bounds, as a FieldError naming it, e.g.
 * "best.genome[130] = 25000: allowed a number in [1000, 20000] N/m (gene k2)"; null if all fit.
 */
export function genomeProblem(layout: GenomeLayout, genome: unknown, where: string): FieldError | null {
  if (!Array.isArray(genome) || genome.length !== layout.n) {
    const got = Array.isArray(genome) ? `${genome.length} values` : typeof genome;
    const allowed = `${layout.n} numbers for groups ${layout.groups.join(", ")}`;
    return new FieldError({ field: where, allowed, got }, { message: `${where}: expected ${allowed}, got ${got}` });
  }
  for (const [i, g] of layout.genes.entries()) {
    const spec = { lo: g.lo, hi: g.hi, unit: g.unit, integer: false };
    try {
      checkNumber(genome[i], spec, `${where}[${i}]`, () => t("errors.gene", { allowed: allowedText(spec), name: g.name }));
    } catch (e) {
      if (e instanceof FieldError) return e;
      throw e;
    }
  }
  return null;
}
