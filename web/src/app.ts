// What the page exposes as window.fishApp, for tests and the benchmark (types only).
import type { WorkerClient } from "./client";
import type { Description, Trajectory } from "./protocol";
import type { FishView } from "./render/view";

export interface FishApp {
  client: WorkerClient;
  view: FishView;
  description: Description | null;
  trajectory: Trajectory | null;
  swim(): Promise<Trajectory>;
}

declare global {
  interface Window { fishApp: FishApp }
}
