// What the race scene adds to the shared FishView: each racer's path in its colour (the
// middle body's centre, so it does not hide the view's white head and yellow tail
// trails) and an HTML label over its head with its name and, once it has reached the
// goal, its place. Lane i's fish, path, label and goal ring share GOAL_COLOURS[i] (the
// view draws goal i in that colour, and the race gives it lane i's goal).
import * as THREE from "three";
import type { Trajectory } from "../../protocol";
import { planeToThree } from "../../render/coords";
import { GOAL_COLOURS } from "../../render/goals";
import { Trail } from "../../render/trails";
import type { FishView } from "../../render/view";
import { must, cycle } from "../../must";
import { t } from "../../i18n/index";

export const RACER_COLOURS = GOAL_COLOURS;
const LIFT = 0.9; // m above the head tip, where the label sits

export const css = (c: number): string => `#${c.toString(16).padStart(6, "0")}`;

/** A finish place: 1 -> "1st", 2 -> "2nd", … (the language's ordinal rules, Intl.PluralRules). */
export function ordinal(n: number): string {
  return t("race.place", { count: n, ordinal: true });
}

export interface Lane {
  name: string;
  /** s towards the race goal; null: not reached in the trial */
  reachTime: number | null;
  /** 1-based finish place; null: did not finish */
  place: number | null;
}

export class RaceOverlay {
  private trails: Trail[] = [];
  private labels: HTMLElement[] = [];
  private t: Trajectory | null = null;
  private lanes: Lane[] = [];
  private frame = 0;
  private readonly off: (() => void)[] = [];

  constructor(private readonly view: FishView, private readonly box: HTMLElement) {
    this.off.push(view.onFrame((f) => { this.frame = f; this.place(); }));
    const moved = (): void => this.place();
    view.controls.addEventListener("change", moved);
    this.off.push(() => view.controls.removeEventListener("change", moved));
  }

  show(t: Trajectory, lanes: Lane[]): void {
    this.clear();
    this.t = t;
    this.lanes = lanes;
    const mid = Math.floor(t.bodies / 2);
    const xy = new Float64Array(t.frames * t.fish * 2);
    for (let i = 0; i < t.frames * t.fish; i++) {
      xy[i * 2] = (t.pose[(i * t.bodies + mid) * 3] ?? NaN);
      xy[i * 2 + 1] = (t.pose[(i * t.bodies + mid) * 3 + 1] ?? NaN);
    }
    lanes.forEach((lane, f) => {
      const colour = cycle(RACER_COLOURS, f);
      const trail = new Trail(xy, t.frames, t.fish, f, t.depth, colour);
      this.view.scene.add(trail.line);
      this.trails.push(trail);
      const label = document.createElement("div");
      label.className = "race-label";
      label.style.borderColor = css(colour);
      label.dataset["lane"] = String(f);
      this.box.append(label);
      this.labels.push(label);
    });
    this.place();
  }

  /** Move the labels over the heads and mark the racers that have finished by now. */
  private place(): void {
    const t = this.t;
    if (!t) return;
    const frame = Math.min(this.frame, t.frames - 1);
    const now = frame * t.dt;
    const w = this.box.clientWidth, h = this.box.clientHeight;
    const p = new THREE.Vector3();
    this.labels.forEach((label, f) => {
      const i = frame * t.fish + f;
      const trail = this.trails[f];
      trail?.showUpTo(frame);
      planeToThree(t.head[i * 2] ?? NaN, t.head[i * 2 + 1] ?? NaN, (t.depth[i] ?? NaN) - LIFT, p).project(this.view.camera);
      label.style.left = `${((p.x + 1) / 2) * w}px`;
      label.style.top = `${((1 - p.y) / 2) * h}px`;
      label.hidden = p.z > 1;
      const lane = must(this.lanes[f], `race lane ${f}`);
      const place = lane.reachTime !== null && lane.reachTime <= now + 1e-9 ? lane.place : null;
      label.textContent = place !== null ? `${lane.name} · ${ordinal(place)}` : lane.name;
      label.dataset["place"] = place !== null ? String(place) : "";
    });
    this.view.requestRender();
  }

  /** The racers that have reached the goal by the frame shown, in finish order. */
  finished(): string[] {
    return this.labels.filter((l) => l.dataset["place"]).sort((a, b) => Number(a.dataset["place"]) - Number(b.dataset["place"]))
      .map((l) => must(this.lanes[Number(l.dataset["lane"])], `race lane ${l.dataset["lane"] ?? "?"}`).name);
  }

  clear(): void {
    for (const t of this.trails) t.dispose();
    for (const l of this.labels) l.remove();
    this.trails = [];
    this.labels = [];
    this.t = null;
  }

  dispose(): void {
    this.clear();
    for (const f of this.off) f();
  }
}
