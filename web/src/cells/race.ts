// Cell 7, Race: up to 4 genomes (from the gallery, the evolution's current best, pasted
// share links, imported run or genome files) swim towards the same goal, one lane each,
// in one scene; each has its colour, label, fitness, reach time and finish place. The
// class race box takes many links, one per line: each is decoded, re-simulated and
// verified by pysim (pysim.api.race), ranked in a table; bad lines are listed with their
// reason and the rest still race. The top 4 can be raced in the scene.
import { problemText } from "../client";
import type { Cell, CellContext, CellParts, SharedGenome } from "../notebook/cell";
import { el, namedButton } from "../notebook/dom";
import { para } from "../notebook/math";
import { fmt } from "../notebook/params";
import { cellScene } from "../notebook/scene";
import type { Description, RaceScore, Trajectory } from "../protocol";
import "../evolution/events";
import "../race/race.css";
import { RACER_COLOURS, RaceOverlay, css, type Lane } from "../race/overlay";
import { checkedFile, classLines, fromGenome, fromLink, type BadLine, type Entry } from "../race/sources";
import { badList, lineupTable, rankingTable } from "../race/tables";
import { planeToThree } from "../render/coords";
import { readJsonFile } from "../share/files";
import { loadGallery, type GalleryEntry } from "../share/gallery";

const MAX_LANES = 4; // pysim.api.race.MAX_SWIMMERS
const GOAL_NAMES = ["goal 0 (ahead)", "goal 1 (left)", "goal 2 (behind)", "goal 3 (right)"];

export const raceCell: Cell = {
  id: "race",
  title: "Race",
  covers: "several genomes, one goal",
  mount(parts, ctx) {
    parts.prose.append(
      para("Up to four fish swim towards the same goal, each in its own lane: the same trial as alone, moved sideways (the water is the same everywhere). Each fish, its path, its label and its goal ring share a colour; a fish's place appears when it reaches its goal."),
      para("Fitness is the product over the four goals (eq. 10), re-simulated here; a link or file that claims a fitness is verified against it. For a class: paste everyone's share links below, one per line, and rank them."),
    );
    return mountWidget(parts, ctx);
  },
};

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<{ api: unknown; dispose(): void }> {
  const { widget, controls, status } = parts;
  const message = el("div", "race-message");
  message.setAttribute("role", "alert");
  const lineup = el("ul", "race-entries");
  const { view, el: sceneEl } = cellScene(widget);
  const overlay = new RaceOverlay(view, sceneEl);
  const finish = el("p", "race-finish");
  finish.setAttribute("role", "status");
  const results = el("div", "race-results");
  widget.prepend(message, lineup);
  widget.append(finish, results);

  // ---------------------------------------------------------------- controls
  const gallerySel = document.createElement("select");
  gallerySel.name = "race-gallery";
  gallerySel.append(new Option("loading the gallery…", ""));
  const addGallery = namedButton("Add", "race-add-gallery");
  const addBest = namedButton("Add the evolution's best", "race-add-best");
  addBest.disabled = true;
  const linkInput = document.createElement("input");
  linkInput.name = "race-link";
  linkInput.placeholder = "paste a share link";
  linkInput.setAttribute("aria-label", "a share link to add to the race");
  const addLink = namedButton("Add", "race-add-link");
  const fileInput = document.createElement("input");
  fileInput.type = "file";
  fileInput.accept = ".json,application/json";
  fileInput.name = "race-import";
  const goalSel = document.createElement("select");
  goalSel.name = "race-goal";
  GOAL_NAMES.forEach((g, i) => goalSel.append(new Option(g, String(i))));
  const start = namedButton("Race", "race-start");
  const clear = namedButton("Clear", "race-clear");
  const line = (...xs: (string | HTMLElement)[]): HTMLElement => { const r = el("div", "race-row"); r.append(...xs); return r; };
  const label = (text: string, x: HTMLElement): HTMLLabelElement => { const l = document.createElement("label"); l.append(`${text} `, x); return l; };
  controls.append(
    line(label("gallery", gallerySel), addGallery), line(addBest), line(linkInput, addLink),
    line(label("import a run or genome file", fileInput)), line(label("towards", goalSel)), line(start, clear),
  );

  // the class race box
  const classBox = el("div", "race-class");
  const heading = el("h3", "race-class-title");
  heading.textContent = "Class race";
  const links = document.createElement("textarea");
  links.name = "class-links";
  links.rows = 5;
  links.placeholder = "one share link per line (Copy link in “Share and save”)";
  const rank = namedButton("Rank the class", "class-rank");
  const top = namedButton("Race the top 4", "class-top");
  top.disabled = true;
  const ranking = el("div", "race-ranking-box");
  classBox.append(heading, label("links", links), line(rank, top), ranking);
  widget.append(classBox);

  const d: Description = await ctx.description;
  view.setModel(d.model);
  view.follow = false;
  frame(view, d, 0);

  // ---------------------------------------------------------------- the lineup
  let entries: Entry[] = [];
  let score: RaceScore | null = null;
  let trajectory: Trajectory | null = null;
  const say = (text: string): void => { message.textContent = text; };
  const showLineup = (): void => {
    lineup.replaceChildren(...entries.map((e, i) => {
      const li = el("li", "race-entry");
      const sw = el("span", "race-swatch");
      sw.style.background = css(RACER_COLOURS[i % RACER_COLOURS.length]!);
      const remove = namedButton("✕", `race-remove-${i}`);
      remove.setAttribute("aria-label", `remove ${e.label}`);
      remove.addEventListener("click", () => { entries.splice(i, 1); showLineup(); });
      li.append(`lane ${i + 1} `, sw, ` ${e.label} `, remove);
      return li;
    }));
    widget.dataset["entries"] = String(entries.length);
    start.disabled = entries.length === 0;
  };
  const add = (e: Entry): void => {
    if (entries.length >= MAX_LANES) { say(`The race has ${MAX_LANES} lanes: remove a fish first (✕) to add ${e.label}.`); return; }
    entries.push(e);
    say("");
    showLineup();
  };
  showLineup();

  // ---------------------------------------------------------------- racing
  const race = async (): Promise<void> => {
    if (!entries.length) { say("Add a fish first."); return; }
    const goal = Number(goalSel.value);
    delete widget.dataset["order"];
    finish.textContent = "Re-simulating the racers…";
    let s = await ctx.client.call("race_score", { racers: entries.map((e) => e.racer), goal });
    if (s.problems.length) {
      const bad = new Set(s.problems.map((p) => p.index));
      say(`Left out: ${s.problems.map((p) => `${entries[p.index]!.label}: ${p.message}`).join("; ")}`);
      entries = entries.filter((_, i) => !bad.has(i));
      showLineup();
      if (!entries.length) { finish.textContent = ""; return; }
      s = await ctx.client.call("race_score", { racers: entries.map((e) => e.racer), goal });
    }
    const t = await ctx.client.call("race_trajectory", { racers: entries.map((e) => e.racer), goal });
    score = s;
    trajectory = t;
    const lanes: Lane[] = s.racers.map((r) => {
      const place = s.order.indexOf(r.index);
      return { name: entries[r.index]!.label, reachTime: r.reachTime, place: place < 0 ? null : place + 1 };
    });
    const goals: [number, number][] = lanes.map((_, f) => [t.goals[f * 2]!, t.goals[f * 2 + 1]!]);
    view.setModel({ ...d.model, goals });
    frame(view, d, goal);
    view.setTrajectory(t);
    overlay.show(t, lanes);
    results.replaceChildren(lineupTable(entries, s, GOAL_NAMES[goal]!));
    const done = s.order.map((i) => `${lanes[i]!.name} (${fmt(s.racers[i]!.reachTime ?? 0)} s)`);
    const out = lanes.filter((l) => l.place === null).map((l) => l.name);
    finish.textContent = `Finish order towards ${GOAL_NAMES[goal]}: ${done.length ? done.join(", ") : "nobody reaches it in the trial"}`
      + `${out.length ? `; not in the trial: ${out.join(", ")}` : ""}.`;
    widget.dataset["order"] = s.order.map((i) => lanes[i]!.name).join("|");
    view.player.loop = false;
    view.player.play();
  };
  const run = (f: () => Promise<void>): void => {
    status.classList.remove("is-error");
    status.textContent = "";
    f().catch((e: unknown) => { finish.textContent = ""; say(`Race refused: ${problemText(e)}`); });
  };
  start.addEventListener("click", () => run(race));
  clear.addEventListener("click", () => { entries = []; showLineup(); overlay.clear(); results.replaceChildren(); finish.textContent = ""; say(""); });

  // ---------------------------------------------------------------- sources
  let gallery: GalleryEntry[] = [];
  const galleryReady = ctx.idle().then(() => loadGallery(ctx.client)).then(({ entries: list, problems }) => {
    gallery = list;
    gallerySel.replaceChildren(...list.map((g, i) => new Option(g.title, String(i))));
    if (problems.length) say(`Gallery: ${problems.join("; ")}`);
    widget.dataset["gallery"] = String(list.length);
  }).catch((e: unknown) => say(`Gallery: ${problemText(e)}`));
  const addFromGallery = (i: number): void => {
    const g = gallery[i];
    if (!g) { say("The gallery is still loading."); return; }
    add({ label: g.title, racer: { genome: g.genome.genome, groups: g.genome.groups, params: g.genome.params, fitness: g.genome.fitness } });
  };
  addGallery.addEventListener("click", () => addFromGallery(Number(gallerySel.value)));

  let best: SharedGenome | null = null;
  const offGenome = ctx.events.on("genome", (g) => {
    if (!g.label.startsWith("evolution")) return;
    best = g;
    addBest.disabled = false;
    addBest.textContent = `Add the evolution's best (${g.label.replace(/^evolution, /, "")})`;
  });
  addBest.addEventListener("click", () => { if (best) add(fromGenome(best, `best, ${best.label.replace(/^evolution, /, "")}`)); });

  let linkCount = 0;
  addLink.addEventListener("click", () => {
    try {
      add(fromLink(linkInput.value, d, `link ${++linkCount}`));
      linkInput.value = "";
    } catch (e) {
      say(`This link cannot race: ${(e as Error).message}`);
    }
  });
  fileInput.addEventListener("change", () => {
    const f = fileInput.files?.[0];
    if (!f) return;
    checkedFile(ctx.client, readJsonFile(f), f.name).then(add, (e: unknown) => say(`Import refused: ${problemText(e)}. The race is unchanged.`));
    fileInput.value = "";
  });

  // ---------------------------------------------------------------- the class race
  let classScore: RaceScore | null = null;
  let classEntries: Entry[] = [];
  let classBad: BadLine[] = [];
  const rankClass = async (): Promise<void> => {
    const { entries: ok, bad } = classLines(links.value, d);
    classBad = bad;
    classEntries = ok;
    classScore = null;
    top.disabled = true;
    ranking.replaceChildren(badList(bad));
    if (!ok.length) { ranking.dataset["ranked"] = "0"; return; }
    const busy = el("p", "race-finish");
    busy.textContent = `Re-simulating ${ok.length} link${ok.length > 1 ? "s" : ""} towards the 4 goals…`;
    ranking.prepend(busy);
    const s = await ctx.client.call("race_score", { racers: ok.map((e) => e.racer), goal: Number(goalSel.value) });
    // pysim refused some (a range only it checks): they join the bad lines
    classBad = [...bad, ...s.problems.map((p) => ({ line: ok[p.index]!.line, text: "", reason: p.message }))].sort((a, b) => a.line - b.line);
    classScore = s;
    ranking.replaceChildren(rankingTable(ok.map((e) => e.label), s), badList(classBad));
    ranking.dataset["ranked"] = String(s.racers.length);
    top.disabled = s.rank.length === 0;
  };
  rank.addEventListener("click", () => { rankClass().catch((e: unknown) => ranking.replaceChildren(badList([{ line: 0, text: "", reason: problemText(e) }]))); });
  top.addEventListener("click", () => {
    if (!classScore) return;
    entries = classScore.rank.slice(0, MAX_LANES).map((i) => classEntries[i]!);
    showLineup();
    run(race);
  });

  return {
    api: {
      view, overlay, galleryReady, addFromGallery,
      get entries() { return entries; }, get score() { return score; }, get trajectory() { return trajectory; },
      get classScore() { return classScore; }, get classBad() { return classBad; },
    },
    dispose() { offGenome(); overlay.dispose(); view.dispose(); },
  };
}

/** The camera beside the course (on the right of the start-goal line, above it): the
 *  race runs from left to right across the screen, the lanes one above the other. */
function frame(view: CellScene, d: Description, goal: number): void {
  const [gx, gy] = d.model.goals[goal] ?? [10, 0];
  const len = Math.hypot(gx, gy) || 1;
  const [ux, uy] = [gx / len, gy / len]; // along the course
  const [nx, ny] = [-uy, ux]; // to its left
  const [mx, my] = [gx / 2, gy / 2];
  const back = len * 0.45, up = len * 0.95; // m: steep enough that the lanes stay apart
  view.controls.target.copy(planeToThree(mx, my, 0));
  view.camera.position.copy(planeToThree(mx - nx * back, my - ny * back, -up));
  view.controls.update();
  view.requestRender();
}

type CellScene = ReturnType<typeof cellScene>["view"];
