// The pseudo-locale (en-XA): every English string with accented letters and about 40 %
// more length, so a layout that breaks in a longer language (German, Finnish) breaks in a
// test first (PhET's "double length" mode, gentler). Placeholders ({{n}}), inline maths
// ($…$), code (`…`) and i18next's nesting stay exactly as they are.

const ACCENTS: Record<string, string> = {
  a: "á", e: "é", i: "í", o: "ó", u: "ú", y: "ý", c: "ç", n: "ñ", s: "š", z: "ž",
  A: "Á", E: "É", I: "Í", O: "Ó", U: "Ú", Y: "Ý", C: "Ç", N: "Ñ", S: "Š", Z: "Ž",
};
const KEEP = /(\{\{[^}]*\}\}|\$[^$]+\$|`[^`]+`|\$t\([^)]*\))/;

/** One string, pseudo-localised: accented, then padded by ~40 % (at least 2 characters). */
export function pseudoString(s: string): string {
  const body = s.split(KEEP).map((part, i) => (i % 2 === 1 ? part : part.replace(/[A-Za-z]/g, (c) => ACCENTS[c] ?? c))).join("");
  const letters = s.replace(new RegExp(KEEP.source, "g"), "").length;
  if (letters === 0) return s;
  // the padding breaks like words do (a run of 200 tildes would be one unbreakable word,
  // wider than a phone, where a real translation's longer words would wrap)
  const n = Math.max(2, Math.round(letters * 0.4));
  const pad = Array.from({ length: n }, (_, i) => (i % 6 === 5 ? " " : "~")).join("").trimEnd();
  return `[${body} ${pad}]`;
}

/** Every string of a catalogue, pseudo-localised (same keys). */
export function pseudoCatalogue<T>(c: T): T {
  const walk = (v: unknown): unknown => {
    if (typeof v === "string") return pseudoString(v);
    if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, walk(x)]));
    return v;
  };
  return walk(c) as T;
}
