// Every long wait of the end-to-end tests, in one place: how long, and what for.
// The bounds are minutes, not seconds: a classroom laptop (or CI with another job on the
// same 2 cores) boots Pyodide and runs an iteration several times slower than the
// development machine, and a test must not fail for that. How fast the page is, is
// measured by scripts/bench-browser.mjs, which prints numbers; no test asserts a time.
// A wait that runs out says what it was waiting for.
import { expect, type Locator, type Page } from "@playwright/test";

/** Python, numpy, pysim and the notebook's cells, from navigation to body[data-ready]. */
export const READY_MS = 5 * 60_000;
/** A piece of work in the worker: a simulation, or a few iterations of a tiny evolution. */
export const WORK_MS = 5 * 60_000;

const minutes = (ms: number): string => `${ms / 60_000} min`;

/** Wait until the page says it is ready (body[data-ready="true"]). */
export async function waitReady(page: Page, what = "the page"): Promise<void> {
  await expect(page.locator("body"),
    `${what}: waited ${minutes(READY_MS)} for body[data-ready="true"] (Python, numpy, pysim and the cells loaded)`)
    .toHaveAttribute("data-ready", "true", { timeout: READY_MS });
}

/** Wait until `locator` has attribute `name` = `value`: the result of work in the worker. */
export async function waitAttr(locator: Locator, name: string, value: string | RegExp, what: string): Promise<void> {
  await expect(locator, `waited ${minutes(WORK_MS)} for ${what} (${name}=${String(value)})`)
    .toHaveAttribute(name, value, { timeout: WORK_MS });
}

/** Poll `read` (an iteration count, a checkpoint...) until the matcher chained on it holds:
 *  `await waitFor(iteration, "iteration 3").toBeGreaterThanOrEqual(3)`. */
export function waitFor<T>(read: () => Promise<T>, what: string) {
  return expect.poll(read, { message: `waited ${minutes(WORK_MS)} for ${what}`, timeout: WORK_MS });
}
