// Lesson links (issue 13, item 6): ?lock= locks the named controls (groups and pysim's
// names) with the reason shown and leaves the others free; "Reset to the lesson" puts
// the link's state back after a student changed things; an unknown lock name is listed
// among the URL problems; the share cell's "Lock in the link" boxes make such a link.
import type {} from "../../web/src/app";
import AxeBuilder from "@axe-core/playwright";
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { encodeLink } from "../../web/src/features/share/link";
import { showCell } from "./notebook-helpers";
import { seedSnapshot } from "./python-snapshot";
import { waitReady } from "./wait";
import { watch, type Watch } from "./watch";

test.describe.configure({ mode: "serial" });

const REASON = "locked by this lesson link";
const run = encodeLink({ config: { optimiser: "pso", groups: ["network", "springs"], population: 12, iterations: 7, seed: 42 }, best: null });
const search = `?run=${run}&lock=genes,optimiser,population,k,gills`;

let context: BrowserContext;
let page: Page;
let seen: Watch;

test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  page = await context.newPage();
  seen = watch(context, page);
  await seedSnapshot(context);
  await page.goto(`/${search}`);
  await waitReady(page, "the lesson link");
});

test.afterAll(async () => { await context.close(); });

const evo = (): ReturnType<Page["locator"]> => page.locator("#cell-evolution");
const field = (name: string): ReturnType<Page["locator"]> => evo().locator(`input[name="${name}"]`);

test("an unknown lock name is listed among the URL problems; the known ones stay locked", async () => {
  const li = page.locator('#url-problems li[data-field="lock"]');
  await expect(li).toContainText('URL field "lock" = "genes,optimiser,population,k,gills" (unknown control "gills"; still locked: genes, optimiser, population, k): allowed ');
  await expect(li).toContainText("allowed a comma-separated list of genes, optimiser, population, iterations, seed, or any of pysim's parameter names (rho, g,");
  await expect(page.locator("#url-problems li")).toHaveCount(1);
  const bar = page.locator(".lesson-bar");
  await expect(bar).toContainText("Opened from a lesson link: genes (the gene groups that evolve), optimiser (the optimiser and its parameters (Table 2)), population (the population), k are locked by this lesson link.");
  await expect(bar.getByRole("button", { name: "Reset to the lesson" })).toBeVisible();
});

test("locked controls are disabled with the reason shown; the others are free", async () => {
  await showCell(evo());
  // the link's configuration, taken by the evolution cell
  await expect(evo().locator('select[name="optimiser"]')).toHaveValue("pso");
  await expect(field("population")).toHaveValue("12");
  await expect(field("iterations")).toHaveValue("7");
  await expect(field("seed")).toHaveValue("42");
  // locked: gene groups, optimiser and its parameters, population, the presets
  await expect(evo().locator('select[name="optimiser"]')).toBeDisabled();
  await expect(field("group-springs")).toBeDisabled();
  await expect(field("group-springs")).toBeChecked();
  await expect(field("group-attachments")).toBeDisabled();
  await expect(field("population")).toBeDisabled();
  await expect(field("w")).toBeDisabled();
  await expect(evo().locator("button[data-experiment]")).toHaveCount(4); // experiments 1-4 (4: the body plan)
  for (const b of await evo().locator("button[data-experiment]").all()) await expect(b).toBeDisabled();
  await expect(evo().locator('fieldset[data-lock="genes"] legend .lock-mark')).toHaveText(`🔒 ${REASON}`);
  await expect(evo().locator('label[data-lock="population"] .lock-mark')).toHaveText(`🔒 ${REASON}`);
  await expect(field("population")).toHaveAttribute("title", REASON);
  // free: iterations, seed, and their rows carry no mark
  await expect(field("iterations")).toBeEnabled();
  await expect(field("seed")).toBeEnabled();
  await expect(evo().locator('label[data-lock="seed"] .lock-mark')).toHaveCount(0);
  // a pysim parameter: k in the springs cell is locked, b is free
  const springs = page.locator("#cell-springs");
  await showCell(springs);
  const k = springs.locator('.control[data-param="k"]');
  await expect(k.locator("input.number")).toBeDisabled();
  await expect(k.locator('input[type="range"]')).toBeDisabled();
  await expect(k.locator(".lock-mark")).toHaveText(`🔒 ${REASON}`);
  const b = springs.locator('.control[data-param="b"]');
  await expect(b.locator("input.number")).toBeEnabled();
  await expect(b.locator(".lock-mark")).toHaveCount(0);
  // the marks and the lesson bar pass axe (WCAG 2 A and AA: contrast, names)
  const r = await new AxeBuilder({ page }).withTags(["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"])
    .include(".lesson-bar").include("#cell-evolution").include("#cell-springs").analyze();
  expect(r.violations.filter((v) => v.impact === "serious" || v.impact === "critical").map((v) => v.id)).toEqual([]);
});

test("Reset to the lesson brings the link's state back after a student's changes", async () => {
  await showCell(evo());
  await field("seed").fill("99");
  await field("seed").press("Tab");
  await expect(field("seed"), "pysim accepted the new seed").toHaveValue("99");
  await field("iterations").fill("9");
  await field("iterations").press("Tab");
  await expect(field("iterations"), "pysim accepted the new iterations").toHaveValue("9");
  await page.locator("#large-toggle").click();
  await expect(page.locator("html")).toHaveClass(/large/);

  await page.getByRole("button", { name: "Reset to the lesson" }).click();
  await expect(page.locator(".lesson-note")).toHaveText("Back to the lesson's settings.");
  await expect(field("seed")).toHaveValue("42");
  await expect(field("iterations")).toHaveValue("7");
  await expect(evo().locator('select[name="optimiser"]')).toHaveValue("pso");
  await expect(field("population")).toHaveValue("12");
  await expect(page.locator("html")).not.toHaveClass(/large/);
  // the redrawn form is locked as before
  await expect(field("population")).toBeDisabled();
  await expect(evo().locator('select[name="optimiser"]')).toBeDisabled();
  await expect(field("seed")).toBeEnabled();
});

test("edits still on their way to pysim when Reset is pressed do not come back over the lesson's values", async () => {
  // Reset's configuration is checked after the edits typed before it (form.set waits in
  // the form's queue): on a slow machine the seed edit's check used to land last (CI, seed 99).
  await showCell(evo());
  // all in one task, as a slow machine sees it: both checks are still in the worker
  await page.evaluate(() => {
    for (const [name, value] of [["seed", "98"], ["iterations", "8"]] as const) {
      const box = document.querySelector<HTMLInputElement>(`#cell-evolution input[name="${name}"]`);
      if (!box) throw new Error(`no ${name} box`);
      box.value = value;
      box.dispatchEvent(new Event("change"));
    }
    document.querySelector<HTMLButtonElement>('button[name="lesson-reset"]')?.click();
  });
  await expect(page.locator(".lesson-note")).toHaveText("Back to the lesson's settings.");
  // said once the form shows the link's values, so no wait is needed for them
  expect(await field("seed").inputValue()).toBe("42");
  expect(await field("iterations").inputValue()).toBe("7");
  // a check sent now is answered after any still in the worker: none comes back over them
  await page.evaluate(async () => {
    await window.fishApp.client.call("evolution_check", { optimiser: "pso", groups: ["network"], population: 12, iterations: 7, seed: 42 });
  });
  expect(await field("seed").inputValue()).toBe("42");
  expect(await field("iterations").inputValue()).toBe("7");
});

test("the share cell's Lock in the link boxes choose the copied link's lock=", async () => {
  const share = page.locator("#cell-share");
  await showCell(share);
  for (const n of ["genes", "optimiser", "population", "k"]) await expect(share.locator(`input[name="lock-${n}"]`)).toBeChecked();
  for (const n of ["iterations", "seed"]) await expect(share.locator(`input[name="lock-${n}"]`)).not.toBeChecked();
  await expect(share.locator('input[name="lock-gills"]')).toHaveCount(0);
  await share.locator('input[name="lock-optimiser"]').uncheck();
  await share.locator('input[name="lock-seed"]').check();
  await share.locator('button[name="copy"]').click();
  const link = await share.locator("input.share-link").inputValue();
  const q = new URL(link).searchParams;
  expect(q.get("lock")).toBe("genes,population,seed,k");
  expect(q.get("run")).toMatch(/^1\.[A-Za-z0-9_-]+\.[0-9a-f]{8}$/);
  expect(seen.errors).toEqual([]);
});

test("a lock-only link resets to the configuration the evolution cell started with; a plain page has no lesson bar", async ({ browser }) => {
  const plain = await browser.newPage();
  await plain.goto("/");
  await expect(plain.locator("section.cell").first()).toBeVisible();
  await expect(plain.locator(".lesson-bar")).toHaveCount(0);
  await plain.close();

  const p = await browser.newPage();
  await seedSnapshot(p.context(), p); // browser.newPage(): a context of one page
  await p.goto("/?lock=seed");
  await waitReady(p, "the lock-only lesson link");
  const cell = p.locator("#cell-evolution");
  await showCell(cell);
  const it = cell.locator('input[name="iterations"]');
  const start = await it.inputValue();
  await expect(cell.locator('input[name="seed"]')).toBeDisabled();
  await it.fill("11");
  await it.press("Tab");
  await expect(it, "pysim accepted the new iterations").toHaveValue("11");
  await p.getByRole("button", { name: "Reset to the lesson" }).click();
  await expect(it).toHaveValue(start);
  await expect(p.locator("#url-problems")).toBeHidden();
  await p.close();
});

test("a lesson link with a run that hides the evolution cell: Reset puts its flags back and says so", async ({ browser }) => {
  const p = await browser.newPage();
  await seedSnapshot(p.context(), p);
  await p.goto(`/?run=${run}&lock=seed&hide=evolution`); // no cell takes the run: Reset must not wait for one
  await waitReady(p, "the lesson link without the evolution cell");
  await expect(p.locator("#cell-evolution")).toHaveCount(0);
  await p.locator("#large-toggle").click();
  await expect(p.locator("html")).toHaveClass(/large/);
  await p.getByRole("button", { name: "Reset to the lesson" }).click();
  await expect(p.locator(".lesson-note")).toHaveText("Back to the lesson's settings.");
  await expect(p.locator("html")).not.toHaveClass(/large/);
  await p.close();
});
