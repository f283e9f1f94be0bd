// The teacher's guide (issue 25, item 4): "For teachers" in the header opens the guide in
// English and in Japanese; three lessons, each with its steps, questions and answers from
// the catalogue; the answers' numbers are measured.json's (pysim's, scripts/lesson_numbers.py),
// and the English text is docs/teaching.md's; printed, the guide alone, one lesson a page;
// each lesson's link opens the notebook configured for it (cells hidden, controls locked,
// the language set).
import { readFileSync } from "node:fs";
import { expect, test, type Page } from "@playwright/test";
import { showCell } from "./notebook-helpers";
import { seedSnapshot } from "./python-snapshot";
import { waitReady } from "./wait";

const read = (path: string): unknown => JSON.parse(readFileSync(new URL(`../../${path}`, import.meta.url), "utf-8"));

interface Lesson { id: string; hide: string[]; lock: string[] }
type Texts = Record<string, string>;
interface LessonText { title: string; goal: string; steps: Texts; questions: Texts; answers: Texts }
interface Teacher { link: string; title: string; lessonHeading: string; open: string; notReached: string; lessons: Record<string, LessonText> }

const LESSONS = read("web/src/features/teacher/lessons.json") as Lesson[];
const VALUES = (read("web/src/features/teacher/measured.json") as { values: Record<string, number | null> }).values;
const CATALOGUE: Record<string, Teacher> = {
  en: (read("web/locales/en.json") as { teacher: Teacher }).teacher,
  ja: (read("web/locales/ja.json") as { teacher: Teacher }).teacher,
};
const DOC = readFileSync(new URL("../../docs/teaching.md", import.meta.url), "utf-8");
const CELLS = ["fish", "springs", "water", "brain", "evolution", "results", "race", "share", "code"];
const PARTS = ["steps", "questions", "answers"] as const;

/** The lesson's query string, as the guide and the doc write it (URL schema order). */
const search = (l: Lesson, lang: string): string => `?hide=${l.hide.join(",")}&lang=${lang}&lock=${l.lock.join(",")}`;
const lesson = (page: Page, id: string): ReturnType<Page["locator"]> => page.locator(`#teachers article.lesson[data-lesson="${id}"]`);

async function openGuide(page: Page, query: string, lang: string): Promise<void> {
  await page.goto(`/${query}`);
  await page.getByRole("link", { name: CATALOGUE[lang]?.link ?? "?" }).click();
  await expect(page).toHaveURL(/#teachers$/);
  await expect(page.locator("#teachers")).toBeVisible();
}

/** Every number in the guide is measured.json's, in the page's language; every one the texts name is shown. */
async function expectMeasured(page: Page, lang: string): Promise<void> {
  const shown = await page.locator("#teachers .measured").evaluateAll((els) =>
    els.map((e) => [(e as HTMLElement).dataset["measure"] ?? "", e.textContent] as const));
  const format = new Intl.NumberFormat(lang, { maximumFractionDigits: 3 });
  expect(shown.length).toBeGreaterThan(30);
  for (const [name, text] of shown) {
    expect(Object.keys(VALUES), `${name} is a measured value`).toContain(name);
    const v = VALUES[name] ?? null;
    expect(text, name).toBe(v === null ? CATALOGUE[lang]?.notReached : format.format(v));
  }
  const named = new Set(Object.values(CATALOGUE[lang]?.lessons ?? {}).flatMap((l) =>
    PARTS.flatMap((p) => Object.values(l[p]).flatMap((s) => [...s.matchAll(/\{\{(\w+)\}\}/g)].map((m) => m[1])))));
  expect(new Set(shown.map(([n]) => n))).toEqual(named);
}

async function expectLessons(page: Page, lang: string): Promise<void> {
  const cat = CATALOGUE[lang];
  if (!cat) throw new Error(`no catalogue ${lang}`);
  await expect(page.locator("#teachers h2")).toHaveText(cat.title);
  await expect(page.locator("#teachers article.lesson")).toHaveCount(3);
  expect(LESSONS.map((l) => l.id)).toEqual(Object.keys(cat.lessons));
  for (const [i, l] of LESSONS.entries()) {
    const el = lesson(page, l.id);
    const text = cat.lessons[l.id];
    if (!text) throw new Error(`no lesson ${l.id}`);
    await expect(el.locator("h3")).toHaveText(`${cat.lessonHeading.replace("{{n}}", String(i + 1))}: ${text.title}`);
    for (const p of PARTS) await expect(el.locator(`ol.lesson-${p} > li`)).toHaveCount(Object.keys(text[p]).length);
    const link = el.locator("a.lesson-link");
    await expect(link).toHaveText(cat.open.replace("{{n}}", String(i + 1)));
    await expect(link).toHaveAttribute("href", `/${search(l, lang)}`);
  }
}

test("For teachers opens the guide in English: three lessons, pysim's numbers, the doc's text", async ({ page }) => {
  await openGuide(page, "", "en");
  await expectLessons(page, "en");
  await expectMeasured(page, "en");
  // docs/teaching.md is the same guide: its links, and every step, question and answer as the page shows it
  for (const l of LESSONS) {
    expect(DOC).toContain(`[\`${search(l, "en")}\`](${search(l, "en")})`);
    expect(DOC).toContain(`[\`${search(l, "ja")}\`](${search(l, "ja")})`);
    for (const p of PARTS) {
      const items = await lesson(page, l.id).locator(`ol.lesson-${p} > li`).allTextContents();
      for (const [i, item] of items.entries()) expect(DOC.replace(/`/g, ""), `${l.id} ${p} ${i + 1}`).toContain(`\n${i + 1}. ${item}\n`);
    }
  }
  // Close hides it and takes #teachers off the address
  await page.getByRole("button", { name: "Close the guide" }).click();
  await expect(page.locator("#teachers")).toBeHidden();
  expect(new URL(page.url()).hash).toBe("");
});

test("?lang=ja: 教員の方へ opens the guide in Japanese, with the same numbers and Japanese lesson links", async ({ page }) => {
  await openGuide(page, "?lang=ja", "ja");
  await expect(page.locator("html")).toHaveAttribute("lang", "ja");
  await expectLessons(page, "ja");
  await expectMeasured(page, "ja");
});

test("#teachers in the address opens the guide; printed, the guide alone with a page break before each lesson", async ({ page }) => {
  await page.goto("/#teachers");
  await expect(page.locator("#teachers")).toBeVisible();
  await page.emulateMedia({ media: "print" });
  await expect(page.locator("header")).toBeHidden();
  await expect(page.locator("#notebook")).toBeHidden();
  await expect(page.locator(".teacher-tools")).toBeHidden();
  await expect(page.locator("#teachers article.lesson")).toHaveCount(3);
  const breaks = await page.locator("#teachers article.lesson").evaluateAll((els) => els.map((e) => getComputedStyle(e).breakBefore));
  expect(breaks).toEqual(["page", "page", "page"]);
  expect(await page.evaluate(() => getComputedStyle(document.body).backgroundColor)).toBe("rgb(255, 255, 255)");
  // not open: printing the notebook is left as it was
  await page.emulateMedia({ media: "screen" });
  await page.getByRole("button", { name: "Close the guide" }).click();
  await page.emulateMedia({ media: "print" });
  await expect(page.locator("header")).toBeVisible();
});

/** The page opened from a lesson link: its cells hidden, its locks locked, its language. */
async function expectConfigured(page: Page, l: Lesson, lang: string): Promise<void> {
  await expect(page.locator("html")).toHaveAttribute("lang", lang);
  expect(new URL(page.url()).search).toBe(new URL(`http://x/${search(l, lang)}`).search);
  for (const id of CELLS) await expect(page.locator(`#cell-${id}`)).toHaveCount(l.hide.includes(id) ? 0 : 1);
  if (l.lock.includes("k")) {
    const springs = page.locator("#cell-springs");
    await showCell(springs);
    for (const name of ["k", "b"]) {
      await expect(springs.locator(`.control[data-param="${name}"] input.number`)).toBeDisabled();
      await expect(springs.locator(`.control[data-param="${name}"] .lock-mark`)).toHaveCount(1);
    }
    await expect(springs.locator('.control[data-param="frequency"] input.number')).toBeEnabled();
  }
  if (l.lock.includes("genes")) {
    const evo = page.locator("#cell-evolution");
    await showCell(evo);
    await expect(evo.locator('input[name="group-springs"]')).toBeDisabled();
    await expect(evo.locator('input[name="seed"]')).toBeDisabled();
    await expect(evo.locator('input[name="population"]')).toBeEnabled();
    await expect(evo.locator('input[name="iterations"]')).toBeEnabled();
  }
  await expect(page.locator(".lesson-bar")).toBeVisible();
}

for (const [i, l] of LESSONS.entries()) {
  test(`lesson ${i + 1} (${l.id}): its link opens the notebook configured for it`, async ({ page }) => {
    await seedSnapshot(page.context()); // Python from the snapshot, as on a second visit
    await openGuide(page, "", "en");
    await lesson(page, l.id).locator("a.lesson-link").click();
    await waitReady(page, `lesson ${i + 1}'s link`);
    await expectConfigured(page, l, "en");
  });
}

test("in Japanese, a lesson link opens the Japanese page configured for it", async ({ page }) => {
  const l = LESSONS[1];
  if (!l) throw new Error("no lesson 2");
  await seedSnapshot(page.context());
  await openGuide(page, "?lang=ja", "ja");
  await lesson(page, l.id).locator("a.lesson-link").click();
  await waitReady(page, "lesson 2's Japanese link");
  await expectConfigured(page, l, "ja");
});
