// What the evolution cell publishes and takes (the "run" and "load" events of the
// notebook's event map, web/src/notebook/events.ts).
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

/** Something to load into the evolution cell; `done` hears when it was taken (no
 *  argument) or refused (the error), for a sender that says so (the lesson's Reset). */
export type LoadRequest = (
  | { kind: "link"; run: SharedRun }
  | { kind: "runFile"; file: Json; summary: RunSummary; label: string }
) & { done?: (error?: Error) => void };
