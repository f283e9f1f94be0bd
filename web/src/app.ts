// What the page exposes as window.fishApp, for tests and the benchmark (types only).
import type { WorkerClient } from "./client";
import type { CellApis, CellId } from "./registry";
import type { GenomeService } from "./genome/service";
import type { PlotHub } from "./plot/hub";
import type { Description, Trajectory } from "./protocol";
import type { FishView } from "./render/view";
import type { UrlState } from "./url/state";
import type { SnapshotOutcome } from "./worker/snapshot";

export interface FishApp {
  client: WorkerClient;
  /** the genome service every cell asks for a genome's trajectory and analysis */
  genomes: GenomeService;
  /** the springs cell's scene (where swim() plays); reading it throws if that cell is hidden */
  view: FishView;
  description: Description | null;
  trajectory: Trajectory | null;
  /** swim pysim's default travelling wave in the springs cell */
  swim(): Promise<Trajectory>;
  /** each mounted cell's api, by cell id (cells mount as they come near the viewport) */
  readonly cells: Partial<CellApis>;
  /** mount cell `id` now if it has not yet, and resolve with its api (undefined if hidden) */
  cell<K extends CellId>(id: K): Promise<CellApis[K] | undefined>;
  /** requests the page's client has sent, by type (WorkerClient.sent) */
  readonly requests: WorkerClient["sent"];
  plots: PlotHub;
  url: UrlState;
  /** this browser's Python snapshot (worker/snapshot.ts), once the page has kept it in idle time */
  snapshot: Promise<SnapshotOutcome>;
}

declare global {
  interface Window { fishApp: FishApp }
}
