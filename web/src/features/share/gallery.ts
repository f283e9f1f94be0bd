// The gallery of pre-evolved genomes: public/genomes/index.json lists pysim-genome
// files (pysim/files.py). Each is fetched and validated by pysim (file.check); it is
// simulated towards the 4 goals when picked, or in idle time after the page is ready
// (simulateAll), never before: nothing the page needs at ready waits for the gallery.
// It is loaded once per genome service (one per page): the results cell (its first-sight fish and strip)
// and the share cell (cell 8) get the same entries, so each simulates once.
import { appURL } from "../../base";
import type { GenomeService } from "../../genome/service";
import type { FileSummary, Json, Trajectory } from "../../protocol";
import { problemText } from "../../fields/error";
import { t } from "../../i18n/index";

/** A gallery genome's label where the page names where a genome came from ("gallery: Experiment 1"). */
export function galleryLabel(title: string): string {
  return t("share.gallery.label", { title });
}

/** An entry's title in the page's language: the index's "Experiment N" is the catalogue's; any other title is kept. */
function entryTitle(title: string, experiment: number | null): string {
  return experiment !== null && title === `Experiment ${experiment}` ? t("share.gallery.experiment", { n: experiment }) : title;
}

export interface GalleryEntry {
  file: string;
  title: string;
  experiment: number | null;
  genome: Extract<FileSummary, { kind: "genome" }>;
  /** the 4-goal trajectory once simulated (null before) */
  trajectory: Trajectory | null;
  /** the trajectory towards the 4 goals, simulated once by the genome service */
  simulate(): Promise<Trajectory>;
}

export interface GalleryLoad {
  entries: GalleryEntry[];
  /** files that could not be used, with the reason */
  problems: string[];
}

const base = (): string => appURL("genomes/");

const loads = new WeakMap<GenomeService, Promise<GalleryLoad>>();

/** The gallery, fetched and checked once per page (later calls share the first). */
export function loadGallery(genomes: GenomeService): Promise<GalleryLoad> {
  let p = loads.get(genomes);
  if (!p) {
    p = fetchGallery(genomes);
    loads.set(genomes, p);
  }
  return p;
}

async function fetchGallery(genomes: GenomeService): Promise<GalleryLoad> {
  const problems: string[] = [];
  let index: unknown;
  try {
    const r = await fetch(`${base()}index.json`);
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    index = await r.json();
  } catch (e) {
    return { entries: [], problems: [t("share.gallery.unreadable", { problem: problemText(e) })] };
  }
  const list = (index as { genomes?: unknown }).genomes;
  if (!Array.isArray(list)) return { entries: [], problems: [t("share.gallery.noList")] };
  const entries: GalleryEntry[] = [];
  for (const [i, item] of list.entries()) {
    const it = item as { file?: unknown; title?: unknown; experiment?: unknown };
    if (typeof it.file !== "string" || !/^[\w.-]+\.json$/.test(it.file)) {
      problems.push(t("share.gallery.badFile", { i }));
      continue;
    }
    try {
      const r = await fetch(base() + it.file);
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      const json = (await r.json()) as Json;
      const s = await genomes.client.call("file_check", { file: json });
      if (s.kind !== "genome") throw new Error(t("share.gallery.notGenome"));
      // the gallery is the paper's: a genome evolved with a student's fitness never enters it
      if (s.fitnessCode !== undefined) throw new Error(t("share.gallery.custom"));
      const entry: GalleryEntry = {
        file: it.file, title: typeof it.title === "string" ? entryTitle(it.title, s.experiment) : it.file,
        experiment: s.experiment, genome: s, trajectory: null,
        simulate: () => genomes.trajectory(s).then((t) => (entry.trajectory = t)), // once: the service keeps it
      };
      entries.push(entry);
    } catch (e) {
      problems.push(`genomes/${it.file}: ${problemText(e)}`);
    }
  }
  return { entries, problems };
}

/** Simulate every entry, one per idle period (each waits for `idle`), in list order. */
export async function simulateAll(entries: GalleryEntry[], idle: () => Promise<void>): Promise<void> {
  for (const e of entries) {
    await idle();
    await e.simulate();
  }
}
