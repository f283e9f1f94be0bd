// The 3D view: renderer, camera, orbit controls and on-demand rendering, composing the
// fish, springs, goals, trails and water. It renders only when something changed
// (camera moved, a frame was played, the size changed), never in an idle loop.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import type { ModelDescription, Trajectory } from "../protocol";
import { planeToThree } from "./coords";
import { describeFrame, describeRest } from "./describe";
import { FishMesh } from "./fish";
import { Goals } from "./goals";
import { Player } from "./player";
import { SpringLines } from "./springs";
import { Trail } from "./trails";
import { Water } from "./water";
import { must } from "../must";
import { OncePerSecond } from "../ui/throttle";
import { VIEW_OFF } from "../ui/notice";
import { t as tr } from "../i18n";
import { makeRenderer } from "./webgl";
import { colours, onPalette } from "../ui/palette";

interface FishParts { mesh: FishMesh; springs: SpringLines; head: Trail; tail: Trail }

export class FishView {
  /** the view's canvas on the page (its WebGL context comes with the first draw) */
  readonly canvas = document.createElement("canvas");
  private gl: THREE.WebGLRenderer | null = null;
  /** false once WebGL could not be created here: the view says it is off and draws nothing */
  private drawable = true;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(45, 1, 0.1, 200);
  readonly controls: OrbitControls;
  readonly player: Player;
  /** keep the camera's target on the fish while playing */
  follow = true;
  private readonly water: Water;
  private model: ModelDescription | null = null;
  private goals: Goals | null = null;
  private fish: FishParts[] = [];
  private trajectory: Trajectory | null = null;
  private forceScale = 1;
  private renderQueued = false;
  private readonly resize: ResizeObserver;
  /** the container's size in CSS pixels, as last fitted */
  private size: [number, number] = [1, 1];
  /** drawing-buffer pixels per CSS pixel, as a share of the display's (setResolution) */
  private resolution = 1;
  /** number of frames rendered (for tests and the benchmark) */
  renders = 0;
  private readonly frameListeners = new Set<(frame: number) => void>();
  private readonly raycaster = new THREE.Raycaster();
  /** what the scene shows, in words (the canvas's aria-label; cells may set the prefix) */
  label = tr("render.view");
  description = "";
  private readonly describer = new OncePerSecond(() => { this.describeNow(); });
  private readonly stopPalette: () => void;

  constructor(private readonly container: HTMLElement) {
    container.appendChild(this.canvas);
    this.water = new Water(this.scene);
    this.camera.position.set(-5, 5, 8);
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.target.set(0, 0, 0);
    this.controls.addEventListener("change", () => this.requestRender());
    // Keyboard: focusable, named, and orbited with the arrow keys (+ and − zoom).
    const canvas = this.canvas;
    canvas.tabIndex = 0;
    canvas.setAttribute("role", "img");
    canvas.addEventListener("keydown", (e) => this.onKey(e));
    this.player = new Player((frame) => this.showFrame(frame));
    this.player.onState(() => this.describe(true));
    this.describe(true);
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(container);
    this.fit();
    this.stopPalette = onPalette(() => { this.followPalette(); });
  }

  /** The palette changed (../ui/palette.ts): water, fish, springs and trails take its colours. */
  private followPalette(): void {
    const c = colours();
    this.water.follow(c);
    for (const p of this.fish) {
      p.mesh.followPalette();
      (p.head.line.material as THREE.LineBasicMaterial).color.setHex(c.headTrail);
      (p.tail.line.material as THREE.LineBasicMaterial).color.setHex(c.tailTrail);
    }
    // the springs' colours are set per frame: draw the shown frame (or the rest pose) again
    if (this.trajectory) this.showFrame(this.player.frame);
    else if (this.model) {
      const m = this.model;
      this.fish[0]?.springs.update(m.restSpringEnds, 0, new Float32Array(m.nSprings), 0, 0, 1);
    }
    this.requestRender();
  }

  /** Build the fish from the model description (replacing and disposing the old one). */
  setModel(model: ModelDescription): void {
    this.model = model;
    this.goals?.dispose();
    this.goals = new Goals(model.goals, model.goalRadius);
    this.scene.add(this.goals.group);
    // A new model may have other bodies: rebuild every fish from it.
    for (const p of this.fish) this.disposeFish(p);
    this.fish = [];
    this.trajectory = null;
    this.player.load(0, model.dt);
    this.setFishCount(model, 1);
    const first = must(this.fish[0], "the first fish");
    first.mesh.setPose(model.restPose, 0, 0);
    first.springs.update(model.restSpringEnds, 0, new Float32Array(model.nSprings), 0, 0, 1);
    this.requestRender();
    this.describe(true);
  }

  /** Show a trajectory (all its fish) at frame 0; play it with `player.play()`. */
  setTrajectory(t: Trajectory): void {
    if (!this.model) throw new Error("setModel before setTrajectory");
    this.trajectory = t;
    this.setFishCount(this.model, t.fish);
    this.fish.forEach((parts, f) => {
      // as many springs as the trajectory's fish have (a body plan: 12 slots), those that exist drawn
      if (parts.springs.count !== t.springs) {
        parts.springs.dispose();
        parts.springs = new SpringLines(t.springs);
        this.scene.add(parts.springs.lines);
      }
      parts.springs.setOn(t.springOn, f * t.springs);
      parts.head.dispose();
      parts.tail.dispose();
      parts.head = new Trail(t.head, t.frames, t.fish, f, t.depth, colours().headTrail);
      parts.tail = new Trail(t.tail, t.frames, t.fish, f, t.depth, colours().tailTrail);
      this.scene.add(parts.head.line, parts.tail.line);
    });
    let max = 0;
    for (const v of t.springForce) max = Math.max(max, Math.abs(v));
    this.forceScale = max;
    this.player.load(t.frames, t.dt);
    this.describe(true);
  }

  /** The springs drawn on fish f (those that exist: a body plan's absent pairs are not), for tests. */
  springsDrawn(f = 0): number {
    return this.fish[f]?.springs.drawn ?? 0;
  }

  /**
   * Refresh the text alternative: at most once a second while playing (a trailing
   * update catches the last frame), at once when `now` (a new model, trajectory, pause).
   */
  describe(now = false): void {
    this.describer.request(now);
  }

  private describeNow(): void {
    const t = this.trajectory, m = this.model;
    const what = t && m ? describeFrame(t, m, this.player.frame, this.player.playing) : m ? describeRest(m) : tr("render.loading");
    this.description = what;
    this.canvas.setAttribute("aria-label", tr("render.canvas", { label: this.label, what }));
  }

  private onKey(e: KeyboardEvent): void {
    const turn = Math.PI / 18; // 10° a press
    const c = this.controls;
    switch (e.key) {
      case "ArrowLeft": c.rotateLeft(turn); break;
      case "ArrowRight": c.rotateLeft(-turn); break;
      case "ArrowUp": c.rotateUp(turn); break;
      case "ArrowDown": c.rotateUp(-turn); break;
      case "+": case "=": c.dollyIn(1.15); break;
      case "-": case "_": c.dollyOut(1.15); break;
      default: return;
    }
    e.preventDefault(); // the page does not scroll while the view turns
    this.requestRender();
  }

  /** Called with each frame shown (playback, seek): cells keep plots and overlays in step. */
  onFrame(f: (frame: number) => void): () => void {
    this.frameListeners.add(f);
    return () => this.frameListeners.delete(f);
  }

  /** The body (0 = head) of the first fish under a client-space point, or null. */
  pickBody(clientX: number, clientY: number): number | null {
    const fish = this.fish[0];
    if (!fish) return null;
    const r = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObject(fish.mesh.group, true)[0];
    return hit ? fish.mesh.bodyOf(hit.object) : null;
  }

  /** Highlight body i of the first fish (null: none). */
  highlightBody(i: number | null): void {
    this.fish[0]?.mesh.highlight(i);
    this.requestRender();
  }

  /**
   * The view's WebGL renderer, created at the first use (the first draw): a context and
   * its shaders cost main thread and GPU-process time, which a scene that has not drawn
   * yet (the page still loading, the cell far away) should not take. Null where WebGL
   * cannot be created: the view then says, where it would be, that it is off.
   */
  tryRenderer(): THREE.WebGLRenderer | null {
    if (!this.gl && this.drawable) {
      this.gl = makeRenderer({ canvas: this.canvas, antialias: true });
      if (!this.gl) {
        this.drawable = false;
        const off = document.createElement("p");
        off.className = "scene-off";
        off.textContent = VIEW_OFF;
        this.container.append(off);
        return null;
      }
      this.fitBuffer(this.gl);
    }
    return this.gl;
  }

  /** Draw at `share` of the display's resolution (1: the display's, at most 2 pixels per
   * CSS pixel): the canvas keeps its size on the page, each frame has fewer pixels to draw. */
  setResolution(share: number): void {
    if (share === this.resolution) return;
    this.resolution = share;
    if (!this.gl) return;
    this.fitBuffer(this.gl);
    this.requestRender();
  }

  /** The drawing buffer at the view's size and resolution. */
  private fitBuffer(gl: THREE.WebGLRenderer): void {
    gl.setPixelRatio(Math.min(2, window.devicePixelRatio) * this.resolution);
    gl.setSize(this.size[0], this.size[1], false);
  }

  /** The renderer (tests, the benchmark); throws where WebGL is off. */
  get renderer(): THREE.WebGLRenderer {
    const r = this.tryRenderer();
    if (!r) throw new Error("the 3D view has no renderer: WebGL is off in this browser");
    return r;
  }

  requestRender(): void {
    if (this.renderQueued) return;
    this.renderQueued = true;
    requestAnimationFrame(() => {
      this.renderQueued = false;
      this.render();
    });
  }

  render(): void {
    // No controls.update() here: it fires "change", which would request the next
    // render and turn on-demand rendering into a loop.
    const r = this.tryRenderer();
    if (!r) return;
    r.render(this.scene, this.camera);
    this.renders++;
  }

  /** Render now and count pixels that differ from the water's background colour. */
  countNonBackgroundPixels(): { total: number; differing: number } {
    if (!this.tryRenderer()) return { total: 0, differing: 0 };
    this.render();
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const bg = new THREE.Color(colours().water);
    const [r, g, b] = [bg.r * 255, bg.g * 255, bg.b * 255];
    let differing = 0;
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs((px[i] ?? NaN) - r) + Math.abs((px[i + 1] ?? NaN) - g) + Math.abs((px[i + 2] ?? NaN) - b) > 24) differing++;
    }
    return { total: w * h, differing };
  }

  dispose(): void {
    this.player.pause();
    this.stopPalette();
    this.describer.dispose();
    this.resize.disconnect();
    this.controls.dispose();
    for (const p of this.fish) this.disposeFish(p);
    this.fish = [];
    this.goals?.dispose();
    this.water.dispose();
    this.gl?.dispose();
    this.canvas.remove();
  }

  private showFrame(frame: number): void {
    const t = this.trajectory;
    if (!t) return;
    const target = new THREE.Vector3();
    this.fish.forEach((parts, f) => {
      const i = frame * t.fish + f;
      const depth = t.depth[i] ?? NaN;
      parts.mesh.setPose(t.pose, i * t.bodies * 3, depth);
      parts.springs.update(t.springEnds, i * t.springs * 4, t.springForce, i * t.springs, depth, this.forceScale);
      parts.head.showUpTo(frame);
      parts.tail.showUpTo(frame);
      // The head's tip is a stable point to follow.
      target.add(planeToThree(t.head[i * 2] ?? NaN, t.head[i * 2 + 1] ?? NaN, depth));
    });
    if (this.follow && this.fish.length > 0) {
      target.divideScalar(this.fish.length);
      const delta = target.sub(this.controls.target);
      this.controls.target.add(delta);
      this.camera.position.add(delta);
      this.controls.update();
    }
    for (const f of this.frameListeners) f(frame);
    this.requestRender();
    this.describe();
  }

  private setFishCount(model: ModelDescription, n: number): void {
    for (let p = this.fish.length > n ? this.fish.pop() : undefined; p; p = this.fish.length > n ? this.fish.pop() : undefined) this.disposeFish(p);
    while (this.fish.length < n) {
      const f = this.fish.length;
      const mesh = new FishMesh(model.bodies, f * 0.07);
      const springs = new SpringLines(model.nSprings);
      const empty = new Float64Array(2);
      const head = new Trail(empty, 1, 1, 0, empty, colours().headTrail);
      const tail = new Trail(empty, 1, 1, 0, empty, colours().tailTrail);
      this.scene.add(mesh.group, springs.lines);
      this.fish.push({ mesh, springs, head, tail });
    }
  }

  private disposeFish(p: FishParts): void {
    p.mesh.dispose();
    p.springs.dispose();
    p.head.dispose();
    p.tail.dispose();
  }

  private fit(): void {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.size = [w, h];
    this.gl?.setSize(w, h, false);
    this.canvas.style.width = "100%";
    this.canvas.style.height = "100%";
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }
}
