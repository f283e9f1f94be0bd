// Cell 6, Results: the latest genome (evolution's best, a gallery pick, a link or an
// imported file) replayed towards each of the 4 goals (Fig. 3), its head and tail paths
// (Figs. 4, 6, 8), joint angles over a chosen window (Fig. 5, default 2–3 s), spring
// attachments (Fig. 7), per-goal fitness and the paper's claims beside this genome, and
// its trajectory as CSV (pysim.export, docs/csv.md).
// Until a genome is picked it shows the gallery's best experiment-3 genome ("first
// sight", loaded and simulated in idle time after ready, never before), and a strip of
// the gallery at its top picks another.
import type { Cell, CellContext, CellParts, SharedGenome } from "../notebook/cell";
import { para } from "../notebook/math";
import { fmt } from "../notebook/params";
import { cellScene } from "../notebook/scene";
import type { Description, GenomeAnalysis, Trajectory } from "../protocol";
import { loadGallery, type GalleryEntry } from "../share/gallery";
import "../evolution/events";
import "../evolution/evolution.css";
import { overview } from "../evolution/replay";
import { claimsTable } from "../results/claims";
import { downloadText } from "../share/files";
import { AttachmentsFigure, JointsFigure, PathsFigure } from "../results/figures";

const GOAL_NAMES = ["ahead", "left", "behind", "right"];
const EVOLUTION_EVERY_MS = 8_000;

export const resultsCell: Cell = {
  id: "results",
  title: "Results",
  covers: "Figs. 3–8, SPEC §10",
  mount(parts, ctx) {
    parts.prose.append(
      para("The paper's figures for one genome: the fish swims towards each of the four goals (Fig. 3), its head and tail draw paths (Figs. 4, 6, 8), its joints bend in a wave (Fig. 5), and its springs sit where evolution put them (Fig. 7)."),
      para("Until you pick one, the best fish of experiment 3 in the gallery (the paper's reproduction) swims here. Pick another in the gallery strip below or in cell 8, open a shared link, or run an evolution (cell 5): its best appears here. Every number is re-simulated by pysim; the table compares them with what the paper reports."),
    );
    return mountWidget(parts, ctx);
  },
};

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<{ api: unknown; dispose(): void }> {
  const { widget, controls, status } = parts;
  const source = document.createElement("p");
  source.className = "res-source";
  source.textContent = "No genome yet: the gallery's best fish comes once the page is ready; or pick one in the gallery (cell 8) or run an evolution (cell 5).";
  const strip = document.createElement("div");
  strip.className = "res-gallery";
  strip.id = "results-gallery";
  strip.setAttribute("role", "group");
  strip.setAttribute("aria-label", "gallery of evolved genomes");
  strip.textContent = "Gallery: loading once the page is ready…";
  const { view } = cellScene(widget);
  const grid = document.createElement("div");
  grid.className = "res-grid";
  const fitness = document.createElement("div");
  const claimsBox = document.createElement("div");
  widget.prepend(strip, source);
  widget.append(grid, fitness, claimsBox);
  const d: Description = await ctx.description;
  view.setModel(d.model);
  view.follow = false;
  overview(view, d);
  const boxes = [0, 1, 2].map(() => { const b = document.createElement("div"); grid.append(b); return b; });
  const paths = new PathsFigure(boxes[0]!, ctx.plots);
  const joints = new JointsFigure(boxes[1]!, ctx.plots, d.model.bodies.length - 1);
  const springs = new AttachmentsFigure(boxes[2]!, ctx.plots, d.model);

  // controls: which goal the paths and joints show, and the joint window
  const goalSel = document.createElement("select");
  goalSel.name = "goal";
  GOAL_NAMES.forEach((g, i) => goalSel.append(new Option(`goal ${i} (${g})`, String(i))));
  const t0 = numberInput("t0", 2), t1 = numberInput("t1", 3);
  const win = document.createElement("div");
  win.className = "res-window";
  const refused = document.createElement("div");
  refused.className = "refused";
  refused.setAttribute("role", "alert");
  win.append(label("paths and joints towards", goalSel), label("joint window from", t0), label("to (s)", t1));
  const csvButton = document.createElement("button");
  csvButton.type = "button";
  csvButton.name = "trajectory-csv";
  csvButton.textContent = "Trajectory CSV";
  csvButton.title = "the shown genome re-simulated towards the 4 goals, one row per goal and 1/60 s (docs/csv.md)";
  csvButton.disabled = true;
  controls.append(win, csvButton, refused);

  let trajectory: Trajectory | null = null;
  let analysis: GenomeAnalysis | null = null;
  let window: [number, number] = [2, 3];
  const trial = (): number => (trajectory ? (trajectory.frames - 1) * trajectory.dt : d.model.steps * d.model.dt);
  const redraw = (): void => {
    if (!trajectory) return;
    const f = Number(goalSel.value);
    paths.show(trajectory, f);
    joints.show(trajectory, f, window[0], window[1]);
  };
  const takeWindow = (): void => {
    const a = Number(t0.value), b = Number(t1.value), T = trial();
    if (!(Number.isFinite(a) && Number.isFinite(b) && a >= 0 && b <= T && b - a >= 0.1)) {
      refused.textContent = `Joint window "${t0.value}"–"${t1.value}" s refused; allowed: 0 ≤ from < to ≤ ${fmt(T)} s (the trial), at least 0.1 s long. Kept ${window[0]}–${window[1]} s.`;
      t0.value = String(window[0]);
      t1.value = String(window[1]);
      return;
    }
    refused.textContent = "";
    window = [a, b];
    redraw();
  };
  goalSel.addEventListener("change", redraw);
  t0.addEventListener("change", takeWindow);
  t1.addEventListener("change", takeWindow);

  // ---------------------------------------------------------------- a genome arrives
  // firstSight: the gallery's exp-3 genome shown until another comes (not published to
  // the notebook: the brain and the share link keep to what the user picked)
  interface Item { g: SharedGenome; firstSight: boolean; simulate: (() => Promise<Trajectory>) | undefined }
  let next: Item | null = null;
  let busy = false;
  let shown: SharedGenome | null = null;
  // While an evolution runs its best changes often; re-simulating each would slow the
  // run down (one worker), so its genomes are taken at most every EVOLUTION_EVERY_MS.
  let lastEvolution = -Infinity;
  const drain = async (): Promise<void> => {
    busy = true;
    while (next) {
      const wait = next.g.label.startsWith("evolution") ? lastEvolution + EVOLUTION_EVERY_MS - performance.now() : 0;
      if (wait > 0) await new Promise((r) => setTimeout(r, wait));
      const item = next;
      if (!item) break;
      next = null;
      const g = item.g;
      if (g.label.startsWith("evolution")) lastEvolution = performance.now();
      try {
        const params = g.params ?? {};
        const t = item.simulate ? await item.simulate() : await ctx.client.call("simulate", { source: { kind: "genome", genome: g.genome, groups: g.groups, goals: [0, 1, 2, 3] }, params });
        const a = await ctx.client.call("genome_analyse", { genome: g.genome, groups: g.groups, params, fitness: g.fitness });
        if (next) continue; // a newer genome came meanwhile
        trajectory = t;
        analysis = a;
        shown = g;
        source.textContent = item.firstSight
          ? `Gallery: experiment 3, the best of the paper's reproduction (${g.groups.join(" + ")}, fitness ${fmt(a.fitness)}). Pick another genome (the strip above, cell 8, a link or an evolution) to replace it.`
          : `Showing: ${g.label} (${g.groups.join(" + ")}, fitness ${fmt(a.fitness)}).`;
        if (item.firstSight) source.dataset["firstSight"] = "true";
        else delete source.dataset["firstSight"];
        view.setTrajectory(t);
        view.player.loop = true;
        view.player.play();
        redraw();
        springs.show(t);
        fitness.replaceChildren(fitnessTable(a));
        claimsBox.replaceChildren(claimsTable(a.claims), claimsNote());
        widget.dataset["shown"] = g.label;
        csvButton.disabled = false;
      } catch (e) {
        ctx.report(e);
      }
    }
    busy = false;
  };
  const take = (g: SharedGenome, firstSight = false, simulate?: () => Promise<Trajectory>): void => {
    next = { g, firstSight, simulate };
    status.classList.remove("is-error");
    status.textContent = "";
    if (!busy) void drain();
  };
  // the trajectory as CSV, made by pysim.export (the same columns as `python -m pysim export`)
  csvButton.addEventListener("click", () => {
    const g = shown;
    if (!g) return;
    ctx.client.call("export_trajectory", { genome: g.genome, groups: g.groups, params: g.params ?? {}, source: g.label })
      .then((out) => {
        downloadText(out.filename, out.text, "text/csv");
        status.classList.remove("is-error");
        status.textContent = `Trajectory CSV downloaded: ${out.rows} rows (4 goals), columns ${out.columns.join(", ")} (docs/csv.md).`;
      }, (e: unknown) => {
        status.classList.add("is-error");
        status.textContent = `Trajectory export failed: ${(e as Error).message}`;
      });
  });
  ctx.events.on("genome", (g) => take(g));
  const last = ctx.events.last("genome");
  if (last) take(last);

  // ---------------------------------------------------------------- first sight
  // In idle time after ready (ctx.idle): the gallery (shared with cell 8, loaded once)
  // and the best experiment-3 genome, unless a genome came meanwhile.
  const firstSight = ctx.idle().then(() => loadGallery(ctx.client)).then(({ entries }) => {
    fillStrip(strip, entries, (e) => ctx.events.emit("genome", galleryGenome(e)));
    const best = entries.filter((e) => e.experiment === 3)
      .reduce<GalleryEntry | null>((b, e) => (b === null || (e.genome.fitness ?? 0) > (b.genome.fitness ?? 0) ? e : b), null);
    if (best && !shown && !next && !busy && !ctx.events.last("genome")) take(galleryGenome(best), true, () => best.simulate());
  }).catch((e: unknown) => ctx.report(e));

  return {
    api: {
      view, paths, joints, springs,
      get trajectory() { return trajectory; }, get analysis() { return analysis; }, get shown() { return shown; },
      firstSight,
    },
    dispose() { view.dispose(); paths.plot.dispose(); joints.plot.dispose(); springs.plot.dispose(); },
  };
}

/** A gallery entry as the notebook shares genomes (the same label as cell 8's pick). */
function galleryGenome(e: GalleryEntry): SharedGenome {
  const s = e.genome;
  return { genome: s.genome, groups: s.groups, fitness: s.fitness, perGoal: s.perGoal, params: s.params, label: `gallery: ${e.title}` };
}

/** The gallery strip at the top of the cell: one button per entry; a click picks it. */
function fillStrip(strip: HTMLElement, entries: GalleryEntry[], pick: (e: GalleryEntry) => void): void {
  strip.replaceChildren("Gallery:");
  for (const e of entries) {
    const b = document.createElement("button");
    b.type = "button";
    b.name = `results-gallery-${e.file.replace(/\.json$/, "")}`;
    b.textContent = e.title;
    b.title = `${e.genome.groups.join(" + ")}; fitness ${e.genome.fitness === null ? "–" : fmt(e.genome.fitness)}`;
    b.addEventListener("click", () => pick(e));
    strip.append(b);
  }
  const more = document.createElement("a");
  more.href = "#cell-share";
  more.textContent = "more in cell 8";
  strip.append(entries.length ? more : "the gallery is empty (see cell 8)");
}

function fitnessTable(a: GenomeAnalysis): HTMLTableElement {
  const t = document.createElement("table");
  t.className = "values";
  t.innerHTML = "<thead><tr><th>goal</th><th>fitness (eq. 10)</th><th>reached at</th></tr></thead>";
  const body = document.createElement("tbody");
  a.perGoal.forEach((f, i) => {
    const tr = document.createElement("tr");
    const r = a.reachTime[i];
    tr.innerHTML = `<td>${i} (${GOAL_NAMES[i] ?? ""})</td><td>${fmt(f)}</td><td>${r === null || r === undefined ? "not in the trial" : `${fmt(r)} s`}</td>`;
    body.append(tr);
  });
  const tr = document.createElement("tr");
  tr.innerHTML = `<td><strong>product</strong></td><td><strong>${fmt(a.fitness)}</strong></td><td></td>`;
  body.append(tr);
  t.append(body);
  return t;
}

function claimsNote(): HTMLParagraphElement {
  const p = document.createElement("p");
  p.className = "claims-note";
  p.textContent = "Each test and the reason for its threshold come from pysim (hover a row). A claim of another experiment than this genome's only indicates. The claims about several runs (comparisons between experiments, spread between runs) are judged over the reproduction's runs in docs/results.md, with the same definitions.";
  return p;
}

function numberInput(name: string, v: number): HTMLInputElement {
  const i = document.createElement("input");
  i.type = "text";
  i.inputMode = "decimal";
  i.name = name;
  i.value = String(v);
  return i;
}

function label(text: string, el: HTMLElement): HTMLLabelElement {
  const l = document.createElement("label");
  l.append(`${text} `, el);
  return l;
}
