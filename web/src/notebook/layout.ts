// Builds the notebook: a contents bar, one <section> per cell in registry order (number,
// title, prose, widget, controls, status), teacher-mode flags from the URL, and the
// message listing any bad URL fields. Every shown cell gets its frame at once, but a
// cell mounts (prose, equations, scene, plots, its first simulation) only when it comes
// near the viewport, or when the URL asks for it (Cell.eager), or on demand (mount(id)):
// a page that is ready at Pyodide's own speed. A hidden cell is not mounted at all (no
// WebGL, no work). A cell that throws while mounting shows its error and the others go on.
import type { Cell, CellContext, CellParts, MountedCell } from "./cell";
import type { UrlState } from "../url/state";
import { announceErrors } from "../ui/live";
import { problemText } from "../fields/error";
import { t } from "../i18n";
import { must } from "../must";

export interface Notebook {
  mounted: Map<string, MountedCell>;
  /** resolves when every mount begun so far (and any begun meanwhile) has settled */
  settled(): Promise<void>;
  /** mount a shown cell now if it is not yet; resolves with its handle once settled */
  mount(id: string): Promise<MountedCell | undefined>;
}

type SharedContext = Omit<CellContext, "report">;

/**
 * How near the viewport a cell starts mounting: half a screen above and below, so a
 * student scrolling at reading speed finds it built.
 */
export const MOUNT_MARGIN = "50% 0px";

export function buildNotebook(root: HTMLElement, cells: readonly Cell[], ctx: SharedContext): Notebook {
  const url = ctx.url;
  applyFlags(url);
  url.onChange(() => applyFlags(url));
  const hidden = new Set(url.get("hide"));

  const nav = document.createElement("nav");
  nav.className = "contents";
  nav.setAttribute("aria-label", t("notebook.contents"));
  root.append(nav);

  const mounted = new Map<string, MountedCell>();
  const work = new Map<string, Promise<MountedCell | undefined>>();
  const frames = new Map<string, { cell: Cell; parts: CellParts }>();
  const wanted = new Set<string>();

  /** `seen`: called by the observer (the cell came near the viewport). */
  const mount = (id: string, seen = false): Promise<MountedCell | undefined> => {
    if (!seen) wanted.add(id); // asked for by code (or the URL): mounts wherever it is
    const started = work.get(id);
    if (started) return started;
    const f = frames.get(id);
    if (!f) return Promise.resolve(undefined); // hidden or unknown: never mounted
    const { cell, parts } = f;
    observer?.unobserve(parts.root);
    // "queued" keeps the placeholder height until the cell's own content is in: cells
    // queued together must not collapse and pull the ones below into view.
    parts.root.dataset["mount"] = "queued";
    const report = (e: unknown): void => showStatus(parts.status, e);
    const done = (m: MountedCell | undefined): MountedCell | undefined => {
      if (m) mounted.set(cell.id, m);
      parts.root.dataset["mount"] = "done";
      return m;
    };
    const failed = (e: unknown): undefined => { report(e); parts.root.dataset["mount"] = "done"; return undefined; };
    // Each cell's mount starts in a task of its own (scene, plots, controls are a few
    // hundred ms of main thread on a slow laptop: several in one task would block).
    const begun = queue.then(nextTask).then(() => {
      // Seen by the observer while the cells above were still empty, and pushed away
      // since by their content: back to waiting.
      if (!wanted.has(id) && observer && !nearViewport(parts.root)) {
        parts.root.dataset["mount"] = "waiting";
        work.delete(id);
        observer.observe(parts.root);
        return { p: Promise.resolve(undefined) };
      }
      parts.root.dataset["mount"] = "mounting";
      try {
        // describe() reaches every cell at once: each cell's continuation gets a task of
        // its own too (together they blocked the page ~400 ms at ready).
        const description = ctx.description.then(async (d) => { await nextTask(); return d; });
        return { p: Promise.resolve(cell.mount(parts, { ...ctx, description, report })).then(done, failed) };
      } catch (e) {
        failed(e);
        return { p: Promise.resolve(undefined) };
      }
    });
    queue = begun.then(() => undefined);
    const p = begun.then((s) => s.p);
    work.set(id, p);
    return p;
  };
  let queue: Promise<void> = Promise.resolve();

  // No IntersectionObserver (very old browsers): mount everything, as before.
  const observer = typeof IntersectionObserver === "undefined" ? null : new IntersectionObserver((entries) => {
    for (const e of entries) if (e.isIntersecting) void mount(must((e.target as HTMLElement).dataset["cell"], "an observed frame's cell id"), true);
  }, { rootMargin: MOUNT_MARGIN });

  cells.forEach((cell, i) => {
    if (hidden.has(cell.id)) return;
    const parts = frame(cell, i + 1);
    parts.root.dataset["mount"] = "waiting";
    root.append(parts.root);
    frames.set(cell.id, { cell, parts });
    const a = document.createElement("a");
    a.href = `#cell-${cell.id}`;
    a.textContent = `${i + 1} ${cell.title}`;
    nav.append(a);
  });
  for (const [id, { cell, parts }] of frames) {
    if (!observer || cell.eager?.(url)) void mount(id);
    else observer.observe(parts.root);
  }

  const settled = async (): Promise<void> => {
    for (let n = -1; n !== work.size;) {
      n = work.size;
      await Promise.all(work.values());
    }
  };
  return { mounted, settled, mount };
}

/** Whether `el` is within MOUNT_MARGIN (half a screen) of the viewport now. */
function nearViewport(el: HTMLElement): boolean {
  const r = el.getBoundingClientRect(), h = window.innerHeight;
  return r.top < h * 1.5 && r.bottom > -h * 0.5;
}

const nextTask = (): Promise<void> => new Promise((r) => setTimeout(r, 0));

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
  el.textContent = problemText(e);
}

/** The list of URL problems, above the notebook (nothing if the URL was fine); redrawn
 *  when the URL is checked again (a lesson link's lock names, once pysim's are known). */
export function showUrlProblems(el: HTMLElement, url: UrlState): void {
  url.onProblems(() => drawUrlProblems(el, url));
  drawUrlProblems(el, url);
}

function drawUrlProblems(el: HTMLElement, url: UrlState): void {
  if (url.problems.length === 0) { el.hidden = true; return; }
  el.hidden = false;
  el.replaceChildren();
  const title = document.createElement("strong");
  title.textContent = t("notebook.urlProblems");
  const ul = document.createElement("ul");
  for (const p of url.problems) {
    const li = document.createElement("li");
    li.dataset["field"] = p.field;
    li.textContent = p.message;
    ul.append(li);
  }
  el.append(title, ul);
}
