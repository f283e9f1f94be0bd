// Builds the notebook: a contents bar, one <section> per cell in registry order (number,
// title, prose, widget, controls, status), teacher-mode flags from the URL, and the
// message listing any bad URL fields. A hidden cell is not mounted at all (no WebGL,
// no work). A cell that throws while mounting shows its error and the others go on.
import type { Cell, CellContext, CellParts, MountedCell } from "./cell";
import type { UrlState } from "../url/state";
import { announceErrors } from "../ui/live";

export interface Notebook {
  mounted: Map<string, MountedCell>;
  /** resolves when every shown cell's mount() has settled */
  settled: Promise<void>;
}

type SharedContext = Omit<CellContext, "report">;

export function buildNotebook(root: HTMLElement, cells: readonly Cell[], ctx: SharedContext): Notebook {
  const url = ctx.url;
  applyFlags(url);
  url.onChange(() => applyFlags(url));
  const hidden = new Set(url.get("hide"));

  const nav = document.createElement("nav");
  nav.className = "contents";
  nav.setAttribute("aria-label", "cells");
  root.append(nav);

  const mounted = new Map<string, MountedCell>();
  const work: Promise<unknown>[] = [];
  cells.forEach((cell, i) => {
    if (hidden.has(cell.id)) return;
    const parts = frame(cell, i + 1);
    root.append(parts.root);
    const a = document.createElement("a");
    a.href = `#cell-${cell.id}`;
    a.textContent = `${i + 1} ${cell.title}`;
    nav.append(a);
    const report = (e: unknown): void => showStatus(parts.status, e);
    try {
      const out = cell.mount(parts, { ...ctx, report });
      work.push(Promise.resolve(out).then(
        (m) => { if (m) mounted.set(cell.id, m); },
        (e: unknown) => report(e),
      ));
    } catch (e) {
      report(e);
    }
  });
  return { mounted, settled: Promise.all(work).then(() => undefined) };
}

function frame(cell: Cell, n: number): CellParts {
  const root = document.createElement("section");
  root.className = "cell";
  root.id = `cell-${cell.id}`;
  root.dataset["cell"] = cell.id;
  const h = document.createElement("h2");
  h.innerHTML = `<span class="cell-number">${n}</span> `;
  h.append(cell.title);
  if (cell.covers) {
    const c = document.createElement("small");
    c.className = "covers";
    c.textContent = cell.covers;
    h.append(" ", c);
  }
  const prose = div("prose");
  const controls = div("controls");
  const widget = div("widget");
  const status = div("cell-status");
  status.setAttribute("role", "status");
  const side = div("cell-side");
  side.append(prose, controls);
  const main = div("cell-main");
  main.append(widget, status);
  announceErrors(status);
  const body = div("cell-body");
  body.append(side, main);
  root.append(h, body);
  return { root, prose, widget, controls, status };
}

function div(cls: string): HTMLDivElement {
  const d = document.createElement("div");
  d.className = cls;
  return d;
}

/** Teacher flags as classes on <html>: CSS does the hiding. */
function applyFlags(url: UrlState): void {
  const c = document.documentElement.classList;
  c.toggle("no-prose", !url.get("prose"));
  c.toggle("no-controls", !url.get("controls"));
  c.toggle("large", url.get("large"));
}

export function showStatus(el: HTMLElement, e: unknown): void {
  el.classList.add("is-error");
  el.textContent = e instanceof Error ? e.message : String(e);
}

/** The list of URL problems, above the notebook (nothing if the URL was fine). */
export function showUrlProblems(el: HTMLElement, url: UrlState): void {
  if (url.problems.length === 0) { el.hidden = true; return; }
  el.hidden = false;
  el.replaceChildren();
  const title = document.createElement("strong");
  title.textContent = "Some settings in the link were not usable:";
  const ul = document.createElement("ul");
  for (const p of url.problems) {
    const li = document.createElement("li");
    li.dataset["field"] = p.field;
    li.textContent = p.message;
    ul.append(li);
  }
  el.append(title, ul);
}
