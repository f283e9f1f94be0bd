// pysim's parameter table (params_json, via describe) read into typed records. Nothing
// here knows a parameter's value, unit or range: they all come from pysim.
import type { Json } from "../protocol";

export type Source = "paper" | "choice";

export interface ParamSpec {
  name: string;
  default: number;
  unit: string;
  lo: number;
  hi: number;
  source: Source;
  doc: string;
  integer: boolean;
  group: string;
}

export class ParamTable {
  private readonly byName = new Map<string, ParamSpec>();

  constructor(raw: Json) {
    if (!Array.isArray(raw)) throw new Error("describe().params: expected a list of parameters");
    raw.forEach((p, i) => {
      if (typeof p !== "object" || p === null || Array.isArray(p)) throw new Error(`describe().params[${i}]: expected an object`);
      const num = (k: string): number => {
        const v = p[k];
        if (typeof v !== "number") throw new Error(`describe().params[${i}].${k}: expected a number`);
        return v;
      };
      const name = String(p["name"]);
      this.byName.set(name, {
        name, default: num("default"), unit: String(p["unit"] ?? ""), lo: num("lo"), hi: num("hi"),
        source: p["source"] === "paper" ? "paper" : "choice", doc: String(p["doc"] ?? ""),
        integer: p["integer"] === true, group: String(p["group"] ?? ""),
      });
    });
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

/** "[1000, 20000] N/m" — a parameter's allowed range as the UI shows it. */
export function rangeText(p: Pick<ParamSpec, "lo" | "hi" | "unit">): string {
  const unit = p.unit && p.unit !== "1" ? ` ${prettyUnit(p.unit)}` : "";
  return `[${fmt(p.lo)}, ${fmt(p.hi)}]${unit}`;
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
