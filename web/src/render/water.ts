// The water look: a deep-blue background with fog, soft light from above, a sandy
// floor with a metre grid below the swimming plane and a faint surface above it.
import * as THREE from "three";

export const WATER_COLOUR = 0x0b3d5c;

export class Water {
  readonly group = new THREE.Group();
  private readonly disposables: { dispose(): void }[] = [];

  constructor(scene: THREE.Scene, size = 60, floorDepth = 3) {
    scene.background = new THREE.Color(WATER_COLOUR);
    // Fog towards the background colour: distant things fade into the water.
    scene.fog = new THREE.Fog(WATER_COLOUR, size * 0.2, size * 0.8);

    const hemi = new THREE.HemisphereLight(0xbfe6ff, 0x2a4a3a, 1.6);
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(5, 20, 8);
    this.group.add(hemi, sun);

    const floorGeom = new THREE.PlaneGeometry(size, size).rotateX(-Math.PI / 2);
    const floorMat = new THREE.MeshStandardMaterial({ color: 0x3c6e6a, roughness: 1 });
    const floor = new THREE.Mesh(floorGeom, floorMat);
    floor.position.y = -floorDepth;
    // A metre grid, faint, so distances can be read.
    const grid = new THREE.GridHelper(size, size, 0xbfe6ff, 0x8fc0c8);
    const gridMat = grid.material as THREE.Material;
    gridMat.transparent = true;
    gridMat.opacity = 0.25;
    grid.position.y = -floorDepth + 0.01;

    const surfGeom = new THREE.PlaneGeometry(size, size).rotateX(Math.PI / 2);
    const surfMat = new THREE.MeshBasicMaterial({ color: 0x9fd8ff, transparent: true, opacity: 0.08, side: THREE.DoubleSide, depthWrite: false });
    const surface = new THREE.Mesh(surfGeom, surfMat);
    surface.position.y = floorDepth;

    this.group.add(floor, grid, surface);
    scene.add(this.group);
    this.disposables.push(floorGeom, floorMat, surfGeom, surfMat, grid.geometry, grid.material);
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const d of this.disposables) d.dispose();
  }
}
