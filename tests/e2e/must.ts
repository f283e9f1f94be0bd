// A value a test cannot go on without: the value, or a failure that says what was missing
// (instead of a non-null assertion, which would fail later with "undefined").
export function must<T>(value: T | null | undefined, what: string): T {
  if (value === null || value === undefined) throw new Error(`missing: ${what}`);
  return value;
}

/** The capture groups of `re` in `text` (each must be there), e.g. numbers in a status line. */
export function groups(re: RegExp, text: string | null): string[] {
  const m = re.exec(must(text, `text for ${String(re)}`));
  if (!m) throw new Error(`${String(re)} does not match: ${String(text)}`);
  return m.slice(1).map((g, i) => must(g, `group ${i + 1} of ${String(re)}`));
}
