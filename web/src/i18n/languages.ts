// The page's languages: one line each. To add a language, write its catalogue
// web/locales/<tag>.json (a copy of en.json, translated) and add its line here.
import en from "../../locales/en.json" with { type: "json" };
import ja from "../../locales/ja.json" with { type: "json" };

/** A catalogue: the English one's shape (every key of en.json; a test keeps the others whole). */
export type Catalogue = typeof en;

export interface Language {
  /** BCP 47 tag: ?lang=, <html lang>, Intl */
  tag: string;
  /** the language's own name, as its speakers write it (the menu shows these) */
  name: string;
  catalogue: Catalogue;
}

export const LANGUAGES: readonly Language[] = [
  { tag: "en", name: "English", catalogue: en },
  { tag: "ja", name: "日本語", catalogue: ja },
];

/** The pseudo-locale for layout tests (?lang=en-XA): English, each string ~40 % longer
 *  with accented letters (./pseudo.ts). Not in the menu. */
export const PSEUDO = "en-XA";

export const DEFAULT_LANGUAGE = "en";
