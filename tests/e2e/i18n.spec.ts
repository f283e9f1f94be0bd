// The page in other languages (issue 25): in Japanese no English sentence is left outside
// code, numbers, units and names (the DOM's text scanned, every cell mounted); the
// pseudo-locale en-XA (every string ~40 % longer) at 360 px and 1366 px: nothing scrolls
// sideways, no control is cut off, axe stays clean; the language menu, the reader's
// choice kept through a reload, the browser's language as the default, and ?lang=xx
// refused with a URL problem that names the field and the allowed values.
import type {} from "../../web/src/app";
import AxeBuilder from "@axe-core/playwright";
import { expect, test, type BrowserContext, type Page } from "@playwright/test";
import { openNotebook } from "./notebook-helpers";
import { seedSnapshot } from "./python-snapshot";
import { waitReady } from "./wait";

/**
 * The rule for "an English sentence": a run of three or more words of ASCII letters (two
 * letters or more each, "a" and "k" do not count), separated only by spaces and , ; :
 * in a text node or an attribute a reader meets (aria-label, title, placeholder, alt),
 * after the allowed names below are taken out. Not scanned: <code>, <kbd>, <pre>,
 * <samp>, <var>, KaTeX (.katex), the code editor (.cm-editor), <script>, <style>, and
 * anything not rendered (display: none, [hidden], zero size). Numbers and units' symbols
 * (m/s, N/m, kg) are not words of two or more letters in a run, so they pass as they are.
 */
const ENGLISH_RUN = /[A-Za-z]{2,}(?:[ \t,;:]+[A-Za-z]{2,}){2,}/;

/** Names that stay as they are in every language (people, programs, formats, units). */
const NAMES = [
  "Fukumoto", "Suzuki", "Yamamoto", "Furukawa", "PSO", "GA", "Python", "Pyodide", "numpy", "NumPy", "pysim",
  "three.js", "WebGL", "KaTeX", "CSV", "JSON", "URL", "QR", "SPEC.md", "README.md", "http", "https", "NaN", "Infinity",
  "null", "true", "false", "English", "BLX", "Euler", "SwiftShader", "Chromium", "Firefox", "Safari", "MIT",
];
const NAME_RE = new RegExp(`(?<![A-Za-z])(?:${NAMES.map((n) => n.replace(/[.*+?^${}()|[\]\\]/g, "\\$&")).join("|")})(?![A-Za-z])`, "g");

interface Found { where: string; text: string }

/** Every English run under the elements `roots` selects (the rule above), with the cell
 *  (or "header") it is in. */
async function englishOnPage(page: Page, roots = "body"): Promise<Found[]> {
  return page.evaluate(({ rootSel, run, names }) => {
    const RUN = new RegExp(run);
    const NAME = new RegExp(names, "g");
    const SKIP = "code, kbd, pre, samp, var, script, style, .katex, .cm-editor, [hidden], [aria-hidden='true'] .katex";
    const out: { where: string; text: string }[] = [];
    const where = (el: Element): string => el.closest("section.cell")?.getAttribute("data-cell") ?? el.closest("header, nav, main")?.tagName.toLowerCase() ?? "page";
    const shown = (el: Element): boolean => {
      if (el.closest(SKIP)) return false;
      const r = el.getBoundingClientRect();
      if (r.width === 0 && r.height === 0 && !el.closest(".sr-only")) return false;
      return getComputedStyle(el).visibility !== "hidden";
    };
    const check = (el: Element, text: string): void => {
      const clean = text.replace(NAME, "·");
      const m = RUN.exec(clean);
      if (m) out.push({ where: where(el), text: text.trim().slice(0, 160) });
    };
    for (const root of document.querySelectorAll(rootSel)) {
      const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
      for (let n = walker.nextNode(); n; n = walker.nextNode()) {
        const el = n.parentElement;
        if (!el || !n.textContent?.trim() || !shown(el)) continue;
        check(el, n.textContent);
      }
      for (const el of [root, ...root.querySelectorAll("[aria-label], [title], [placeholder], [alt]")]) {
        if (el.closest(SKIP) || el.closest("[hidden]")) continue;
        for (const a of ["aria-label", "title", "placeholder", "alt"]) {
          const v = el.getAttribute(a);
          if (v) check(el, v);
        }
      }
    }
    return out;
  }, { rootSel: roots, run: ENGLISH_RUN.source, names: NAME_RE.source });
}

/** Mount every shown cell, in registry order (the page's sections are in that order). */
async function mountAll(page: Page): Promise<string[]> {
  const ids = await page.locator("section.cell").evaluateAll((els) => els.map((e) => e.getAttribute("data-cell") ?? ""));
  for (const id of ids) {
    await page.evaluate(async (cell) => { await window.fishApp.cell(cell as never); }, id);
  }
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return ids;
}

const byCell = (found: Found[]): Record<string, string[]> => {
  const out: Record<string, string[]> = {};
  for (const f of found) (out[f.where] ??= []).push(f.text);
  return out;
};

test("the rule finds English and passes Japanese, code, numbers, units and names", () => {
  const english = (s: string): boolean => ENGLISH_RUN.test(s.replace(NAME_RE, "·"));
  expect(english("Reset to the lesson")).toBe(true);
  expect(english("授業の設定に戻す")).toBe(false);
  expect(english("k = 2000 N/m, b = 3.5 N·s/m")).toBe(false);
  expect(english("福本・鈴木 (2010) PSO と GA, Python, numpy")).toBe(false);
  expect(english("Python numpy pysim")).toBe(false);
});

test.describe("in Japanese (?lang=ja)", () => {
  test.describe.configure({ mode: "serial" });
  let context: BrowserContext;
  let page: Page;
  test.beforeAll(async ({ browser }) => {
    context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
    page = await context.newPage();
    await openNotebook(page, "?lang=ja");
    await mountAll(page);
  });
  test.afterAll(async () => { await context.close(); });

  test("<html lang=ja>, and the shell (header, controls' badges, units and ranges, replays) has no English", async () => {
    await expect(page.locator("html")).toHaveAttribute("lang", "ja");
    await expect(page.locator("#language")).toHaveValue("ja");
    await expect(page.locator("nav.contents")).toHaveAttribute("aria-label", "セル");
    expect(await page.locator(".control .source").count()).toBeGreaterThan(5);
    // the parts the shell writes (a control's label is the cell's, or pysim's field's)
    const shell = await englishOnPage(page, "header, .control .source, .control .unit, .control input.number, .scene-play");
    expect(byCell(shell), "English in the shell's parts").toEqual({});
  });

  test("the whole page: no English sentence outside code, numbers, units and names", async () => {
    const found = byCell(await englishOnPage(page));
    console.log(`cells still showing English: ${Object.keys(found).join(", ") || "none"}`);
    for (const [cell, lines] of Object.entries(found)) console.log(`  ${cell}: ${lines.length} runs, e.g. ${JSON.stringify(lines.slice(0, 4))}`);
    expect(found).toEqual({});
  });
});

test("a lesson link in Japanese: the lesson bar, the lock marks and the URL problems", async ({ page }) => {
  await openNotebook(page, "?lang=ja&lock=genes,k&large=abc");
  await page.evaluate(async () => { await window.fishApp.cell("springs"); });
  await expect(page.locator(".lesson-bar button[name=lesson-reset]")).toHaveText("授業の設定に戻す");
  await expect(page.locator(".lesson-bar")).toContainText("固定されています");
  await expect(page.locator('#url-problems li[data-field="large"]')).toHaveText('URL のフィールド "large" = "abc": 使える値は 0 または 1。既定値 (0) を使います。');
  await expect(page.locator('#cell-springs .control[data-param="k"] .lock-mark').first()).toContainText("この授業用リンクで固定されています");
  expect(byCell(await englishOnPage(page, "header, .lock-mark, .control .source"))).toEqual({});
});

/** axe findings accepted here, each with its reason (as tests/e2e/accessibility.spec.ts). */
const ALLOWED: { rule: string; target: RegExp; reason: string }[] = [
  {
    rule: "scrollable-region-focusable", target: /\.cm-scroller/,
    reason: "CodeMirror's own scroller (third-party markup) in the Python cell (web/src/features/code, another part of issue 25), wider than 360 px; reported there, not fixed here",
  },
];

test.describe("the pseudo-locale (?lang=en-XA)", () => {
  test.describe.configure({ mode: "serial" });
  let context: BrowserContext;
  let page: Page;
  test.beforeAll(async ({ browser }) => {
    context = await browser.newContext({ viewport: { width: 1366, height: 800 } });
    page = await context.newPage();
    await openNotebook(page, "?lang=en-XA");
    await mountAll(page);
  });
  test.afterAll(async () => { await context.close(); });

  for (const width of [360, 1366]) {
    test(`${width} px: nothing scrolls sideways, no control is cut off, axe is clean`, async () => {
      await page.setViewportSize({ width, height: 800 });
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      await expect(page.locator("html")).toHaveAttribute("lang", "en-XA");
      await expect(page.locator("h1")).toContainText("Á fíšh");
      const s = await page.evaluate(() => {
        // the deepest elements reaching past the right edge, to say what is too wide
        const wide = [...document.querySelectorAll<HTMLElement>("body *")]
          .filter((e) => e.getBoundingClientRect().right > window.innerWidth + 1 && ![...e.children].some((c) => c.getBoundingClientRect().right > window.innerWidth + 1))
          .slice(0, 6).map((e) => `${e.tagName.toLowerCase()}.${e.className} "${e.textContent.trim().slice(0, 50)}"`);
        return { scrollWidth: document.documentElement.scrollWidth, innerWidth: window.innerWidth, wide };
      });
      expect(s.scrollWidth, `scrollWidth at ${width} px; too wide: ${s.wide.join(" | ")}`).toBeLessThanOrEqual(s.innerWidth);
      const cut = await page.evaluate(() => {
        const out: string[] = [];
        for (const el of document.querySelectorAll<HTMLElement>("button, input, select, textarea, a[href]")) {
          if (el.closest("[hidden], .sr-only") || (el instanceof HTMLInputElement && el.type === "hidden")) continue;
          const r = el.getBoundingClientRect();
          if (r.width <= 1 || r.height <= 1 || getComputedStyle(el).visibility === "hidden") continue;
          // inside a box that scrolls sideways on its own (a wide table), it is reachable
          let scroller = false;
          for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
            const o = getComputedStyle(p).overflowX;
            if ((o === "auto" || o === "scroll") && p.scrollWidth > p.clientWidth) { scroller = true; break; }
          }
          if (scroller) continue;
          if (r.left < -1 || r.right > window.innerWidth + 1) {
            out.push(`${el.closest("section.cell")?.getAttribute("data-cell") ?? "header"}: <${el.tagName.toLowerCase()}> "${(el.textContent || el.getAttribute("aria-label") || el.getAttribute("name") || "").trim().slice(0, 40)}" ${Math.round(r.left)}..${Math.round(r.right)}`);
          }
        }
        return out;
      });
      expect(cut, `controls cut off at ${width} px`).toEqual([]);
      const r = await new AxeBuilder({ page }).withTags(["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]).analyze();
      const bad = r.violations.filter((v) => v.impact === "serious" || v.impact === "critical")
        .map((v) => ({ id: v.id, targets: v.nodes.map((n) => n.target.join(" ")).filter((t) => !ALLOWED.some((x) => x.rule === v.id && x.target.test(t))) }))
        .filter((v) => v.targets.length > 0)
        .map((v) => `${v.id}: ${v.targets.slice(0, 5).join(", ")}`);
      expect(bad, `axe at ${width} px`).toEqual([]);
    });
  }
});

test("the language menu switches to Japanese, and the choice survives a reload", async ({ page }) => {
  await openNotebook(page, "");
  await expect(page.locator("html")).toHaveAttribute("lang", "en");
  await page.locator("#language").selectOption("ja");
  await page.waitForURL(/lang=ja/);
  await waitReady(page, "the page after choosing Japanese");
  await expect(page.locator("html")).toHaveAttribute("lang", "ja");
  await expect(page.locator("h1")).toHaveText("バネで泳ぐ魚");
  expect(await page.evaluate(() => localStorage.getItem("fish-lang"))).toBe("ja");
  await page.goto("/"); // no ?lang=: the stored choice
  await waitReady(page, "the page reloaded without ?lang=");
  await expect(page.locator("html")).toHaveAttribute("lang", "ja");
  await expect(page.locator("#language")).toHaveValue("ja");
});

test("the browser's language picks the default (a ja-JP browser gets Japanese)", async ({ browser }) => {
  const context = await browser.newContext({ locale: "ja-JP" });
  await seedSnapshot(context);
  const page = await context.newPage();
  await page.goto("/");
  await waitReady(page, "the page in a ja-JP browser");
  await expect(page.locator("html")).toHaveAttribute("lang", "ja");
  await expect(page.locator("#status-text")).toContainText("Python の準備完了");
  await context.close();
});

test("?lang=xx: a URL problem names the field and the allowed values; the page stays English", async ({ page }) => {
  await openNotebook(page, "?lang=xx");
  const p = page.locator('#url-problems li[data-field="lang"]');
  await expect(p).toContainText('URL field "lang" = "xx": allowed "en", "ja", "en-XA"');
  await expect(page.locator("html")).toHaveAttribute("lang", "en");
});
