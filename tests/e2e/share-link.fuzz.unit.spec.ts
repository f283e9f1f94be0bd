// Fuzzing the share-link codec (web/src/features/share/link.ts) with fast-check, in Node.
//
//  * 10,000 generated valid payloads (every optimiser and mix of gene groups, genomes
//    anywhere inside the gene bounds, engine parameters inside pysim's table, optimiser
//    parameters, seeds up to 2^53 - 1, null or numeric fitness) round-trip exactly:
//    decodeLink(encodeLink(p)) deep-equals p.
//  * 10,000 mutated links, in three kinds: a valid link's text cut short, with characters
//    changed, inserted or deleted; a valid payload changed as JSON (a field deleted or
//    added, a value replaced by any JSON value: other types, huge, negative, deeply
//    nested, long strings; lists made longer or shorter) and re-encoded with a correct
//    checksum, so the payload checks are reached; and arbitrary text.
//    Each is decoded to a valid payload (it re-encodes and decodes to itself) or refused
//    with a FieldError whose .field names a field and leads its message; nothing else is
//    thrown. No input can hang: the codec refuses text over 20,000 characters and
//    payloads that inflate past 200,000 bytes before parsing, and the test itself is
//    bounded by Playwright's test timeout.
//
//  * 2,000 share URLs: a generated link's ?run= beside a lesson's ?lock= (groups, pysim's
//    names, near misses, any text), read by the URL schema (web/src/url/state.ts): the
//    link decodes to its payload, only known names are locked, each unknown one is named
//    in the one "lock" problem, and the state written back reads the same.
//
// Fixed seeds: the same inputs on every run. endOnFailure: a failure is reported as found
// (shrinking a 144-gene payload can take longer than the test may). Population,
// iterations and seed are checked against pysim's specs (describe().config); what the codec
// leaves to pysim (optimiser parameter names and ranges) is checked by evolve.check in the
// page, which pytest covers.
import { isDeepStrictEqual } from "node:util";
import { expect, test } from "@playwright/test";
import fc from "fast-check";
import type { Description } from "../../web/src/protocol";
import { FieldError } from "../../web/src/fields/error";
import { decodeLink, encodeLink, type SharedRun } from "../../web/src/features/share/link";
import { LOCK_GROUPS, formatState, lockableNames, parseState } from "../../web/src/url/state";
import { describePysim, layoutGenes, linkOfJson } from "./share-link-fixtures";

const ROUND_TRIPS = 10_000;
const MUTATIONS = 10_000; // split over the three kinds below
const SEED = 20_261_216;

let d: Description;

test.beforeAll(() => {
  d = describePysim();
});

// JSON has no negative zero (JSON.stringify(-0) is "0"): a -0 comes back as 0, the same
// number for every calculation of the engine. Generators give +0 so "exactly" is exact.
const noNegZero = (x: number): number => (Object.is(x, -0) ? 0 : x);

interface ParamInfo { name: string; lo: number; hi: number; integer?: boolean }

function payload(): fc.Arbitrary<SharedRun> {
  const optimisers = Object.keys((d.optimisers as { defaults: Record<string, unknown> }).defaults);
  const table = d.params as unknown as ParamInfo[];
  const configSpec = (name: string): ParamInfo => {
    const p = d.config.find((q) => q.name === name);
    if (!p) throw new Error(`describe().config has no ${name}`);
    return p;
  };
  const extra = ["springs", "attachments"];
  const goals = d.model.goals.length;
  const number = (lo: number, hi: number): fc.Arbitrary<number> =>
    fc.double({ min: lo, max: hi, noNaN: true, noDefaultInfinity: true }).map(noNegZero);
  const engineParam = (p: ParamInfo): fc.Arbitrary<number> =>
    p.integer ? fc.integer({ min: Math.ceil(p.lo), max: Math.floor(p.hi) }) : number(p.lo, p.hi);
  return fc.subarray(extra).chain((more) => {
    const groups = ["network", ...extra.filter((g) => more.includes(g))];
    const genes = layoutGenes(d, groups.join(","));
    const config = fc.record({
      optimiser: fc.constantFrom(...optimisers),
      groups: fc.constant(groups),
      // the run configuration's fields, in pysim's ranges (describe().config)
      population: engineParam(configSpec("population")),
      iterations: engineParam(configSpec("iterations")),
      seed: engineParam(configSpec("seed")),
      // pysim checks names and ranges; the codec carries numbers and groups of numbers
      optimiserParams: fc.dictionary(fc.string({ minLength: 1, maxLength: 12 }),
        fc.oneof(number(-1e6, 1e6), fc.dictionary(fc.string({ minLength: 1, maxLength: 8 }), number(-1e3, 1e3), { maxKeys: 3, noNullPrototype: true })),
        { minKeys: 1, maxKeys: 4, noNullPrototype: true }),
      params: fc.subarray(table, { minLength: 1, maxLength: 5 }).chain((ps) =>
        fc.tuple(...ps.map(engineParam)).map((vs) => Object.fromEntries(ps.map((p, i) => [p.name, vs[i] ?? NaN])))),
    }, { requiredKeys: ["optimiser", "groups", "population", "iterations", "seed"], noNullPrototype: true });
    const fitness = fc.option(number(0, Number.MAX_VALUE), { nil: null });
    const best = fc.option(fc.record({
      genome: fc.tuple(...genes.map((g) => number(g.lo, g.hi))),
      fitness,
      perGoal: fc.option(fc.array(number(0, Number.MAX_VALUE), { minLength: goals, maxLength: goals }), { nil: null }),
    }, { noNullPrototype: true }), { nil: null });
    return fc.record({ config, best }, { noNullPrototype: true });
  });
}

/** Decoded to a valid payload, or refused with a FieldError naming a field: nothing else. */
function decodedOrRefused(text: string, tally: Map<string, number>): void {
  let run: SharedRun;
  try {
    run = decodeLink(text, d);
  } catch (e) {
    if (!(e instanceof FieldError)) throw new Error(`not a FieldError: ${String(e)} for ${text.slice(0, 200)}`, { cause: e });
    // the message leads with the field or the object holding it ("config: missing field(s)
    // optimiser" for config.optimiser; "link: ..." for the text or the payload's root)
    const lead = e.message.split(/[:=\s]/)[0] ?? "";
    const named = typeof e.field === "string" && e.field.length > 0 && e.message.length < 1000
      && (e.message.startsWith(e.field) || lead === "link" || e.field === lead
        || e.field.startsWith(`${lead}.`) || e.field.startsWith(`${lead}[`));
    if (!named) throw new Error(`a FieldError that does not name its field: field ${JSON.stringify(e.field)}, message ${e.message.slice(0, 300)}`, { cause: e });
    const key = `refused ${e.field.split(/[.[]/)[0] ?? ""}`;
    tally.set(key, (tally.get(key) ?? 0) + 1);
    return;
  }
  same(decodeLink(encodeLink(run), d), run, "an accepted link that does not re-encode to itself");
  tally.set("accepted", (tally.get("accepted") ?? 0) + 1);
}

// Plain checks inside the properties: a Playwright expect() records a step per call, and
// 40,000 of them in one test make it crawl. Deep strict equality: -0 is not 0, NaN is NaN.
function same(got: unknown, want: unknown, what: string): void {
  if (!isDeepStrictEqual(got, want)) {
    throw new Error(`${what}:\n got  ${JSON.stringify(got).slice(0, 400)}\n want ${JSON.stringify(want).slice(0, 400)}`);
  }
}

const show = (tally: Map<string, number>): string =>
  [...tally].sort().map(([k, v]) => `${k} ${v}`).join(", ");

test("10,000 generated payloads round-trip exactly", () => {
  let n = 0;
  fc.assert(fc.property(payload(), (run) => {
    n++;
    const text = encodeLink(run);
    if (!/^1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/.test(text)) throw new Error(`not a link: ${text.slice(0, 100)}`);
    same(decodeLink(text, d), run, "a payload that does not round-trip");
  }), { numRuns: ROUND_TRIPS, seed: SEED, endOnFailure: true });
  expect(n).toBeGreaterThanOrEqual(ROUND_TRIPS);
  console.log(`share link: ${n} generated payloads round-tripped exactly`);
});

test("10,000 mutated links are decoded to a valid payload or refused naming a field", () => {
  const tally = new Map<string, number>();
  const url = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.";
  const char = fc.oneof(fc.constantFrom(...url.split("")), fc.string({ unit: "binary", minLength: 1, maxLength: 1 }));

  // 1. the text of a valid link, cut short or with characters changed, inserted, deleted
  const textEdit = fc.tuple(payload(), fc.array(fc.tuple(fc.constantFrom("cut", "set", "insert", "delete"), fc.nat(), char),
    { minLength: 1, maxLength: 3 })).map(([run, edits]) => {
    let t = encodeLink(run);
    for (const [op, at, c] of edits) {
      const i = t.length ? at % t.length : 0;
      if (op === "cut") t = t.slice(0, i);
      else if (op === "set") t = t.slice(0, i) + c + t.slice(i + 1);
      else if (op === "insert") t = t.slice(0, i) + c + t.slice(i);
      else t = t.slice(0, i) + t.slice(i + 1);
    }
    return t;
  });

  // 2. a valid payload changed as JSON and re-encoded with a correct checksum
  // deep nesting is spliced into the JSON text (JSON.stringify of it would overflow the stack)
  const deep = fc.constantFrom(1_000, 10_000, 60_000).map((n) => `${DEEP}${n}`);
  const anyValue: fc.Arbitrary<unknown> = fc.oneof(
    fc.jsonValue({ maxDepth: 3 }),
    fc.constantFrom(null, true, false, 0, -1, 1.5, 2 ** 53, 2 ** 64, -(2 ** 64), 1e308, -1e308, 5e-324, "", "1", "network"),
    fc.string({ maxLength: 30 }), fc.string({ minLength: 20_000, maxLength: 30_000, unit: "binary-ascii" }), deep);
  const jsonEdit = fc.tuple(payload(), fc.array(fc.tuple(fc.constantFrom("set", "delete", "add", "grow", "shrink"),
    fc.array(fc.nat(), { minLength: 1, maxLength: 4 }), anyValue), { minLength: 1, maxLength: 3 }))
    .map(([run, edits]) => {
      let p: unknown = JSON.parse(JSON.stringify({ v: 1, config: run.config, best: run.best }));
      for (const [op, path, value] of edits) p = edit(p, op, path, value);
      return linkOfJson(spliceDeep(JSON.stringify(p)));
    });

  // 3. any text: random link-shaped strings and random JSON with a valid checksum
  const anyText = fc.oneof(
    fc.string({ maxLength: 200 }),
    fc.tuple(fc.string({ unit: fc.constantFrom(...url.split("")), maxLength: 300 }), fc.stringMatching(/^[0-9a-f]{8}$/))
      .map(([b, h]) => `1.${b}.${h}`),
    fc.jsonValue({ maxDepth: 4 }).map((v) => linkOfJson(JSON.stringify(v))),
    fc.record({ v: anyValue, config: anyValue, best: anyValue }, { noNullPrototype: true }).map((p) => linkOfJson(spliceDeep(JSON.stringify(p)))));

  const kinds: [string, fc.Arbitrary<string>, number][] = [
    ["link text edits", textEdit, 3_000], ["payload JSON edits", jsonEdit, 5_000], ["any text", anyText, 2_000]];
  let total = 0;
  for (const [kind, arb, runs] of kinds) {
    fc.assert(fc.property(arb, (text) => { total++; decodedOrRefused(text, tally); }),
      { numRuns: runs, seed: SEED + runs, endOnFailure: true });
    console.log(`share link, ${kind}: ${runs} inputs`);
  }
  expect(total).toBeGreaterThanOrEqual(MUTATIONS);
  expect(tally.get("accepted") ?? 0).toBeGreaterThan(0);
  console.log(`share link: ${total} mutated links: ${show(tally)}`);
});

test("2,000 share URLs with lock= are read with every unknown name reported and round-trip", () => {
  // What a page gets: a share link's ?run= (generated payloads) with a lesson's ?lock= of
  // groups, pysim's names, near misses and any text, read as the page reads it once
  // pysim's names are known (url/state.ts parseState with controlNames).
  const names = lockableNames(d);
  const known = new Set([...Object.keys(LOCK_GROUPS), ...names]);
  const ctx = { cellIds: ["fish", "springs", "water", "brain", "evolution", "results", "share"], controlNames: names };
  const lockName = fc.oneof(fc.constantFrom(...known), fc.constantFrom("gills", "Genes", "k2", "population ", ""),
    fc.string({ maxLength: 12 }), fc.stringMatching(/^[a-z_]{1,10}$/));
  let n = 0;
  let reported = 0;
  fc.assert(fc.property(payload(), fc.array(lockName, { maxLength: 6 }), (run, locks) => {
    n++;
    const token = encodeLink(run);
    const q = new URLSearchParams({ run: token, lock: locks.join(",") });
    const { values, problems } = parseState(`?${q.toString()}`, ctx);
    same(values.run, token, "the share link's text, changed by the URL");
    same(decodeLink(values.run, d), run, "the share link beside a lock list does not decode to its payload");
    // the names the page reads: a generated name may hold commas itself
    const asked = [...new Set(locks.join(",").split(",").map((l) => l.trim()).filter((l) => l !== ""))];
    const unknown = asked.filter((l) => !known.has(l));
    same(values.lock, asked.filter((l) => known.has(l)), "the locked names are the known ones asked for");
    if (unknown.length) {
      reported++;
      const p = problems.find((x) => x.field === "lock");
      if (!p || problems.length !== 1) throw new Error(`lock=${locks.join(",")}: no single lock problem: ${JSON.stringify(problems)}`);
      for (const u of unknown) if (!p.message.includes(`"${u}"`)) throw new Error(`lock problem does not name "${u}": ${p.message}`);
    } else same(problems, [], "problems for known lock names");
    // written back (formatState) and read again: the same values, nothing reported
    same(parseState(formatState(values), ctx), { values, problems: [] }, "a URL state that does not round-trip");
  }), { numRuns: 2_000, seed: SEED, endOnFailure: true });
  expect(reported).toBeGreaterThan(0);
  console.log(`share link with lock=: ${n} URLs read, ${reported} with unknown lock names reported`);
});

const DEEP = "\u0001deep:";
/** The JSON text with each DEEP marker string replaced by that many nested lists. */
const spliceDeep = (json: string): string =>
  json.replace(/"\\u0001deep:(\d+)"/g, (_, n: string) => "[".repeat(Number(n)) + "]".repeat(Number(n)));

/** One JSON edit at the place `path` leads to (each step picks a child, modulo). */
function edit(root: unknown, op: string, path: number[], value: unknown): unknown {
  let parent: Record<string, unknown> | unknown[] | null = null;
  let key: string | number = "";
  let node: unknown = root;
  for (const step of path) {
    if (node === null || typeof node !== "object") break;
    const keys: (string | number)[] = Array.isArray(node) ? node.map((_, i) => i) : Object.keys(node);
    if (!keys.length) break;
    parent = node as Record<string, unknown> | unknown[];
    key = keys[step % keys.length] ?? key;
    node = (parent as Record<string | number, unknown>)[key];
  }
  if (parent === null) return op === "set" ? value : root;
  const p = parent as Record<string | number, unknown>;
  if (op === "set") p[key] = value;
  else if (op === "delete") {
    if (Array.isArray(parent)) parent.splice(key as number, 1);
    else Reflect.deleteProperty(p, key);
  } else if (op === "add" && node !== null && typeof node === "object" && !Array.isArray(node)) {
    (node as Record<string, unknown>)[["colour", "__proto__", "v", "genome", "k"][path.length % 5] ?? "k"] = value;
  } else if (op === "grow" && Array.isArray(node)) node.push(node.length ? node[node.length - 1] : value);
  else if (op === "shrink" && Array.isArray(node)) node.pop();
  else p[key] = value;
  return root;
}
