// The page's URL state as a small declarative, typed schema (in the spirit of
// tensorflow/playground's state.ts). Each field says its default, how to read it from
// the URL and how to write it back. A bad value never crashes the page: it becomes a
// UrlProblem naming the field and what is allowed, and the field keeps its default.
//
// To add a field: add one line to SCHEMA (the share-link fields go at the end). Its type
// flows into UrlState.get/set from the field constructor.

/** What a field's parser may consult (e.g. the notebook's cell ids). */
export interface StateContext {
  cellIds: readonly string[];
}

export class FieldError extends Error {}

export interface Field<T> {
  default: T;
  doc: string;
  /** the allowed values, in words, for messages ("0 or 1", "an integer in [0, 99]") */
  allowed(ctx: StateContext): string;
  /** read the raw URL text; throw FieldError (any message) when it is not allowed */
  parse(raw: string, ctx: StateContext): T;
  format(v: T): string;
  equal?(a: T, b: T): boolean;
}

// ---------------------------------------------------------------- field constructors

export function bool(def: boolean, doc: string): Field<boolean> {
  return {
    default: def, doc,
    allowed: () => "0 or 1",
    parse(raw) {
      if (raw === "1" || raw === "true") return true;
      if (raw === "0" || raw === "false") return false;
      throw new FieldError();
    },
    format: (v) => (v ? "1" : "0"),
  };
}

export function int(def: number, lo: number, hi: number, doc: string): Field<number> {
  return {
    default: def, doc,
    allowed: () => `an integer in [${lo}, ${hi}]`,
    parse(raw) {
      const v = Number(raw);
      if (raw.trim() === "" || !Number.isInteger(v) || v < lo || v > hi) throw new FieldError();
      return v;
    },
    format: (v) => String(v),
  };
}

export function num(def: number, lo: number, hi: number, doc: string): Field<number> {
  return {
    default: def, doc,
    allowed: () => `a number in [${lo}, ${hi}]`,
    parse(raw) {
      const v = Number(raw);
      if (raw.trim() === "" || !Number.isFinite(v) || v < lo || v > hi) throw new FieldError();
      return v;
    },
    format: (v) => String(v),
  };
}

export function oneOf<const V extends string>(def: V, values: readonly V[], doc: string): Field<V> {
  return {
    default: def, doc,
    allowed: () => values.map((v) => `"${v}"`).join(", "),
    parse(raw) {
      if (!(values as readonly string[]).includes(raw)) throw new FieldError();
      return raw as V;
    },
    format: (v) => v,
  };
}

/** A comma-separated list of the notebook's cell ids (?hide=water,brain). */
export function cellList(doc: string): Field<string[]> {
  return {
    default: [], doc,
    allowed: (ctx) => `a comma-separated list of ${ctx.cellIds.join(", ")}`,
    parse(raw, ctx) {
      const ids = raw.split(",").map((s) => s.trim()).filter((s) => s !== "");
      const bad = ids.filter((id) => !ctx.cellIds.includes(id));
      if (bad.length > 0) throw new FieldError(`unknown cell ${bad.map((b) => `"${b}"`).join(", ")}`);
      return [...new Set(ids)];
    },
    format: (v) => v.join(","),
    equal: (a, b) => a.length === b.length && a.every((x, i) => x === b[i]),
  };
}

/**
 * Opaque text another module decodes (a share link's payload): only its characters and
 * length are checked here; the decoder names what is wrong inside.
 */
export function token(pattern: RegExp, maxLength: number, allowed: string, doc: string): Field<string> {
  return {
    default: "", doc,
    allowed: () => allowed,
    parse(raw) {
      if (raw.length > maxLength) throw new FieldError(`${raw.length} characters, at most ${maxLength}`);
      if (!pattern.test(raw)) throw new FieldError();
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
  // share-link fields (issue 5, item 7) go below
  run: token(/^[A-Za-z0-9._-]+$/, 20_000,
    "a link made by “Copy link” (cell 7)",
    "configuration, seed and best genome (web/src/share/link.ts)"),
  code: token(/^1\.[A-Za-z0-9_-]+$/, 40_000, "code put in the link by the Python cell (Run)",
    "Python code for the Python cell, compressed (web/src/code/link.ts); shown, never run before Run"),
// eslint-disable-next-line @typescript-eslint/no-explicit-any -- each field keeps its own T
} satisfies Record<string, Field<any>>;

export type Schema = typeof SCHEMA;
export type FieldName = keyof Schema;
export type ValueOf<F> = F extends Field<infer T> ? T : never;
export type StateValues = { [K in FieldName]: ValueOf<Schema[K]> };

export interface UrlProblem {
  field: string;
  raw: string;
  /** the whole message, e.g. `URL field "large": "abc" is not allowed; allowed: 0 or 1. Using the default (0).` */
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
      values[name] = f.parse(raw, ctx);
    } catch (e) {
      const why = e instanceof FieldError && e.message ? ` (${e.message})` : "";
      problems.push({
        field: name, raw,
        message: `URL field "${name}": "${raw}" is not allowed${why}; allowed: ${f.allowed(ctx)}. `
          + `Using the default (${f.format(f.default) || "none"}).`,
      });
    }
  }
  for (const name of new Set(q.keys())) {
    if (!(name in fields)) {
      problems.push({
        field: name, raw: q.get(name) ?? "",
        message: `URL field "${name}" is not known and was ignored; known fields: ${Object.keys(fields).join(", ")}.`,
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

/** The live URL state: read once at start, written back (replaceState) on set. */
export class UrlState {
  readonly problems: UrlProblem[];
  private values: StateValues;
  private readonly listeners = new Set<(name: FieldName) => void>();

  constructor(search: string, readonly ctx: StateContext, private readonly writeUrl = true) {
    const { values, problems } = parseState(search, ctx);
    this.values = values;
    this.problems = problems;
  }

  get<K extends FieldName>(name: K): StateValues[K] {
    return this.values[name];
  }

  set<K extends FieldName>(name: K, value: StateValues[K]): void {
    this.values = { ...this.values, [name]: value };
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
