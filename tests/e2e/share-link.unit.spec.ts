// The share-link codec (web/src/features/share/link.ts) on its own, in Node: round trip, size,
// and every kind of bad link refused with a message naming the field. The layouts and
// parameter table come from pysim (describe), as in the page.
import { expect, test } from "@playwright/test";
import { deflateSync } from "fflate";
import type { Description } from "../../web/src/protocol";
import { FieldError } from "../../web/src/fields/error";
import { decodeLink, encodeLink, type SharedRun } from "../../web/src/features/share/link";
import { LINK_FIXTURES, describePysim, layoutGenes as genesOf, withPayload } from "./share-link-fixtures";

let d: Description;

test.beforeAll(() => {
  d = describePysim();
});

const layoutGenes = (groups: string): ReturnType<typeof genesOf> => genesOf(d, groups);

function sample(groups = "network,springs,attachments"): SharedRun {
  const genome = layoutGenes(groups).map((g, i) => g.startLo + ((i * 0.618) % 1) * (g.startHi - g.startLo) + 1e-13 * i);
  return {
    config: {
      optimiser: "hybrid", groups: groups.split(","), population: 50, iterations: 500, seed: 12345,
      optimiserParams: { patience: 12 }, params: { k: 6000, strips: 4 },
    },
    best: { genome, fitness: 1.2345678901234567e9, perGoal: [301.5, 200.25, 150.125, 120.0625] },
  };
}

function fails(text: string): string {
  try {
    decodeLink(text, d);
  } catch (e) {
    expect(e).toBeInstanceOf(FieldError);
    return (e as Error).message;
  }
  throw new Error("decoded a bad link");
}

test("round trip keeps every number exactly; a paper-scale link stays short", () => {
  const run = sample();
  const text = encodeLink(run);
  expect(text).toMatch(/^1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
  expect(text.length).toBeLessThan(4000);
  expect(decodeLink(text, d)).toEqual(run);
  const small = sample("network");
  small.best = null;
  delete small.config.params;
  expect(decodeLink(encodeLink(small), d)).toEqual(small);
});

test("truncated, corrupted, foreign and hostile links are refused with a clear message", () => {
  const text = encodeLink(sample());
  expect(fails("")).toContain("empty");
  expect(fails(text.slice(0, text.length - 12))).toContain("cut short");
  expect(fails(text.slice(0, 200) + text.slice(-9))).toMatch(/truncated|checksum/);
  const mid = text.length >> 1;
  const flipped = text.slice(0, mid) + (text[mid] === "A" ? "B" : "A") + text.slice(mid + 1);
  expect(fails(flipped)).toMatch(/corrupted|checksum|truncated/);
  expect(fails("3." + text.slice(2))).toContain("allowed: [1, 2]");
  expect(fails("1.ab$cd.00000000")).toContain("URL-safe");
  expect(fails("x".repeat(30_000))).toContain("at most");
  // A zip bomb: a small link that inflates to megabytes.
  const bomb = deflateSync(new Uint8Array(5_000_000).fill(32), { level: 9 });
  let s = "";
  for (const b of bomb) s += String.fromCharCode(b);
  const bombText = `1.${btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "")}.00000000`;
  expect(bombText.length).toBeLessThan(20_000);
  expect(fails(bombText)).toContain("refused");
  // A syntactically fine link with a bad payload (re-encoded with a valid checksum).
  const good = JSON.parse(JSON.stringify({ v: 1, ...sample() })) as { v: number; config: Record<string, unknown>; best: { genome: number[]; perGoal: unknown } };
  expect(decodeLink(withPayload(good), d)).toEqual(sample());
  const bad = (edit: (p: typeof good) => void): string => {
    const p = JSON.parse(JSON.stringify(good)) as typeof good;
    edit(p);
    return fails(withPayload(p));
  };
  expect(bad((p) => { p.best.genome[130] = 25000; })).toBe(
    "best.genome[130] = 25000: allowed a number in [1000, 20000] N/m (gene k2)");
  expect(bad((p) => { p.best.genome.pop(); })).toContain("expected 144 numbers");
  expect(bad((p) => { p.config["optimiser"] = "sgd"; })).toContain("config.optimiser");
  expect(bad((p) => { p.config["groups"] = ["legs"]; })).toContain("config.groups");
  expect(bad((p) => { p.config["population"] = 2.5; })).toContain("config.population");
  expect(bad((p) => { p.config["params"] = { sigma: 9 }; })).toContain("config.params.sigma = 9: allowed a number in [0, 0.5]");
  expect(bad((p) => { p.config["params"] = { warp: 1 }; })).toContain("unknown engine parameter");
  expect(bad((p) => { p.config["colour"] = "red"; })).toContain("unknown field(s) colour");
  expect(bad((p) => { p.best.perGoal = [1, 2]; })).toContain("best.perGoal");
  expect(bad((p) => { p.v = 3; })).toContain("allowed: [1]");
  expect(fails(withPayload([1, 2, 3]))).toContain("expected an object");
});

// a link made before a change opens to the same configuration and genome after it: the
// links of LINK_FIXTURES (tests/e2e/fixtures/link-made-at-<commit>.txt), each made by
// encodeLink at that commit
for (const f of LINK_FIXTURES) {
  test(`a link made by commit ${f.made}'s codec (${f.what}) still opens, unchanged`, () => {
    expect(decodeLink(f.text, d)).toEqual(f.expected);
  });
}

test("the links made before: an old codec's and the current one's, the newest made again by encodeLink", () => {
  expect(LINK_FIXTURES.map((f) => f.made)).toEqual(["7650dc7", "5380e15"]);
  const [old, now] = LINK_FIXTURES.map((f) => decodeLink(f.text, d));
  expect(old?.config.groups).toEqual(["network", "springs", "attachments"]);
  expect(now?.config).toMatchObject({ optimiser: "pso", params: { substeps: 1, integrator: 1 } });
  expect(now?.config.fitnessCode).toContain("def fitness(trace):");
  // the newest link is what the current codec makes, character for character (when the
  // codec changes, this fails: add a link made by the new one, and keep the others)
  const newest = LINK_FIXTURES.at(-1);
  expect(newest && encodeLink(decodeLink(newest.text, d))).toBe(newest?.text);
});


test("a genome with the body plan (experiment 4) makes a version-2 link; version 1 cannot hold it", () => {
  const groups = "network,springs,attachments,bodyplan";
  const run = sample(groups);
  const text = encodeLink(run);
  expect(text).toMatch(/^2\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
  expect(decodeLink(text, d)).toEqual(run);
  expect(encodeLink(sample())).toMatch(/^1\./); // experiments 1-3: version 1, as before
  const v1 = withPayload({ v: 1, ...JSON.parse(JSON.stringify(run)) as object });
  expect(fails(v1)).toBe("v = 1: a link whose genes hold the body plan has version 2; allowed: [2]");
  const span = layoutGenes(groups).findIndex((g) => g.name === "span2");
  const wide = { ...run, best: { ...run.best, genome: run.best?.genome.map((v, i) => (i === span ? 7 : v)) } };
  expect(fails(encodeLink(wide as SharedRun))).toBe(`best.genome[${String(span)}] = 7: allowed a number in [1, 6] joints (gene span2)`);
});
