// The page's words: every string a reader sees comes from a locale catalogue
// (web/locales/<tag>.json) through t(). i18next does the lookup, placeholders and plurals
// (Intl.PluralRules: "1 worker", "2 workers"; Japanese has one form); numbers and units
// are formatted by Intl. Why i18next: docs/choices.md, "The page's languages".
//
// The language is chosen once per page load (?lang=, then the reader's last choice, then
// the browser's languages, then English); changing it reloads the page (./menu.ts).
import i18next, { type TOptions } from "i18next";
import { DEFAULT_LANGUAGE, LANGUAGES, PSEUDO, type Catalogue } from "./languages";
import { pseudoCatalogue } from "./pseudo";

declare module "i18next" {
  interface CustomTypeOptions {
    resources: { translation: Catalogue };
    returnNull: false;
  }
}

/** Where the reader's choice is kept between visits. */
export const STORAGE_KEY = "fish-lang";

const TAGS = [...LANGUAGES.map((l) => l.tag), PSEUDO];

/** The best supported tag for a requested one ("ja-JP" -> "ja"), or null. */
export function supported(tag: string | null | undefined): string | null {
  if (!tag) return null;
  const exact = TAGS.find((t) => t.toLowerCase() === tag.toLowerCase());
  if (exact) return exact;
  const base = tag.toLowerCase().split("-")[0];
  return LANGUAGES.find((l) => l.tag === base)?.tag ?? null;
}

/** ?lang= first, then the reader's stored choice, then the browser's languages, then English. */
export function detectLanguage(): string {
  if (typeof window === "undefined") return DEFAULT_LANGUAGE;
  const fromUrl = supported(new URLSearchParams(location.search).get("lang"));
  if (fromUrl) return fromUrl;
  let stored: string | null = null;
  try { stored = localStorage.getItem(STORAGE_KEY); } catch { /* storage off: a private window */ }
  const fromStore = supported(stored);
  if (fromStore) return fromStore;
  for (const l of navigator.languages) {
    const s = supported(l);
    if (s && s !== PSEUDO) return s;
  }
  return DEFAULT_LANGUAGE;
}

const english = LANGUAGES.find((l) => l.tag === DEFAULT_LANGUAGE)?.catalogue;
const resources: Record<string, { translation: Catalogue }> = {};
for (const l of LANGUAGES) resources[l.tag] = { translation: l.catalogue };
if (english) resources[PSEUDO] = { translation: pseudoCatalogue(english) };

export const i18n = i18next.createInstance();
void i18n.init({
  resources, lng: detectLanguage(), fallbackLng: DEFAULT_LANGUAGE, initAsync: false,
  // the page writes text with textContent (never innerHTML), so no HTML escaping here
  interpolation: { escapeValue: false },
  returnNull: false,
});

/** The page's current language tag. */
export function lang(): string {
  return i18n.language;
}

/** A string of the catalogue (key checked by the compiler against en.json). */
export const t = i18n.t.bind(i18n);

/** English, whatever the page's language: for docs generated from code and for logs. */
export const tEnglish = i18n.getFixedT(DEFAULT_LANGUAGE);

/** A number in the page's language (Intl): digits, grouping, decimal sign. */
export function num(v: number, o: Intl.NumberFormatOptions = {}): string {
  return new Intl.NumberFormat(lang(), o).format(v);
}

export type { TOptions };

type Vars = Record<string, unknown>;
const untyped = i18n.t as unknown as (key: string, vars?: Vars) => string;

/**
 * A string whose key is made at run time (`fields.${name}.label`, a key named in HTML),
 * so the compiler cannot check it: a key missing from the catalogue is reported in the
 * console and shows as the key itself, never as empty text. Prefer t() with a literal key.
 */
export function tKey(key: string, vars?: Vars): string {
  if (!i18n.exists(key)) console.warn(`i18n: no key "${key}" in the ${lang()} catalogue`);
  return untyped(key, vars);
}

/** Whether the catalogue has `key` (in the page's language or English). */
export function hasKey(key: string): boolean {
  return i18n.exists(key);
}
