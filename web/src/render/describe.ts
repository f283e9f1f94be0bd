// The 3D scene in words, for screen readers (the canvas's text alternative): where each
// fish is, how far from its goal, how fast it swims, and the playback time. Pure
// functions of the trajectory; FishView calls them at most once a second.
import type { ModelDescription, Trajectory } from "../protocol";
import { t as tr } from "../i18n";

/** The scene at rest (no trajectory yet). */
export function describeRest(model: ModelDescription): string {
  const goals = model.goals.length;
  const bodies = model.bodies.length;
  return goals ? tr("render.restGoals", { bodies, goals }) : tr("render.rest", { bodies });
}

/**
 * The scene at `frame`: per fish (at most four), its distance to its goal (or from
 * its start for a drive) in m and its swimming speed in m/s over the last half second.
 * Goals are numbered from 1, as the cells show them.
 */
export function describeFrame(t: Trajectory, model: ModelDescription, frame: number, playing: boolean): string {
  const f = Math.max(0, Math.min(t.frames - 1, frame));
  const back = Math.max(0, f - Math.max(1, Math.round(0.5 / t.dt)));
  const parts: string[] = [];
  for (let k = 0; k < Math.min(4, t.fish); k++) {
    const i = f * t.fish + k, j = back * t.fish + k;
    const x = (t.head[i * 2] ?? NaN), y = (t.head[i * 2 + 1] ?? NaN);
    const speed = f > back ? Math.hypot(x - (t.head[j * 2] ?? NaN), y - (t.head[j * 2 + 1] ?? NaN)) / ((f - back) * t.dt) : 0;
    const name = t.fish > 1 ? tr("render.fishN", { n: k + 1 }) : tr("render.fish");
    const moving = tr("render.swimming", { speed: speed.toFixed(1) });
    if (t.goals.length >= 2 * (k + 1)) {
      const gx = (t.goals[k * 2] ?? NaN), gy = (t.goals[k * 2 + 1] ?? NaN);
      const g = model.goals.findIndex(([a, b]) => Math.abs(a - gx) < 1e-6 && Math.abs(b - gy) < 1e-6);
      parts.push(tr("render.fromGoal", { name, d: Math.hypot(gx - x, gy - y).toFixed(1), goal: g >= 0 ? g + 1 : "?", moving }));
    } else {
      const x0 = (t.head[k * 2] ?? NaN), y0 = (t.head[k * 2 + 1] ?? NaN);
      parts.push(tr("render.fromStart", { name, d: Math.hypot(x - x0, y - y0).toFixed(1), moving }));
    }
  }
  if (t.fish > 4) parts.push(tr("render.moreFish", { count: t.fish - 4 }));
  const state = playing ? tr("render.playing") : tr("render.paused");
  const time = tr("render.time", { t: (f * t.dt).toFixed(1), total: ((t.frames - 1) * t.dt).toFixed(1), state });
  return `${parts.join("; ")}; ${time}`;
}
