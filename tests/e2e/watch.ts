// Records what a page does that tests assert on: every request (page and its worker)
// and every console error or uncaught exception.
import type { BrowserContext, Page } from "@playwright/test";

export interface Watch {
  requests: string[];
  errors: string[];
}

export function watch(context: BrowserContext, page: Page): Watch {
  const w: Watch = { requests: [], errors: [] };
  // Context-level: includes requests made by the page's dedicated worker.
  context.on("request", (r) => w.requests.push(r.url()));
  page.on("console", (m) => { if (m.type() === "error") w.errors.push(m.text()); });
  page.on("pageerror", (e) => w.errors.push(String(e)));
  page.on("worker", (wk) => wk.on("console", (m) => { if (m.type() === "error") w.errors.push(`[worker] ${m.text()}`); }));
  return w;
}

/** Requests that left the page's origin (data: and blob: URLs stay local). */
export function foreign(requests: string[], origin: string): string[] {
  return requests.filter((u) => !u.startsWith(origin + "/") && !u.startsWith("data:") && !u.startsWith("blob:"));
}
