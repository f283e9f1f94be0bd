// The race's tables: the lineup of the scene (colour, racer, fitness, reach time, place)
// and the class race's ranking (rank, line, fitness, reach time, verified), with the
// lines that could not race and why.
import { fmt } from "../../notebook/params";
import type { RaceScore } from "../../protocol";
import { RACER_COLOURS, css, ordinal } from "./overlay";
import type { BadLine, Entry } from "./sources";
import { must, cycle } from "../../must";
import { t } from "../../i18n/index";

type Scored = RaceScore["racers"][number];

const seconds = (x: number | null): string => (x === null ? t("race.table.notInTrial") : t("results.seconds", { s: fmt(x) }));
const verified = (s: Scored): string =>
  s.verified === null ? t("race.table.nothingClaimed") : s.verified ? t("race.table.yes") : t("race.table.no", { claimed: fmt(s.claimed ?? 0) });

function table(cls: string, head: string[]): { t: HTMLTableElement; body: HTMLTableSectionElement } {
  const tab = document.createElement("table");
  tab.className = `values ${cls}`;
  const tr = tab.createTHead().insertRow();
  for (const h of head) { const th = document.createElement("th"); th.textContent = h; tr.append(th); }
  return { t: tab, body: tab.createTBody() };
}

function row(body: HTMLTableSectionElement, cells: (string | Node)[]): HTMLTableRowElement {
  const tr = body.insertRow();
  for (const c of cells) tr.insertCell().append(c);
  return tr;
}

function swatch(i: number): HTMLElement {
  const s = document.createElement("span");
  s.className = "race-swatch";
  s.style.background = css(cycle(RACER_COLOURS, i));
  return s;
}

/** The scene's racers, in lane order, with their finish place (— : did not finish). */
export function lineupTable(entries: Entry[], score: RaceScore, goalName: string): HTMLTableElement {
  const { t: tab, body } = table("race-lineup", [t("race.table.lane"), t("race.table.racer"), t("race.table.fitness"), t("race.table.reached", { goal: goalName }), t("race.table.place"), t("race.table.verified")]);
  score.racers.forEach((s) => {
    const place = score.order.indexOf(s.index);
    const tr = row(body, [swatch(s.index), must(entries[s.index], `racer ${s.index}`).label, fmt(s.fitness), seconds(s.reachTime),
      place < 0 ? t("race.table.dnf") : ordinal(place + 1), verified(s)]);
    tr.dataset["place"] = place < 0 ? "" : String(place + 1);
  });
  return tab;
}

/** The class race: racers ranked by fitness; `lines[k]` names racer k. */
export function rankingTable(lines: string[], score: RaceScore): HTMLTableElement {
  const { t: tab, body } = table("race-ranking", [t("race.table.rank"), t("race.table.line"), t("race.table.fitness"), t("race.table.reachTime"), t("race.table.verified")]);
  const byIndex = new Map(score.racers.map((s) => [s.index, s]));
  score.rank.forEach((i, r) => {
    const s = must(byIndex.get(i), `racer ${i}'s score`);
    const tr = row(body, [String(r + 1), lines[i] ?? t("race.table.racerN", { n: i + 1 }), fmt(s.fitness), seconds(s.reachTime), verified(s)]);
    tr.dataset["verified"] = String(s.verified);
  });
  return tab;
}

/** The lines that did not race, each with its reason. */
export function badList(bad: BadLine[]): HTMLElement {
  const box = document.createElement("div");
  box.className = "race-bad";
  box.setAttribute("role", "alert");
  if (!bad.length) return box;
  const p = document.createElement("p");
  p.textContent = t("race.badLines", { count: bad.length });
  const ul = document.createElement("ul");
  for (const b of bad) {
    const li = document.createElement("li");
    li.dataset["line"] = String(b.line);
    li.textContent = t("race.badLine", { n: b.line, reason: b.reason });
    li.title = b.text;
    ul.append(li);
  }
  box.append(p, ul);
  return box;
}
