// What a notebook cell is, and what the notebook hands it when it mounts.
//
// A cell is one section of the paper (prose, equations, a live widget). It lives in its
// own folder web/src/features/<name>/ and is listed once in web/src/registry.ts. The notebook builds
// the cell's frame (heading, prose, widget and controls areas) at once and calls mount()
// with it when the cell comes near the viewport (./layout.ts), which may be before Python
// is ready: prose and equations show while the engine loads; anything that needs pysim
// awaits `ctx.description`. Work nobody looks at yet waits for `ctx.idle()`.
import type { WorkerClient } from "../client";
import type { GenomeService } from "../genome/service";
import type { Description } from "../protocol";
import type { PlotHub } from "../plot/hub";
import type { UrlState } from "../url/state";
import type { EventHub } from "./events";
import type { ParamTable } from "./params";

export type { EventHub, NotebookEvents, SharedGenome } from "./events";

/** The areas of a cell's frame. Teacher mode may hide `prose` and `controls`. */
export interface CellParts {
  /** the whole <section> (data-cell = id) */
  root: HTMLElement;
  /** short text and equations (hidden by ?prose=0) */
  prose: HTMLElement;
  /** the live widget: a 3D view, plots, a drawing (always shown) */
  widget: HTMLElement;
  /** inputs that change the widget (hidden by ?controls=0) */
  controls: HTMLElement;
  /** one line under the widget for results and refused inputs (role=status) */
  status: HTMLElement;
}

export interface CellContext {
  client: WorkerClient;
  /** a genome's trajectory and analysis, simulated once for every cell that shows it */
  genomes: GenomeService;
  /** pysim's describe(), once Python is ready (rejects if start-up failed) */
  description: Promise<Description>;
  /** the parameter table from the same describe() (names, units, ranges, paper|choice) */
  params: Promise<ParamTable>;
  /** the page's URL state (teacher flags and whatever fields cells added) */
  url: UrlState;
  /** the shared plot renderer: plots.create(container, options) */
  plots: PlotHub;
  events: EventHub;
  /**
   * Resolves in idle time after the page is ready (body[data-ready]): for work that
   * no one waits for at load (the gallery's simulations), so it never delays ready.
   */
  idle(): Promise<void>;
  /** show an error in this cell's status line (and keep the cell usable) */
  report(e: unknown): void;
}

/** A handle a cell returns from mount (for tests and for disposing). */
export interface MountedCell<Api = unknown> {
  /** what tests or other code may read (window.fishApp.cells[id]; typed by web/src/registry.ts CellApis) */
  api: Api;
  dispose?(): void;
}

/** A cell whose mount hands back an `Api` (see web/src/registry.ts CellApis). */
export interface Cell<Api = unknown> {
  /** a short lowercase id used in URLs (?hide=water) and as the section's data-cell */
  id: string;
  title: string;
  /** the paper's equations/figures the cell covers, shown beside the title ("eqs. 1–3") */
  covers?: string;
  /** mount at load whatever the viewport shows, when the URL needs it (a shared link) */
  eager?(url: UrlState): boolean;
  mount(parts: CellParts, ctx: CellContext): MountedCell<Api> | Promise<MountedCell<Api>>;
}
