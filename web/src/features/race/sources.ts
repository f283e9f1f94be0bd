// Where racers come from: the gallery, the evolution's current best, a pasted share link
// (a whole URL with ?run=… or the token alone) and imported run or genome files. Every
// racer is re-simulated by pysim (pysim.api.race); what it claims (the link's or the
// file's fitness) is only compared with that.
import type { WorkerClient } from "../../client";
import type { SharedGenome } from "../../notebook/cell";
import type { Description, FileSummary, Json, Racer } from "../../protocol";
import { FieldError, problemText } from "../../fields/error";
import { decodeLink } from "../share/link";
import { SCHEMA } from "../../url/state";
import { t } from "../../i18n/index";

/** A racer with the name the page shows for it. */
export interface Entry {
  label: string;
  racer: Racer;
}

/** A line of the class race that cannot race, and why (the field named first). */
export interface BadLine {
  line: number;
  text: string;
  reason: string;
}

export function fromGenome(g: SharedGenome, label = g.label): Entry {
  return { label, racer: { genome: g.genome, groups: g.groups, params: g.params ?? {}, fitness: finite(g.fitness) } };
}

/** A checked file (pysim.api.file_check): a genome file's genome, a run file's best. */
export function fromFile(s: FileSummary, name: string): Entry {
  if (s.kind === "genome") {
    // a student's fitness is not what the race verifies (SPEC §9's): nothing is claimed
    const custom = s.fitnessCode !== undefined;
    return {
      label: custom ? t("race.yourFitness", { name }) : name,
      racer: { genome: s.genome, groups: s.groups, params: s.params, fitness: custom ? null : finite(s.fitness) },
    };
  }
  if (!s.best) {
    throw new FieldError({ field: "best", allowed: t("race.noBestAllowed"), got: "null" }, { message: t("race.noBest", { name }) });
  }
  return {
    label: t("race.fileIteration", { name, iteration: s.iteration }),
    racer: {
      genome: s.best.genome, groups: s.config.groups, params: s.config.params ?? {},
      fitness: s.config.fitnessCode === undefined ? finite(s.best.fitness) : null,
    },
  };
}

/** The link token in a pasted line: the `run` field of a URL (…?run=1.x.y), or the
 *  line itself when it is the token alone. Checked with the URL schema's `run` field. */
export function linkToken(line: string): string {
  const text = line.trim();
  const at = text.search(/[?&]run=/);
  const token = at >= 0 ? (new URLSearchParams(text.slice(at + 1).split("#")[0]).get("run") ?? "") : text;
  try {
    return SCHEMA.run.parse(token, { cellIds: [] });
  } catch {
    const allowed = t("race.runAllowed", { allowed: SCHEMA.run.allowed({ cellIds: [] }) });
    throw new FieldError({ field: "run", allowed, got: null }, { message: t("race.notLink", { allowed }) });
  }
}

/** A pasted share link -> a racer (its best genome and the fitness it claims). Throws
 *  FieldError naming the field. */
export function fromLink(line: string, d: Description, label: string): Entry {
  const run = decodeLink(linkToken(line), d);
  if (!run.best) {
    const allowed = t("race.linkNoBestAllowed");
    throw new FieldError({ field: "best", allowed, got: "null" }, { message: t("race.linkNoBest", { allowed }) });
  }
  return {
    label,
    racer: { genome: run.best.genome, groups: run.config.groups, params: run.config.params ?? {}, fitness: run.best.fitness },
  };
}

/** The class race box: one link per line (blank lines skipped). Lines that cannot be
 *  decoded come back in `bad` with the decoder's reason; the rest race. */
export function classLines(text: string, d: Description): { entries: (Entry & { line: number })[]; bad: BadLine[] } {
  const entries: (Entry & { line: number })[] = [];
  const bad: BadLine[] = [];
  text.split(/\r?\n/).forEach((raw, i) => {
    if (!raw.trim()) return;
    try {
      entries.push({ ...fromLink(raw, d, t("race.lineLabel", { n: i + 1 })), line: i + 1 });
    } catch (e) {
      bad.push({ line: i + 1, text: raw.trim(), reason: problemText(e) });
    }
  });
  return { entries, bad };
}

/** Read and check an imported file through the worker (pysim.api.file_check). */
export async function checkedFile(client: WorkerClient, json: Promise<Json>, name: string): Promise<Entry> {
  const s = await client.call("file_check", { file: await json });
  return fromFile(s, name);
}

function finite(x: number | null | undefined): number | null {
  return x === null || x === undefined || !Number.isFinite(x) ? null : x;
}
