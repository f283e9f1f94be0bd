// The race's tables: the lineup of the scene (colour, racer, fitness, reach time, place)
// and the class race's ranking (rank, line, fitness, reach time, verified), with the
// lines that could not race and why.
import { fmt } from "../../notebook/params";
import type { RaceScore } from "../../protocol";
import { RACER_COLOURS, css, ordinal } from "./overlay";
import type { BadLine, Entry } from "./sources";
import { must, cycle } from "../../must";

type Scored = RaceScore["racers"][number];

const seconds = (t: number | null): string => (t === null ? "not in the trial" : `${fmt(t)} s`);
const verified = (s: Scored): string =>
  s.verified === null ? "nothing claimed" : s.verified ? "yes" : `no (claimed ${fmt(s.claimed ?? 0)})`;

function table(cls: string, head: string[]): { t: HTMLTableElement; body: HTMLTableSectionElement } {
  const t = document.createElement("table");
  t.className = `values ${cls}`;
  const tr = t.createTHead().insertRow();
  for (const h of head) { const th = document.createElement("th"); th.textContent = h; tr.append(th); }
  return { t, body: t.createTBody() };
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
  const { t, body } = table("race-lineup", ["lane", "racer", "fitness (4 goals)", `reached ${goalName}`, "place", "verified"]);
  score.racers.forEach((s) => {
    const place = score.order.indexOf(s.index);
    const tr = row(body, [swatch(s.index), must(entries[s.index], `racer ${s.index}`).label, fmt(s.fitness), seconds(s.reachTime),
      place < 0 ? "did not finish" : ordinal(place + 1), verified(s)]);
    tr.dataset["place"] = place < 0 ? "" : String(place + 1);
  });
  return t;
}

/** The class race: racers ranked by fitness; `lines[k]` names racer k. */
export function rankingTable(lines: string[], score: RaceScore): HTMLTableElement {
  const { t, body } = table("race-ranking", ["rank", "line", "fitness (4 goals)", "reach time", "verified"]);
  const byIndex = new Map(score.racers.map((s) => [s.index, s]));
  score.rank.forEach((i, r) => {
    const s = must(byIndex.get(i), `racer ${i}'s score`);
    const tr = row(body, [String(r + 1), lines[i] ?? `racer ${i + 1}`, fmt(s.fitness), seconds(s.reachTime), verified(s)]);
    tr.dataset["verified"] = String(s.verified);
  });
  return t;
}

/** The lines that did not race, each with its reason. */
export function badList(bad: BadLine[]): HTMLElement {
  const box = document.createElement("div");
  box.className = "race-bad";
  box.setAttribute("role", "alert");
  if (!bad.length) return box;
  const p = document.createElement("p");
  p.textContent = `${bad.length} line${bad.length > 1 ? "s" : ""} could not race (the others did):`;
  const ul = document.createElement("ul");
  for (const b of bad) {
    const li = document.createElement("li");
    li.dataset["line"] = String(b.line);
    li.textContent = `line ${b.line}: ${b.reason}`;
    li.title = b.text;
    ul.append(li);
  }
  box.append(p, ul);
  return box;
}
