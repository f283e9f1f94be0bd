// Compared runs and CSV exports (issue 13, items 4 and 5): a short evolution and an
// imported run file (docs/runs) overlaid in the fitness chart with a legend entry each and
// their settings on hover; the optimiser shoot-out's three runs; the statistics and
// trajectory CSV downloads, parsed, with the columns of docs/csv.md (pysim/export.py).
import type {} from "../../web/src/app";
import { readFile } from "node:fs/promises";
import { expect, test, type BrowserContext, type Download, type Locator, type Page } from "@playwright/test";
import { openSharedNotebook, showCell } from "./notebook-helpers";
import { waitAttr, waitFor } from "./wait";
import type { Watch } from "./watch";
import { must } from "./must";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;
let seen: Watch;

const STATISTICS = [
  "iteration", "phase", "best", "best_so_far", "mean", "seconds", "best_goal0", "best_goal1", "best_goal2", "best_goal3",
];

async function setField(cell: Locator, name: string, value: string): Promise<void> {
  const box = cell.locator(`input[name="${name}"]`);
  await box.fill(value);
  await box.press("Enter");
  await expect(box).toHaveValue(value);
  // pysim checks the configuration before the form takes it
  const taken = (): Promise<unknown> => page.evaluate((n) => {
    const form = window.fishApp.cells.evolution?.form;
    if (!form) throw new Error("the evolution cell is not mounted");
    return (form.config as unknown as Record<string, unknown>)[n];
  }, name);
  await waitFor(taken, `the form to take ${name} = ${value}`).toBe(Number(value));
}

/** A downloaded CSV: its two comment lines, the header and the rows as records. */
async function csv(download: Download) {
  const lines = (await readFile(await download.path(), "utf8")).trimEnd().split("\n");
  const header = must(lines[2], "the CSV header").split(",");
  const rows = lines.slice(3).map((l) => Object.fromEntries(l.split(",").map((v, i) => [header[i] ?? `column ${i}`, v])));
  return { comment: must(lines[0], "the CSV comment"), units: must(lines[1], "the CSV units").replace(/^# units: /, "").split(","), header, rows };
}

const legend = (cell: Locator): Locator => cell.locator('.evo-chart .plot-key[data-key^="run-"]');

test.beforeAll(async ({ browser }) => {
  ({ context, page, seen } = await openSharedNotebook(browser, { width: 1366, height: 900 }));
});

test.afterAll(async () => { await context.close(); });

test("a short evolution and an imported run file: two legend entries with their settings on hover", async () => {
  const cell = page.locator("#cell-evolution");
  await showCell(cell);
  await setField(cell, "population", "4");
  await setField(cell, "iterations", "3");
  await cell.locator('button[name="run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "done", "the 3-iteration evolution to finish");
  await expect(legend(cell)).toHaveCount(1);
  await cell.locator('input[name="compare-file-input"]').setInputFiles("docs/runs/exp1-seed0.json");
  await expect(legend(cell), "the run file overlaid beside the current run").toHaveCount(2);
  await expect(cell.locator(".evo-compare")).toHaveAttribute("data-compared", "1");
  const keys = legend(cell);
  await expect(keys.nth(0)).toHaveText("best so far: hybrid, seed 0");
  await expect(keys.nth(0)).toHaveAttribute("title", /population: 4\niterations: 3 of 3\nseed: 0/);
  await expect(keys.nth(1)).toHaveText("hybrid, seed 0");
  const imported = await keys.nth(1).getAttribute("title");
  expect(imported).toContain("the file exp1-seed0.json");
  expect(imported).toContain("experiment 1, genes: network");
  expect(imported).toContain("population: 50\niterations: 500 of 500\nseed: 0");
  const points = await page.evaluate(() => {
    const p = (window.fishApp.cells["evolution"] as { chart: { plot: { length(i: number): number } } }).chart.plot;
    return [p.length(0), p.length(2)];
  });
  expect(points).toEqual([3, 500]);
});

test("the statistics CSV of the run parses with the documented columns and the run's numbers", async () => {
  const cell = page.locator("#cell-evolution");
  const [download] = await Promise.all([page.waitForEvent("download"), cell.locator('button[name="statistics-csv"]').click()]);
  expect(download.suggestedFilename()).toBe("statistics-hybrid-seed0-it3.csv");
  const { comment, units, header, rows } = await csv(download);
  expect(comment).toMatch(/^# pysim \d+\.\d+\.\d+ export of the page's evolution run \(hybrid, seed 0\), schema csv-1, statistics$/);
  expect(header).toEqual(STATISTICS);
  expect(units).toEqual(["1", "-", "1", "1", "1", "s", "1", "1", "1", "1"]);
  expect(rows.map((r) => r["iteration"])).toEqual(["1", "2", "3"]);
  const history = await page.evaluate(() =>
    (window.fishApp.cells["evolution"] as { session: { history: { best: number[]; mean: number[] } } }).session.history);
  expect(rows.map((r) => Number(r["best"]))).toEqual(history.best);
  expect(rows.map((r) => Number(r["mean"]))).toEqual(history.mean);
  for (const r of rows) {
    // the live run recorded each iteration's best per goal; their product is its fitness
    const product = [0, 1, 2, 3].reduce((p, g) => p * Number(r[`best_goal${g}`]), 1);
    expect(product / Number(r["best"])).toBeCloseTo(1, 9);
  }
});

test("the trajectory CSV of the genome shown in the results cell parses with the documented columns", async () => {
  const results = page.locator("#cell-results");
  await showCell(results);
  await waitAttr(results.locator(".widget"), "data-shown", /^evolution/, "the results cell to show the evolution's best");
  const [download] = await Promise.all([page.waitForEvent("download"), results.locator('button[name="trajectory-csv"]').click()]);
  const { comment, units, header, rows } = await csv(download);
  expect(comment).toMatch(/export of evolution, iteration \d, schema csv-1, trajectory$/);
  expect(header.slice(0, 6)).toEqual(["goal", "t", "com_x", "com_y", "head_x", "head_y"]);
  expect(header.slice(6, 11)).toEqual(["joint1", "joint2", "joint3", "joint4", "joint5"]);
  expect(header.slice(-2)).toEqual(["f_D", "f_T"]);
  expect(header).toHaveLength(25);
  expect(units.slice(17, 23)).toEqual(["N", "N", "N", "N", "N", "N"]);
  expect(rows).toHaveLength(4 * 301);
  expect(rows[0]?.["f_D"]).toBe("");
  // per goal, the sum of f_D + f_T is that goal's fitness (eq. 10), as the results cell shows it
  const perGoal = await page.evaluate(() =>
    (window.fishApp.cells["results"] as { analysis: { perGoal: number[] } }).analysis.perGoal);
  for (const g of [0, 1, 2, 3]) {
    const sum = rows.filter((r) => r["goal"] === String(g)).slice(1).reduce((s, r) => s + Number(r["f_D"]) + Number(r["f_T"]), 0);
    expect(sum / (perGoal[g] ?? NaN)).toBeCloseTo(1, 9);
  }
});

test("the optimiser shoot-out runs PSO, GA and hybrid from one seed and overlays them", async () => {
  const cell = page.locator("#cell-evolution");
  await showCell(cell);
  await cell.locator('button[name="shoot-out"]').click();
  await waitAttr(cell.locator(".evo-compare"), "data-shooting", "false", "the three shoot-out runs to finish");
  await expect(cell.locator(".cell-status")).toContainText("Shoot-out done: PSO, GA, hybrid from seed 0, 12 fitness evaluations each");
  await expect(legend(cell)).toHaveText(["best so far: hybrid, seed 0", "PSO, seed 0", "GA, seed 0"]);
  await expect(legend(cell).nth(1)).toHaveAttribute("title", /optimiser: pso\n.*\npopulation: 4\niterations: 3 of 3\nseed: 0/);
  await expect(legend(cell).nth(2)).toHaveAttribute("title", /optimiser: ga\n/);
  expect(seen.errors).toEqual([]);
});
