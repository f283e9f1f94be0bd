// Shader programs are compiled before their first draw, without blocking: three.js's
// compileAsync starts the compile and polls (KHR_parallel_shader_compile where there is
// one). A first draw that compiled in place blocked the page for 100-400 ms on a laptop
// with software WebGL.
import type * as THREE from "three";

/** Whether `scene` holds a material not in `seen` (and remember them all). */
export function hasNewMaterials(scene: THREE.Object3D, seen: WeakSet<THREE.Material>): boolean {
  let fresh = false;
  scene.traverse((o) => {
    const m = (o as THREE.Mesh).material as THREE.Material | THREE.Material[] | undefined;
    if (!m) return;
    for (const x of Array.isArray(m) ? m : [m]) if (!seen.has(x)) { seen.add(x); fresh = true; }
  });
  return fresh;
}

/**
 * Wrap a draw function: when the scene has new materials, compile them asynchronously
 * first and draw when they are ready; otherwise draw now.
 */
export function compileBeforeDraw(renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.Camera, draw: () => void): () => void {
  const seen = new WeakSet<THREE.Material>();
  let compiling = false;
  return () => {
    if (compiling) return; // drawn when the compile is done
    if (!hasNewMaterials(scene, seen)) { draw(); return; }
    compiling = true;
    renderer.compileAsync(scene, camera).catch(() => undefined).finally(() => { compiling = false; draw(); });
  };
}
