// The paper's claims (SPEC §10) beside what this genome shows. Every claim, its measure,
// threshold and reason come from pysim (pysim.claims via genome.analyse), the same
// definitions docs/results.md reads; this module only draws them. A claim of another
// experiment than the genome's says so, and its verdict is marked indicative.
import type { ClaimVerdict } from "../../protocol";

export type Verdict = "yes" | "no" | "–";

export const verdictWord = (c: ClaimVerdict): Verdict => (c.verdict === null ? "–" : c.verdict ? "yes" : "no");

export function claimsTable(rows: ClaimVerdict[]): HTMLTableElement {
  const table = document.createElement("table");
  table.className = "claims";
  table.innerHTML = "<thead><tr><th>exp.</th><th>the paper says</th><th>this genome (test)</th><th>holds?</th></tr></thead>";
  const body = document.createElement("tbody");
  for (const c of rows) {
    const tr = document.createElement("tr");
    tr.dataset["claim"] = c.key;
    const word = verdictWord(c);
    const paper = c.indicative ? `${c.paper} (claim of experiment ${c.experiment})` : c.paper;
    const verdict = c.indicative && word !== "–" ? `${word} (indicative)` : word;
    const cells: [string, string, string][] = [
      [String(c.experiment), "", ""],
      [paper, "", ""],
      [`${c.evidence} (test: ${c.test})`, "", `${c.measure}. Why this test: ${c.reason}.`],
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
