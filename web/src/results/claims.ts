// The paper's claims (SPEC §10) beside what this genome shows, measured by pysim
// (pysim.analysis via genome.analyse) plus the head path's straightness from the
// trajectory. A verdict is "yes", "no" or "–" (not measurable, or the genes that the
// claim is about were not evolved).
import { fmt } from "../notebook/params";
import type { GenomeAnalysis, Trajectory } from "../protocol";

export interface Claim {
  experiment: string;
  paper: string;
  measure: string;
  verdict: "yes" | "no" | "–";
}

/** Straight distance / path length of fish f's head tip (1 = no detour). */
export function straightness(t: Trajectory, f: number): number | null {
  let len = 0;
  const at = (k: number): [number, number] => [t.head[(k * t.fish + f) * 2]!, t.head[(k * t.fish + f) * 2 + 1]!];
  for (let k = 1; k < t.frames; k++) {
    const [x0, y0] = at(k - 1), [x1, y1] = at(k);
    len += Math.hypot(x1 - x0, y1 - y0);
  }
  const [a, b] = at(0), [c, d] = at(t.frames - 1);
  return len > 1e-6 ? Math.hypot(c - a, d - b) / len : null;
}

const yn = (ok: boolean | null): Claim["verdict"] => (ok === null ? "–" : ok ? "yes" : "no");
const num = (v: number | null | undefined, unit = ""): string => (v === null || v === undefined ? "–" : `${fmt(v)}${unit}`);

export function claims(a: GenomeAnalysis, t: Trajectory | null): Claim[] {
  const s = t ? straightness(t, 0) : null;
  const kMean = a.k ? a.k.reduce((x, y) => x + y, 0) / a.k.length : null;
  const ratio = a.headAmplitude !== null && a.tailAmplitude !== null && a.tailAmplitude > 0
    ? a.headAmplitude / a.tailAmplitude : null;
  const reach0 = a.reachTime[0] ?? null;
  return [
    {
      experiment: "1", paper: "The path to goal 0 has no detour (Fig. 4).",
      measure: `head path straightness ${num(s)} (straight distance / path length)`, verdict: yn(s === null ? null : s >= 0.9),
    },
    {
      experiment: "1", paper: "It swims with the tail: the tail's path is a clean wave, the head's an irregular one.",
      measure: `lateral amplitude head ${num(a.headAmplitude, " m")}, tail ${num(a.tailAmplitude, " m")}`,
      verdict: yn(ratio === null ? null : ratio < 1),
    },
    {
      experiment: "1", paper: "Joint angles (2–3 s, Fig. 5): a wave travels from head to tail, its amplitude growing towards the tail.",
      measure: `phase lag joint 1→5 ${num(a.phaseLagCycles, " cycles")}, amplitude ratio joint 5 / joint 1 ${num(a.amplitudeRatio)}, period ${num(a.period, " s")}`,
      verdict: yn(a.phaseLag === null || a.amplitudeRatio === null ? null : a.phaseLag > 0 && a.amplitudeRatio > 1),
    },
    {
      experiment: "2", paper: "k converges to about twice its start, ≈ 10 000 N/m; b differs between runs.",
      measure: a.k ? `k = ${a.k.map((k) => fmt(k)).join(", ")} N/m; b = ${a.b!.map((b) => fmt(b)).join(", ")} N·s/m` : "springs not evolved",
      verdict: yn(kMean === null ? null : kMean > 7500 && kMean < 15000),
    },
    {
      experiment: "2", paper: "The fish reaches goal 0 within the 5 s (Fig. 6).",
      measure: reach0 === null ? `not reached in ${fmt(a.trial)} s` : `reached at ${fmt(reach0)} s`,
      verdict: yn(reach0 !== null),
    },
    {
      experiment: "3", paper: "Evolved attachments keep the head steady and swing the tail widely (Figs. 7, 8).",
      measure: a.u ? `head / tail amplitude ${num(ratio)}` : "attachments not evolved",
      verdict: a.u ? yn(ratio === null ? null : ratio < 0.5) : "–",
    },
    {
      experiment: "3", paper: "It turns faster towards goals behind it.",
      measure: `reaches goal 2 (behind) ${a.reachTime[2] === null || a.reachTime[2] === undefined ? "not in the trial" : `at ${fmt(a.reachTime[2])} s`}; fitness on goal 2 ${num(a.perGoal[2])}`,
      verdict: a.u ? yn(a.reachTime[2] !== null && a.reachTime[2] !== undefined) : "–",
    },
  ];
}

export function claimsTable(rows: Claim[]): HTMLTableElement {
  const table = document.createElement("table");
  table.className = "claims";
  table.innerHTML = "<thead><tr><th>exp.</th><th>the paper says</th><th>this genome</th><th>holds?</th></tr></thead>";
  const body = document.createElement("tbody");
  for (const r of rows) {
    const tr = document.createElement("tr");
    for (const [text, cls] of [[r.experiment, ""], [r.paper, ""], [r.measure, ""], [r.verdict, `verdict-${r.verdict === "yes" ? "yes" : r.verdict === "no" ? "no" : "none"}`]] as const) {
      const td = document.createElement("td");
      td.textContent = text;
      if (cls) td.className = cls;
      tr.append(td);
    }
    body.append(tr);
  }
  table.append(body);
  return table;
}
