// Cell 7, Share and save: "Copy link" (the URL carries the configuration, seed and best
// genome; share/link.ts), opening such a link (restores the configuration, re-simulates
// the genome and says whether its fitness matches the stored one), export and import of
// run and genome files (validated by pysim.files), and a gallery of pre-evolved genomes
// that plays at once. Bad links and files show pysim's or the decoder's message; what the
// page had stays.
import { problemText } from "../../client";
import type { Cell, CellContext, CellParts, MountedCell, SharedGenome } from "../../notebook/cell";
import { para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene } from "../../notebook/scene";
import type { Description, Trajectory } from "../../protocol";
import type { FishView } from "../../render/view";
import "../evolution/evolution.css";
import { overview } from "../evolution/replay";
import { download, exportRunFile, readJsonFile } from "./files";
import { galleryLabel, loadGallery, simulateAll, type GalleryEntry } from "./gallery";
import { groupsText } from "../results/goals";
import { decodeLink, encodeLink, sharedBest } from "./link";
import { el, namedButton } from "../../notebook/dom";
import { LOCK_GROUPS, SCHEMA, lockGroupText, lockableNames, type LockGroup } from "../../url/state";
import { lang, t } from "../../i18n/index";
import { DEFAULT_LANGUAGE } from "../../i18n/languages";

/** What the share cell exposes (window.fishApp.cells.share). */
export interface ShareApi {
  view: FishView;
  readonly gallery: GalleryEntry[];
  /** the gallery loaded, shown and simulated */
  galleryReady: Promise<void>;
}

export const shareCell: Cell<ShareApi> = {
  id: "share",
  title: t("share.title"),
  covers: t("share.covers"),
  // A shared link (?run=) is opened by this cell, wherever it is on the page.
  eager: (url) => Boolean(url.get("run")),
  mount(parts, ctx) {
    parts.prose.append(
      para(t("share.prose1")),
      para(t("share.prose2")),
    );
    return mountWidget(parts, ctx);
  },
};

/** The widget's and the controls' elements. */
interface ShareUi {
  message: HTMLElement;
  check: HTMLElement;
  galleryBox: HTMLElement;
  view: FishView;
  copy: HTMLButtonElement;
  linkField: HTMLInputElement;
  exportRun: HTMLButtonElement;
  exportGenome: HTMLButtonElement;
  importInput: HTMLInputElement;
}

function frame({ widget, controls }: CellParts): ShareUi {
  const message = el("div", "share-message");
  message.setAttribute("role", "alert");
  const check = el("p", "share-check");
  check.setAttribute("role", "status");
  const galleryBox = el("div", "gallery");
  galleryBox.textContent = t("share.galleryLoading");
  const { view } = cellScene(widget);
  widget.prepend(message, check);
  widget.append(galleryBox);

  const copy = namedButton(t("share.copy"), "copy");
  const linkField = document.createElement("input");
  linkField.className = "share-link";
  linkField.readOnly = true;
  linkField.name = "link";
  linkField.placeholder = t("share.linkPlaceholder");
  linkField.setAttribute("aria-label", t("share.linkLabel"));
  const exportRun = namedButton(t("share.exportRun"), "export-run");
  const exportGenome = namedButton(t("share.exportGenome"), "export-genome");
  const importInput = document.createElement("input");
  importInput.type = "file";
  importInput.accept = ".json,application/json";
  importInput.name = "import";
  const importLabel = document.createElement("label");
  importLabel.append(`${t("share.import")} `, importInput);
  const row = el("div", "button-row");
  row.append(copy, exportRun, exportGenome);
  controls.append(row, linkField, importLabel);
  return { message, check, galleryBox, view, copy, linkField, exportRun, exportGenome, importInput };
}

/** What the cell's parts share: its elements, and how to say things and play a genome. */
interface Share {
  ui: ShareUi;
  ctx: CellContext;
  fail: (text: string) => void;
  ok: () => void;
  play: (t: Trajectory) => void;
  /** the genome towards the 4 goals (the genome service: simulated once) */
  sim: (g: SharedGenome) => Promise<Trajectory>;
  /** re-simulate (pysim.analysis) and say whether the stored fitness is matched */
  verify: (g: SharedGenome) => Promise<void>;
}

async function mountWidget(parts: CellParts, ctx: CellContext): Promise<MountedCell<ShareApi>> {
  const ui = frame(parts);
  const { view, check } = ui;
  const d: Description = await ctx.description;
  const lockBox = lockChoices(ctx.url.get("lock"), lockableNames(d));
  ui.linkField.before(lockBox.el);
  view.setModel(d.model);
  view.follow = false;
  overview(view, d);
  const share: Share = {
    ui, ctx,
    fail: (text) => { ui.message.textContent = text; },
    ok: () => { ui.message.textContent = ""; },
    play: (t) => {
      view.setTrajectory(t);
      view.player.loop = true;
      view.player.play();
    },
    sim: (g) => ctx.genomes.trajectory(g),
    verify: async (g) => {
      check.className = "share-check";
      check.textContent = t("share.resimulating");
      const a = await ctx.genomes.analysis(g, g.fitness);
      const stored = g.fitness === null || !Number.isFinite(g.fitness) ? t("share.noneStored") : fmt(g.fitness);
      const diff = a.fitnessRelDiff === null ? "" : t("share.relDiff", { diff: a.fitnessRelDiff.toExponential(1) });
      const verdict = a.fitnessMatches === null ? "" : `${a.fitnessMatches ? t("share.matches") : t("share.mismatch")}${diff}`;
      check.classList.add(a.fitnessMatches === false ? "is-mismatch" : "is-match");
      check.dataset["match"] = String(a.fitnessMatches);
      check.textContent = verdict
        ? t("share.verified", { label: g.label, fitness: fmt(a.fitness), stored, verdict })
        : t("share.verifiedNoVerdict", { label: g.label, fitness: fmt(a.fitness), stored });
    },
  };
  await openLink(share, d);
  copyLink(share, lockBox);
  exports(share);
  imports(share);
  const gallery = galleryPart(share, parts.widget);
  return {
    api: { view, get gallery() { return gallery.entries; }, galleryReady: gallery.ready },
    dispose() { view.dispose(); },
  };
}

/** A shared link (?run=): the configuration to the evolution cell, its genome played and verified. */
async function openLink({ ctx, fail, play, sim, verify }: Share, d: Description): Promise<void> {
  const linkText = ctx.url.get("run");
  if (!linkText) return;
  try {
    const run = decodeLink(linkText, d);
    await ctx.client.call("evolution_check", run.config); // pysim's ranges
    // pysim's checks of the genome (a body plan with no spring pair: genome.check_plan),
    // before the link replaces anything: a refused link leaves the page as it was
    if (run.best) {
      await ctx.client.call("genome_file", {
        genome: run.best.genome, groups: run.config.groups, params: run.config.params ?? {}, fitness: null, perGoal: null,
      });
    }
    ctx.events.emit("load", { kind: "link", run });
    if (run.best) {
      const g: SharedGenome = {
        genome: run.best.genome, groups: run.config.groups, fitness: run.best.fitness,
        perGoal: run.best.perGoal, params: run.config.params ?? {},
        label: run.config.fitnessCode === undefined ? t("share.sharedLink") : t("share.sharedLinkCustom"),
      };
      play(await sim(g));
      await verify(g);
    }
  } catch (e) {
    fail(t("share.linkRefused", { problem: problemText(e) }));
  }
}

/**
 * Copy link: the evolution cell's configuration, with the genome shown last (the run's
 * best, a gallery pick or an imported genome: what the results cell shows) and its groups.
 */
function copyLink({ ui, ctx, fail, ok }: Share, lockBox: { chosen: () => string[] }): void {
  const { check, linkField } = ui;
  ui.copy.addEventListener("click", () => {
    const run = ctx.events.last("run");
    if (!run) { fail(t("share.nothingYet")); return; }
    const g = ctx.events.last("genome");
    const config = g ? { ...run.config, groups: g.groups, params: g.params ?? run.config.params ?? {} } : run.config;
    const best = g
      ? { genome: g.genome, fitness: g.fitness !== null && Number.isFinite(g.fitness) ? g.fitness : null, perGoal: g.perGoal ?? null }
      : sharedBest(run.best);
    const token = encodeLink({ config, best });
    const q = new URLSearchParams(ctx.url.search());
    q.set("run", token);
    const locks = lockBox.chosen();
    if (locks.length) q.set("lock", SCHEMA.lock.format(locks)); else q.delete("lock");
    // the link opens in the language it was made in (English: the reader's own choice)
    if (lang() !== DEFAULT_LANGUAGE) q.set("lang", lang());
    const link = `${location.origin}${location.pathname}?${q.toString()}`;
    linkField.value = link;
    linkField.select();
    ok();
    // undefined outside a secure context (plain http), though the DOM types say otherwise
    (navigator.clipboard as Clipboard | undefined)?.writeText(link).then(
      () => {
        check.className = "share-check";
        check.textContent = locks.length ? t("share.copiedLocks", { n: link.length, locks: locks.join(", ") }) : t("share.copied", { n: link.length });
      },
      () => { check.className = "share-check"; check.textContent = t("share.clipboardRefused"); },
    );
  });
}

/** Export the run file and the shown genome's file. */
function exports({ ui, ctx, fail, ok }: Share): void {
  ui.exportRun.addEventListener("click", () => {
    exportRunFile(ctx.client, ctx.events.last("run")).then(ok, (e: unknown) => fail(t("share.exportFailed", { problem: problemText(e) })));
  });
  ui.exportGenome.addEventListener("click", () => {
    void (async () => {
      const g = ctx.events.last("genome");
      if (!g) { fail(t("share.noGenome")); return; }
      const file = await ctx.client.call("genome_file", {
        genome: g.genome, groups: g.groups, params: g.params ?? {},
        fitness: g.fitness !== null && Number.isFinite(g.fitness) ? g.fitness : null, perGoal: g.perGoal ?? null,
        ...(g.fitnessCode === undefined ? {} : { fitnessCode: g.fitnessCode }), // marked custom_fitness
      });
      download("fish-genome.json", file);
      ok();
    })().catch((e: unknown) => fail(t("share.exportFailed", { problem: problemText(e) })));
  });
}

/** Import a run file (to the evolution cell) or a genome file (played, verified, shared). */
function imports({ ui, ctx, fail, ok, play, sim, verify }: Share): void {
  const { importInput, check } = ui;
  importInput.addEventListener("change", () => {
    const f = importInput.files?.[0];
    if (!f) return;
    void (async () => {
      const json = await readJsonFile(f);
      const s = await ctx.client.call("file_check", { file: json });
      ok();
      if (s.kind === "run") {
        ctx.events.emit("load", { kind: "runFile", file: json, summary: s, label: t("share.runFileLabel", { name: f.name }) });
        check.className = "share-check";
        check.textContent = t("share.runTaken", { name: f.name, iteration: s.iteration, iterations: s.config.iterations });
        if (s.best) play(await sim({ genome: s.best.genome, groups: s.config.groups, fitness: s.best.fitness, params: s.config.params ?? {}, label: f.name }));
      } else {
        // a genome evolved with a student's fitness: its stored fitness is not SPEC §9's, so
        // nothing compares it with the paper's; the label says whose it is
        const custom = s.fitnessCode !== undefined;
        const g: SharedGenome = {
          genome: s.genome, groups: s.groups, fitness: custom ? null : s.fitness, perGoal: custom ? null : s.perGoal, params: s.params,
          label: custom ? t("share.fileCustom", { name: f.name }) : f.name,
          ...(custom ? { fitnessCode: s.fitnessCode } : {}),
        };
        ctx.events.emit("genome", g);
        play(await sim(g));
        await verify(g);
      }
    })().catch((e: unknown) => fail(t("share.importRefused", { problem: problemText(e) })))
      .finally(() => { importInput.value = ""; });
  });
}

/**
 * The gallery: loaded and simulated in idle time after ready; a pick before its
 * simulation is done simulates it then. data-gallery = how many entries play at once
 * (all simulated).
 */
function galleryPart({ ui, ctx, fail, play }: Share, widget: HTMLElement): { readonly entries: GalleryEntry[]; ready: Promise<void> } {
  const { galleryBox, check } = ui;
  let gallery: GalleryEntry[] = [];
  let picked: GalleryEntry | null = null;
  const pick = async (e: GalleryEntry): Promise<void> => {
    picked = e;
    const traj = e.trajectory ?? await e.simulate();
    if (picked !== e) return; // another pick came meanwhile
    play(traj);
    const g: SharedGenome = {
      genome: e.genome.genome, groups: e.genome.groups, fitness: e.genome.fitness, perGoal: e.genome.perGoal,
      params: e.genome.params, label: galleryLabel(e.title),
    };
    ctx.events.emit("genome", g);
    const simulated = Array.from(traj.fitness).reduce((x, y) => x * y, 1);
    check.className = "share-check";
    check.textContent = t("share.galleryPlayed", { label: g.label, fitness: fmt(simulated), stored: e.genome.fitness === null ? t("share.none") : fmt(e.genome.fitness) });
    widget.dataset["playing"] = e.file;
  };
  const ready = ctx.idle().then(() => loadGallery(ctx.genomes)).then(async ({ entries, problems }) => {
    gallery = entries;
    galleryBox.replaceChildren();
    for (const e of entries) {
      const b = namedButton("", `gallery-${e.file.replace(/\.json$/, "")}`);
      const title = document.createElement("strong");
      title.textContent = e.title;
      const sub = document.createElement("small");
      sub.textContent = t("results.stripTitle", { groups: groupsText(e.genome.groups), fitness: e.genome.fitness === null ? "–" : fmt(e.genome.fitness) });
      b.append(title, sub);
      b.addEventListener("click", () => { pick(e).catch((err: unknown) => fail(t("share.galleryProblem", { problem: problemText(err) }))); });
      galleryBox.append(b);
    }
    if (problems.length) fail(t("share.galleryProblem", { problem: problems.join("; ") }));
    if (!entries.length && !problems.length) galleryBox.textContent = t("share.galleryEmpty");
    await simulateAll(entries, () => ctx.idle());
    widget.dataset["gallery"] = String(entries.length);
  }).catch((e: unknown) => fail(t("share.galleryProblem", { problem: problemText(e) })));
  return { get entries() { return gallery; }, ready };
}

/**
 * "Lock in the link": a checkbox per lock group (url/state.ts LOCK_GROUPS), and one per
 * other name the page's own link locks (one of pysim's `known` names, such as k), checked
 * as the page's ?lock= has them. The copied link carries the checked ones as ?lock=.
 */
function lockChoices(current: readonly string[], known: readonly string[]): { el: HTMLElement; chosen(): string[] } {
  const box = document.createElement("fieldset");
  box.className = "share-locks";
  const legend = document.createElement("legend");
  legend.textContent = t("share.locksLegend");
  box.append(legend);
  const names = [...Object.keys(LOCK_GROUPS), ...current.filter((n) => !(n in LOCK_GROUPS) && known.includes(n))];
  const boxes = names.map((n) => {
    const label = document.createElement("label");
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.name = `lock-${n}`;
    cb.value = n;
    cb.checked = current.includes(n);
    label.title = n in LOCK_GROUPS ? lockGroupText(n as LockGroup) : t("share.pysimName", { name: n });
    label.append(cb, ` ${n in LOCK_GROUPS ? lockGroupName(n as LockGroup) : n} `);
    box.append(label);
    return cb;
  });
  return { el: box, chosen: () => boxes.filter((b) => b.checked).map((b) => b.value) };
}

/** A lock group's short name beside its box ("genes"; the link's ?lock= keeps the English name). */
function lockGroupName(n: LockGroup): string {
  const text: Record<LockGroup, string> = {
    genes: t("share.lockNames.genes"), optimiser: t("share.lockNames.optimiser"), population: t("share.lockNames.population"),
    iterations: t("share.lockNames.iterations"), seed: t("share.lockNames.seed"),
  };
  return text[n];
}
