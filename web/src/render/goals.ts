// The goals (SPEC §9): a ring on the floor of the swimming plane and a glowing buoy,
// one colour per goal.
import * as THREE from "three";
import { planeToThree } from "./coords";
import { cycle } from "../must";
import { litMaterial } from "./shading";

export const GOAL_COLOURS = [0x3ddc97, 0xffd166, 0xef476f, 0x7aa2ff] as const;

export class Goals {
  readonly group = new THREE.Group();
  private readonly geometries: THREE.BufferGeometry[] = [];
  private readonly materials: THREE.Material[] = [];

  constructor(goals: [number, number][], radius: number) {
    const ring = new THREE.RingGeometry(radius * 0.8, radius, 48).rotateX(-Math.PI / 2);
    const buoy = new THREE.SphereGeometry(radius * 0.35, 20, 12);
    this.geometries.push(ring, buoy);
    goals.forEach(([x, y], i) => {
      const colour = cycle(GOAL_COLOURS, i);
      const ringMat = new THREE.MeshBasicMaterial({ color: colour, side: THREE.DoubleSide, transparent: true, opacity: 0.8 });
      const buoyMat = litMaterial({ color: colour, emissive: colour, emissiveIntensity: 0.6 });
      this.materials.push(ringMat, buoyMat);
      const r = new THREE.Mesh(ring, ringMat);
      planeToThree(x, y, 0, r.position);
      const b = new THREE.Mesh(buoy, buoyMat);
      planeToThree(x, y, 0, b.position);
      r.name = b.name = `goal ${i}`;
      this.group.add(r, b);
    });
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const g of this.geometries) g.dispose();
    for (const m of this.materials) m.dispose();
  }
}
