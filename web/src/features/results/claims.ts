// The paper's claims (SPEC §10) beside what this genome shows. Every claim, its measure,
// threshold and reason come from pysim (pysim.claims via genome.analyse), the same
// definitions docs/results.md reads; this module only draws them. A claim of another
// experiment than the genome's says so, and its verdict is marked indicative.
import type { ClaimVerdict, GenomeAnalysis } from "../../protocol";
import { t } from "../../i18n/index";
import { claimText } from "./claimtext";

export type Verdict = "yes" | "no" | "–";

export const verdictWord = (c: ClaimVerdict): Verdict => (c.verdict === null ? "–" : c.verdict ? "yes" : "no");

/** The claims table; `analysis` (the genome's) gives another language the evidence's numbers. */
export function claimsTable(rows: ClaimVerdict[], analysis: GenomeAnalysis | null = null): HTMLTableElement {
  const table = document.createElement("table");
  table.className = "claims";
  const head = table.createTHead().insertRow();
  for (const h of [t("results.claims.exp"), t("results.claims.paper"), t("results.claims.genome"), t("results.claims.holds")]) {
    const th = document.createElement("th");
    th.textContent = h;
    head.append(th);
  }
  const body = document.createElement("tbody");
  for (const c of rows) {
    const tr = document.createElement("tr");
    tr.dataset["claim"] = c.key;
    const word = verdictWord(c);
    const text = claimText(c, analysis);
    const paper = c.indicative ? t("results.claims.ofExperiment", { paper: text.paper, n: c.experiment }) : text.paper;
    const shownWord = word === "yes" ? t("results.claims.yes") : word === "no" ? t("results.claims.no") : word;
    const verdict = c.indicative && word !== "–" ? t("results.claims.indicative", { verdict: shownWord }) : shownWord;
    const cells: [string, string, string][] = [
      [String(c.experiment), "", ""],
      [paper, "", ""],
      [t("results.claims.evidence", { evidence: text.evidence, test: text.test }), "", t("results.claims.why", { measure: text.measure, reason: text.reason })],
      [verdict, `verdict-${word === "yes" ? "yes" : word === "no" ? "no" : "none"}${c.indicative ? " indicative" : ""}`, ""],
    ];
    for (const [text, cls, title] of cells) {
      const td = document.createElement("td");
      td.textContent = text;
      if (cls) td.className = cls;
      if (title) td.title = title;
      tr.append(td);
    }
    body.append(tr);
  }
  table.append(body);
  return table;
}
