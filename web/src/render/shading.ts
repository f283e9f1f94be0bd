// The lit material of the scenes' solid things (the floor, the fish, the buoys). Where
// WebGL is drawn on the CPU (software WebGL: SwiftShader, llvmpipe; ./webgl.ts), Lambert
// shading (diffuse light only) instead of three.js's physically based one: on SwiftShader
// the floor alone, which covers most of a scene, took about half of each frame (a
// 775 × 285 px scene: ~32 ms a frame, ~11 ms without the floor). A rough floor and a
// nearly matt fish look almost the same either way. docs/choices.md, "software WebGL".
import * as THREE from "three";
import { softwareWebGL } from "./webgl";

export type LitMaterial = THREE.MeshStandardMaterial | THREE.MeshLambertMaterial;

/** What the scenes set on a lit material: a colour, a glow, and for the physically based
 * one its roughness and metalness (which Lambert shading has no use for). */
export interface LitParams {
  color: THREE.ColorRepresentation;
  emissive?: THREE.ColorRepresentation;
  emissiveIntensity?: number;
  roughness?: number;
  metalness?: number;
}

/** A lit material for this browser's WebGL (asks the WebGL probe once, ./webgl.ts). */
export function litMaterial(params: LitParams): LitMaterial {
  const { roughness: _r, metalness: _m, ...common } = params;
  return softwareWebGL() ? new THREE.MeshLambertMaterial(common) : new THREE.MeshStandardMaterial(params);
}
