// What the lanes read from the page (window.fishApp, web/src/app.ts's FishApp): only the
// parts the smoke steps use, typed here because the lanes are plain Node scripts, checked
// by tsconfig.scripts.json, which does not compile web/src (Vite's types). A field renamed
// in the app fails the lane at run time with the step that reads it.
export interface LaneOutcome {
  best: number[]; mean: number[]; phase: string[]; bestSoFar: number[];
  genome: number[]; perGoal: number[]; fitness: number;
}

interface LaneView {
  renders: number;
  canvas: HTMLCanvasElement;
  render(): void;
  player: { frame: number; frameCount: number; playing: boolean; speed: number; play(): void };
  countNonBackgroundPixels(): { total: number; differing: number };
}

interface LaneTrajectory { frames: number; fish: number; head: Float64Array }

export interface LaneApp {
  client: {
    pythonStart: { from: "scratch"; note: string | null } | { from: "snapshot" } | null;
    stages: { stage: string; progress: number }[];
  };
  view: LaneView;
  swim(): Promise<LaneTrajectory>;
  cell(id: string): Promise<unknown>;
  readonly cells: Record<string, unknown>;
  snapshot: Promise<{ kind: "saved"; bytes: number; seconds: number } | { kind: "kept" } | { kind: "off"; why: string }>;
}

export interface LaneEvolutionApi {
  session: {
    state: string;
    history: { best: number[]; mean: number[]; phase: string[] };
    bestSoFar: number[];
    best: { genome: number[]; fitness: number; perGoal: number[] } | null;
  };
  pool: { status: { using: number; target: number; states: string[] } };
}

/** The page's window as the lanes see it (a cast, as scripts/bench-browser.mjs does: no
 * global declaration, so other scripts keep their own view of fishApp). */
export type LaneWindow = Window & typeof globalThis & {
  fishApp: LaneApp;
  /** set by the lanes: the snapshot's outcome, once the page has kept it */
  __laneSnapshot?: Awaited<LaneApp["snapshot"]>;
};
