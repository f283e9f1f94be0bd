// The lesson-link builder and the projector palette (issue 25, items 5 and 6). Builder:
// the choices -> the preview -> Copy -> the QR code decodes (jsqr) to the copied link ->
// that link opens to exactly what the preview listed (cells hidden, controls locked,
// language, large type, palette). Palette: ?palette=projector and the header's button;
// the plots' pixels and a scene's clear colour follow it; axe stays clean in it.
import type {} from "../../web/src/app";
import AxeBuilder from "@axe-core/playwright";
import { expect, test, type Page } from "@playwright/test";
import jsQR from "jsqr";
import { lessonLink } from "../../web/src/features/lesson-builder/link";
import { PALETTES } from "../../web/src/ui/palette";
import { openNotebook, showCell } from "./notebook-helpers";

test.describe.configure({ mode: "serial" });

const TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"];

/** axe's serious and critical violations under `include` (the whole page without). */
async function axe(page: Page, include?: string): Promise<string[]> {
  let b = new AxeBuilder({ page }).withTags(TAGS);
  if (include) b = b.include(include);
  const r = await b.analyze();
  return r.violations.filter((v) => v.impact === "serious" || v.impact === "critical")
    .map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(" ")).join("; ")}`);
}

/** The QR canvas's pixels, decoded by jsqr in node. */
async function decodeQr(page: Page): Promise<string | null> {
  const { w, h, b64 } = await page.locator("#lesson-builder canvas.lb-qr").evaluate((c: HTMLCanvasElement) => {
    const ctx = c.getContext("2d");
    if (!ctx) throw new Error("the QR canvas has no 2d context");
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let s = "";
    for (let i = 0; i < px.length; i += 0x8000) s += String.fromCharCode(...px.subarray(i, i + 0x8000));
    return { w: c.width, h: c.height, b64: btoa(s) };
  });
  const data = new Uint8ClampedArray(Buffer.from(b64, "base64"));
  return jsQR(data, w, h)?.data ?? null;
}

const hex = (n: number): string => `#${n.toString(16).padStart(6, "0")}`;

/** The share of a plot canvas's pixels that are `colour` (its background, where nothing is drawn). */
const backgroundShare = (page: Page, sel: string, colour: number): Promise<number> =>
  page.locator(sel).first().evaluate((c: HTMLCanvasElement, bg) => {
    const ctx = c.getContext("2d");
    if (!ctx || c.width < 2) return 0;
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    const [r, g, b] = [(bg >> 16) & 255, (bg >> 8) & 255, bg & 255];
    let same = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs((px[i] ?? 0) - r) + Math.abs((px[i + 1] ?? 0) - g) + Math.abs((px[i + 2] ?? 0) - b) < 12) same++;
    }
    return same / (px.length / 4);
  }, colour);

test("builder: preview, Copy, the QR code decodes to the link, and the link opens to what the preview listed", async ({ browser, baseURL }) => {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  await context.grantPermissions(["clipboard-read", "clipboard-write"], { origin: baseURL ?? "" });
  const page = await context.newPage();
  await openNotebook(page);

  await page.locator("#teacher").getByRole("button", { name: "Make a lesson link" }).click();
  const dialog = page.getByRole("dialog", { name: "Make a lesson link" });
  await expect(dialog).toBeVisible();
  // pysim's names join the lock list (Python is ready)
  await expect(dialog.locator('.lb-params input[value="k"]')).toHaveCount(1);
  const box = (name: string, value: string) => dialog.locator(`input[name="${name}"][value="${value}"]`);
  await box("hide", "water").check();
  await box("hide", "race").check();
  await box("lock", "genes").check();
  await box("lock", "seed").check();
  await box("lock", "k").check();
  await box("large", "1").check();
  await box("palette", "projector").check();
  await dialog.locator('select[name="lang"]').selectOption("ja");

  // the link: the URL schema's own format of these choices
  const link = lessonLink(`${baseURL ?? ""}/`, {
    hide: ["water", "race"], lock: ["genes", "seed", "k"], lang: "ja", large: true, palette: "projector", prose: true, controls: true,
  });
  expect(link).toBe(`${baseURL ?? ""}/?hide=water%2Crace&large=1&palette=projector&lang=ja&lock=genes%2Cseed%2Ck`);
  await expect(dialog.locator("input.lb-link")).toHaveValue(link);

  // the preview lists it
  const pv = (kind: string) => dialog.locator(`.lb-preview-list > li[data-preview="${kind}"]`);
  const shown = ["fish", "springs", "brain", "evolution", "results", "share", "code"];
  await expect(pv("shown")).toHaveAttribute("data-value", shown.join(","));
  await expect(pv("shown").locator("li[data-cell]")).toHaveText(["1 The fish", "2 Springs as muscles", "4 Brain", "5 Evolution", "6 Results", "8 Share and save", "9 Your own drive / fitness"]);
  await expect(pv("hidden")).toHaveAttribute("data-value", "water,race");
  await expect(pv("hidden").locator("li[data-cell]")).toHaveText(["3 Water", "7 Race"]);
  await expect(pv("locked")).toHaveAttribute("data-value", "genes,seed,k");
  await expect(pv("locked").locator("li[data-lock]")).toHaveText(["genes (the gene groups that evolve)", "seed (the random seed)", "k"]);
  await expect(pv("lang")).toHaveText("Language: 日本語");
  await expect(pv("large")).toHaveText("Type: large");
  await expect(pv("palette")).toHaveText("Colours: projector (high contrast)");
  await expect(pv("prose")).toHaveAttribute("data-value", "1");
  await expect(pv("controls")).toHaveAttribute("data-value", "1");
  expect(await axe(page, "#lesson-builder")).toEqual([]);

  // Copy puts the link on the clipboard
  await dialog.getByRole("button", { name: "Copy" }).click();
  await expect(dialog.locator(".lb-status")).toHaveText("Copied the link.");
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  expect(copied).toBe(link);

  // the QR code decodes back to the same link
  await expect(dialog.locator("canvas.lb-qr")).toHaveAttribute("data-link", link);
  expect(await decodeQr(page)).toBe(copied);
  await page.screenshot({ path: "test-results/lesson-builder.png" });

  // the copied link opens to what the preview listed
  const student = await context.newPage();
  await openNotebook(student, copied.slice((baseURL ?? "").length + 1));
  await expect(student.locator("html")).toHaveAttribute("lang", "ja");
  await expect(student.locator("html")).toHaveClass(/\blarge\b/);
  await expect(student.locator("html")).toHaveClass(/\bprojector\b/);
  await expect(student.locator("html")).not.toHaveClass(/no-prose|no-controls/);
  expect(await student.locator("section.cell").evaluateAll((s) => s.map((e) => (e as HTMLElement).dataset["cell"]))).toEqual(shown);
  await expect(student.locator("nav.contents a")).toHaveCount(shown.length);
  await expect(student.locator("#url-problems")).toBeHidden();
  await expect(student.locator("#palette-toggle")).toHaveAttribute("aria-pressed", "true");
  // locked: the gene groups, the seed, k; free: the population, b
  const evo = student.locator("#cell-evolution");
  await showCell(evo);
  await expect(evo.locator('input[name="group-springs"]')).toBeDisabled();
  await expect(evo.locator('input[name="seed"]')).toBeDisabled();
  await expect(evo.locator('input[name="population"]')).toBeEnabled();
  const springs = student.locator("#cell-springs");
  await showCell(springs);
  await expect(springs.locator('.control[data-param="k"] input.number')).toBeDisabled();
  await expect(springs.locator('.control[data-param="b"] input.number')).toBeEnabled();
  await context.close();
});

test("palette: the flag and the button; plots and a scene follow it; axe is clean in it", async ({ browser }) => {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  const page = await context.newPage();
  await openNotebook(page, "?palette=projector");
  const html = page.locator("html");
  const button = page.locator("#teacher").getByRole("button", { name: "projector colours" });
  await expect(html).toHaveClass(/\bprojector\b/);
  await expect(button).toHaveAttribute("aria-pressed", "true");
  await expect(page.locator("body")).toHaveCSS("background-color", "rgb(0, 0, 0)");

  await page.evaluate(async () => { await window.fishApp.cell("springs"); });
  const springs = page.locator("#cell-springs");
  await showCell(springs);
  const plot = "#cell-springs .plot canvas";
  const scene = (): Promise<string> => page.evaluate(() => {
    const bg = window.fishApp.view.scene.background;
    return bg && "getHexString" in bg ? `#${bg.getHexString()}` : "none";
  });
  const { projector, normal } = PALETTES;
  expect(await scene()).toBe(hex(projector.water));
  await expect.poll(() => backgroundShare(page, plot, projector.plotBackground), { timeout: 60_000 }).toBeGreaterThan(0.5);
  await page.screenshot({ path: "test-results/palette-projector.png" });
  // every cell mounted, then axe (colour-contrast among its rules) over the whole page
  for (const c of await page.locator("section.cell").all()) await showCell(c);
  expect(await axe(page)).toEqual([]);
  await page.locator("#cell-brain").screenshot({ path: "test-results/palette-brain.png" });
  await springs.scrollIntoViewIfNeeded(); // plots off screen draw when they come back (plot/hub.ts)

  // the button: back to the normal colours, in the URL too
  await button.click();
  await expect(button).toHaveAttribute("aria-pressed", "false");
  await expect(html).not.toHaveClass(/\bprojector\b/);
  expect(new URL(page.url()).searchParams.get("palette")).toBeNull();
  expect(await scene()).toBe(hex(normal.water));
  await expect.poll(() => backgroundShare(page, plot, normal.plotBackground), { timeout: 60_000 }).toBeGreaterThan(0.5);
  expect(await backgroundShare(page, plot, projector.plotBackground)).toBeLessThan(0.05);

  // and to the projector again
  const renders = await page.evaluate(() => window.fishApp.view.renders);
  await button.click();
  await expect(html).toHaveClass(/\bprojector\b/);
  expect(new URL(page.url()).searchParams.get("palette")).toBe("projector");
  expect(await scene()).toBe(hex(projector.water));
  await expect.poll(() => page.evaluate(() => window.fishApp.view.renders), { timeout: 60_000 }).toBeGreaterThan(renders);
  await expect.poll(() => backgroundShare(page, plot, projector.plotBackground), { timeout: 60_000 }).toBeGreaterThan(0.5);
  await context.close();
});
