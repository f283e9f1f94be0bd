// The catalogues on their own, in Node: every language has every key of English, none
// empty, with the same placeholders ({{x}}), inline maths ($…$) and code (`…`); the
// pseudo-locale keeps those whole; and the shell's words in Japanese: a refusal rendered
// from pysim's FieldError fields, URL problems, while docs/teaching.md's table stays English.
import { expect, test } from "@playwright/test";
import { i18n, t } from "../../web/src/i18n";
import { LANGUAGES, DEFAULT_LANGUAGE } from "../../web/src/i18n/languages";
import { pseudoCatalogue, pseudoString } from "../../web/src/i18n/pseudo";
import { FieldError, problemText } from "../../web/src/fields/error";
import { allowedText } from "../../web/src/fields/check";
import { localAllowed } from "../../web/src/fields/allowed";
import { flagTable, parseState } from "../../web/src/url/state";
import { must } from "./must";

type Tree = { [k: string]: string | Tree };

/** Every string of a catalogue by its dotted key. */
function flatten(tree: Tree, prefix = ""): Map<string, string> {
  const out = new Map<string, string>();
  for (const [k, v] of Object.entries(tree)) {
    const key = prefix ? `${prefix}.${k}` : k;
    if (typeof v === "string") out.set(key, v);
    else for (const [kk, vv] of flatten(v, key)) out.set(kk, vv);
  }
  return out;
}

const PLURAL = /_(zero|one|two|few|many|other)$/;
/** What must appear alike in every language: placeholders, inline maths, code. */
const kept = (s: string): string[] => [...s.matchAll(/\{\{[^}]*\}\}|\$[^$]+\$|`[^`]+`/g)].map((m) => m[0]).sort();
const placeholders = (s: string): string[] => [...new Set([...s.matchAll(/\{\{\s*([^},\s]+)[^}]*\}\}/g)].map((m) => m[1] ?? ""))].sort();

const english = flatten(must(LANGUAGES.find((l) => l.tag === DEFAULT_LANGUAGE), "English").catalogue);
const others = LANGUAGES.filter((l) => l.tag !== DEFAULT_LANGUAGE);

test("the catalogue has strings, and Japanese is one of its languages", () => {
  expect(english.size).toBeGreaterThan(100);
  expect(others.map((l) => l.tag)).toContain("ja");
});

for (const l of others) {
  const theirs = flatten(l.catalogue);

  test(`${l.tag}: every key of English is there and none is empty`, () => {
    const missing: string[] = [];
    for (const key of english.keys()) {
      // a plural form English has (key_one) may be folded into another (Japanese: key_other only)
      const base = key.replace(PLURAL, "");
      const has = theirs.has(key) || (PLURAL.test(key) && [...theirs.keys()].some((k) => k.replace(PLURAL, "") === base));
      if (!has) missing.push(key);
    }
    expect(missing, `keys of en.json missing from ${l.tag}.json`).toEqual([]);
    const empty = [...english, ...theirs].filter(([, v]) => v.trim() === "").map(([k]) => k);
    expect(empty, "empty strings").toEqual([]);
    const extra = [...theirs.keys()].filter((k) => !english.has(k) && !english.has(k.replace(PLURAL, "_other")) && !english.has(k.replace(PLURAL, "")));
    expect(extra, `keys of ${l.tag}.json that English lacks`).toEqual([]);
  });

  test(`${l.tag}: the same placeholders, maths and code as English`, () => {
    const differ: string[] = [];
    for (const [key, en] of english) {
      const other = theirs.get(key) ?? theirs.get(key.replace(PLURAL, "_other"));
      if (other === undefined) continue; // reported by the test above
      if (JSON.stringify(placeholders(en)) !== JSON.stringify(placeholders(other))) {
        differ.push(`${key}: {{${placeholders(en).join(", ")}}} vs {{${placeholders(other).join(", ")}}}`);
      }
      const mathsAndCode = (s: string): string[] => kept(s).filter((k) => !k.startsWith("{{"));
      if (JSON.stringify(mathsAndCode(en)) !== JSON.stringify(mathsAndCode(other))) differ.push(`${key}: maths/code ${mathsAndCode(en).join(" ")} vs ${mathsAndCode(other).join(" ")}`);
    }
    expect(differ).toEqual([]);
  });
}

test("the pseudo-locale keeps every placeholder, $maths$ and `code`, and is longer", () => {
  const pseudo = flatten(pseudoCatalogue(Object.fromEntries(english)));
  expect([...pseudo.keys()]).toEqual([...english.keys()]);
  const broken: string[] = [];
  for (const [key, en] of english) {
    const p = must(pseudo.get(key), key);
    if (JSON.stringify(kept(en)) !== JSON.stringify(kept(p))) broken.push(`${key}: ${p}`);
    // the words (outside placeholders, maths and code) grow by ~40 %
    const words = (x: string): number => x.replace(/\{\{[^}]*\}\}|\$[^$]+\$|`[^`]+`/g, "").length;
    if (words(en) > 0 && words(p) < words(en) * 1.3) broken.push(`${key}: not ~40 % longer: ${p}`);
  }
  expect(broken).toEqual([]);
  const p = pseudoString("k = {{k}} N/m, $k_i$ in `pysim`");
  for (const part of ["{{k}}", "$k_i$", "`pysim`", "íñ"]) expect(p).toContain(part);
  expect(p).toMatch(/^\[.* ~+\]$/);
});

test.describe("in Japanese", () => {
  test.beforeAll(async () => { await i18n.changeLanguage("ja"); });
  test.afterAll(async () => { await i18n.changeLanguage(DEFAULT_LANGUAGE); });

  test("pysim's FieldError is rendered from its fields, never in pysim's English", () => {
    const e = new FieldError({ field: "config.population", allowed: "an integer in [2, 10000]", got: "1" },
      { message: "config.population = 1: allowed an integer in [2, 10000]", pythonType: "FieldError" });
    expect(problemText(e)).toBe("config.population = 1: 使える値は [2, 10000] の整数");
    expect(localAllowed("k2: a number in [1000, 20000] N/m")).toBe("k2: [1000, 20000] N/m の数値");
    expect(localAllowed("one of ['ga', 'hybrid', 'pso']")).toBe("['ga', 'hybrid', 'pso'] のいずれか");
    expect(localAllowed("a number or null")).toBe("数値または null");
    // the page's own checks say it in the page's language from the start
    expect(allowedText({ lo: 1000, hi: 20000, integer: false, unit: "N/m" })).toBe("[1000, 20000] N/m の数値");
    expect(allowedText({ lo: 1, hi: 600, integer: true, unit: "steps" })).toBe("[1, 600] ステップ の整数");
  });

  test("URL problems are Japanese; docs/teaching.md's flag table stays English", () => {
    const { problems } = parseState("?large=abc&hide=gills&xx=1", { cellIds: ["fish", "water"] });
    const line = (field: string): string => must(problems.find((p) => p.field === field), field).message;
    expect(line("large")).toBe('URL のフィールド "large" = "abc": 使える値は 0 または 1。既定値 (0) を使います。');
    expect(line("hide")).toContain('不明なセル "gills"');
    expect(line("xx")).toContain('URL のフィールド "xx" は不明なので無視しました');
    expect(flagTable()).toContain("| `large` | 0 or 1 | 0 | large type for a projector |");
    expect(flagTable()).not.toMatch(/[ぁ-んァ-ン一-龯]/);
    expect(t("lesson.locked", { count: 2, names: "a、b" })).toContain("固定されています");
  });
});
