// The fish mesh, built from the model's body table (never from numbers typed here):
// each body a tapered tube whose elliptic cross-section goes linearly from its front
// (height, width) to its back, placed so its centre of mass is the body's origin; a
// rounded joint (an ellipsoid as wide and high as the section there) fills the gap that
// opens when neighbours bend.
import * as THREE from "three";
import type { BodyGeometry } from "../protocol";
import { headingToRotationY, planeToThree } from "./coords";
import { litMaterial, type LitMaterial } from "./shading";
import { colours } from "../ui/palette";

const SEGMENTS = 24; // around the section
const RINGS = 6; // along the body (linear taper; extra rings only smooth the shading)

/** A tube from x = +front to x = -back (local frame, +x towards the head). */
export function bodyGeometry(b: BodyGeometry): THREE.BufferGeometry {
  const xFront = b.comFromFront;
  const xBack = b.comFromFront - b.length;
  const pos: number[] = [];
  const idx: number[] = [];
  for (let r = 0; r <= RINGS; r++) {
    const s = r / RINGS; // 0 at the front, 1 at the back
    const x = xFront + (xBack - xFront) * s;
    const h = b.height[0] + (b.height[1] - b.height[0]) * s;
    const w = b.width[0] + (b.width[1] - b.width[0]) * s;
    for (let k = 0; k <= SEGMENTS; k++) {
      const a = (k / SEGMENTS) * Math.PI * 2;
      pos.push(x, (h / 2) * Math.sin(a), (w / 2) * Math.cos(a));
    }
  }
  const row = SEGMENTS + 1;
  for (let r = 0; r < RINGS; r++) {
    for (let k = 0; k < SEGMENTS; k++) {
      const a = r * row + k, b2 = a + row;
      idx.push(a, a + 1, b2, a + 1, b2 + 1, b2); // counter-clockwise seen from outside
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
  g.setIndex(idx);
  g.computeVertexNormals();
  return g;
}

export class FishMesh {
  readonly group = new THREE.Group();
  private readonly bodies: THREE.Object3D[] = [];
  private readonly geometries: THREE.BufferGeometry[] = [];
  private readonly materials: LitMaterial[] = [];

  constructor(bodies: BodyGeometry[], private readonly tint = 0) {
    const sphere = new THREE.SphereGeometry(1, 20, 14);
    this.geometries.push(sphere);
    bodies.forEach((b, i) => {
      const mat = litMaterial({ color: this.bodyColour(i), roughness: 0.55, metalness: 0.05 });
      this.materials.push(mat);
      const geom = bodyGeometry(b);
      this.geometries.push(geom);
      const holder = new THREE.Group();
      holder.add(new THREE.Mesh(geom, mat));
      // Rounded joint at the back end, sized to the section there (skipped where it
      // tapers to nothing, e.g. the tail's tip).
      const [hBack, wBack] = [b.height[1], b.width[1]];
      if (i < bodies.length - 1 && hBack > 0 && wBack > 0) {
        const joint = new THREE.Mesh(sphere, mat);
        joint.scale.set(wBack / 2, hBack / 2, wBack / 2);
        joint.position.set(b.comFromFront - b.length, 0, 0);
        holder.add(joint);
      }
      this.bodies.push(holder);
      this.group.add(holder);
    });
  }

  /** Body i's colour in the palette in use (each fish of a race tinted apart). */
  private bodyColour(i: number): THREE.Color {
    const list = colours().bodies;
    return new THREE.Color(list[i % list.length]).offsetHSL(this.tint, 0, 0);
  }

  /** Take the palette's body colours (the view redraws after). */
  followPalette(): void {
    this.materials.forEach((m, i) => m.color.copy(this.bodyColour(i)));
  }

  /** The body index (0 = head) an object of this fish belongs to, or null. */
  bodyOf(o: THREE.Object3D | null): number | null {
    for (let x = o; x; x = x.parent) {
      const i = this.bodies.indexOf(x);
      if (i >= 0) return i;
    }
    return null;
  }

  /** Light up body i (null: none), e.g. under the mouse. */
  highlight(i: number | null): void {
    this.materials.forEach((m, b) => {
      m.emissive.setHex(b === i ? 0x553311 : 0x000000);
    });
  }

  /** Place body b at (x, y) heading θ, the fish at `depth`, from one frame of a pose array. */
  setPose(pose: ArrayLike<number>, offset: number, depth: number): void {
    this.bodies.forEach((body, b) => {
      const o = offset + b * 3;
      planeToThree(pose[o] ?? NaN, pose[o + 1] ?? NaN, depth, body.position);
      body.rotation.set(0, headingToRotationY(pose[o + 2] ?? NaN), 0);
    });
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const g of this.geometries) g.dispose();
    for (const m of this.materials) m.dispose();
  }
}
