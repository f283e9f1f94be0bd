// The Race cell: three gallery genomes race towards goal 0 and finish in the order
// pysim gives in CPython (pinned in tests/python/test_race.py: experiment 3 at 2.43 s,
// experiment 2 at 3.08 s, experiment 1 not within the 5 s trial); a class race of share
// links with one corrupted line ranks the others, verifies their claimed fitness and
// names the bad line's field.
import type {} from "../../web/src/app";
import { readFileSync } from "node:fs";
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { encodeLink } from "../../web/src/features/share/link";
import { openSharedNotebook, showCell } from "./notebook-helpers";
import { waitAttr } from "./wait";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;

test.beforeAll(async ({ browser }) => {
  ({ context, page } = await openSharedNotebook(browser, { width: 1366, height: 900 }));
});

test.afterAll(async () => { await context.close(); });

interface GenomeFile { groups: string[]; values: number[]; fitness: number; per_goal: number[] }
const file = (name: string): GenomeFile => JSON.parse(readFileSync(`public/genomes/${name}.json`, "utf8")) as GenomeFile;

/** The share link token of a gallery genome, as "Copy link" makes it. */
function token(name: string, change: (g: GenomeFile) => void = () => {}): string {
  const g = file(name);
  change(g);
  return encodeLink({
    config: { optimiser: "hybrid", groups: g.groups, population: 50, iterations: 500, seed: 1 },
    best: { genome: g.values, fitness: g.fitness, perGoal: g.per_goal },
  });
}

test("three gallery genomes race towards goal 0 and finish in pysim's order", async () => {
  const cell = page.locator("#cell-race");
  await showCell(cell);
  const widget = cell.locator(".widget");
  await waitAttr(widget, "data-gallery", "4", "the race cell's gallery loaded and checked by pysim");
  for (const i of ["0", "1", "2"]) {
    await cell.locator('select[name="race-gallery"]').selectOption(i);
    await cell.locator('button[name="race-add-gallery"]').click();
  }
  await expect(widget).toHaveAttribute("data-entries", "3");
  await cell.locator('button[name="race-start"]').click();
  await waitAttr(widget, "data-order", "Experiment 3|Experiment 2", "the race simulated and its finish order known");
  await expect(cell.locator(".race-finish")).toHaveText(
    "Finish order towards goal 0 (ahead): Experiment 3 (2.433 s), Experiment 2 (3.083 s); not in the trial: Experiment 1.");
  const rows = cell.locator("table.race-lineup tbody tr");
  await expect(rows).toHaveCount(3);
  await expect(rows.nth(0)).toContainText("Experiment 1");
  await expect(rows.nth(0)).toContainText("did not finish");
  await expect(rows.nth(1)).toContainText("2nd");
  await expect(rows.nth(2)).toContainText("1st");
  for (let i = 0; i < 3; i++) await expect(rows.nth(i).locator("td").last()).toHaveText("yes"); // re-simulated = stored

  // one scene of three fish in lanes; at the end the labels carry the places
  const state = await page.evaluate(() => {
    const race = window.fishApp.cells["race"] as { view: { player: { frameCount: number; seek(f: number): void } }; trajectory: { fish: number; goals: Float64Array } };
    race.view.player.seek(race.view.player.frameCount - 1);
    return { fish: race.trajectory.fish, goals: Array.from(race.trajectory.goals) };
  });
  expect(state).toEqual({ fish: 3, goals: [10, -1.5, 10, 0, 10, 1.5] });
  const labels = cell.locator(".race-label");
  await expect(labels).toHaveCount(3);
  await expect(labels.nth(2)).toHaveText("Experiment 3 · 1st");
  await expect(labels.nth(1)).toHaveText("Experiment 2 · 2nd");
  await expect(labels.nth(0)).toHaveText("Experiment 1");
});

test("a class race ranks the good links, verifies them and names the corrupted line", async () => {
  const cell = page.locator("#cell-race");
  await showCell(cell);
  const url = (t: string): string => `http://localhost/?run=${t}`;
  const lines = [
    url(token("exp1")),
    url(token("exp2", (g) => { g.values[130] = 1e9; })), // k2 far out of its range
    token("exp3"), // the token alone
    url(token("exp2", (g) => { g.fitness = 2e10; })), // claims more than it swims
  ];
  await cell.locator('textarea[name="class-links"]').fill(lines.join("\n"));
  await cell.locator('button[name="class-rank"]').click();
  const box = cell.locator(".race-ranking-box");
  await waitAttr(box, "data-ranked", "3", "the class's 3 good links re-simulated and ranked");
  const rows = box.locator("table.race-ranking tbody tr");
  await expect(rows).toHaveCount(3);
  const cells = async (i: number): Promise<string[]> => rows.nth(i).locator("td").allTextContents();
  expect((await cells(0)).slice(0, 2)).toEqual(["1", "line 3"]);
  expect((await cells(1)).slice(0, 2)).toEqual(["2", "line 4"]);
  expect((await cells(2)).slice(0, 2)).toEqual(["3", "line 1"]);
  expect((await cells(0))[4]).toBe("yes");
  expect((await cells(1))[4]).toMatch(/^no \(claimed 2(\.0+)?e\+?10|^no \(claimed /);
  const bad = box.locator(".race-bad li");
  await expect(bad).toHaveCount(1);
  await expect(bad).toHaveAttribute("data-line", "2");
  await expect(bad).toHaveText("line 2: best.genome[130] = 1000000000: allowed a number in [1000, 20000] N/m (gene k2)");

  // the top 4 (here the 3 good ones) race in the scene
  await cell.locator('button[name="class-top"]').click();
  await waitAttr(cell.locator(".widget"), "data-order", "line 3|line 4", "the class's top racers swum");
});

test("an imported genome file and a pasted link race too", async () => {
  const cell = page.locator("#cell-race");
  await showCell(cell);
  await cell.locator('button[name="race-clear"]').click();
  await cell.locator('input[name="race-import"]').setInputFiles("public/genomes/exp2.json");
  await expect(cell.locator(".race-entries li")).toHaveCount(1);
  await cell.locator('input[name="race-link"]').fill(`http://localhost/?large=1&run=${token("exp3")}#cell-share`);
  await cell.locator('button[name="race-add-link"]').click();
  await cell.locator('input[name="race-link"]').fill("http://localhost/?run=1.abc");
  await cell.locator('button[name="race-add-link"]').click();
  await expect(cell.locator(".race-message")).toHaveText(
    "This link cannot race: link: incomplete (its checksum is missing: was it cut short?)");
  await expect(cell.locator(".race-entries li")).toHaveText([/exp2\.json/, /link 1/]);
  await cell.locator('button[name="race-start"]').click();
  await waitAttr(cell.locator(".widget"), "data-order", "link 1|exp2.json", "the file and the link raced");
});
