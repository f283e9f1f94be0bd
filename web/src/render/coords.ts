// The engine's plane (x, y; depth + down) mapped into three.js (y up):
// plane x -> three x, plane y -> three -z, depth -> three -y. Seen from above
// (+y looking down), +x points right and +y (the fish's left) points up the screen.
import * as THREE from "three";

export function planeToThree(x: number, y: number, depth = 0, out = new THREE.Vector3()): THREE.Vector3 {
  return out.set(x, -depth, -y);
}

/** A heading θ in the plane is a rotation by +θ about three's y axis. */
export function headingToRotationY(theta: number): number {
  return theta;
}
