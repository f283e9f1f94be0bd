// WebGL where the browser has it. A blocklisted GPU, a browser started with WebGL off or
// headless Firefox give no WebGL context: then no three.js renderer is made (three.js
// would throw and log "Error creating WebGL context"), the 3D views say they are off
// (ui/notice.ts) and the plots draw with a 2D canvas instead (plot/flat.ts).
import * as THREE from "three";
import { showNotice } from "../ui/notice";

let available: boolean | null = null;

/** Whether this page can create a WebGL 2 context (asked once, with a throwaway canvas
 * whose context is released at once). */
export function webglAvailable(): boolean {
  if (available === null) {
    const probe = document.createElement("canvas").getContext("webgl2");
    available = probe !== null;
    probe?.getExtension("WEBGL_lose_context")?.loseContext();
  }
  return available;
}

/** A three.js renderer, or null where WebGL cannot be created (the page says so, once). */
export function makeRenderer(params: THREE.WebGLRendererParameters): THREE.WebGLRenderer | null {
  if (webglAvailable()) {
    try {
      return new THREE.WebGLRenderer(params);
    } catch {
      available = false; // the probe's context was granted, this one was not
    }
  }
  showNotice("webgl");
  return null;
}
