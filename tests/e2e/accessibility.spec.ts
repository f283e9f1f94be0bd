// Accessibility (issue 17): axe-core (WCAG 2 A and AA rules) on the ready page and on
// each cell after its main interaction; text alternatives of scenes and plots that
// follow the data; the keyboard (a cell tabbed through and operated without the mouse,
// a visible focus ring, the 3D view orbited with the arrow keys); no sideways scrolling
// from 360 px up and with large type at 200 % zoom; touch; reduced motion; plot series
// that differ in greyscale.
import type {} from "../../web/src/app";
import AxeBuilder from "@axe-core/playwright";
import { expect, test, type BrowserContext, type Locator, type Page } from "@playwright/test";
import { openNotebook, openSharedNotebook, showCell } from "./notebook-helpers";
import { must } from "./must";

test.describe.configure({ mode: "serial" });

const TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"];

/**
 * Violations we accept, each with its reason. Only third-party markup belongs here;
 * a rule of our own markup is fixed, not listed. (Empty today: KaTeX's MathML and
 * its visual copy, aria-hidden, pass these rules; an entry would look like
 * { rule: "…", target: /\.katex/, reason: "KaTeX's markup, not ours" }.)
 */
const ALLOWED: { rule: string; target: RegExp; reason: string }[] = [];

interface Found { rule: string; impact: string; targets: string[] }

/** axe on the page (or one part of it): the serious and critical violations not allowed. */
async function axe(page: Page, include?: string): Promise<Found[]> {
  let builder = new AxeBuilder({ page }).withTags(TAGS);
  if (include) builder = builder.include(include);
  const r = await builder.analyze();
  const all = r.violations.map((v) => `${v.id} (${v.impact ?? "?"}, ${v.nodes.length})`);
  console.log(`axe ${include ?? "page"}: ${r.passes.length} rules pass; violations: ${all.join(", ") || "none"}`);
  return r.violations
    .filter((v) => v.impact === "serious" || v.impact === "critical")
    .map((v) => ({
      rule: v.id, impact: v.impact ?? "none",
      targets: v.nodes.map((n) => n.target.join(" ")).filter((t) => !ALLOWED.some((a) => a.rule === v.id && a.target.test(t))),
    }))
    .filter((v) => v.targets.length > 0);
}

/** Scroll every cell into view once (cells may mount only near the viewport). */
async function visitCells(page: Page): Promise<void> {
  for (const c of await page.locator("section.cell").all()) await showCell(c);
}

async function sideways(page: Page): Promise<{ scrollWidth: number; clientWidth: number }> {
  await visitCells(page);
  return page.evaluate(() => ({ scrollWidth: document.documentElement.scrollWidth, clientWidth: document.documentElement.clientWidth }));
}

const label = (l: Locator): Promise<string> => l.evaluate((e) => e.getAttribute("aria-label") ?? "");

let context: BrowserContext;
let page: Page;

test.beforeAll(async ({ browser }) => {
  ({ context, page } = await openSharedNotebook(browser, { width: 1366, height: 768 }));
});

test.afterAll(async () => { await context.close(); });

test("axe: the ready page has no serious or critical violation", async () => {
  await visitCells(page);
  await showCell(page.locator("#cell-fish"));
  expect(await axe(page)).toEqual([]);
});

test("axe after each cell's main interaction; scenes and plots describe what they show", async () => {
  // 1 fish: bend it
  const fish = page.locator("#cell-fish");
  await showCell(fish);
  await fish.getByRole("button", { name: /S-bend/ }).click();
  await expect(fish.locator(".cell-status")).toContainText("largest joint angle");
  await expect.poll(() => label(fish.locator(".plot canvas"))).toMatch(/joint 1 -?[\d.]+ ° at time [\d.]+ s, from -?[\d.]+ to -?[\d.]+/);
  expect(await axe(page, "#cell-fish")).toEqual([]);

  // 2 springs: swim
  const springs = page.locator("#cell-springs");
  await showCell(springs);
  await springs.locator("#swim").click();
  await expect(page.locator("#swim-result")).toContainText("head moved");
  await expect.poll(() => label(springs.locator(".scene canvas"))).toMatch(/^3D view, Springs as muscles: fish [\d.]+ m from (its start|goal 1), swimming at [\d.]+ m\/s; t = [\d.]+ of [\d.]+ s/);
  await expect.poll(() => label(springs.locator(".plot canvas").first())).toMatch(/spring lengths: length against time\. left 1 [\d.]+ m at time [\d.]+ s/);
  expect(await axe(page, "#cell-springs")).toEqual([]);

  // 3 water: turn the water off (a toggle)
  const water = page.locator("#cell-water");
  await showCell(water);
  await water.locator('.control[data-param="water"] input').uncheck();
  await expect(water.locator(".cell-status")).toContainText("water off");
  expect(await axe(page, "#cell-water")).toEqual([]);
  await water.locator('.control[data-param="water"] input').check();

  // 4 brain: another goal
  const brain = page.locator("#cell-brain");
  await showCell(brain);
  await brain.getByRole("combobox", { name: "goal" }).selectOption("2");
  await expect(brain.locator(".cell-status")).toContainText("fitness towards goal 3");
  await expect.poll(() => label(brain.locator(".scene canvas"))).toMatch(/fish [\d.]+ m from goal 3, swimming at [\d.]+ m\/s/);
  console.log(`brain scene: ${await label(brain.locator(".scene canvas"))}`);
  expect(await axe(page, "#cell-brain")).toEqual([]);

  // 5 evolution: a run started (tiny population)
  const evo = page.locator("#cell-evolution");
  await showCell(evo);
  for (const [name, v] of [["population", "4"], ["iterations", "300"]] as const) {
    await evo.locator(`input[name="${name}"]`).fill(v);
    await evo.locator(`input[name="${name}"]`).press("Enter");
    await expect(evo.locator(`input[name="${name}"]`)).toHaveValue(v);
  }
  await evo.locator('button[name="run"]').click();
  await expect(evo.locator(".widget")).toHaveAttribute("data-state", "running");
  await expect.poll(() => page.evaluate(() => (window.fishApp.cells["evolution"] as { session: { iteration: number } }).session.iteration),
    { timeout: 180_000, message: "two iterations of a 4-genome run" }).toBeGreaterThanOrEqual(2);
  await expect.poll(() => label(evo.locator(".plot canvas"))).toMatch(/best so far [\d.e-]+ at iteration \d+/);
  await expect.poll(() => label(evo.locator(".scene canvas")), { timeout: 180_000, message: "the best's replay towards 4 goals" })
    .toMatch(/^3D view, Evolution: fish 1 [\d.]+ m from goal 1, swimming at [\d.]+ m\/s; fish 2 [\d.]+ m from goal 2/);
  console.log(`evolution chart: ${await label(evo.locator(".plot canvas"))}`);
  console.log(`evolution scene: ${await label(evo.locator(".scene canvas"))}`);
  expect(await axe(page, "#cell-evolution")).toEqual([]);
  await evo.locator('button[name="stop"]').click();
  await expect(evo.locator(".widget")).not.toHaveAttribute("data-state", "running");

  // 7 share, then 6 results: a genome picked in the gallery
  const share = page.locator("#cell-share");
  await showCell(share);
  await expect(share.locator(".widget")).toHaveAttribute("data-gallery", "4", { timeout: 180_000 });
  await share.locator('button[name="gallery-exp1"]').click();
  await expect(share.locator(".share-check")).toContainText("gallery: Experiment 1");
  expect(await axe(page, "#cell-share")).toEqual([]);
  const results = page.locator("#cell-results");
  await showCell(results);
  await expect(results.locator(".widget")).toHaveAttribute("data-shown", "gallery: Experiment 1", { timeout: 180_000 });
  expect(await axe(page, "#cell-results")).toEqual([]);

  // a link opened
  await showCell(share);
  await share.locator('button[name="copy"]').click();
  const link = await share.locator('input[name="link"]').inputValue();
  const other = await context.newPage();
  await openNotebook(other, link.slice(link.indexOf("?")));
  await expect(other.locator("#cell-share .share-check")).toHaveAttribute("data-match", "true", { timeout: 180_000 });
  await showCell(other.locator("#cell-share"));
  expect(await axe(other)).toEqual([]);
  await other.close();
});

test("plot series differ in greyscale: similar lightness means another dash", async () => {
  const plots = await page.locator("figure.plot").evaluateAll((figs) => figs.map((f) => ({
    title: f.querySelector(".plot-title")?.textContent ?? "",
    keys: Array.from(f.querySelectorAll<HTMLElement>(".plot-key")).map((k) => ({ name: k.textContent, colour: k.dataset["colour"] ?? "", dash: k.dataset["dash"] ?? "" })),
  })));
  expect(plots.length).toBeGreaterThanOrEqual(8);
  // CIE L* from sRGB hex (computed here, independently of the page's palette code)
  const lightness = (hex: string): number => {
    const lin = [0, 2, 4].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255).map((c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4));
    const [rl = NaN, gl = NaN, bl = NaN] = lin;
    const y = 0.2126 * rl + 0.7152 * gl + 0.0722 * bl;
    return y > 216 / 24389 ? 116 * Math.cbrt(y) - 16 : (24389 / 27) * y;
  };
  const clashes: string[] = [];
  for (const p of plots) {
    const keys = p.keys.filter((k) => k.name);
    keys.forEach((a, i) => keys.slice(i + 1).forEach((b) => {
      const alike = a.colour === b.colour || Math.abs(lightness(a.colour) - lightness(b.colour)) < 10;
      if (alike && a.dash === b.dash) clashes.push(`${p.title}: "${a.name}" and "${b.name}" (${a.colour}, ${b.colour}, both ${a.dash})`);
    }));
  }
  // Same-colour groups (e.g. the left springs of Fig. 7) are one series in the legend's sense.
  expect(clashes.filter((c) => !/left spring \d" and "left spring|right spring \d" and "right spring/.test(c))).toEqual([]);
});

test("keyboard: tab through the springs cell and operate it without the mouse", async () => {
  const cell = page.locator("#cell-springs");
  await page.locator('nav.contents a[href="#cell-springs"]').focus();
  await page.keyboard.press("Enter"); // to the cell: the next Tab starts there
  const seen: { what: string; outline: string; inCell: boolean }[] = [];
  let reachedSwim = false;
  for (let i = 0; i < 60 && !reachedSwim; i++) {
    await page.keyboard.press("Tab");
    const f = await page.evaluate(() => {
      const e = document.activeElement as HTMLElement;
      const s = getComputedStyle(e);
      return {
        what: `${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ""}[${e.getAttribute("aria-label") ?? e.textContent.trim().slice(0, 20)}]`,
        outline: `${s.outlineStyle} ${s.outlineWidth}`, inCell: !!e.closest("#cell-springs"),
      };
    });
    seen.push(f);
    if (f.what.startsWith("button#swim")) reachedSwim = true;
    // Operate the amplitude slider from the keyboard: End = the largest amplitude.
    if (f.what.startsWith("input[amplitude (slider)")) {
      await page.keyboard.press("End");
      await expect(cell.locator('.control[data-param="amplitude"] input.number')).toHaveValue("1");
      await expect(cell.locator(".cell-status")).toContainText("A = 1,");
    }
  }
  expect(reachedSwim).toBe(true);
  const order = seen.map((s) => s.what);
  expect(order.some((w) => w.startsWith("input[amplitude (slider)"))).toBe(true);
  expect(order.findIndex((w) => w.startsWith("input[amplitude (slider)"))).toBeGreaterThanOrEqual(0);
  expect(order.findIndex((w) => w.startsWith("input[amplitude (slider)"))).toBeLessThan(order.findIndex((w) => w.startsWith("button#swim")));
  for (const s of seen.filter((x) => x.inCell)) expect(s.outline, `focus ring on ${s.what}`).toMatch(/^solid [3-9]/);

  await page.keyboard.press("Enter"); // swim
  await expect(cell.locator(".cell-status")).toContainText("travelling wave A = 1,");
  // on to the 3D view (after the speed menu and the sliders of the other fieldsets)
  let onCanvas = false;
  for (let i = 0; i < 40 && !onCanvas; i++) {
    await page.keyboard.press("Tab");
    onCanvas = await page.evaluate(() => document.activeElement?.tagName === "CANVAS" && !!document.activeElement.closest("#cell-springs .scene"));
  }
  expect(onCanvas).toBe(true);
  const camera = (): Promise<number[]> => page.evaluate(() => (window.fishApp.cells["springs"] as { view: { camera: { position: { toArray(): number[] } } } }).view.camera.position.toArray());
  const before = await camera();
  await page.keyboard.press("ArrowLeft");
  await page.keyboard.press("ArrowUp");
  const after = await camera();
  expect(Math.hypot(...after.map((v, i) => v - (before[i] ?? NaN)))).toBeGreaterThan(0.2);
  // the scene's play/pause button comes next
  await page.keyboard.press("Tab");
  await expect(cell.locator(".scene-play")).toBeFocused();
  const playing = (): Promise<boolean> => page.evaluate(() => (window.fishApp.cells["springs"] as { view: { player: { playing: boolean } } }).view.player.playing);
  const was = await playing();
  await page.keyboard.press("Space");
  await expect.poll(playing).toBe(!was);
});

test("keyboard: run, pause, step, stop, a toggle, a gallery card, copy link and import", async () => {
  const press = async (l: Locator, key = "Enter"): Promise<void> => { await l.scrollIntoViewIfNeeded(); await l.focus(); await page.keyboard.press(key); };
  const water = page.locator("#cell-water");
  await press(water.locator('.control[data-param="water"] input'), "Space");
  await expect(water.locator(".cell-status")).toContainText("water off");
  await press(water.locator('.control[data-param="water"] input'), "Space");
  await expect(water.locator(".cell-status")).not.toContainText("water off");

  const evo = page.locator("#cell-evolution");
  const state = evo.locator(".widget");
  await press(evo.locator('button[name="reset"]'));
  await press(evo.locator('button[name="run"]'));
  await expect(state).toHaveAttribute("data-state", "running");
  await press(evo.locator('button[name="pause"]'), "Space");
  await expect(state).toHaveAttribute("data-state", "paused");
  const it = (): Promise<number> => page.evaluate(() => (window.fishApp.cells["evolution"] as { session: { iteration: number } }).session.iteration);
  const n = await it();
  await press(evo.locator('button[name="step"]'));
  await expect.poll(it, { timeout: 180_000, message: "one step by hand" }).toBe(n + 1);
  await press(evo.locator('button[name="stop"]'));
  await expect(state).toHaveAttribute("data-state", "stopped");

  const share = page.locator("#cell-share");
  await press(share.locator('button[name="gallery-exp2"]'));
  await expect(share.locator(".widget")).toHaveAttribute("data-playing", "exp2.json");
  await press(share.locator('button[name="copy"]'));
  await expect(share.locator('input[name="link"]')).toHaveValue(/\?run=/);
  const chooser = page.waitForEvent("filechooser");
  await press(share.locator('input[name="import"]'), "Space");
  await (await chooser).setFiles("dist/genomes/exp3.json");
  await expect(share.locator(".share-check")).toContainText("exp3.json", { timeout: 180_000 });
});

test("progress is polite, errors are assertive: a refused value and a cell's error reach role=alert", async () => {
  await expect(page.locator("#status")).toHaveAttribute("aria-live", "polite");
  await expect(page.locator("#cell-evolution .evo-progress")).toHaveAttribute("aria-live", "polite");
  await expect(page.locator("#cell-springs .cell-status")).toHaveAttribute("role", "status");
  const springs = page.locator("#cell-springs");
  await showCell(springs);
  const box = springs.locator('.control[data-param="k"] input.number');
  await box.fill("50");
  await box.press("Enter");
  await expect(springs.locator('.control[data-param="k"] [role="alert"]')).toContainText("[1000, 20000] N/m");
  await box.fill("5000");
  await box.press("Enter");
  // a cell's error (the path ctx.report takes): copied into the alert region beside the status
  await page.evaluate(() => {
    const s = document.querySelector<HTMLElement>("#cell-water .cell-status");
    if (!s) throw new Error("no #cell-water .cell-status");
    s.classList.add("is-error");
    s.textContent = "water: a test error";
  });
  await expect(page.locator('#cell-water .cell-status + [role="alert"]')).toHaveText("water: a test error");
});

test("no sideways scrolling at 360, 390, 768 and 1024 px", async () => {
  for (const width of [360, 390, 768, 1024]) {
    await page.setViewportSize({ width, height: 800 });
    const s = await sideways(page);
    expect(s.scrollWidth, `scrollWidth at ${width} px`).toBeLessThanOrEqual(s.clientWidth);
  }
  await page.setViewportSize({ width: 1366, height: 768 });
});

test("large type at 200 % zoom (683 px wide): no sideways scrolling, every cell's controls on screen", async ({ browser }) => {
  const ctx = await browser.newContext({ viewport: { width: 683, height: 384 }, deviceScaleFactor: 2 });
  const p = await ctx.newPage();
  await openNotebook(p, "?large=1");
  await expect(p.locator("html")).toHaveClass(/large/);
  const s = await sideways(p);
  expect(s.scrollWidth).toBeLessThanOrEqual(s.clientWidth);
  const outside = await p.locator("section.cell button:visible, section.cell input:visible, section.cell select:visible").evaluateAll((els) =>
    els.filter((e) => { const r = e.getBoundingClientRect(); return r.left < 0 || r.right > document.documentElement.clientWidth + 0.5; })
      .map((e) => e.getAttribute("name") ?? e.getAttribute("aria-label") ?? e.textContent));
  expect(outside).toEqual([]);
  await ctx.close();
});

test("touch: 44 px controls, a tap works, one finger orbits the view", async ({ browser }) => {
  const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  const p = await ctx.newPage();
  await openNotebook(p);
  expect(await p.evaluate(() => matchMedia("(pointer: coarse)").matches)).toBe(true);
  const fish = p.locator("#cell-fish");
  await showCell(fish);
  const curl = fish.getByRole("button", { name: /curl/ });
  expect(must(await curl.boundingBox(), "the curl button's box").height).toBeGreaterThanOrEqual(44);
  await curl.tap();
  await expect(fish.locator(".cell-status")).toContainText("curl: the largest joint angle");
  // OrbitControls' touch rotation is on: a one-finger drag turns the camera.
  const canvas = fish.locator(".scene canvas");
  await canvas.scrollIntoViewIfNeeded();
  const box = must(await canvas.boundingBox(), "the canvas's box");
  const camera = (): Promise<number[]> => p.evaluate(() => (window.fishApp.cells["fish"] as { view: { camera: { position: { toArray(): number[] } } } }).view.camera.position.toArray());
  const before = await camera();
  const cdp = await ctx.newCDPSession(p);
  const at = (dx: number) => [{ x: box.x + box.width / 2 + dx, y: box.y + box.height / 2 }];
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: at(0) });
  for (let dx = 10; dx <= 120; dx += 10) await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: at(dx) });
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await expect.poll(async () => { const a = await camera(); return Math.hypot(...a.map((v, i) => v - (before[i] ?? NaN))); }).toBeGreaterThan(0.2);
  const small = await p.locator("section.cell button:visible, section.cell select:visible, section.cell input.number:visible").evaluateAll((els) =>
    els.filter((e) => e.getBoundingClientRect().height < 44).map((e) => e.getAttribute("name") ?? e.textContent));
  expect(small).toEqual([]);
  await ctx.close();
});

test("reduced motion: replays start paused, nothing moves until the play button", async ({ browser }) => {
  const ctx = await browser.newContext({ viewport: { width: 1366, height: 768 }, reducedMotion: "reduce" });
  const p = await ctx.newPage();
  await openNotebook(p);
  await visitCells(p);
  const springs = p.locator("#cell-springs");
  await showCell(springs);
  await expect(p.locator("#swim-result")).toContainText("head moved"); // the first swim was simulated...
  const players = (): Promise<{ id: string; playing: boolean; frame: number }[]> => p.evaluate(() =>
    Object.entries(window.fishApp.cells).flatMap(([id, api]) => {
      const v = (api as { view?: { player: { playing: boolean; frame: number } } }).view;
      return v ? [{ id, playing: v.player.playing, frame: v.player.frame }] : [];
    }));
  expect((await players()).length).toBeGreaterThanOrEqual(4);
  await p.waitForTimeout(1500);
  for (const s of await players()) { expect(s.playing, s.id).toBe(false); expect(s.frame, s.id).toBeLessThanOrEqual(0); } // ...but not played
  const play = springs.locator(".scene-play");
  await expect(play).toHaveAttribute("data-state", "held");
  await expect(play).toHaveAccessibleName("play the replay");
  await play.click();
  await expect.poll(async () => (await players()).find((s) => s.id === "springs")?.playing).toBe(true);
  await expect(play).toHaveAccessibleName("pause the replay");
  await ctx.close();
});
