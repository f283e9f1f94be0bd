// The Python cell's notebook events (added to notebook/cell.ts's NotebookEvents by
// declaration merging, as web/src/evolution/events.ts does).
import type { CodeEntry } from "../../protocol";

/** The student's fitness, once it has been run (checked) in the Python cell. */
export interface FitnessCode {
  code: string;
  /** the built-in fitness's time divided by this one's, per batch (null: not measured) */
  slowdown: number | null;
}

declare module "../../notebook/cell" {
  interface NotebookEvents {
    /** published by the Python cell after the user ran a fitness(trace) */
    fitnessCode: FitnessCode;
    /** asks the Python cell to show code (a run file or link brought it); it is not run */
    showCode: { entry: CodeEntry; code: string; from: string };
  }
}
