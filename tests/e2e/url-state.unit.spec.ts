// The URL schema (web/src/url/state.ts) on its own, in Node: the lesson link's ?lock=
// (groups and pysim's names, unknown names listed as URL problems and the rest kept, the
// late check once pysim's names are known), round trips, and docs/teaching.md's table of URL
// flags, which must equal flagTable() (the schema's own text), so the two cannot drift.
import { readFileSync, writeFileSync } from "node:fs";
import { expect, test } from "@playwright/test";
import { LOCK_GROUPS, SCHEMA, UrlState, flagTable, formatState, lockableNames, parseState } from "../../web/src/url/state";
import { describePysim } from "./share-link-fixtures";
import { must } from "./must";

const cellIds = ["fish", "springs", "water", "brain", "evolution", "results", "share"];
let names: string[];

test.beforeAll(() => {
  names = lockableNames(describePysim());
});

test("lockable names are the groups and pysim's names (engine, drives, optimisers)", () => {
  expect(Object.keys(LOCK_GROUPS)).toEqual(["genes", "optimiser", "population", "iterations", "seed"]);
  for (const n of ["k", "b", "rho", "water", "amplitude", "z", "w", "c1", "elite_frac", "patience"]) expect(names).toContain(n);
  for (const n of Object.keys(LOCK_GROUPS)) expect(names).not.toContain(n); // population is a group
});

test("?lock= keeps known names and lists unknown ones among the URL problems", () => {
  const ok = parseState("?lock=genes,optimiser,population,k", { cellIds, controlNames: names });
  expect(ok.problems).toEqual([]);
  expect(ok.values.lock).toEqual(["genes", "optimiser", "population", "k"]);

  const bad = parseState("?lock=genes,gills,k,genes", { cellIds, controlNames: names });
  expect(bad.values.lock).toEqual(["genes", "k"]); // the rest still locked, duplicates dropped
  expect(bad.problems).toHaveLength(1);
  const p = must(bad.problems[0], "a problem");
  expect(p.field).toBe("lock");
  expect(p.raw).toBe("genes,gills,k,genes");
  expect(p.message).toContain('URL field "lock" = "genes,gills,k,genes" (unknown control "gills"; still locked: genes, k): allowed ');
  expect(p.message).toContain("allowed a comma-separated list of genes, optimiser, population, iterations, seed, or any of pysim's parameter names (rho, g,");
  expect(p.message).toMatch(/Using genes,k\.$/);

  const none = parseState("?lock=gills", { cellIds, controlNames: names });
  expect(none.values.lock).toEqual([]);
  expect(none.problems[0]?.message).toMatch(/Using none\.$/);
  expect(parseState("?lock=a%20b", { cellIds, controlNames: names }).problems[0]?.field).toBe("lock");
});

test("before pysim's names are known, well-formed names wait; recheck lists the unknown", () => {
  const url = new UrlState("?lock=seed,gills&large=1", { cellIds }, false);
  expect(url.problems).toEqual([]);
  expect(url.get("lock")).toEqual(["seed", "gills"]);
  url.set("large", false); // set since the start: kept through the recheck
  let told = 0;
  url.onProblems(() => told++);
  url.recheck({ controlNames: names });
  expect(told).toBe(1);
  expect(url.problems.map((p) => p.field)).toEqual(["lock"]);
  expect(url.get("lock")).toEqual(["seed"]);
  expect(url.get("large")).toBe(false);
  expect(url.initial.large).toBe(true); // the link's state, for "Reset to the lesson"
  expect(url.initial.lock).toEqual(["seed"]);
  // a bad character is refused at once, names or not
  expect(new UrlState("?lock=seed,<b>", { cellIds }, false).problems[0]?.field).toBe("lock");
});

test("the lock list round-trips through the query string, with a share link", () => {
  const { values } = parseState("?lock=genes,k&run=1.abc.01234567&hide=water", { cellIds, controlNames: names });
  const q = formatState(values);
  expect(q).toBe("?hide=water&lock=genes%2Ck&run=1.abc.01234567");
  expect(parseState(q, { cellIds, controlNames: names })).toEqual({ values, problems: [] });
});

// UPDATE_DOCS=1 writes flagTable() into docs/teaching.md first (after a change to the schema).
test("docs/teaching.md's table of URL flags is the schema's (flagTable)", () => {
  const DOC = "docs/teaching.md";
  const TABLE = /(<!-- url-flags:start[^>]*-->\n)([\s\S]*?)(<!-- url-flags:end -->)/;
  if (process.env["UPDATE_DOCS"]) {
    writeFileSync(DOC, readFileSync(DOC, "utf8").replace(TABLE, (_, a: string, _b, c: string) => `${a}${flagTable()}\n${c}`));
  }
  const m = TABLE.exec(readFileSync(DOC, "utf8"));
  expect(m, `${DOC} has the url-flags table between its markers`).not.toBeNull();
  expect(m?.[2], `${DOC}'s table is flagTable()'s output (UPDATE_DOCS=1 writes it)`).toBe(`${flagTable()}\n`);
  for (const name of Object.keys(SCHEMA)) expect(m?.[2]).toContain(`| \`${name}\` |`);
});
