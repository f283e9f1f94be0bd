// The page's one error for a value that is not allowed, and the one function that renders
// it. pysim raises its own FieldError (pysim/errors.py) with the same three fields and
// renders it with the same words (pysim.errors.field_text), so a refusal reads alike
// whichever side made it: "config.population = 1: allowed an integer in [2, 10000]".
import type { FieldProblem } from "../protocol";
import { DEFAULT_LANGUAGE } from "../i18n/languages";
import { lang, t } from "../i18n";
import { localAllowed } from "./allowed";

export type { FieldProblem };

/** How a refused value is shown in a message: JSON, cut to a readable length. */
export function shown(v: unknown): string {
  let text: string;
  try {
    // undefined (not a string) for undefined and functions, whatever its declared type says
    const json: unknown = JSON.stringify(v);
    text = typeof json === "string" ? json : typeof v;
  } catch {
    text = Array.isArray(v) ? "a list" : typeof v; // nested too deeply to print
  }
  return text.length <= 60 ? text : `${text.slice(0, 59)}…`;
}

/**
 * The one line for a refused value: "field = got: allowed …", or "field is missing;
 * allowed …". `reason` (optional) says what is wrong beyond the range: "field = got
 * (reason): allowed …".
 */
export function fieldText(p: FieldProblem & { reason?: string | undefined }, lng?: string): string {
  const o = lng === undefined ? {} : { lng };
  const why = p.reason ? t("errors.why", { reason: p.reason, ...o }) : "";
  return p.got === null
    ? t("errors.missing", { field: p.field, why, allowed: p.allowed, ...o })
    : t("errors.got", { field: p.field, got: p.got, why, allowed: p.allowed, ...o });
}

export interface FieldErrorOptions {
  /** the message, when it says more than fieldText would (pysim's own wording) */
  message?: string;
  /** the Python exception's type name for an error pysim raised ("FieldError"), else null */
  pythonType?: string | null;
  /** what is wrong beyond the range, for fieldText */
  reason?: string;
  /** the part of the value that is usable (a URL field keeps it instead of its default) */
  partial?: unknown;
}

/** A value that is not allowed: where it sits, what is allowed, what came (shown; null:
 *  missing). Made by the page's checks and, from pysim's reply, by the worker client. */
export class FieldError extends Error implements FieldProblem {
  readonly field: string;
  readonly allowed: string;
  readonly got: string | null;
  readonly pythonType: string | null;
  readonly reason: string | undefined;
  readonly partial: unknown;

  constructor(problem: FieldProblem, o: FieldErrorOptions = {}) {
    super(o.message ?? fieldText({ ...problem, reason: o.reason }));
    this.name = o.pythonType ?? "FieldError";
    this.field = problem.field;
    this.allowed = problem.allowed;
    this.got = problem.got;
    this.pythonType = o.pythonType ?? null;
    this.reason = o.reason;
    this.partial = o.partial;
  }
}

/**
 * One line for the user about an error. A FieldError's message is fieldText's line (pysim
 * renders its own with the same words, or writes one that says more, e.g. a file's
 * "values[130] (k2, N/m) = 25000: ..."); anything else by its message. In another
 * language than English, pysim's FieldError is rendered from its fields instead (its
 * English wording is never shown): fieldText with pysim's allowed phrase translated.
 */
export function problemText(e: unknown): string {
  if (e instanceof FieldError && e.pythonType === "FieldError" && lang() !== DEFAULT_LANGUAGE) {
    return fieldText({ field: e.field, allowed: localAllowed(e.allowed), got: e.got, reason: e.reason });
  }
  return e instanceof Error ? e.message : String(e);
}
