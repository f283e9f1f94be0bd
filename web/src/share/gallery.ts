// The gallery of pre-evolved genomes: public/genomes/index.json lists pysim-genome
// files (pysim/files.py). Each is fetched, validated by pysim (file.check) and
// simulated towards the 4 goals as soon as Python is ready, so a pick plays at once.
import type { WorkerClient } from "../client";
import type { FileSummary, Json, Trajectory } from "../protocol";

export interface GalleryEntry {
  file: string;
  title: string;
  experiment: number | null;
  genome: Extract<FileSummary, { kind: "genome" }>;
  trajectory: Trajectory;
}

export interface GalleryLoad {
  entries: GalleryEntry[];
  /** files that could not be used, with the reason */
  problems: string[];
}

const base = (): string => `${import.meta.env.BASE_URL}genomes/`;

export async function loadGallery(client: WorkerClient): Promise<GalleryLoad> {
  const problems: string[] = [];
  let index: unknown;
  try {
    const r = await fetch(`${base()}index.json`);
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    index = await r.json();
  } catch (e) {
    return { entries: [], problems: [`genomes/index.json: cannot be read (${(e as Error).message})`] };
  }
  const list = (index as { genomes?: unknown }).genomes;
  if (!Array.isArray(list)) return { entries: [], problems: ["genomes/index.json: expected {genomes: [...]}"] };
  const entries: GalleryEntry[] = [];
  for (const [i, item] of list.entries()) {
    const it = item as { file?: unknown; title?: unknown; experiment?: unknown };
    if (typeof it.file !== "string" || !/^[\w.-]+\.json$/.test(it.file)) {
      problems.push(`genomes/index.json: genomes[${i}].file: expected a file name like exp1.json`);
      continue;
    }
    try {
      const r = await fetch(base() + it.file);
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      const json = (await r.json()) as Json;
      const s = await client.request({ type: "file.check", file: json });
      if (s.kind !== "genome") throw new Error("expected a pysim-genome file");
      const trajectory = await client.request({
        type: "simulate", req: { source: { kind: "genome", genome: s.genome, groups: s.groups, goals: [0, 1, 2, 3] }, params: s.params },
      });
      entries.push({
        file: it.file, title: typeof it.title === "string" ? it.title : it.file,
        experiment: s.experiment, genome: s, trajectory,
      });
    } catch (e) {
      problems.push(`genomes/${it.file}: ${(e as Error).message}`);
    }
  }
  return { entries, problems };
}
