// A cell's 3D scene: a FishView in the widget area, built from pysim's model once Python
// is ready. Page scrolling stays page scrolling (no wheel zoom inside a notebook).
import type { ModelDescription } from "../protocol";
import { FishView } from "../render/view";

export function cellScene(widget: HTMLElement, cls = "scene"): { view: FishView; el: HTMLElement } {
  const el = document.createElement("div");
  el.className = cls;
  widget.append(el);
  const view = new FishView(el);
  view.controls.enableZoom = false;
  return { view, el };
}

/** Seen from above, the fish's whole length in view (for cells that watch it bend). */
export function topDown(view: FishView, model: ModelDescription, distance = 5.5): void {
  view.camera.position.set(0, distance, 0.001);
  view.controls.target.set(0, 0, 0);
  view.camera.lookAt(0, 0, 0);
  view.controls.update();
  void model;
  view.requestRender();
}
