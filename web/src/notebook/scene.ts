// A cell's 3D scene: a FishView in the widget area, built from pysim's model once Python
// is ready. Page scrolling stays page scrolling (no wheel zoom inside a notebook).
import type { ModelDescription } from "../protocol";
import { compileBeforeDraw } from "../render/compile";
import { FishView } from "../render/view";

export function cellScene(widget: HTMLElement, cls = "scene"): { view: FishView; el: HTMLElement } {
  const el = document.createElement("div");
  el.className = cls;
  widget.append(el);
  const view = new FishView(el);
  view.controls.enableZoom = false;
  skipWhenOffscreen(view, el);
  return { view, el };
}

/** Seen from above (a little tilted; straight down makes orbit controls degenerate). */
export function topDown(view: FishView, model: ModelDescription, distance = 5.5): void {
  const [x, y] = [model.restPose[0] ?? 0, model.restPose[1] ?? 0];
  view.controls.target.set(x, 0, -y);
  view.camera.position.set(x, distance, -y + distance * 0.45);
  view.controls.update();
  view.requestRender();
}

/**
 * A notebook has several scenes; only those on screen are drawn (WebGL on the CPU is
 * slow and playback goes on everywhere). Coming into view draws the current frame.
 */
function skipWhenOffscreen(view: FishView, el: HTMLElement): void {
  let visible = true;
  const draw = compileBeforeDraw(view.renderer, view.scene, view.camera, view.render.bind(view));
  view.render = () => { if (visible) draw(); };
  new IntersectionObserver((entries) => {
    visible = entries.some((e) => e.isIntersecting);
    if (visible) view.requestRender();
  }).observe(el);
}
