// Cell 7, Race: up to 4 genomes (from the gallery, the evolution's current best, pasted
// share links, imported run or genome files) swim towards the same goal, one lane each,
// in one scene; each has its colour, label, fitness, reach time and finish place. The
// class race box takes many links, one per line: each is decoded, re-simulated and
// verified by pysim (pysim.api.race), ranked in a table; bad lines are listed with their
// reason and the rest still race. The top 4 can be raced in the scene.
import { problemText } from "../../client";
import type { Cell, CellContext, CellParts, MountedCell, SharedGenome } from "../../notebook/cell";
import { el, namedButton } from "../../notebook/dom";
import { para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene } from "../../notebook/scene";
import type { Description, RaceScore, Trajectory } from "../../protocol";
import "./race.css";
import { RACER_COLOURS, RaceOverlay, css, type Lane } from "./overlay";
import { checkedFile, classLines, fromGenome, fromLink, type BadLine, type Entry } from "./sources";
import { badList, lineupTable, rankingTable } from "./tables";
import { planeToThree } from "../../render/coords";
import { readJsonFile } from "../share/files";
import { loadGallery, type GalleryEntry } from "../share/gallery";
import { cycle, must } from "../../must";
import { t } from "../../i18n/index";
import { goalLabel } from "../results/goals";
import { FieldError } from "../../fields/error";

const MAX_LANES = 4; // pysim.api.race.MAX_SWIMMERS

/** What the race cell exposes (window.fishApp.cells.race). */
export interface RaceApi {
  view: CellScene;
  overlay: RaceOverlay;
  /** the gallery loaded into the select */
  galleryReady: Promise<void>;
  addFromGallery: (i: number) => void;
  readonly entries: Entry[];
  readonly score: RaceScore | null;
  readonly trajectory: Trajectory | null;
  readonly classScore: RaceScore | null;
  readonly classBad: BadLine[];
}

export const raceCell: Cell<RaceApi> = {
  id: "race",
  title: t("race.title"),
  covers: t("race.covers"),
  mount(parts, ctx) {
    parts.prose.append(
      para(t("race.prose1")),
      para(t("race.prose2")),
    );
    return mountWidget(parts, ctx);
  },
};

/** The cell's elements: the scene, the lineup and the finish, the controls, the class race box. */
function raceFrame({ widget, controls }: CellParts): RaceUi {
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

  const gallerySel = document.createElement("select");
  gallerySel.name = "race-gallery";
  gallerySel.append(new Option(t("race.galleryLoading"), ""));
  const addGallery = namedButton(t("race.add"), "race-add-gallery");
  const addBest = namedButton(t("race.addBest"), "race-add-best");
  addBest.disabled = true;
  const linkInput = document.createElement("input");
  linkInput.name = "race-link";
  linkInput.placeholder = t("race.linkPlaceholder");
  linkInput.setAttribute("aria-label", t("race.linkLabel"));
  const addLink = namedButton(t("race.add"), "race-add-link");
  const fileInput = document.createElement("input");
  fileInput.type = "file";
  fileInput.accept = ".json,application/json";
  fileInput.name = "race-import";
  const goalSel = document.createElement("select");
  goalSel.name = "race-goal";
  for (let i = 0; i < 4; i++) goalSel.append(new Option(goalLabel(i), String(i)));
  const start = namedButton(t("race.start"), "race-start");
  const clear = namedButton(t("race.clear"), "race-clear");
  controls.append(
    line(label(t("race.gallery"), gallerySel), addGallery), line(addBest), line(linkInput, addLink),
    line(label(t("race.import"), fileInput)), line(label(t("race.towards"), goalSel)), line(start, clear),
  );
  return {
    widget, message, lineup, view, overlay, finish, results,
    gallerySel, addGallery, addBest, linkInput, addLink, fileInput, goalSel, start, clear, ...classFrame(widget),
  };
}

/** The class race box: links, one per line; rank them; race the top 4. */
function classFrame(widget: HTMLElement): { links: HTMLTextAreaElement; rank: HTMLButtonElement; top: HTMLButtonElement; ranking: HTMLElement } {
  const classBox = el("div", "race-class");
  const heading = el("h3", "race-class-title");
  heading.textContent = t("race.classTitle");
  const links = document.createElement("textarea");
  links.name = "class-links";
  links.rows = 5;
  links.placeholder = t("race.classPlaceholder");
  const rank = namedButton(t("race.rank"), "class-rank");
  const top = namedButton(t("race.top"), "class-top");
  top.disabled = true;
  const ranking = el("div", "race-ranking-box");
  classBox.append(heading, label(t("race.links"), links), line(rank, top), ranking);
  widget.append(classBox);
  return { links, rank, top, ranking };
}

const line = (...xs: (string | HTMLElement)[]): HTMLElement => { const r = el("div", "race-row"); r.append(...xs); return r; };
const label = (text: string, x: HTMLElement): HTMLLabelElement => { const l = document.createElement("label"); l.append(`${text} `, x); return l; };

interface RaceUi {
  widget: HTMLElement; message: HTMLElement; lineup: HTMLElement; view: CellScene; overlay: RaceOverlay;
  finish: HTMLElement; results: HTMLElement;
  gallerySel: HTMLSelectElement; addGallery: HTMLButtonElement; addBest: HTMLButtonElement;
  linkInput: HTMLInputElement; addLink: HTMLButtonElement; fileInput: HTMLInputElement; goalSel: HTMLSelectElement;
  start: HTMLButtonElement; clear: HTMLButtonElement;
  links: HTMLTextAreaElement; rank: HTMLButtonElement; top: HTMLButtonElement; ranking: HTMLElement;
}

/** The race as it stands (the lineup, its last score and trajectory, the class race), and its parts' shared actions. */
class Race {
  entries: Entry[] = [];
  score: RaceScore | null = null;
  trajectory: Trajectory | null = null;
  classScore: RaceScore | null = null;
  classEntries: Entry[] = [];
  classBad: BadLine[] = [];

  constructor(readonly ui: RaceUi, readonly d: Description, readonly ctx: CellContext, private readonly status: HTMLElement) {}

  readonly say = (text: string): void => { this.ui.message.textContent = text; };

  readonly showLineup = (): void => {
    const { ui } = this;
    ui.lineup.replaceChildren(...this.entries.map((e, i) => {
      const li = el("li", "race-entry");
      const sw = el("span", "race-swatch");
      sw.style.background = css(cycle(RACER_COLOURS, i));
      const remove = namedButton("✕", `race-remove-${i}`);
      remove.setAttribute("aria-label", t("race.remove", { label: e.label }));
      remove.addEventListener("click", () => { this.entries.splice(i, 1); this.showLineup(); });
      li.append(`${t("race.lane", { n: i + 1 })} `, sw, ` ${e.label} `, remove);
      return li;
    }));
    ui.widget.dataset["entries"] = String(this.entries.length);
    ui.start.disabled = this.entries.length === 0;
  };

  readonly add = (e: Entry): void => {
    if (this.entries.length >= MAX_LANES) { this.say(t("race.full", { n: MAX_LANES, label: e.label })); return; }
    this.entries.push(e);
    this.say("");
    this.showLineup();
  };

  /** Race the lineup: scored and swum by pysim (pysim.api.race); racers it refuses are left out. */
  readonly race = async (): Promise<void> => {
    const { ui, ctx } = this;
    if (!this.entries.length) { this.say(t("race.empty")); return; }
    const goal = Number(ui.goalSel.value);
    delete ui.widget.dataset["order"];
    ui.finish.textContent = t("race.resimulating");
    let s = await ctx.client.call("race_score", { racers: this.entries.map((e) => e.racer), goal });
    if (s.problems.length) {
      const bad = new Set(s.problems.map((p) => p.index));
      this.say(t("race.leftOut", { list: s.problems.map((p) => `${must(this.entries[p.index], `racer ${p.index}`).label}: ${pysimProblem(p)}`).join("; ") }));
      this.entries = this.entries.filter((_, i) => !bad.has(i));
      this.showLineup();
      if (!this.entries.length) { ui.finish.textContent = ""; return; }
      s = await ctx.client.call("race_score", { racers: this.entries.map((e) => e.racer), goal });
    }
    const traj = await ctx.client.call("race_trajectory", { racers: this.entries.map((e) => e.racer), goal });
    this.score = s;
    this.trajectory = traj;
    this.showRace(s, traj, goal);
  };

  private showRace(s: RaceScore, traj: Trajectory, goal: number): void {
    const { ui, d } = this;
    const lanes: Lane[] = s.racers.map((r) => {
      const place = s.order.indexOf(r.index);
      return { name: must(this.entries[r.index], `racer ${r.index}`).label, reachTime: r.reachTime, place: place < 0 ? null : place + 1 };
    });
    const goals: [number, number][] = lanes.map((_, f) => [traj.goals[f * 2] ?? NaN, traj.goals[f * 2 + 1] ?? NaN]);
    ui.view.setModel({ ...d.model, goals });
    frame(ui.view, d, goal);
    ui.view.setTrajectory(traj);
    ui.overlay.show(traj, lanes);
    ui.results.replaceChildren(lineupTable(this.entries, s, goalLabel(goal)));
    const done = s.order.map((i) => t("race.finished", { name: must(lanes[i], `lane ${i}`).name, s: fmt(must(s.racers[i], `racer ${i}`).reachTime ?? 0) }));
    const out = lanes.filter((l) => l.place === null).map((l) => l.name);
    const order = done.length ? done.join(t("race.listSep")) : t("race.nobody");
    ui.finish.textContent = out.length
      ? t("race.finishOut", { goal: goalLabel(goal), order, out: out.join(t("race.listSep")) })
      : t("race.finish", { goal: goalLabel(goal), order });
    ui.widget.dataset["order"] = s.order.map((i) => must(lanes[i], `lane ${i}`).name).join("|");
    ui.view.player.loop = false;
    ui.view.player.play();
  }

  /** Run a race action: its refusal is said in the message line. */
  readonly run = (f: () => Promise<void>): void => {
    this.status.classList.remove("is-error");
    this.status.textContent = "";
    f().catch((e: unknown) => { this.ui.finish.textContent = ""; this.say(t("race.refused", { problem: problemText(e) })); });
  };
}

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<MountedCell<RaceApi>> {
  const ui = raceFrame(parts);
  const { view, overlay } = ui;
  const d: Description = await ctx.description;
  view.setModel(d.model);
  view.follow = false;
  frame(view, d, 0);
  const r = new Race(ui, d, ctx, parts.status);
  r.showLineup();
  ui.start.addEventListener("click", () => r.run(r.race));
  ui.clear.addEventListener("click", () => { r.entries = []; r.showLineup(); overlay.clear(); ui.results.replaceChildren(); ui.finish.textContent = ""; r.say(""); });
  const gallery = gallerySource(r);
  const offGenome = bestSource(r);
  linkAndFileSources(r);
  classRace(r);
  return {
    api: {
      view, overlay, galleryReady: gallery.ready, addFromGallery: gallery.add,
      get entries() { return r.entries; }, get score() { return r.score; }, get trajectory() { return r.trajectory; },
      get classScore() { return r.classScore; }, get classBad() { return r.classBad; },
    },
    dispose() { offGenome(); overlay.dispose(); view.dispose(); },
  };
}

/** Racers from the gallery (loaded in idle time after ready). */
function gallerySource({ ui, ctx, say, add }: Race): { ready: Promise<void>; add: (i: number) => void } {
  let gallery: GalleryEntry[] = [];
  const ready = ctx.idle().then(() => loadGallery(ctx.genomes)).then(({ entries: list, problems }) => {
    gallery = list;
    ui.gallerySel.replaceChildren(...list.map((g, i) => new Option(g.title, String(i))));
    if (problems.length) say(t("share.galleryProblem", { problem: problems.join("; ") }));
    ui.widget.dataset["gallery"] = String(list.length);
  }).catch((e: unknown) => say(t("share.galleryProblem", { problem: problemText(e) })));
  const addFromGallery = (i: number): void => {
    const g = gallery[i];
    if (!g) { say(t("race.galleryStillLoading")); return; }
    add({ label: g.title, racer: { genome: g.genome.genome, groups: g.genome.groups, params: g.genome.params, fitness: g.genome.fitness } });
  };
  ui.addGallery.addEventListener("click", () => addFromGallery(Number(ui.gallerySel.value)));
  return { ready, add: addFromGallery };
}

/** The evolution's current best as a racer; returns the listener's removal. */
function bestSource({ ui, ctx, add }: Race): () => void {
  let best: SharedGenome | null = null;
  const off = ctx.events.on("genome", (g) => {
    if (!g.label.startsWith("evolution")) return;
    best = g;
    ui.addBest.disabled = false;
    ui.addBest.textContent = t("race.addBestOf", { label: g.label.replace(/^evolution, /, "") });
  });
  ui.addBest.addEventListener("click", () => { if (best) add(fromGenome(best, t("race.bestLabel", { label: best.label.replace(/^evolution, /, "") }))); });
  return off;
}

/** Racers from a pasted share link and from an imported run or genome file. */
function linkAndFileSources({ ui, ctx, d, say, add }: Race): void {
  let linkCount = 0;
  ui.addLink.addEventListener("click", () => {
    try {
      add(fromLink(ui.linkInput.value, d, t("race.linkLabelN", { n: ++linkCount })));
      ui.linkInput.value = "";
    } catch (e) {
      say(t("race.linkRefused", { problem: problemText(e) }));
    }
  });
  ui.fileInput.addEventListener("change", () => {
    const f = ui.fileInput.files?.[0];
    if (!f) return;
    checkedFile(ctx.client, readJsonFile(f), f.name).then(add, (e: unknown) => say(t("race.importRefused", { problem: problemText(e) })));
    ui.fileInput.value = "";
  });
}

/** The class race: every link re-simulated and ranked by pysim; bad lines listed with their reason. */
function classRace(r: Race): void {
  const { ui, ctx, d } = r;
  const { ranking, top } = ui;
  const rankClass = async (): Promise<void> => {
    const { entries: ok, bad } = classLines(ui.links.value, d);
    r.classBad = bad;
    r.classEntries = ok;
    r.classScore = null;
    top.disabled = true;
    ranking.replaceChildren(badList(bad));
    if (!ok.length) { ranking.dataset["ranked"] = "0"; return; }
    const busy = el("p", "race-finish");
    busy.textContent = t("race.classBusy", { count: ok.length });
    ranking.prepend(busy);
    const s = await ctx.client.call("race_score", { racers: ok.map((e) => e.racer), goal: Number(ui.goalSel.value) });
    // pysim refused some (a range only it checks): they join the bad lines
    r.classBad = [...bad, ...s.problems.map((p) => ({ line: must(ok[p.index], `link ${p.index}`).line, text: "", reason: pysimProblem(p) }))].sort((a, b) => a.line - b.line);
    r.classScore = s;
    ranking.replaceChildren(rankingTable(ok.map((e) => e.label), s), badList(r.classBad));
    ranking.dataset["ranked"] = String(s.racers.length);
    top.disabled = s.rank.length === 0;
  };
  ui.rank.addEventListener("click", () => { rankClass().catch((e: unknown) => ranking.replaceChildren(badList([{ line: 0, text: "", reason: problemText(e) }]))); });
  top.addEventListener("click", () => {
    if (!r.classScore) return;
    r.entries = r.classScore.rank.slice(0, MAX_LANES).map((i) => must(r.classEntries[i], `ranked link ${i}`));
    r.showLineup();
    r.run(r.race);
  });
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

/** A racer pysim refused, through the page's one error renderer (its fields; pysim's words). */
function pysimProblem(p: RaceScore["problems"][number]): string {
  return problemText(new FieldError({ field: p.field, allowed: p.allowed, got: p.got }, { message: p.message, pythonType: "FieldError" }));
}
