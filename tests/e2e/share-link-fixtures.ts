// What the share-link specs (share-link.unit.spec.ts, share-link.fuzz.unit.spec.ts) share:
// pysim's description (layouts, parameter table, optimisers), read from Python as the page
// reads it through the worker, a link built around any payload with a valid checksum, and
// the links made by earlier codecs that must still open (LINK_FIXTURES).
import { execFileSync } from "node:child_process";
import { existsSync, readFileSync } from "node:fs";
import { deflateSync, strToU8 } from "fflate";
import type { SharedRun } from "../../web/src/features/share/link";
import type { Description, Gene } from "../../web/src/protocol";
import { must } from "./must";

const PY = [".venv/bin/python", "/tmp/venv-dev/bin/python", "python3"].find((p) => existsSync(p)) ?? "python3";

export function describePysim(): Description {
  const out = execFileSync(PY, ["-c", "import json; from pysim import api; print(json.dumps(api.describe()))"]);
  return JSON.parse(out.toString()) as Description;
}

export function layoutGenes(d: Description, groups: string): Gene[] {
  return must(d.genomeLayoutsByGroups[groups], `the layout of ${groups}`).genes;
}

const b64url = (bytes: Uint8Array): string => {
  let b = "";
  for (const x of bytes) b += String.fromCharCode(x);
  return btoa(b).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
};

/** A link text carrying `json` (any text) with a correct checksum: what a hand-made or
 *  re-encoded link looks like, so the payload's own checks are reached. */
export function linkOfJson(json: string): string {
  let h = 0x811c9dc5;
  for (let i = 0; i < json.length; i++) { h ^= json.charCodeAt(i); h = Math.imul(h, 0x01000193); }
  return `1.${b64url(deflateSync(strToU8(json)))}.${(h >>> 0).toString(16).padStart(8, "0")}`;
}

/** A link carrying `payload` as JSON with a correct checksum. */
export const withPayload = (payload: unknown): string => linkOfJson(JSON.stringify(payload));

// ---------------------------------------------------------------- links made before

interface GenomeFile { groups: string[]; values: number[]; fitness: number; per_goal: number[] }
const genomeFile = (name: string): GenomeFile =>
  JSON.parse(readFileSync(`public/genomes/${name}`, "utf8")) as GenomeFile;

/** A link text made by the codec of commit `made` (web/src/features/share/link.ts's
 *  encodeLink), kept in tests/e2e/fixtures/link-made-at-<made>.txt, and what decodeLink
 *  must open it to: the same configuration and genome, whatever the codec becomes. */
export interface LinkFixture {
  made: string;
  text: string;
  /** what it was made of */
  what: string;
  expected: SharedRun;
}

function fixture(made: string, what: string, expected: (g: GenomeFile) => SharedRun, genome: string): LinkFixture {
  const text = readFileSync(`tests/e2e/fixtures/link-made-at-${made}.txt`, "utf8").trim();
  return { made, text, what, expected: expected(genomeFile(genome)) };
}

export const LINK_FIXTURES: readonly LinkFixture[] = [
  // 7650dc7's web/src/share/link.ts (before the refactor of issue 15), bundled with esbuild
  fixture("7650dc7", "the gallery's experiment-3 genome, a hybrid configuration and a changed k", (g) => ({
    config: {
      optimiser: "hybrid", groups: g.groups, population: 50, iterations: 500, seed: 3,
      optimiserParams: { patience: 12 }, params: { k: 6000 },
    },
    best: { genome: g.values, fitness: g.fitness, perGoal: g.per_goal },
  }), "exp3.json"),
  // 5380e15's web/src/features/share/link.ts (as the genome-view branch left it), bundled
  // with esbuild: the newer fields, a student's fitness code and the PhysX-like solver
  fixture("5380e15", "the gallery's experiment-2 genome, PSO, a softer k, the PhysX-like solver, a fitness code", (g) => ({
    config: {
      optimiser: "pso", groups: g.groups, population: 30, iterations: 200, seed: 7,
      optimiserParams: { w: 0.7, c1: 1.5 }, params: { k: 4000, substeps: 1, integrator: 1 },
      fitnessCode: "def fitness(trace):\n    return trace.builtin\n",
    },
    best: { genome: g.values, fitness: g.fitness, perGoal: g.per_goal },
  }), "exp2.json"),
];
