// The share link's payload: the whole evolution configuration (gene groups, optimiser
// and its parameters, population, iterations, seed, engine parameter overrides) and the
// best genome with its fitness, as compressed, URL-safe, versioned text:
//
//   "1." + base64url(deflate(JSON)) + "." + FNV-1a-32 of the JSON (8 hex digits)
//
// The leading "1" is the format version (v = 1 inside the JSON too; 2 for a genome that
// holds the evolved body plan of experiment 4, so a page from before it refuses such a
// link by its version instead of misreading it; version-1 links still open); the checksum
// catches a link cut short or mistyped (deflate itself has none). Decoding validates
// every field and throws FieldError (web/src/fields/error.ts) naming it (`.field`) and what
// is allowed; numbers go through the page's one check (fields/check.ts) against pysim's
// specs from describe: genome values against the layout's bounds, engine parameters against
// pysim's parameter table, population, iterations and seed against the run configuration's
// fields (describe().config). The optimiser's parameters are checked for their type here
// (numbers, or groups of numbers) and for their ranges by pysim: the page sends the decoded
// configuration to evolve.check before use (web/src/features/share/cell.ts). Fuzzed in
// tests/e2e/share-link.fuzz.unit.spec.ts.
import { Inflate, deflateSync, strFromU8, strToU8 } from "fflate";
import { checkNumber } from "../../fields/check";
import { FieldError, shown } from "../../fields/error";
import { genomeProblem, layoutFor } from "../../genome/layout";
import type { BestGenome, Description, EvolutionConfig, Json } from "../../protocol";
import { t } from "../../i18n/index";

export const LINK_VERSION = 1;
/** The version of a link whose gene groups hold the body plan (pysim's group "bodyplan",
 *  as pysim.results.files.version_for gives its files version 2). */
export const BODYPLAN_LINK_VERSION = 2;
const BODYPLAN_GROUP = "bodyplan";
/** The versions a link may have. */
export const LINK_VERSIONS: readonly number[] = [LINK_VERSION, BODYPLAN_LINK_VERSION];

/** The version a link of these gene groups is written with: 1 unless the body plan evolves. */
export function linkVersion(groups: readonly string[]): number {
  return groups.includes(BODYPLAN_GROUP) ? BODYPLAN_LINK_VERSION : LINK_VERSION;
}
/** Longest link text accepted (a paper-scale genome takes ≈ 2 000 characters). */
export const MAX_LINK_CHARS = 20_000;
/** Most bytes a link may inflate to (a hostile link must not exhaust memory). */
export const MAX_JSON_BYTES = 200_000;

/** What a link carries. `best` is null for a configuration without a result. */
export interface SharedRun {
  config: EvolutionConfig;
  best: { genome: number[]; fitness: number | null; perGoal: number[] | null } | null;
}

/** A link that cannot be used: a FieldError whose `field` says where, dotted ("link" for
 *  the text itself, "v", "config.population", "best.genome[130]"); the message (in the
 *  page's language) starts with it; `allowed` by default: a link made by "Copy link". */
function refuse(field: string, message: string, allowed = t("share.link.allowed")): FieldError {
  return new FieldError({ field, allowed, got: null }, { message });
}

// ---------------------------------------------------------------- encode

export function encodeLink(run: SharedRun): string {
  const c = run.config;
  const config: Record<string, Json> = {
    optimiser: c.optimiser, groups: c.groups, population: c.population, iterations: c.iterations, seed: c.seed,
  };
  if (c.optimiserParams && Object.keys(c.optimiserParams).length) config["optimiserParams"] = c.optimiserParams;
  if (c.params && Object.keys(c.params).length) config["params"] = c.params;
  // a run with the student's fitness (the Python cell) carries its code: never run on opening
  if (c.fitnessCode !== undefined) config["fitnessCode"] = c.fitnessCode;
  const version = linkVersion(c.groups);
  const payload = { v: version, config, best: run.best };
  const json = JSON.stringify(payload);
  const packed = deflateSync(strToU8(json), { level: 9 });
  return `${version}.${toBase64Url(packed)}.${fnv1a(json)}`;
}

// ---------------------------------------------------------------- decode

/** Text of a link -> its validated payload; throws FieldError naming what is wrong. */
export function decodeLink(text: string, d: Description): SharedRun {
  const [version, json] = unpack(text);
  let value: unknown;
  try {
    value = JSON.parse(json);
  } catch {
    throw refuse("link", t("share.link.notJson"));
  }
  return validate(value, d, version);
}

const allowedVersions = (): string => `[${LINK_VERSIONS.join(", ")}]`;

/** The link's version and its JSON text. */
function unpack(text: string): [number, string] {
  if (typeof text !== "string" || text.length === 0) throw refuse("link", t("share.link.empty"));
  if (text.length > MAX_LINK_CHARS) {
    throw refuse("link", t("share.link.tooLong", { n: text.length, max: MAX_LINK_CHARS }));
  }
  const parts = text.split(".");
  const version = parts[0] ?? "";
  if (!/^\d+$/.test(version) || !LINK_VERSIONS.includes(Number(version))) {
    throw refuse("v", t("share.link.version", { got: shown(version), allowed: LINK_VERSIONS.join(", ") }), allowedVersions());
  }
  const body = parts[1] ?? "";
  const sum = parts[2] ?? "";
  if (parts.length !== 3 || !/^[0-9a-f]{8}$/.test(sum)) {
    throw refuse("link", t("share.link.incomplete"));
  }
  if (!/^[A-Za-z0-9_-]+$/.test(body)) {
    throw refuse("link", t("share.link.notUrlSafe"));
  }
  let bytes: Uint8Array;
  try {
    bytes = fromBase64Url(body);
  } catch {
    throw refuse("link", t("share.link.notBase64"));
  }
  const json = inflateLimited(bytes);
  if (fnv1a(json) !== sum) throw refuse("link", t("share.link.checksum"));
  return [Number(version), json];
}

function inflateLimited(bytes: Uint8Array): string {
  const chunks: Uint8Array[] = [];
  let total = 0;
  const end = { seen: false }; // set in the callback, which the type checker does not follow
  const stream = new Inflate((chunk, final) => {
    total += chunk.length;
    if (total > MAX_JSON_BYTES) throw refuse("link", t("share.link.bomb", { max: MAX_JSON_BYTES }));
    chunks.push(chunk);
    if (final) end.seen = true;
  });
  try {
    stream.push(bytes, true);
  } catch (e) {
    if (e instanceof FieldError) throw e;
    throw refuse("link", t("share.link.inflate"));
  }
  if (!end.seen) throw refuse("link", t("share.link.inflateShort"));
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.length; }
  try {
    return strFromU8(out);
  } catch {
    throw refuse("link", t("share.link.notUtf8"));
  }
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => typeof v === "object" && v !== null && !Array.isArray(v);

/** The field `key` of the object at `where` ("link" is the payload itself). */
const at = (where: string, key: string): string => (where === "link" ? key : `${where}.${key}`);

function fields(o: unknown, where: string, required: string[], optional: string[] = []): Obj {
  if (!isObj(o)) throw refuse(where, t("share.link.notObject", { where, fields: required.join(", ") }));
  const missing = required.filter((k) => !Object.hasOwn(o, k));
  const firstMissing = missing[0];
  if (firstMissing !== undefined) throw refuse(at(where, firstMissing), t("share.link.missing", { where, fields: missing.join(", ") }));
  const unknown = Object.keys(o).filter((k) => !required.includes(k) && !optional.includes(k));
  const firstUnknown = unknown[0];
  if (firstUnknown !== undefined) {
    throw refuse(at(where, firstUnknown), t("share.link.unknown", { where, fields: unknown.join(", "), allowed: [...required, ...optional].join(", ") }), [...required, ...optional].join(", "));
  }
  return o;
}

/** A field of the run configuration (population, iterations, seed), in pysim's range. */
function configField(o: Obj, key: string, d: Description): number {
  const spec = d.config.find((p) => p.name === key);
  if (!spec) throw new Error(`describe().config has no "${key}"`); // a bug: pysim names them
  return checkNumber(o[key], spec, `config.${key}`);
}

function fitnessValue(v: unknown, where: string): number | null {
  if (v === null) return null;
  if (typeof v !== "number" || !Number.isFinite(v) || v < 0) {
    throw refuse(where, t("share.link.fitness", { where, got: shown(v) }));
  }
  return v;
}

/** The optimiser's parameters as pysim takes them: names with finite numbers, or (up to
 *  `depth` levels, the hybrid's "pso" and "ga") objects of such; names and ranges are
 *  pysim's to check (evolve.check), as for a run file's optimizer_params. */
function plainNumbers(v: unknown, where: string, depth: number): { [name: string]: Json } {
  if (!isObj(v)) throw refuse(where, t("share.link.namedNumbers", { where }));
  for (const [k, x] of Object.entries(v)) {
    if (isObj(x) && depth > 0) plainNumbers(x, `${where}.${k}`, depth - 1);
    else if (typeof x !== "number" || !Number.isFinite(x)) {
      throw refuse(`${where}.${k}`, t("share.link.finite", { where: `${where}.${k}`, got: shown(x) }));
    }
  }
  return v as { [name: string]: Json };
}

function engineParams(v: unknown, d: Description, where: string): { [name: string]: number } {
  if (!isObj(v)) throw refuse(where, t("share.link.engineParams", { where }));
  const table = d.params;
  const out: { [name: string]: number } = {};
  for (const [name, value] of Object.entries(v)) {
    const p = table.find((q) => q.name === name);
    if (!p) throw refuse(`${where}.${name}`, t("share.link.unknownParam", { where: `${where}.${name}`, known: table.map((q) => q.name).join(", ") }), table.map((q) => q.name).join(", "));
    out[name] = checkNumber(value, p, `${where}.${name}`);
  }
  return out;
}

function validate(value: unknown, d: Description, version: number): SharedRun {
  const root = fields(value, "link", ["v", "config", "best"]);
  if (root["v"] !== version) { // the JSON's version is the text's
    throw refuse("v", t("share.link.version", { got: shown(root["v"]), allowed: version }), `[${version}]`);
  }
  const c = fields(root["config"], "config", ["optimiser", "groups", "population", "iterations", "seed"],
    ["optimiserParams", "params", "fitnessCode"]);
  const optimisers = Object.keys(d.optimisers.defaults);
  if (typeof c["optimiser"] !== "string" || !optimisers.includes(c["optimiser"])) {
    throw refuse("config.optimiser", t("share.link.optimiser", { got: shown(c["optimiser"]), allowed: optimisers.join(", ") }), optimisers.join(", "));
  }
  const groups = c["groups"];
  if (!Array.isArray(groups) || !groups.every((g) => typeof g === "string")) {
    throw refuse("config.groups", t("share.link.groups"));
  }
  let layout;
  try {
    layout = layoutFor(d, groups);
  } catch (e) {
    throw refuse("config.groups", `config.${(e as Error).message}`);
  }
  if (linkVersion(layout.groups) > version) { // a version-1 link cannot hold the body plan
    const v = linkVersion(layout.groups);
    throw refuse("v", t("share.link.bodyplanVersion", { got: version, allowed: v }), `[${String(v)}]`);
  }
  const config: EvolutionConfig = {
    optimiser: c["optimiser"], groups: layout.groups,
    population: configField(c, "population", d), iterations: configField(c, "iterations", d),
    seed: configField(c, "seed", d),
  };
  // an empty object is left out, as encodeLink does: a decoded link re-encodes to itself
  if ("optimiserParams" in c) {
    const op = plainNumbers(c["optimiserParams"], "config.optimiserParams", 1);
    if (Object.keys(op).length) config.optimiserParams = op;
  }
  if ("params" in c) {
    const params = engineParams(c["params"], d, "config.params");
    if (Object.keys(params).length) config.params = params;
  }
  if ("fitnessCode" in c) {
    const code = c["fitnessCode"];
    if (typeof code !== "string") throw refuse("config.fitnessCode", t("share.link.codeType"));
    if (code.length > d.code.maxLinkChars) {
      throw refuse("config.fitnessCode", t("share.link.codeLong", { n: code.length, max: d.code.maxLinkChars }));
    }
    config.fitnessCode = code;
  }
  let best: SharedRun["best"] = null;
  if (root["best"] !== null) {
    const b = fields(root["best"], "best", ["genome", "fitness", "perGoal"]);
    const problem = genomeProblem(layout, b["genome"], "best.genome");
    if (problem) throw problem;
    const perGoal = b["perGoal"];
    if (perGoal !== null && (!Array.isArray(perGoal) || perGoal.length !== d.model.goals.length)) {
      throw refuse("best.perGoal", t("share.link.perGoal", { n: d.model.goals.length }));
    }
    const goals = perGoal === null ? null : (perGoal as unknown[]).map((x, i) => {
      const v = fitnessValue(x, `best.perGoal[${i}]`);
      if (v === null) throw refuse(`best.perGoal[${i}]`, t("share.link.perGoalNull", { i }));
      return v;
    });
    best = { genome: b["genome"] as number[], fitness: fitnessValue(b["fitness"], "best.fitness"), perGoal: goals };
  }
  return { config, best };
}

/** A BestGenome as the link stores it. */
export function sharedBest(b: BestGenome | null): SharedRun["best"] {
  return b === null ? null : { genome: b.genome, fitness: b.fitness, perGoal: b.perGoal };
}

// ---------------------------------------------------------------- bytes <-> text

function toBase64Url(bytes: Uint8Array): string {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function fromBase64Url(text: string): Uint8Array {
  if (text.length % 4 === 1) throw new Error("bad length");
  const b64 = text.replace(/-/g, "+").replace(/_/g, "/") + "===".slice((text.length + 3) % 4);
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

/** FNV-1a 32-bit hash of a string's UTF-16 code units, as 8 hex digits. */
function fnv1a(s: string): string {
  let h = 0x811c9dc5;
  for (let i = 0; i < s.length; i++) {
    h ^= s.charCodeAt(i);
    h = Math.imul(h, 0x01000193);
  }
  return (h >>> 0).toString(16).padStart(8, "0");
}
