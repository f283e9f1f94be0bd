// pysim's parameter table (params_json, via describe, checked in the worker) by name.
// Nothing here knows a parameter's value, unit or range: they all come from pysim.
import type { ParamSpec } from "../protocol";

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

/** A number for labels: up to 4 significant digits, no trailing zeros. */
export function fmt(v: number): string {
  if (!Number.isFinite(v)) return String(v);
  if (v !== 0 && (Math.abs(v) >= 1e5 || Math.abs(v) < 1e-3)) return v.toExponential(2).replace("e+", "e");
  return String(Number(v.toPrecision(4)));
}
