// The fish's two vision vectors and the line to the goal, drawn in a FishView's scene
// at one frame of a trajectory; θ1, θ2 come from the network's inputs (pysim's obs).
import * as THREE from "three";
import type { Trajectory } from "../../protocol";
import { planeToThree } from "../../render/coords";
import { must } from "../../must";

const EYE_LENGTH = 1.6; // m, drawing only

export class VisionLines {
  readonly lines: THREE.LineSegments;
  private readonly pos = new Float32Array(3 * 2 * 3);

  constructor(scene: THREE.Scene) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(this.pos, 3).setUsage(THREE.DynamicDrawUsage));
    const c = new Float32Array([0.3, 0.9, 1, 0.3, 0.9, 1, 1, 0.4, 0.8, 1, 0.4, 0.8, 1, 1, 1, 1, 1, 1]);
    g.setAttribute("color", new THREE.BufferAttribute(c, 3));
    this.lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false, transparent: true }));
    this.lines.renderOrder = 11;
    this.lines.frustumCulled = false;
    this.lines.visible = false;
    scene.add(this.lines);
  }

  /** θ1, θ2 (rad) at frame `frame` of fish f, with the lines placed there. */
  show(t: Trajectory, frame: number, eyeAngle: number, f = 0): { theta1: number; theta2: number } {
    const i = frame * t.fish + f;
    const hx = (t.head[i * 2] ?? NaN), hy = (t.head[i * 2 + 1] ?? NaN), depth = (t.depth[i] ?? NaN);
    const heading = (t.pose[i * t.bodies * 3 + 2] ?? NaN);
    const tmp = new THREE.Vector3();
    const put = (k: number, x: number, y: number): void => { planeToThree(x, y, depth, tmp).toArray(this.pos, k * 3); };
    [heading + eyeAngle, heading - eyeAngle].forEach((a, e) => {
      put(e * 2, hx, hy);
      put(e * 2 + 1, hx + EYE_LENGTH * Math.cos(a), hy + EYE_LENGTH * Math.sin(a));
    });
    put(4, hx, hy);
    put(5, t.goals[f * 2] ?? NaN, t.goals[f * 2 + 1] ?? NaN);
    must(this.lines.geometry.attributes["position"], "the sight lines' positions").needsUpdate = true;
    this.lines.visible = true;
    const o = i * 10;
    return { theta1: Math.atan2(t.obs[o + 1] ?? NaN, t.obs[o] ?? NaN), theta2: Math.atan2(t.obs[o + 3] ?? NaN, t.obs[o + 2] ?? NaN) };
  }

  dispose(): void {
    this.lines.removeFromParent();
    this.lines.geometry.dispose();
    (this.lines.material as THREE.Material).dispose();
  }
}
