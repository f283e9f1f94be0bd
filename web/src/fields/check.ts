// The page's one range check. Ranges come from pysim's specs (describe(): parameters,
// drives, the evolution configuration's fields, gene layouts), read by the worker; a
// field the page checks before Python is up (URL flags) passes its own spec here.
import { fmt, unitText } from "../notebook/params";
import { t } from "../i18n";
import { FieldError, shown } from "./error";

/** The part of a spec a check needs (pysim's ParamSpec has these and more). */
export interface RangeSpec {
  lo: number;
  hi: number;
  integer: boolean;
  /** pysim's unit ("N/m", "1" or "" for none) */
  unit: string;
}

/** A bound as a message shows it: integers exactly, other numbers as labels do. */
function bound(v: number): string {
  return Number.isSafeInteger(v) ? String(v) : fmt(v);
}

/** What is allowed, in words (the page's language, or `lng`): "an integer in [2, 10000]",
 *  "a number in [1000, 20000] N/m". */
export function allowedText(s: RangeSpec, lng?: string): string {
  const unit = s.unit && s.unit !== "1" ? ` ${unitText(s.unit, lng)}` : "";
  const vars = { lo: bound(s.lo), hi: bound(s.hi), unit, ...(lng === undefined ? {} : { lng }) };
  return s.integer ? t("errors.integerIn", vars) : t("errors.numberIn", vars);
}

/** What a refusal says is allowed: built only when a value is refused (its words are a
 *  translation, and a genome's check runs one per gene, most of them fitting). */
export type Allowed = () => string;

/** `value` if it is a finite number in the spec's range (an integer where it must be);
 *  else FieldError naming `field`. Text is refused: JSON and the page's inputs send numbers. */
export function checkNumber(value: unknown, s: RangeSpec, field: string, allowed: Allowed = () => allowedText(s)): number {
  const ok = typeof value === "number" && Number.isFinite(value) && value >= s.lo && value <= s.hi
    && (!s.integer || Number.isInteger(value));
  if (!ok) throw new FieldError({ field, allowed: allowed(), got: shown(value) });
  return value;
}

/** A number typed or read as text (an input box, a URL flag), checked as checkNumber does;
 *  the refusal shows the text as given. */
export function parseNumber(text: string, s: RangeSpec, field: string, allowed: Allowed = () => allowedText(s)): number {
  const v = text.trim() === "" ? NaN : Number(text);
  try {
    return checkNumber(v, s, field, allowed);
  } catch {
    throw new FieldError({ field, allowed: allowed(), got: shown(text) });
  }
}
