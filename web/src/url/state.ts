// The page's URL state as a small declarative, typed schema (in the spirit of
// tensorflow/playground's state.ts). Each field says its default, how to read it from
// the URL and how to write it back. A bad value never crashes the page: it becomes a
// UrlProblem naming the field and what is allowed, and the field keeps its default.
//
// To add a field: add one line to SCHEMA (the share-link fields go at the end). Its type
// flows into UrlState.get/set from the field constructor. docs/teaching.md's table of flags is
// flagTable()'s output (a unit test keeps the two equal).
//
// Messages are in the page's language (the catalogue's "url" and "errors" sections);
// allowed(ctx, lng) takes a language so that docs/teaching.md's table stays English.
import { allowedText, parseNumber, type RangeSpec } from "../fields/check";
import { FieldError, fieldText, shown } from "../fields/error";
import type { Description, Json } from "../protocol";
import { supported, t, tEnglish } from "../i18n";
import { DEFAULT_LANGUAGE, LANGUAGES, PSEUDO } from "../i18n/languages";
import { PALETTE_NAMES } from "../ui/palette";

/** What a field's parser may consult (e.g. the notebook's cell ids). */
export interface StateContext {
  cellIds: readonly string[];
  /**
   * pysim's names a lesson link may lock besides LOCK_GROUPS (engine parameters, drives,
   * optimiser parameters: lockableNames(describe())). Unknown until Python is ready:
   * UrlState.recheck() supplies them, and only then are unknown names reported.
   */
  controlNames?: readonly string[];
}

/** A raw value that is not allowed: the one FieldError, `reason` saying what is wrong
 *  beyond the allowed values and `partial` the usable part (kept instead of the default). */
function refused(raw: string, field: string, allowed: string, o: { reason?: string; partial?: unknown } = {}): FieldError {
  return new FieldError({ field, allowed, got: shown(raw) }, o);
}

/** i18next's options for language `lng` (none: the page's). */
const inLang = (lng?: string): { lng?: string } => (lng === undefined ? {} : { lng });
const listOf = (names: readonly string[]): string => names.map((b) => `"${b}"`).join(", ");

export interface Field<T> {
  default: T;
  doc: string;
  /** the allowed values, in words, for messages ("0 or 1", "an integer in [0, 99]");
   *  without a context (docs/teaching.md's table) in general terms; in the page's
   *  language, or in `lng` */
  allowed(ctx?: Partial<StateContext>, lng?: string): string;
  /** read the raw URL text; throw FieldError (its reason and partial value are used)
   *  when it is not allowed; `field` names it (the URL field's name) */
  parse(raw: string, ctx: StateContext, field?: string): T;
  format(v: T): string;
  equal?(a: T, b: T): boolean;
}

// ---------------------------------------------------------------- field constructors

export function bool(def: boolean, doc: string): Field<boolean> {
  return {
    default: def, doc,
    allowed: (_ctx, lng) => t("url.zeroOrOne", inLang(lng)),
    parse(raw, _ctx, field = "value") {
      if (raw === "1" || raw === "true") return true;
      if (raw === "0" || raw === "false") return false;
      throw refused(raw, field, t("url.zeroOrOne"));
    },
    format: (v) => (v ? "1" : "0"),
  };
}

/** A number in a spec's range (integer or not), checked by the page's one checker; the
 *  spec is pysim's (describe) or, for a flag read before Python is up, the flag's own. */
export function number(def: number, spec: RangeSpec, doc: string): Field<number> {
  return {
    default: def, doc,
    allowed: (_ctx, lng) => allowedText(spec, lng),
    parse: (raw, _ctx, field = "value") => parseNumber(raw, spec, field),
    format: (v) => String(v),
  };
}

export function oneOf<const V extends string>(def: V, values: readonly V[], doc: string): Field<V> {
  const allowed = values.map((v) => `"${v}"`).join(", ");
  return {
    default: def, doc,
    allowed: () => allowed,
    parse(raw, _ctx, field = "value") {
      if (!(values as readonly string[]).includes(raw)) throw refused(raw, field, allowed);
      return raw as V;
    },
    format: (v) => v,
  };
}

/** A comma-separated list of the notebook's cell ids (?hide=water,brain). */
export function cellList(doc: string): Field<string[]> {
  const allowed = (ctx?: Partial<StateContext>, lng?: string): string =>
    t("url.cells", { ids: ctx?.cellIds ? ctx.cellIds.join(", ") : t("url.cellsGeneral", inLang(lng)), ...inLang(lng) });
  return {
    default: [], doc, allowed,
    parse(raw, ctx, field = "value") {
      const ids = raw.split(",").map((s) => s.trim()).filter((s) => s !== "");
      const bad = ids.filter((id) => !ctx.cellIds.includes(id));
      if (bad.length > 0) throw refused(raw, field, allowed(ctx), { reason: t("url.unknownCell", { names: listOf(bad) }) });
      return [...new Set(ids)];
    },
    format: (v) => v.join(","),
    equal: (a, b) => a.length === b.length && a.every((x, i) => x === b[i]),
  };
}

/** The page's language: a tag of web/src/i18n/languages.ts (or the pseudo-locale en-XA);
 *  "" (none) lets the page choose (web/src/i18n/index.ts, detectLanguage). */
export function language(doc: string): Field<string> {
  const tags = [...LANGUAGES.map((l) => l.tag), PSEUDO];
  const allowed = tags.map((v) => `"${v}"`).join(", ");
  return {
    default: "", doc,
    allowed: () => allowed,
    parse(raw, _ctx, field = "value") {
      const tag = supported(raw);
      if (tag === null) throw refused(raw, field, allowed);
      return tag;
    },
    format: (v) => v,
  };
}

/** Lock groups: names for several inputs of the evolution cell at once. */
export const LOCK_GROUPS = {
  genes: "the gene groups that evolve",
  optimiser: "the optimiser and its parameters (Table 2)",
  population: "the population",
  iterations: "the number of iterations",
  seed: "the random seed",
} as const;
export type LockGroup = keyof typeof LOCK_GROUPS;

/** A lock group's description in the page's language (the catalogue's url.lockGroups;
 *  LOCK_GROUPS above is the English, for docs). */
export function lockGroupText(g: LockGroup): string {
  return t(`url.lockGroups.${g}`);
}

const NAME = /^[A-Za-z][A-Za-z0-9_]*$/;

/**
 * pysim's names a lesson link may lock, from describe(): engine parameters (k, rho, …),
 * drives (amplitude, z, …) and the optimisers' parameters (w, elite_frac, …; the
 * population is the run's, the "population" group). A control named by a drive plus a number (z1, z2, z3) is
 * locked by the drive's name.
 */
export function lockableNames(d: Pick<Description, "params" | "drives" | "optimisers">): string[] {
  const out = new Set<string>([...d.params.map((p) => p.name), ...d.drives.map((p) => p.name)]);
  const walk = (o: { [k: string]: Json }): void => {
    for (const [k, v] of Object.entries(o)) {
      if (typeof v === "object" && v !== null && !Array.isArray(v)) walk(v);
      else if (typeof v === "number") out.add(k);
    }
  };
  walk(d.optimisers.defaults);
  return [...out].filter((n) => !(n in LOCK_GROUPS));
}

/**
 * A comma-separated list of controls to lock (?lock=genes,optimiser,k): a group of
 * LOCK_GROUPS or one of pysim's names (ctx.controlNames). Unknown names are reported and
 * the known ones still locked. Before pysim's names are known any well-formed name is
 * kept (UrlState.recheck reports the unknown ones once they are).
 */
export function lockList(doc: string): Field<string[]> {
  const groups = Object.keys(LOCK_GROUPS);
  const allowed = (ctx?: Partial<StateContext>, lng?: string): string => t("url.lockAllowed", {
    groups: groups.join(", "),
    names: ctx?.controlNames ? ctx.controlNames.join(", ") : t("url.lockNamesGeneral", inLang(lng)),
    ...inLang(lng),
  });
  return {
    default: [], doc, allowed,
    parse(raw, ctx, field = "value") {
      const names = [...new Set(raw.split(",").map((s) => s.trim()).filter((s) => s !== ""))];
      const known = (n: string): boolean => NAME.test(n)
        && (groups.includes(n) || (ctx.controlNames ? ctx.controlNames.includes(n) : true));
      const bad = names.filter((n) => !known(n));
      if (bad.length > 0) {
        const good = names.filter(known);
        const unknown = t("url.unknownControl", { names: listOf(bad) });
        const reason = good.length ? t("url.stillLocked", { reason: unknown, names: good.join(", ") }) : unknown;
        throw refused(raw, field, allowed(ctx), { reason, partial: good });
      }
      return names;
    },
    format: (v) => v.join(","),
    equal: (a, b) => a.length === b.length && a.every((x, i) => x === b[i]),
  };
}

/**
 * Opaque text another module decodes (a share link's payload): only its characters and
 * length are checked here; the decoder names what is wrong inside.
 */
export function token(pattern: RegExp, maxLength: number, allowed: (lng?: string) => string, doc: string): Field<string> {
  return {
    default: "", doc,
    allowed: (_ctx, lng) => allowed(lng),
    parse(raw, _ctx, field = "value") {
      if (raw.length > maxLength) throw refused(raw, field, allowed(), { reason: t("url.tooLong", { n: raw.length, max: maxLength }) });
      if (!pattern.test(raw)) throw refused(raw, field, allowed());
      return raw;
    },
    format: (v) => v,
  };
}

// ---------------------------------------------------------------- the schema

export const SCHEMA = {
  // teacher mode (issue 5, item 8)
  hide: cellList("cells to hide"),
  prose: bool(true, "show the cells' prose and equations"),
  controls: bool(true, "show the cells' controls"),
  large: bool(false, "large type for a projector"),
  palette: oneOf("normal", PALETTE_NAMES, "colours: “projector” is a high-contrast profile for a washed-out projector (black, white and bright lines; the header's button beside large type)"),
  lang: language("the page's language (the header's menu; without it: the reader's last choice, then the browser's)"),
  // lesson links (issue 13, item 6)
  lock: lockList("controls a lesson link locks (shown disabled, with the reason); “Reset to the lesson” puts the link's state back"),
  // share-link fields (issue 5, item 7) go below
  run: token(/^[A-Za-z0-9._-]+$/, 20_000,
    (lng) => t("url.runAllowed", inLang(lng)),
    "configuration, seed and best genome (web/src/features/share/link.ts)"),
  code: token(/^1\.[A-Za-z0-9_-]+$/, 40_000, (lng) => t("url.codeAllowed", inLang(lng)),
    "Python code for the Python cell, compressed (web/src/features/code/link.ts); shown, never run before Run"),
// eslint-disable-next-line @typescript-eslint/no-explicit-any -- each field keeps its own T
} satisfies Record<string, Field<any>>;

export type Schema = typeof SCHEMA;
export type FieldName = keyof Schema;
export type ValueOf<F> = F extends Field<infer T> ? T : never;
export type StateValues = { [K in FieldName]: ValueOf<Schema[K]> };

export interface UrlProblem {
  field: string;
  raw: string;
  /** the whole message, e.g. `URL field "large" = "abc": allowed 0 or 1. Using the default (0).` */
  message: string;
}

type AnyField = Field<unknown>;
const fields = SCHEMA as unknown as Record<string, AnyField>;

/** Read every schema field from a query string; bad or unknown fields become problems. */
export function parseState(search: string, ctx: StateContext): { values: StateValues; problems: UrlProblem[] } {
  const q = new URLSearchParams(search);
  const values: Record<string, unknown> = {};
  const problems: UrlProblem[] = [];
  for (const [name, f] of Object.entries(fields)) {
    values[name] = f.default;
    const raw = q.get(name);
    if (raw === null) continue;
    try {
      values[name] = f.parse(raw, ctx, name);
    } catch (e) {
      const refusal = e instanceof FieldError ? e : new FieldError({ field: name, allowed: f.allowed(ctx), got: shown(raw) });
      const partial = refusal.partial !== undefined;
      if (partial) values[name] = refusal.partial;
      // the field's refusal, shown under the URL's name (URL field "large")
      const line = fieldText({ field: t("url.field", { name }), allowed: refusal.allowed, got: refusal.got, reason: refusal.reason });
      problems.push({
        field: name, raw,
        message: partial
          ? t("url.using", { line, value: f.format(values[name]) || t("common.none") })
          : t("url.usingDefault", { line, value: f.format(f.default) || t("common.none") }),
      });
    }
  }
  for (const name of new Set(q.keys())) {
    if (!(name in fields)) {
      problems.push({
        field: name, raw: q.get(name) ?? "",
        message: t("url.unknownField", { name, fields: Object.keys(fields).join(", ") }),
      });
    }
  }
  return { values: values as StateValues, problems };
}

/** The query string for `values`: only fields that differ from their defaults. */
export function formatState(values: StateValues): string {
  const q = new URLSearchParams();
  for (const [name, f] of Object.entries(fields)) {
    const v = (values as Record<string, unknown>)[name];
    const same = f.equal ? f.equal(v, f.default) : v === f.default;
    if (!same) q.set(name, f.format(v));
  }
  const s = q.toString();
  return s ? `?${s}` : "";
}

/**
 * docs/teaching.md's table of URL flags ("| flag | allowed | default | what it does |"), one
 * row per schema field, in schema order (tests/e2e/url-state.unit.spec.ts keeps the
 * copy in docs/teaching.md equal to it).
 */
export function flagTable(): string {
  const rows = Object.entries(fields).map(([name, f]) =>
    `| \`${name}\` | ${f.allowed(undefined, DEFAULT_LANGUAGE)} | ${f.format(f.default) || tEnglish("common.none")} | ${f.doc} |`);
  return ["| flag | allowed | default | what it does |", "|---|---|---|---|", ...rows].join("\n");
}

/** The live URL state: read once at start, written back (replaceState) on set. */
export class UrlState {
  problems: UrlProblem[];
  private start: StateValues;
  private values: StateValues;
  private readonly listeners = new Set<(name: FieldName) => void>();
  private readonly problemListeners = new Set<() => void>();
  private readonly changed = new Set<FieldName>();

  constructor(private readonly raw: string, public ctx: StateContext, private readonly writeUrl = true) {
    const { values, problems } = parseState(raw, ctx);
    this.values = values;
    this.start = values;
    this.problems = problems;
  }

  /** The values the page was opened with (a lesson link's state). */
  get initial(): StateValues { return this.start; }

  /**
   * The context grew (pysim's names arrived): read the URL again with it. Fields set
   * since the start keep their values; the problem list is replaced and listeners told.
   */
  recheck(more: Partial<StateContext>): void {
    this.ctx = { ...this.ctx, ...more };
    const { values, problems } = parseState(this.raw, this.ctx);
    const kept = Object.fromEntries([...this.changed].map((n) => [n, this.values[n]]));
    this.values = { ...values, ...kept };
    this.start = values;
    this.problems = problems;
    for (const f of this.problemListeners) f();
  }

  onProblems(f: () => void): () => void {
    this.problemListeners.add(f);
    return () => this.problemListeners.delete(f);
  }

  get<K extends FieldName>(name: K): StateValues[K] {
    return this.values[name];
  }

  set<K extends FieldName>(name: K, value: StateValues[K]): void {
    this.values = { ...this.values, [name]: value };
    this.changed.add(name);
    if (this.writeUrl) history.replaceState(history.state, "", location.pathname + formatState(this.values) + location.hash);
    for (const f of this.listeners) f(name);
  }

  onChange(f: (name: FieldName) => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  /** The query string of the current state (for share links). */
  search(): string {
    return formatState(this.values);
  }
}
