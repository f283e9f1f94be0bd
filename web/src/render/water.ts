// The water look: a deep-blue background with fog, soft light from above, a sandy
// floor with a metre grid below the swimming plane and a faint surface above it.
import * as THREE from "three";
import { colours, type Colours } from "../ui/palette";
import { must } from "../must";
import { litMaterial, type LitMaterial } from "./shading";

export class Water {
  readonly group = new THREE.Group();
  private readonly disposables: { dispose(): void }[] = [];
  private readonly background: THREE.Color;
  private readonly fog: THREE.Fog;
  private readonly floorMat: LitMaterial;
  private readonly gridMat: THREE.LineBasicMaterial;
  private readonly gridGeom: THREE.BufferGeometry;

  constructor(scene: THREE.Scene, size = 60, floorDepth = 3) {
    const c = colours();
    this.background = new THREE.Color(c.water);
    scene.background = this.background;
    // Fog towards the background colour: distant things fade into the water.
    this.fog = new THREE.Fog(c.water, size * 0.2, size * 0.8);
    scene.fog = this.fog;

    const hemi = new THREE.HemisphereLight(0xbfe6ff, 0x2a4a3a, 1.6);
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(5, 20, 8);
    this.group.add(hemi, sun);

    const floorGeom = new THREE.PlaneGeometry(size, size).rotateX(-Math.PI / 2);
    const floorMat = litMaterial({ color: c.floor, roughness: 1 });
    this.floorMat = floorMat;
    const floor = new THREE.Mesh(floorGeom, floorMat);
    floor.position.y = -floorDepth;
    // A metre grid, faint, so distances can be read.
    const grid = new THREE.GridHelper(size, size, c.gridCentre, c.grid);
    const gridMat = grid.material;
    gridMat.transparent = true;
    gridMat.opacity = c.gridOpacity;
    this.gridMat = gridMat;
    this.gridGeom = grid.geometry;
    grid.position.y = -floorDepth + 0.01;

    const surfGeom = new THREE.PlaneGeometry(size, size).rotateX(Math.PI / 2);
    const surfMat = new THREE.MeshBasicMaterial({ color: 0x9fd8ff, transparent: true, opacity: 0.08, side: THREE.DoubleSide, depthWrite: false });
    const surface = new THREE.Mesh(surfGeom, surfMat);
    surface.position.y = floorDepth;

    this.group.add(floor, grid, surface);
    scene.add(this.group);
    this.disposables.push(floorGeom, floorMat, surfGeom, surfMat, grid.geometry, grid.material);
  }

  /** Take the palette's colours (water, fog, floor, grid): the view redraws after. */
  follow(c: Colours): void {
    this.background.setHex(c.water);
    this.fog.color.setHex(c.water);
    this.floorMat.color.setHex(c.floor);
    this.gridMat.opacity = c.gridOpacity;
    // GridHelper colours per vertex: the centre lines (x = 0 or z = 0) and the others
    const pos = must(this.gridGeom.attributes["position"], "the grid's positions");
    const col = must(this.gridGeom.attributes["color"], "the grid's colours");
    const centre = new THREE.Color(c.gridCentre), line = new THREE.Color(c.grid);
    for (let i = 0; i < pos.count; i++) {
      const k = pos.getX(i) === 0 || pos.getZ(i) === 0 ? centre : line;
      col.setXYZ(i, k.r, k.g, k.b);
    }
    col.needsUpdate = true;
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const d of this.disposables) d.dispose();
  }
}
