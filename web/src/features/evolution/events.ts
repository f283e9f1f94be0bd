// The notebook events the evolution, results and share cells exchange (added to
// notebook/cell.ts's NotebookEvents by declaration merging, so that file stays as is).
import type { BestGenome, EvolutionConfig, EvolutionState, Json, RunSummary } from "../../protocol";
import type { SharedRun } from "../share/link";

/** The evolution cell's configuration and its run's best so far. */
export interface RunSnapshot {
  config: EvolutionConfig;
  /** the run's best (or the genome a link or file brought), null before any */
  best: BestGenome | null;
  runId: string | null;
  state: EvolutionState | "idle" | "crashed";
  iteration: number;
}

/** Something to load into the evolution cell. */
export type LoadRequest =
  | { kind: "link"; run: SharedRun }
  | { kind: "runFile"; file: Json; summary: RunSummary; label: string };

declare module "../../notebook/cell" {
  interface NotebookEvents {
    /** published by the evolution cell whenever its configuration or best changes */
    run: RunSnapshot;
    /** asks the evolution cell to take a link's configuration or an imported run file */
    load: LoadRequest;
  }
  interface SharedGenome {
    /** engine parameter overrides the genome was evolved with (pysim names) */
    params?: { [name: string]: number | string | boolean };
    perGoal?: number[] | null;
    /** evolved with a student's fitness (the Python cell): `fitness` is of this code */
    fitnessCode?: string;
  }
}
