// The words of a claim row in the page's language. pysim.results.claims defines each
// claim once, in English (the page in English shows pysim's own words); another language
// takes the claim's sentence, measure, test and reason from the catalogue by the claim's
// key, and rebuilds the evidence from the genome's analysis (the same numbers pysim's
// evidence line prints). A claim the catalogue does not know keeps pysim's words.
import type { ClaimVerdict, GenomeAnalysis } from "../../protocol";
import { hasKey, lang, tKey } from "../../i18n/index";
import { DEFAULT_LANGUAGE } from "../../i18n/languages";

export interface ClaimText { paper: string; measure: string; test: string; reason: string; evidence: string }

/** A number as Python's format(x, ".Nf") writes it; "n/a" for null. */
const f = (x: number | null | undefined, digits: number): string => (x === null || x === undefined ? na() : x.toFixed(digits));
/** As Python's ".Ng": N significant digits, trailing zeros dropped, an exponent for very large or small numbers. */
function g(x: number | null | undefined, digits: number): string {
  if (x === null || x === undefined) return na();
  const e = x === 0 ? 0 : Math.floor(Math.log10(Math.abs(x)));
  if (e < -4 || e >= digits) return x.toExponential(digits - 1).replace(/\.?0+e/, "e");
  return String(Number(x.toPrecision(digits)));
}
const na = (): string => tKey("results.claimText.na");

/** The evidence line for claim `key` from the analysis, in the catalogue's words (null: not one of the per-genome claims). */
function evidence(key: string, a: GenomeAnalysis): string | null {
  const k = `results.claimText.${key}.`;
  const r0 = a.reachTime[0] ?? null;
  switch (key) {
    case "detour":
      return tKey(r0 === null ? `${k}evidenceNotReached` : `${k}evidence`, { s: f(a.straightness, 3), t: f(r0, 2) });
    case "tail-wave":
      return tKey(`${k}evidence`, { tail: f(a.tailConcentration, 2), tailHz: g(a.tailFrequency, 3), head: f(a.headConcentration, 2), headHz: g(a.headFrequency, 3) });
    case "joint-wave":
      return tKey(`${k}evidence`, { lag: f(a.phaseLag, 2), cycles: f(a.phaseLagCycles, 2), ratio: f(a.amplitudeRatio, 2), period: f(a.period, 3) });
    case "k-twice": {
      if (a.k === null) return tKey(`${k}evidenceNone`);
      const sorted = [...a.k].sort((x, y) => x - y);
      const med = sorted.length % 2 ? (sorted[(sorted.length - 1) / 2] ?? NaN) : ((sorted[sorted.length / 2 - 1] ?? NaN) + (sorted[sorted.length / 2] ?? NaN)) / 2;
      return tKey(`${k}evidence`, {
        k: a.k.map((x) => x.toFixed(0)).join(", "), median: med.toFixed(0), times: (med / 5000).toFixed(2),
        b: (a.b ?? []).map((x) => g(x, 3)).join(", "),
      });
    }
    case "reach":
      return tKey(r0 === null ? `${k}evidenceNotReached` : `${k}evidence`, { t: f(r0, 2), trial: f(a.trial, 2) });
    case "head-steady":
      return tKey(`${k}evidence`, { head: f(a.headAmplitude, 3), tail: f(a.tailAmplitude, 3), speed: g(a.speed, 3), per: f(a.headAmplitudePerSpeed, 3) });
    case "turn-behind": {
      const tt = a.turnTime[2] ?? null;
      return tKey(tt === null ? `${k}evidenceNever` : `${k}evidence`, { t: f(tt, 2), trial: f(a.trial, 2), fitness: g(a.perGoal[2], 4) });
    }
    default:
      return null;
  }
}

/** Claim `c`'s words for the page: pysim's in English, the catalogue's otherwise. */
export function claimText(c: ClaimVerdict, a: GenomeAnalysis | null): ClaimText {
  const own: ClaimText = { paper: c.paper, measure: c.measure, test: c.test, reason: c.reason, evidence: c.evidence };
  const k = `results.claimText.${c.key}.`;
  if (lang() === DEFAULT_LANGUAGE || !hasKey(`${k}paper`)) return own;
  return {
    paper: tKey(`${k}paper`), measure: tKey(`${k}measure`), test: tKey(`${k}test`), reason: tKey(`${k}reason`),
    evidence: (a && evidence(c.key, a)) ?? c.evidence,
  };
}
