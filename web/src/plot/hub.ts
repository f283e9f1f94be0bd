// The one WebGL renderer behind every plot on the page. Each plot draws into its own
// 2D canvas: the hub renders the plot's scene into the shared (off-page) WebGL canvas
// and copies the pixels over, so the page holds a single WebGL context for all plots
// however many there are (Chromium allows about 16). Rendering is on demand: a plot
// that changed asks for a frame; idle, nothing runs.
import * as THREE from "three";
import { compileFirst } from "../render/compile";
import { makeRenderer } from "../render/webgl";
import { drawFlat } from "./flat";
import { Plot, type PlotOptions, type PlotRenderer } from "./plot";

/** At most this much plot drawing per animation frame (ms); at least one plot is drawn. */
const FRAME_BUDGET_MS = 30;

export class PlotHub implements PlotRenderer {
  private gl: THREE.WebGLRenderer | null = null;
  private drawable = true;
  private readonly plots = new Set<Plot>();
  private readonly dirty = new Set<Plot>();
  private queued = false;
  private held = false;
  private readonly seen = new WeakSet<THREE.Material>();
  /** plot frames drawn (tests check rendering stops when nothing changes) */
  renders = 0;

  /** The shared renderer, made at the first draw (no WebGL context while the page loads);
   * null where WebGL cannot be created: the plots then draw with a 2D canvas (./flat.ts). */
  private tryRenderer(): THREE.WebGLRenderer | null {
    if (!this.gl && this.drawable) {
      const canvas = document.createElement("canvas");
      this.gl = makeRenderer({ canvas, antialias: true, alpha: false });
      if (!this.gl) { this.drawable = false; return null; }
      this.gl.setPixelRatio(1); // the hub sizes in device pixels itself
      this.gl.setSize(1, 1, false);
      this.gl.setScissorTest(true);
    }
    return this.gl;
  }

  /** The shared renderer (tests); throws where WebGL is off. */
  get renderer(): THREE.WebGLRenderer {
    const r = this.tryRenderer();
    if (!r) throw new Error("the plots have no WebGL renderer: WebGL is off, they draw in 2D");
    return r;
  }

  create(container: HTMLElement, options: PlotOptions): Plot {
    const p = new Plot(container, options, this);
    this.plots.add(p);
    return p;
  }

  /**
   * Hold every draw until `until` resolves (main.ts: idle time after ready), then draw
   * what changed meanwhile: a plot's first draws (its line shaders) took main-thread and
   * GPU-process time from Python's boot on two cores.
   */
  holdUntil(until: Promise<unknown>): void {
    this.held = true;
    void until.finally(() => {
      this.held = false;
      this.schedule();
    });
  }

  /** Called by a plot that changed. */
  request(p: Plot): void {
    this.dirty.add(p);
    if (!this.held) this.schedule();
  }

  /** A frame for the changed plots, unless one is already queued. */
  private schedule(): void {
    if (this.dirty.size === 0 || this.queued) return;
    this.queued = true;
    requestAnimationFrame(() => this.drawDirty());
  }

  /**
   * Draw the changed plots, but stop after FRAME_BUDGET_MS and leave the rest for the
   * next frame: at load many plots change at once, and drawing them all in one frame
   * blocked the page for half a second on a software-GL laptop.
   */
  private drawDirty(): void {
    this.queued = false;
    const start = performance.now();
    for (const q of [...this.dirty]) {
      if (performance.now() - start > FRAME_BUDGET_MS) break;
      this.dirty.delete(q);
      if (this.plots.has(q) && q.visible) this.draw(q);
    }
    this.schedule(); // what the budget left, unless a draw asked for a frame itself
  }

  /** Draw one plot now (its scene -> the shared canvas -> the plot's own canvas). */
  draw(p: Plot): void {
    const target = p.canvas;
    const w = target.width, h = target.height;
    if (w < 2 || h < 2) return;
    const renderer = this.tryRenderer();
    if (!renderer) { this.drawFlat(p, w, h); return; }
    const gl = renderer.domElement;
    if (gl.width < w || gl.height < h) renderer.setSize(Math.max(gl.width, w), Math.max(gl.height, h), false);
    const H = gl.height;
    renderer.setViewport(0, 0, w, h);
    renderer.setScissor(0, 0, w, h);
    p.prepare(w, h);
    // New line materials: compile them without blocking, draw once they are ready.
    const wait = compileFirst(renderer, p.scene, p.camera, this.seen);
    if (wait) {
      void wait.finally(() => this.request(p));
      return;
    }
    renderer.setClearColor(p.background, 1);
    renderer.clear();
    renderer.render(p.scene, p.camera);
    // The viewport sits at the bottom-left of the GL canvas (y up); drawImage reads top-down.
    const ctx = target.getContext("2d");
    if (!ctx) return;
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(gl, 0, H - h, w, h, 0, 0, w, h);
    this.renders++;
  }

  /** Draw one plot with its 2D canvas alone (WebGL is off). */
  private drawFlat(p: Plot, w: number, h: number): void {
    const ctx = p.canvas.getContext("2d");
    if (!ctx) return;
    p.prepare(w, h);
    drawFlat(ctx, w, h, p.picture());
    this.renders++;
  }

  forget(p: Plot): void {
    this.plots.delete(p);
    this.dirty.delete(p);
  }

  get count(): number { return this.plots.size; }

  dispose(): void {
    for (const p of [...this.plots]) p.dispose();
    this.gl?.dispose();
  }
}
