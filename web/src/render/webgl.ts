// WebGL where the browser has it. A blocklisted GPU, a browser started with WebGL off or
// headless Firefox give no WebGL context: then no three.js renderer is made (three.js
// would throw and log "Error creating WebGL context"), the 3D views say they are off
// (ui/notice.ts) and the plots draw with a 2D canvas instead (plot/flat.ts).
import * as THREE from "three";
import { showNotice } from "../ui/notice";

let available: boolean | null = null;
let software = false;

/** A WebGL drawn on the CPU: SwiftShader (Chromium without a GPU), llvmpipe/softpipe
 * (Mesa, Firefox and WebKit on Linux without one), Microsoft's Basic Render Driver. */
const SOFTWARE = /swiftshader|llvmpipe|softpipe|software|basic render/i;

/** Whether this page can create a WebGL 2 context (asked once, with a throwaway canvas
 * whose context is released at once), and whether that WebGL is software (the GPU
 * string, where the browser tells it). */
export function webglAvailable(): boolean {
  if (available === null) {
    const probe = document.createElement("canvas").getContext("webgl2");
    available = probe !== null;
    if (probe) {
      const info = probe.getExtension("WEBGL_debug_renderer_info");
      const gpu: unknown = probe.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : probe.RENDERER);
      software = typeof gpu === "string" && SOFTWARE.test(gpu);
    }
    probe?.getExtension("WEBGL_lose_context")?.loseContext();
  }
  return available;
}

/** WebGL is there but drawn on the CPU, where every frame costs the cores Python runs on:
 * renderers are made without antialiasing, and scenes draw fewer frames a second
 * (notebook/scene.ts; docs/choices.md, "software WebGL"). */
export function softwareWebGL(): boolean {
  return webglAvailable() && software;
}

/** A three.js renderer, or null where WebGL cannot be created (the page says so, once).
 * On software WebGL without antialiasing: 4x multisampling on the CPU made each draw
 * several times dearer, for edges a moving fish hardly shows. */
export function makeRenderer(params: THREE.WebGLRendererParameters): THREE.WebGLRenderer | null {
  if (webglAvailable()) {
    try {
      return new THREE.WebGLRenderer(software ? { ...params, antialias: false } : params);
    } catch {
      available = false; // the probe's context was granted, this one was not
    }
  }
  showNotice("webgl");
  return null;
}
