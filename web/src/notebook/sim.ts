// Small helpers for reading trajectories in cells (no physics here: pysim computes it).
import type { ParamSpec, Trajectory } from "../protocol";

/** Times of each frame (s). */
export function times(t: Trajectory): number[] {
  return Array.from({ length: t.frames }, (_, k) => k * t.dt);
}

/** Column `j` of a frames × fish × n array for fish f. */
export function column(a: ArrayLike<number>, t: Trajectory, n: number, j: number, f = 0, scale = 1): number[] {
  return Array.from({ length: t.frames }, (_, k) => (a[(k * t.fish + f) * n + j] ?? NaN) * scale);
}

/** How far the head tip moved along +x (m), frame 0 to the last, for fish f. */
export function headDistance(t: Trajectory, f = 0): number {
  const last = ((t.frames - 1) * t.fish + f) * 2;
  return (t.head[last] ?? NaN) - (t.head[f * 2] ?? NaN);
}

/** A drive setting from describe().drives (same shape as params); throws naming it. */
export function driveSpec(drives: readonly ParamSpec[], name: string): ParamSpec {
  const d = drives.find((x) => x.name === name);
  if (!d) throw new Error(`describe().drives has no "${name}"; known: ${drives.map((x) => x.name).join(", ")}`);
  return d;
}
