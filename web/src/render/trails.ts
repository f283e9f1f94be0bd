// Trails of the head and the tail tips: the whole path is uploaded once, and the
// draw range grows with the played frame (no per-frame allocation).
import * as THREE from "three";
import { planeToThree } from "./coords";

export class Trail {
  readonly line: THREE.Line;

  /** xy[(frame * stride + offset) * 2 + 0..1] for frame 0..frames-1. */
  constructor(xy: ArrayLike<number>, frames: number, stride: number, offset: number, depth: ArrayLike<number>, colour: number) {
    const pos = new Float32Array(frames * 3);
    const v = new THREE.Vector3();
    for (let t = 0; t < frames; t++) {
      const k = (t * stride + offset) * 2;
      planeToThree(xy[k] ?? NaN, xy[k + 1] ?? NaN, depth[t * stride + offset], v).toArray(pos, t * 3);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    g.setDrawRange(0, 1);
    this.line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.9 }));
    this.line.frustumCulled = false;
  }

  showUpTo(frame: number): void {
    this.line.geometry.setDrawRange(0, frame + 1);
  }

  dispose(): void {
    this.line.removeFromParent();
    this.line.geometry.dispose();
    (this.line.material as THREE.Material).dispose();
  }
}
