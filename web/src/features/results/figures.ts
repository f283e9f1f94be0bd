// The results cell's plots, drawn with the shared plot module: head and tail paths
// (Figs. 4, 6, 8), joint angles over a time window (Fig. 5), and the springs'
// attachment points on the straight fish seen from above (Fig. 7).
import type { Plot } from "../../plot/plot";
import type { PlotHub } from "../../plot/hub";
import type { ModelDescription, Trajectory } from "../../protocol";
import { OKABE_ITO } from "../../plot/palette";
import { cycle } from "../../must";
import { t } from "../../i18n/index";

// colour-blind safe (plot/palette.ts); similar lightnesses get dashes there
const JOINT_COLOURS = [OKABE_ITO.white, OKABE_ITO.skyBlue, OKABE_ITO.bluishGreen, OKABE_ITO.orange, OKABE_ITO.vermillion] as const;

export class PathsFigure {
  readonly plot: Plot;
  constructor(el: HTMLElement, hub: PlotHub) {
    this.plot = hub.create(el, {
      title: t("results.plots.paths"),
      x: { label: "x", unit: "m" }, y: { label: "y", unit: "m" },
      series: [{ name: t("results.plots.headTip"), colour: 0xffffff }, { name: t("results.plots.tailTip"), colour: 0xffd166 }],
      height: "11rem",
    });
  }

  show(t: Trajectory, f: number): void {
    const pick = (a: Float64Array, c: number): number[] =>
      Array.from({ length: t.frames }, (_, k) => (a[(k * t.fish + f) * 2 + c] ?? NaN));
    this.plot.setData(0, pick(t.head, 0), pick(t.head, 1));
    this.plot.setData(1, pick(t.tail, 0), pick(t.tail, 1));
  }
}

export class JointsFigure {
  readonly plot: Plot;
  constructor(el: HTMLElement, hub: PlotHub, joints: number) {
    this.plot = hub.create(el, {
      title: t("results.plots.joints"),
      x: { label: t("results.plots.time"), unit: "s" }, y: { label: "φ", unit: "°" },
      series: Array.from({ length: joints }, (_, j) => ({ name: t("results.plots.joint", { n: j + 1 }), colour: cycle(JOINT_COLOURS, j) })),
      height: "11rem",
    });
  }

  /** Fish f's joint angles between t0 and t1 seconds. */
  show(t: Trajectory, f: number, t0: number, t1: number): void {
    const J = t.bodies - 1;
    const k0 = Math.max(0, Math.round(t0 / t.dt)), k1 = Math.min(t.frames - 1, Math.round(t1 / t.dt));
    const ts: number[] = [];
    for (let k = k0; k <= k1; k++) ts.push(k * t.dt);
    for (let j = 0; j < J; j++) {
      const ys = ts.map((_, i) => ((t.jointAngle[((k0 + i) * t.fish + f) * J + j] ?? NaN) * 180) / Math.PI);
      this.plot.setData(j, ts, ys);
    }
    this.plot.setRange("x", t0, t1);
  }
}

export class AttachmentsFigure {
  plot: Plot;
  private springs: number;
  constructor(private readonly el: HTMLElement, private readonly hub: PlotHub, private readonly model: ModelDescription) {
    this.springs = model.nSprings;
    this.plot = this.make(this.springs);
  }

  /** The plot for `springs` springs [left 1..n, right 1..n] (a body plan's 12: absent ones stay empty). */
  private make(springs: number): Plot {
    const plot = this.hub.create(this.el, {
      title: t("results.plots.attachments"),
      x: { label: "x", unit: "m" }, y: { label: "y", unit: "m" },
      series: [
        { name: t("results.plots.outline"), colour: 0x8ecae6, width: 1.5 },
        ...Array.from({ length: springs }, (_, s) => ({
          name: s < springs / 2 ? t("results.plots.leftSpring", { n: s + 1 }) : t("results.plots.rightSpring", { n: s + 1 - springs / 2 }),
          colour: s < springs / 2 ? OKABE_ITO.vermillion : OKABE_ITO.bluishGreen, width: 2.5,
          dash: s < springs / 2 ? "solid" as const : "dash" as const,
        })),
      ],
      height: "9rem",
    });
    const [xs, ys] = outline(this.model);
    plot.setData(0, xs, ys);
    return plot;
  }

  /** The springs' ends at frame 0 (the straight start pose) of fish 0 (an absent spring's are NaN: not drawn). */
  show(t: Trajectory): void {
    if (t.springs !== this.springs) { // another body plan's number of springs: a plot with its series
      this.plot.dispose();
      this.springs = t.springs;
      this.plot = this.make(t.springs);
    }
    for (let s = 0; s < t.springs; s++) {
      const o = s * 4;
      const on = t.springOn[s] === true;
      this.plot.setData(1 + s, on ? [t.springEnds[o] ?? NaN, t.springEnds[o + 2] ?? NaN] : [], on ? [t.springEnds[o + 1] ?? NaN, t.springEnds[o + 3] ?? NaN] : []);
    }
  }
}

/** The straight fish's outline from above (restPose and Table 1 widths), closed. */
export function outline(model: ModelDescription): [number[], number[]] {
  const left: [number, number][] = [];
  model.bodies.forEach((b, i) => {
    const x = model.restPose[i * 3] ?? NaN, y = model.restPose[i * 3 + 1] ?? NaN;
    const front = x + b.comFromFront, back = front - b.length;
    left.push([front, y + b.width[0] / 2], [back, y + b.width[1] / 2]);
  });
  const right = left.map(([x, y]) => [x, -y] as [number, number]).reverse();
  const all = [...left, ...right, ...left.slice(0, 1)];
  return [all.map((p) => p[0]), all.map((p) => p[1])];
}
