// Shader programs are compiled before their first draw, without blocking the page: a
// first draw that compiled and linked in place blocked it for 100-400 ms on a laptop with
// software WebGL. compile() only issues the work (the GPU process does it meanwhile);
// the draw waits until it is likely done: polled with KHR_parallel_shader_compile, or an
// idle period where that extension is missing. Materials whose programs three.js already
// has (the same shader again) draw at once.
import type * as THREE from "three";
import { whenIdle } from "../notebook/idle";

/** Whether `scene` holds a material not in `seen` (and remember them all). */
function hasNewMaterials(scene: THREE.Object3D, seen: WeakSet<THREE.Material>): boolean {
  let fresh = false;
  scene.traverse((o) => {
    const m = "material" in o ? (o as { material?: THREE.Material | THREE.Material[] }).material : undefined;
    if (!m) return;
    for (const x of Array.isArray(m) ? m : [m]) if (!seen.has(x)) { seen.add(x); fresh = true; }
  });
  return fresh;
}

/**
 * null if `scene` can be drawn now; otherwise a promise that resolves when the new
 * programs it needs (compiling from now on) are ready to draw.
 */
export function compileFirst(
  renderer: THREE.WebGLRenderer, scene: THREE.Object3D, camera: THREE.Camera, seen: WeakSet<THREE.Material>,
): Promise<void> | null {
  // Programs another scene or plot of this renderer started are cached but maybe not
  // linked yet: drawing with them would wait for the link on the main thread too.
  const started = pending.get(renderer) ?? null;
  if (!hasNewMaterials(scene, seen)) return started;
  const before = renderer.info.programs?.length ?? 0;
  renderer.compile(scene, camera);
  if ((renderer.info.programs?.length ?? 0) === before) return started; // all cached
  const wait = renderer.extensions.has("KHR_parallel_shader_compile")
    ? renderer.compileAsync(scene, camera).then(() => undefined, () => undefined)
    : whenIdle(500);
  const done: Promise<void> = Promise.all([wait, started]).then(() => {
    if (pending.get(renderer) === done) pending.delete(renderer);
  });
  pending.set(renderer, done);
  return done;
}

/** Per renderer, the compile wait in progress (if any). */
const pending = new WeakMap<THREE.WebGLRenderer, Promise<void>>();

/** Wrap a draw function so that a first draw with new programs waits for compileFirst. */
export function compileBeforeDraw(renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.Camera, draw: () => void): () => void {
  const seen = new WeakSet<THREE.Material>();
  let compiling = false;
  return () => {
    if (compiling) return; // drawn when the compile is done
    const wait = compileFirst(renderer, scene, camera, seen);
    if (!wait) { draw(); return; }
    compiling = true;
    void wait.finally(() => { compiling = false; draw(); });
  };
}
