// What the Python cell publishes and takes (the "fitnessCode" and "showCode" events of
// the notebook's event map, web/src/notebook/events.ts).
import type { CodeEntry } from "../../protocol";

/** The student's fitness, once it has been run (checked) in the Python cell. */
export interface FitnessCode {
  code: string;
  /** the built-in fitness's time divided by this one's, per batch (null: not measured) */
  slowdown: number | null;
}

/** Code for the Python cell to show (a run file or link brought it); it is not run. */
export interface ShowCode { entry: CodeEntry; code: string; from: string }
