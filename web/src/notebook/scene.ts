// A cell's 3D scene: a FishView in the widget area, built from pysim's model once Python
// is ready. Page scrolling stays page scrolling (no wheel zoom inside a notebook; a
// pinch zooms on touch screens, + and − from the keyboard). Each scene has a play/pause
// button: moving content can be stopped (WCAG 2.2.2) and, with reduced motion, started.
import type { ModelDescription } from "../protocol";
import { compileBeforeDraw } from "../render/compile";
import { FishView } from "../render/view";
import { softwareWebGL } from "../render/webgl";
import { whenIdle } from "./idle";
import { t } from "../i18n";

export function cellScene(widget: HTMLElement, cls = "scene"): { view: FishView; el: HTMLElement } {
  const el = document.createElement("div");
  el.className = cls;
  widget.append(el);
  const view = new FishView(el);
  // Named after the cell (once the caller has put the widget in its section).
  queueMicrotask(() => {
    const title = el.closest("section")?.querySelector("h2")?.childNodes;
    if (!title) return;
    view.label = t("render.viewOf", { title: [...title].filter((n) => !(n instanceof HTMLElement)).map((n) => n.textContent).join("").trim() });
    view.describe(true);
  });
  // Zoom stays on for pinch and keys; the wheel is stopped before OrbitControls sees it
  // (capture on the container), so it scrolls the page as before.
  el.addEventListener("wheel", (e) => e.stopPropagation(), { capture: true });
  playButton(view, el);
  skipWhenOffscreen(view, el);
  scenes.add(view);
  const dispose = view.dispose.bind(view);
  view.dispose = () => { scenes.delete(view); dispose(); };
  if (sparing && softwareWebGL()) view.setResolution(SPARING_SOFTWARE_RESOLUTION);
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

/** Play / pause for the scene's replay (hidden until there is something to play). */
function playButton(view: FishView, el: HTMLElement): void {
  const b = document.createElement("button");
  b.type = "button";
  b.className = "scene-play";
  b.hidden = true;
  const show = (): void => {
    const p = view.player;
    b.hidden = p.frameCount < 2;
    b.textContent = p.playing ? t("render.pause") : t("render.play");
    b.setAttribute("aria-label", p.playing ? t("render.pauseLabel") : t("render.playLabel"));
    b.dataset["state"] = p.playing ? "playing" : p.held ? "held" : "paused";
  };
  b.addEventListener("click", () => { if (view.player.playing) view.player.pause(); else view.player.play(true); });
  view.player.onState(show);
  el.append(b);
  show();
}

// Scenes draw nothing until the page is ready (openScenes): a scene's first draws (its
// WebGL context's shaders, on the CPU with software WebGL) took main-thread and GPU-process
// time from Python's boot on two cores, and before Python a scene shows only water
// (the canvas's CSS background is the water's colour). After ready, the scenes that
// asked to draw get their turn one by one, each in an idle period of its own.
let scenesOpen = false;
const held = new Set<FishView>();

/** Let scenes draw from now on (main.ts, once the page is ready). */
export async function openScenes(): Promise<void> {
  scenesOpen = true;
  for (const view of held) {
    await whenIdle();
    view.requestRender();
  }
  held.clear();
}

// While an evolution runs, every scene draws at most SPARING_FPS frames a second: with
// software WebGL each draw costs main-thread and GPU-process time that the Python workers
// need (on 2 cores a replay at full rate took the better part of a core from the pool).
const SPARING_FPS = 8;
let sparing = false;
// On software WebGL a replay at the display's rate kept a core busy drawing (the GPU
// process and the main thread): scenes draw at most SOFTWARE_FPS frames a second there.
const SOFTWARE_FPS = 20;
// During a run on software WebGL, fewer still: with the software compositor each frame a
// scene draws is read back on the main thread (a glReadPixels that waits for the CPU
// rasteriser to finish it: ~9 s of a 20 s run's main thread at 8 frames a second).
const SPARING_SOFTWARE_FPS = 3;
// ...and at half the resolution (a quarter of the pixels): on SwiftShader a frame of the
// evolution cell's scene still kept the GPU process busy 75-160 ms (traced during a run)
// at 3 frames a second: a W = 2 run's GPU process used 1.35-1.38 s of CPU, 0.73-0.79 s at
// half the resolution (with Lambert shading, render/shading.ts). Full resolution after.
const SPARING_SOFTWARE_RESOLUTION = 0.5;
/** The scenes on the page (the live ones), whose resolution a run lowers. */
const scenes = new Set<FishView>();

/** ms between playback's frames in a scene out of view (its time still goes on). */
const UNSEEN_MS = 1000;

/** The most frames a second a scene draws now. */
function maxFps(): number {
  const soft = softwareWebGL();
  if (sparing) return soft ? SPARING_SOFTWARE_FPS : SPARING_FPS;
  return soft ? SOFTWARE_FPS : Infinity;
}

/** While `on` (an evolution runs), scenes draw at most SPARING_FPS frames a second. */
export function spareTheWorkers(on: boolean): void {
  sparing = on;
  if (!softwareWebGL()) return;
  for (const view of scenes) view.setResolution(on ? SPARING_SOFTWARE_RESOLUTION : 1);
}

/**
 * A notebook has several scenes; only those on screen are drawn (WebGL on the CPU is
 * slow and playback goes on everywhere). Coming into view draws the current frame.
 */
function skipWhenOffscreen(view: FishView, el: HTMLElement): void {
  let visible = true;
  let drawnAt = -Infinity;
  let later: ReturnType<typeof setTimeout> | null = null;
  // Never drawn, a WebGL canvas is black: see-through until its first draw (the water
  // colour behind it), still there for focus and its label.
  const canvas = view.canvas;
  canvas.style.opacity = "0";
  const render = view.render.bind(view);
  // Made at the first draw, with the view's renderer (and its WebGL context) then.
  let draw: (() => void) | null = null;
  view.render = () => {
    if (!scenesOpen) { held.add(view); return; }
    if (!visible) return;
    drawnAt = performance.now();
    if (!draw) {
      const renderer = view.tryRenderer();
      if (!renderer) return; // WebGL is off: the view says so where it would be
      draw = compileBeforeDraw(renderer, view.scene, view.camera, () => { render(); canvas.style.opacity = ""; });
    }
    draw();
  };
  // The frame rate is capped where frames are asked for (playback, orbiting, resizes);
  // a direct render() (tests, the bench) draws at once.
  const request = view.requestRender.bind(view);
  view.requestRender = () => {
    // Before its first draw a scene asks WebGL nothing (softwareWebGL() would create a
    // probe context while the page loads): no cap applies yet anyway.
    const wait = drawnAt === -Infinity ? 0 : drawnAt + 1000 / maxFps() - performance.now();
    if (wait > 0) { // the frame is drawn later (the last one asked for, then)
      later ??= setTimeout(() => { later = null; view.requestRender(); }, wait);
      return;
    }
    request();
  };
  // Playback's frames follow the same cap, and an unseen scene moves once a second: each
  // frame shown moves the cell's DOM too (plot cursors, the brain's activations), and
  // at the display's rate those paints took a third of a core from a running pool.
  view.player.pace = () => (visible ? 1000 / maxFps() : UNSEEN_MS);
  new IntersectionObserver((entries) => {
    visible = entries.some((e) => e.isIntersecting);
    if (visible) view.requestRender();
  }).observe(el);
}
