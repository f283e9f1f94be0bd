// Reading what the types cannot prove is there, with a failure that names it. The tsconfig
// has noUncheckedIndexedAccess, so every indexed read may be undefined; these say what to do
// then instead of a non-null assertion, which would fail later as "undefined".

/** `value`, or an Error naming `what` when it is missing (a bug: it was built to be there). */
export function must<T>(value: T | null | undefined, what: string): T {
  if (value === null || value === undefined) throw new Error(`missing: ${what}`);
  return value;
}

/** The i-th item of a non-empty palette or list, wrapping around (i >= 0). */
export function cycle<T>(list: readonly [T, ...T[]], i: number): T {
  return list[i % list.length] ?? list[0];
}
