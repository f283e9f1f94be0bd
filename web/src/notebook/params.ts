// pysim's parameter table (params_json, via describe, checked in the worker) by name.
// Nothing here knows a parameter's value, unit or range: they all come from pysim.
// Their labels and word units are the catalogue's ("fields" in web/locales/*.json, one
// entry per field pysim describes; tests/python/test_locale_fields.py keeps it whole).
import type { ParamSpec } from "../protocol";
import { hasKey, t, tKey } from "../i18n";

export type { ParamSpec };
export type Source = ParamSpec["source"];

export class ParamTable {
  private readonly byName: Map<string, ParamSpec>;

  constructor(specs: readonly ParamSpec[]) {
    this.byName = new Map(specs.map((p) => [p.name, p]));
  }

  /** The parameter `name`; throws naming it if pysim has no such parameter. */
  get(name: string): ParamSpec {
    const p = this.byName.get(name);
    if (!p) throw new Error(`pysim has no parameter "${name}"; known: ${[...this.byName.keys()].join(", ")}`);
    return p;
  }

  has(name: string): boolean { return this.byName.has(name); }
  all(): ParamSpec[] { return [...this.byName.values()]; }
}

/** pysim writes units in ASCII ("N*s/m", "kg/m^3"); show them typeset-ish. */
export function prettyUnit(u: string): string {
  return u.replace(/\*/g, "·").replace(/\^3/g, "³").replace(/\^2/g, "²");
}

/** A unit as the reader sees it: symbols typeset (prettyUnit), words ("steps", "per body")
 *  from the catalogue in the page's language (or `lng`). */
export function unitText(u: string, lng?: string): string {
  const key = `fields.units.${u}`;
  return u !== "" && hasKey(key) ? tKey(key, lng === undefined ? {} : { lng }) : prettyUnit(u);
}

const warned = new Set<string>();

/** A field's label in the page's language: the catalogue's entry for pysim's name, or
 *  else (a field pysim describes that the catalogue lacks) pysim's own doc text, with a
 *  console warning once. */
export function fieldLabel(spec: Pick<ParamSpec, "name" | "doc">): string {
  const key = `fields.${spec.name}.label`;
  if (hasKey(key)) return tKey(key);
  if (!warned.has(key)) { warned.add(key); console.warn(`i18n: no catalogue entry "${key}" for pysim's field ${spec.name}; showing pysim's text`); }
  return spec.doc;
}

/** "paper" or "our choice", as the badges say it. */
export function sourceText(source: Source): string {
  return source === "paper" ? t("common.paper") : t("common.choice");
}

/** A number for labels: up to 4 significant digits, no trailing zeros. */
export function fmt(v: number): string {
  if (!Number.isFinite(v)) return String(v);
  if (v !== 0 && (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3)) return v.toExponential(2).replace("e+", "e");
  return String(Number(v.toPrecision(4)));
}
