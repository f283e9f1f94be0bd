// Springs as line segments between their attachment points, coloured by force:
// red when pulling (tension), blue when pushing, grey near zero. Drawn over the
// bodies (no depth test) because they lie on the bodies' side surfaces. Any number of
// springs between any two bodies (an evolved body plan, experiment 4): only those that
// exist are drawn (`setOn`); a body plan's absent pairs are never drawn.
import * as THREE from "three";
import { planeToThree } from "./coords";
import { must } from "../must";
import { colours } from "../ui/palette";

// The palette's spring colours (../ui/palette.ts), read at each update.
const PULL = new THREE.Color();
const PUSH = new THREE.Color();
const SLACK = new THREE.Color();

export class SpringLines {
  readonly lines: THREE.LineSegments;
  private readonly positions: Float32Array;
  private readonly colours: Float32Array;
  private readonly tmp = new THREE.Vector3();
  private readonly colour = new THREE.Color();
  /** the springs drawn, in order (the indices of those that exist) */
  private shown: number[];

  constructor(readonly count: number) {
    this.shown = Array.from({ length: count }, (_, s) => s);
    this.positions = new Float32Array(count * 2 * 3);
    this.colours = new Float32Array(count * 2 * 3);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(this.positions, 3).setUsage(THREE.DynamicDrawUsage));
    g.setAttribute("color", new THREE.BufferAttribute(this.colours, 3).setUsage(THREE.DynamicDrawUsage));
    const m = new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true });
    this.lines = new THREE.LineSegments(g, m);
    this.lines.renderOrder = 10;
    this.lines.frustumCulled = false;
  }

  /** Which springs exist (on[o + s] for spring s; all when `on` is null): only those are drawn. */
  setOn(on: ArrayLike<boolean> | null, o = 0): void {
    this.shown = [];
    for (let s = 0; s < this.count; s++) if (on === null || on[o + s] === true) this.shown.push(s);
    this.lines.geometry.setDrawRange(0, this.shown.length * 2);
  }

  /** The number of springs drawn (those that exist). */
  get drawn(): number {
    return this.shown.length;
  }

  /**
   * ends[o + 4s .. ] = x0, y0, x1, y1 of spring s; forces[f + s] its force (N);
   * `scale` = the force drawn at full colour (the trajectory's largest |force|).
   */
  update(ends: ArrayLike<number>, o: number, forces: ArrayLike<number>, f: number, depth: number, scale: number): void {
    const c = colours();
    PULL.setHex(c.pull);
    PUSH.setHex(c.push);
    SLACK.setHex(c.slack);
    this.shown.forEach((s, d) => { // spring s drawn as segment d
      const e = o + s * 4;
      planeToThree(ends[e] ?? NaN, ends[e + 1] ?? NaN, depth, this.tmp).toArray(this.positions, d * 6);
      planeToThree(ends[e + 2] ?? NaN, ends[e + 3] ?? NaN, depth, this.tmp).toArray(this.positions, d * 6 + 3);
      const force = (forces[f + s] ?? NaN);
      const t = scale > 0 ? Math.min(1, Math.abs(force) / scale) : 0;
      this.colour.copy(SLACK).lerp(force >= 0 ? PULL : PUSH, t);
      this.colour.toArray(this.colours, d * 6);
      this.colour.toArray(this.colours, d * 6 + 3);
    });
    const g = this.lines.geometry;
    must(g.attributes["position"], "the springs' positions").needsUpdate = true;
    must(g.attributes["color"], "the springs' colours").needsUpdate = true;
  }

  dispose(): void {
    this.lines.removeFromParent();
    this.lines.geometry.dispose();
    (this.lines.material as THREE.Material).dispose();
  }
}
