// Small helpers for reading trajectories in cells (no physics here: pysim computes it).
import type { Json, Trajectory } from "../protocol";
import type { ParamSpec } from "./params";

/** Times of each frame (s). */
export function times(t: Trajectory): number[] {
  return Array.from({ length: t.frames }, (_, k) => k * t.dt);
}

/** Column `j` of a frames × fish × n array for fish f. */
export function column(a: ArrayLike<number>, t: Trajectory, n: number, j: number, f = 0, scale = 1): number[] {
  return Array.from({ length: t.frames }, (_, k) => a[(k * t.fish + f) * n + j]! * scale);
}

/** How far the head tip moved along +x (m), frame 0 to the last, for fish f. */
export function headDistance(t: Trajectory, f = 0): number {
  const last = ((t.frames - 1) * t.fish + f) * 2;
  return t.head[last]! - t.head[f * 2]!;
}

/** A drive setting from describe().drives as a ParamSpec (same shape as params). */
export function driveSpec(drives: Json, name: string): ParamSpec {
  if (!Array.isArray(drives)) throw new Error("describe().drives: expected a list");
  const d = drives.find((x) => typeof x === "object" && x !== null && !Array.isArray(x) && x["name"] === name);
  if (!d || typeof d !== "object" || Array.isArray(d)) throw new Error(`describe().drives has no "${name}"`);
  return {
    name, default: Number(d["default"]), unit: String(d["unit"] ?? ""), lo: Number(d["lo"]), hi: Number(d["hi"]),
    source: d["source"] === "paper" ? "paper" : "choice", doc: String(d["doc"] ?? ""), integer: false, group: "drive",
  };
}
