// What the share-link specs (share-link.unit.spec.ts, share-link.fuzz.unit.spec.ts) share:
// pysim's description (layouts, parameter table, optimisers), read from Python as the page
// reads it through the worker, and a link built around any payload with a valid checksum.
import { execFileSync } from "node:child_process";
import { existsSync } from "node:fs";
import { deflateSync, strToU8 } from "fflate";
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
