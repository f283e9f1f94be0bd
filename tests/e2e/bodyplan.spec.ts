// Experiment 4 (the evolved body plan, beyond the paper) in the page: the gallery's
// experiment-4 fish has its springs drawn wherever they attach (2 per pair that exists,
// none for an absent pair) and swims; the brain cell draws its 16-8-6 network; its share
// link has version 2 and opens to the same genome; a version-1 link still opens; a link
// whose plan has no spring pair, or a version-1 link holding the body plan, is refused
// naming the field with the page intact; the body-plan toggle gives 258 genes.
import type {} from "../../web/src/app";
import { readFileSync } from "node:fs";
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { encodeLink } from "../../web/src/features/share/link";
import { openNotebook, openSharedNotebook, showCell } from "./notebook-helpers";
import { withPayload } from "./share-link-fixtures";
import { waitAttr } from "./wait";
import type { Watch } from "./watch";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;
let seen: Watch;

test.beforeAll(async ({ browser }) => {
  ({ context, page, seen } = await openSharedNotebook(browser, { width: 1366, height: 900 }));
});

test.afterAll(async () => { await context.close(); });

interface GenomeFile { groups: string[]; names: string[]; values: number[]; fitness: number; per_goal: number[] }
const file = (name: string): GenomeFile => JSON.parse(readFileSync(`public/genomes/${name}.json`, "utf8")) as GenomeFile;
const exp4 = file("exp4");
/** The pairs the experiment-4 genome has: its "on" genes at 0.5 or more (pysim's ON_AT). */
const onGenes = exp4.names.flatMap((n, i) => (/^on\d+$/.test(n) ? [i] : []));
const pairs = onGenes.filter((i) => (exp4.values[i] ?? 0) >= 0.5).length;

/** A share link token of a genome file, as "Copy link" makes it (population 20: not the page's own 50). */
function token(g: GenomeFile): string {
  return encodeLink({
    config: { optimiser: "hybrid", groups: g.groups, population: 20, iterations: 60, seed: 2 },
    best: { genome: g.values, fitness: g.fitness, perGoal: g.per_goal },
  });
}

/** The springs drawn on the share cell's fish and whether it plays. */
const shareView = (p: Page): Promise<{ drawn: number; playing: boolean }> => p.evaluate(() => {
  const v = (window.fishApp.cells["share"] as { view: { springsDrawn(f?: number): number; player: { playing: boolean } } }).view;
  return { drawn: v.springsDrawn(0), playing: v.player.playing };
});

test("the experiment-4 gallery fish: its springs drawn where they attach, its 16-8-6 network, and it swims", async () => {
  expect(onGenes).toHaveLength(6);
  expect(pairs).toBeGreaterThan(0);
  expect(pairs).toBeLessThanOrEqual(6); // absent pairs, if any, are not drawn (the count below)
  const share = page.locator("#cell-share");
  await showCell(share);
  await waitAttr(share.locator(".widget"), "data-gallery", "4", "the 4 gallery genomes simulated");
  await share.locator('button[name="gallery-exp4"]').click();
  await expect(share.locator(".share-check")).toContainText("gallery: Experiment 4");
  expect(await shareView(page)).toEqual({ drawn: 2 * pairs, playing: true });
  // simulated in the page to the fitness it was stored with
  await expect(share.locator(".share-check")).toHaveText(/fitness (\S+) \(stored \1\)/);
  // it swims: its head moves more than a metre in the trial towards goal 0
  const moved = await page.evaluate(() => {
    const entries = (window.fishApp.cells["share"] as { gallery: { file: string; trajectory: { head: Float64Array; frames: number; fish: number } | null }[] }).gallery;
    const t = entries.find((e) => e.file === "exp4.json")?.trajectory;
    if (!t) return NaN;
    const last = (t.frames - 1) * t.fish * 2; // fish 0 (goal 0)
    return Math.hypot((t.head[last] ?? NaN) - (t.head[0] ?? NaN), (t.head[last + 1] ?? NaN) - (t.head[1] ?? NaN));
  });
  expect(moved).toBeGreaterThan(1);
  // the results cell shows it with its springs
  const results = page.locator("#cell-results");
  await showCell(results);
  await waitAttr(results.locator(".widget"), "data-shown", "gallery: Experiment 4", "the results cell showing experiment 4");
  // the brain cell draws its network: 16 inputs, 8 hidden, 6 outputs
  const brain = page.locator("#cell-brain");
  await showCell(brain);
  await expect(brain.locator("svg.network")).toHaveAttribute("aria-label", "a 16-8-6 neural network");
  await expect(brain.locator("svg.network circle")).toHaveCount(16 + 8 + 6);
  expect(seen.errors).toEqual([]);
});

test("its share link has version 2 and opens to the same fish; a version-1 link still opens", async () => {
  const link = token(exp4);
  expect(link).toMatch(/^2\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
  const other = await context.newPage();
  await openNotebook(other, `?run=${link}`);
  const share = other.locator("#cell-share");
  await waitAttr(share.locator(".share-check"), "data-match", "true", "the linked experiment-4 genome re-simulated to its fitness");
  await expect(share.locator(".share-message")).toBeEmpty();
  expect((await shareView(other)).drawn).toBe(2 * pairs);
  await showCell(other.locator("#cell-evolution"));
  await expect(other.locator("#cell-evolution .evo-form")).toHaveAttribute("data-genome-length", "258");
  await expect(other.locator('#cell-evolution input[name="population"]')).toHaveValue("20");
  // "Copy link" makes a version-2 link of it again
  await share.locator('button[name="copy"]').click();
  const copied = new URL(await share.locator('input[name="link"]').inputValue()).searchParams.get("run");
  expect(copied).toMatch(/^2\./);
  await other.close();

  const old = token(file("exp3"));
  expect(old).toMatch(/^1\./); // experiments 1-3: links as before
  const third = await context.newPage();
  await openNotebook(third, `?run=${old}`);
  await waitAttr(third.locator("#cell-share .share-check"), "data-match", "true", "the version-1 link's genome re-simulated");
  expect((await shareView(third)).drawn).toBe(6);
  await third.close();
});

test("a link whose body plan has no spring pair is refused naming the field; the page goes on", async () => {
  const none = { ...exp4, values: exp4.values.map((v, i) => (onGenes.includes(i) ? 0.1 : v)) };
  const other = await context.newPage();
  await openNotebook(other, `?run=${token(none)}`);
  const msg = other.locator("#cell-share .share-message");
  await expect(msg).toContainText("This link could not be used");
  await expect(msg).toContainText(`genome[${String(onGenes[0])}] = `);
  await expect(msg).toContainText("allowed at least one of on0..on5 in [0.5, 1] (a spring pair that exists)");
  // nothing was taken from the link: the evolution cell keeps its own settings, the gallery plays
  await showCell(other.locator("#cell-evolution"));
  await expect(other.locator('#cell-evolution input[name="population"]')).toHaveValue("50");
  await expect(other.locator("#cell-evolution .evo-form")).toHaveAttribute("data-genome-length", "126");
  await other.locator("#cell-share .widget[data-gallery='4'] button[name='gallery-exp4']").click();
  await showCell(other.locator("#cell-results"));
  await waitAttr(other.locator("#cell-results .widget"), "data-shown", "gallery: Experiment 4", "the results cell showing experiment 4");
  await other.close();

  // a body-plan gene out of range, and a version-1 link holding the body plan: refused by the page's codec
  const span = exp4.names.indexOf("span2");
  const wide = { ...exp4, values: exp4.values.map((v, i) => (i === span ? 7 : v)) };
  const third = await context.newPage();
  await openNotebook(third, `?run=${token(wide)}`);
  await expect(third.locator("#cell-share .share-message")).toContainText(`best.genome[${String(span)}] = 7: allowed a number in [1, 6] joints (gene span2)`);
  const v1 = withPayload({
    v: 1, config: { optimiser: "hybrid", groups: exp4.groups, population: 20, iterations: 60, seed: 2 },
    best: { genome: exp4.values, fitness: exp4.fitness, perGoal: exp4.per_goal },
  });
  await openNotebook(third, `?run=${v1}`);
  await expect(third.locator("#cell-share .share-message")).toContainText("v = 1: a link whose genes hold the body plan has version 2; allowed: [2]");
  // in Japanese: the field, and pysim's allowed values in the page's words
  await openNotebook(third, `?lang=ja&run=${token(none)}`);
  const ja = third.locator("#cell-share .share-message");
  await expect(ja).toContainText(`genome[${String(onGenes[0])}]`);
  await expect(ja).toContainText("on0..on5 のうち少なくとも 1 つが [0.5, 1] の範囲（存在するバネ対）");
  await third.close();

  // a genome file whose plan has no spring pair: refused naming the field, nothing changed
  const share = page.locator("#cell-share");
  await showCell(share);
  const shown = await page.locator("#cell-results .widget").getAttribute("data-shown");
  await share.locator('input[name="import"]').setInputFiles({
    name: "no-springs.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(none)),
  });
  const msg2 = share.locator(".share-message");
  await expect(msg2).toContainText(`values[${String(onGenes[0])}]`);
  await expect(msg2).toContainText("Nothing was changed");
  expect(await page.locator("#cell-results .widget").getAttribute("data-shown")).toBe(shown);
});

test("the body-plan toggle and the experiment-4 preset give pysim's 258 genes", async () => {
  const cell = page.locator("#cell-evolution");
  await showCell(cell);
  const form = cell.locator(".evo-form");
  await cell.locator('button[data-experiment="3"]').click();
  await expect(form).toHaveAttribute("data-genome-length", "144");
  await expect(cell.locator('input[name="group-bodyplan"]')).toBeVisible();
  await expect(cell.locator('label:has(input[name="group-bodyplan"])')).toContainText("body plan");
  await cell.locator('input[name="group-bodyplan"]').check();
  await expect(form).toHaveAttribute("data-genome-length", "258");
  await expect(cell.locator(".genome-length")).toContainText("experiment 4");
  await cell.locator('input[name="group-bodyplan"]').uncheck();
  await expect(form).toHaveAttribute("data-genome-length", "144");
  await cell.locator('button[data-experiment="4"]').click();
  await expect(form).toHaveAttribute("data-genome-length", "258");
  await expect(cell.locator('button[data-experiment="4"]')).toHaveAttribute("aria-pressed", "true");
  await expect(cell.locator('input[name="group-bodyplan"]')).toBeChecked();
});
