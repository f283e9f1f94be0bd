// One plot: an orthographic three.js scene of line series (fat lines), optional shaded
// bands and a cursor, with axes, ticks, labels, units and a legend as HTML laid over
// the canvas. Data are kept as given and drawn normalised to [0, 1] (no float32 trouble
// with large values). Draws through the page's PlotHub (one WebGL context for all).
import * as THREE from "three";
import { Line2 } from "three/examples/jsm/lines/Line2.js";
import { LineGeometry } from "three/examples/jsm/lines/LineGeometry.js";
import { LineMaterial } from "three/examples/jsm/lines/LineMaterial.js";
import { DASHES, assignDashes, swatchBackground, type Dash } from "./palette";
import { niceRange, tickLabel, ticks } from "./ticks";
import { OncePerSecond } from "../ui/throttle";
import { colours, onPalette } from "../ui/palette";
import type { FlatPicture } from "./flat";
import { t } from "../i18n";

/** What a plot needs from the renderer that draws it (./hub.ts's PlotHub), named here so
 * the two modules do not import each other. */
export interface PlotRenderer {
  /** draw `p` on the next animation frame */
  request(p: Plot): void;
  /** `p` is disposed: never draw it again */
  forget(p: Plot): void;
}

export interface AxisOptions {
  label: string;
  unit?: string;
  /** fixed ends; either may be left out to follow the data */
  min?: number;
  max?: number;
  /** a log10 axis (values ≤ 0 are left out) */
  log?: boolean;
}

export interface SeriesOptions {
  name: string;
  colour: string | number;
  /** line width in CSS pixels (default 2) */
  width?: number;
  /** line pattern; by default chosen so series differ in greyscale (palette.ts) */
  dash?: Dash;
  /** shown on hovering the legend entry (e.g. a run's settings) */
  title?: string;
  /** the legend entry's data-key (tests and styles find it by that) */
  key?: string;
}

export interface Band {
  from: number;
  to: number;
  colour: string | number;
  /** shown at the band's top when it is wide enough */
  label?: string;
  opacity?: number;
}

export interface PlotOptions {
  title?: string;
  x: AxisOptions;
  y: AxisOptions;
  series: SeriesOptions[];
  /** CSS height of the plot area (default 10rem) */
  height?: string;
  /** canvas background (default the palette's plot background, ../ui/palette.ts) */
  background?: string | number;
}

interface Series {
  opts: SeriesOptions;
  xs: number[];
  ys: number[];
  line: Line2 | null;
  material: LineMaterial;
  /** the line's points as drawn, normalised (x, y, 0, ...) */
  points: number[];
  dash: readonly [number, number] | null;
}

export class Plot {
  readonly root: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.OrthographicCamera(0, 1, 1, 0, -10, 10);
  readonly background: THREE.Color;
  private readonly area: HTMLElement;
  private readonly tickLayer: HTMLElement;
  private readonly series: Series[];
  private bands: Band[] = [];
  /** the bands as drawn, normalised */
  private bandRects: FlatPicture["bands"] = [];
  private gridSegments: number[] = [];
  private readonly bandGroup = new THREE.Group();
  private readonly grid: THREE.LineSegments;
  private readonly cursorLine: THREE.Line;
  private cursor: number | null = null;
  private dataDirty = true;
  private range = { x: [0, 1] as [number, number], y: [0, 1] as [number, number] };
  private readonly resize: ResizeObserver;
  private disposed = false;
  private readonly stopPalette: () => void;
  /** the plot in words (the canvas's aria-label), refreshed at most once a second */
  description = "";
  private readonly describer = new OncePerSecond(() => { this.describeNow(); });
  private readonly seen: IntersectionObserver;
  /** on screen (the hub skips plots that are not; they draw when they come into view) */
  visible = true;

  constructor(container: HTMLElement, private readonly o: PlotOptions, private readonly hub: PlotRenderer) {
    this.background = new THREE.Color(o.background ?? colours().plotBackground);
    this.root = el("figure", "plot");
    if (o.title) this.root.append(el("figcaption", "plot-title", o.title));
    const legend = el("div", "plot-legend");
    const dashes = assignDashes(o.series);
    o.series.forEach((s, i) => {
      const dash = dashes[i] ?? "solid";
      const item = el("span", "plot-key");
      const sw = el("i", "plot-swatch");
      const colour = new THREE.Color(s.colour);
      sw.style.background = swatchBackground(colour.getStyle(), dash);
      item.dataset["colour"] = colour.getHexString();
      item.dataset["dash"] = dash;
      if (s.key !== undefined) item.dataset["key"] = s.key;
      if (s.title !== undefined) item.title = s.title;
      item.append(sw, s.name);
      legend.append(item);
    });
    this.root.append(legend);
    this.root.append(el("div", "plot-ylabel", axisTitle(o.y)));
    this.area = el("div", "plot-area");
    this.area.style.height = o.height ?? "10rem";
    this.canvas = document.createElement("canvas");
    this.canvas.setAttribute("role", "img");
    this.tickLayer = el("div", "plot-ticks");
    this.area.append(this.canvas, this.tickLayer);
    this.root.append(this.area, el("div", "plot-xlabel", axisTitle(o.x)));
    container.append(this.root);

    this.series = o.series.map((s, i) => {
      const d = DASHES[dashes[i] ?? "solid"];
      const material = new LineMaterial({ color: new THREE.Color(s.colour).getHex(), linewidth: s.width ?? 2 });
      if (d) Object.assign(material, { dashed: true, dashSize: d[0], gapSize: d[1] });
      return { opts: s, xs: [], ys: [], line: null, material, points: [], dash: d };
    });
    this.scene.add(this.bandGroup);
    this.grid = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colours().plotGrid }));
    this.scene.add(this.grid);
    const cg = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 1, 1)]);
    this.cursorLine = new THREE.Line(cg, new THREE.LineBasicMaterial({ color: colours().plotCursor }));
    this.cursorLine.visible = false;
    this.scene.add(this.cursorLine);
    this.camera.position.z = 5;
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(this.area);
    this.seen = new IntersectionObserver((entries) => {
      this.visible = entries.some((e) => e.isIntersecting);
      if (this.visible) this.hub.request(this);
    });
    this.seen.observe(this.area);
    this.fit();
    this.describe(true);
    this.stopPalette = onPalette(() => { this.followPalette(); });
  }

  /** The palette changed (../ui/palette.ts): background, grid and cursor from it, redrawn. */
  private followPalette(): void {
    const c = colours();
    if (this.o.background === undefined) this.background.setHex(c.plotBackground);
    (this.grid.material as THREE.LineBasicMaterial).color.setHex(c.plotGrid);
    (this.cursorLine.material as THREE.LineBasicMaterial).color.setHex(c.plotCursor);
    this.hub.request(this);
  }

  /** Replace series i's data. */
  setData(i: number, xs: ArrayLike<number>, ys: ArrayLike<number>): void {
    const s = this.at(i);
    s.xs = Array.from(xs);
    s.ys = Array.from(ys);
    this.changed();
  }

  /** Append one point to series i (streaming). */
  append(i: number, x: number, y: number): void {
    const s = this.at(i);
    s.xs.push(x);
    s.ys.push(y);
    this.changed();
  }

  clear(): void {
    for (const s of this.series) { s.xs = []; s.ys = []; }
    this.bands = [];
    this.cursor = null;
    this.changed();
  }

  /** Shaded x-intervals (e.g. PSO and GA phases), drawn under the lines. */
  setBands(bands: Band[]): void {
    this.bands = bands.map((b) => ({ ...b }));
    this.changed();
  }

  /** A vertical line at x (e.g. the playback time), or none. */
  setCursor(x: number | null): void {
    if (x === this.cursor) return;
    this.cursor = x;
    this.hub.request(this);
  }

  /** Change an axis's fixed ends (undefined: follow the data). */
  setRange(axis: "x" | "y", min?: number, max?: number): void {
    const a = this.o[axis];
    if (min === undefined) delete a.min; else a.min = min;
    if (max === undefined) delete a.max; else a.max = max;
    this.changed();
  }

  /** Points in series i (tests). */
  length(i: number): number { return this.at(i).xs.length; }

  /** The axes' current ends, as drawn. */
  get ranges(): { x: [number, number]; y: [number, number] } {
    return { x: [...this.range.x], y: [...this.range.y] };
  }

  /** Called by the hub just before rendering, with the canvas size in device pixels. */
  prepare(w: number, h: number): void {
    if (this.dataDirty) this.rebuild();
    for (const s of this.series) s.material.resolution.set(w, h);
    const [x0, x1] = this.range.x;
    if (this.cursor !== null && this.cursor >= x0 && this.cursor <= x1) {
      this.cursorLine.visible = true;
      this.cursorLine.position.x = (this.cursor - x0) / (x1 - x0);
    } else this.cursorLine.visible = false;
  }

  /** What prepare() set up, for a 2D canvas where WebGL is off (./flat.ts). */
  picture(): FlatPicture {
    return {
      background: this.background.getStyle(),
      bands: this.bandRects,
      grid: { colour: (this.grid.material as THREE.LineBasicMaterial).color.getStyle(), segments: this.gridSegments },
      lines: this.series.filter((s) => s.points.length >= 6).map((s) => ({
        points: s.points, colour: s.material.color.getStyle(), width: s.material.linewidth, dash: s.dash,
      })),
      cursor: this.cursorLine.visible ? this.cursorLine.position.x : null,
    };
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stopPalette();
    this.describer.dispose();
    this.hub.forget(this);
    this.resize.disconnect();
    this.seen.disconnect();
    for (const s of this.series) { s.line?.geometry.dispose(); s.material.dispose(); }
    this.clearBands();
    this.grid.geometry.dispose();
    (this.grid.material as THREE.Material).dispose();
    this.cursorLine.geometry.dispose();
    (this.cursorLine.material as THREE.Material).dispose();
    this.root.remove();
  }

  // ---------------------------------------------------------------- internals

  private at(i: number): Series {
    const s = this.series[i];
    if (!s) throw new Error(`plot "${this.o.title ?? ""}" has no series ${i} (it has ${this.series.length})`);
    return s;
  }

  private changed(): void {
    this.dataDirty = true;
    this.hub.request(this);
    this.describe();
  }

  /**
   * The text alternative: per series with data, its last value and where, and its
   * range ("best so far 3.6e8 at iteration 5, from 12 to 3.6e8"). At most once a
   * second (streaming appends are frequent); a trailing update catches the last point.
   */
  describe(now = false): void {
    this.describer.request(now);
  }

  private describeNow(): void {
    const yu = this.o.y.unit ? ` ${this.o.y.unit}` : "", xu = this.o.x.unit ? ` ${this.o.x.unit}` : "";
    const parts: string[] = [];
    for (const s of this.series) {
      const n = s.ys.length;
      if (!n || !s.opts.name) continue;
      let lo = Infinity, hi = -Infinity;
      for (const v of s.ys) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      parts.push(t("plot.series", { name: s.opts.name, y: num(s.ys[n - 1] ?? NaN), yu, x: this.o.x.label, xv: num(s.xs[n - 1] ?? NaN), xu })
        + (n > 1 && hi > lo ? t("plot.range", { lo: num(lo), hi: num(hi) }) : ""));
    }
    const what = t("plot.what", { title: this.o.title ?? t("plot.plot"), y: this.o.y.label, x: this.o.x.label });
    const listed = parts.length
      ? parts.slice(0, 8).join("; ") + (parts.length > 8 ? t("plot.more", { count: parts.length - 8 }) : "")
      : t("plot.noData");
    this.description = t("plot.description", { what, parts: listed });
    this.canvas.setAttribute("aria-label", this.description);
  }

  private fit(): void {
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const w = Math.max(1, Math.round(this.area.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.area.clientHeight * dpr));
    if (w === this.canvas.width && h === this.canvas.height) return;
    this.canvas.width = w;
    this.canvas.height = h;
    this.hub.request(this);
  }

  private ty(v: number): number { return this.o.y.log ? (v > 0 ? Math.log10(v) : NaN) : v; }

  private computeRange(axis: "x" | "y"): [number, number] {
    const a = this.o[axis];
    let lo = Infinity, hi = -Infinity;
    for (const s of this.series) {
      for (const raw of axis === "x" ? s.xs : s.ys) {
        const v = axis === "y" ? this.ty(raw) : raw;
        if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
      }
    }
    if (axis === "x") for (const b of this.bands) { lo = Math.min(lo, b.from); hi = Math.max(hi, b.to); }
    const fixedLo = a.min !== undefined ? (axis === "y" ? this.ty(a.min) : a.min) : undefined;
    const fixedHi = a.max !== undefined ? (axis === "y" ? this.ty(a.max) : a.max) : undefined;
    if (!Number.isFinite(lo)) { lo = fixedLo ?? 0; hi = fixedHi ?? 1; }
    if (fixedLo !== undefined) lo = fixedLo;
    if (fixedHi !== undefined) hi = fixedHi;
    if (!(hi > lo)) [lo, hi] = niceRange(lo, hi);
    if (fixedLo === undefined || fixedHi === undefined) {
      const [nlo, nhi] = niceRange(lo, hi);
      if (fixedLo === undefined) lo = nlo;
      if (fixedHi === undefined) hi = nhi;
    }
    return [lo, hi];
  }

  private rebuild(): void {
    this.dataDirty = false;
    this.range = { x: this.computeRange("x"), y: this.computeRange("y") };
    const [x0, x1] = this.range.x, [y0, y1] = this.range.y;
    const nx = (v: number): number => (v - x0) / (x1 - x0);
    const ny = (v: number): number => (this.ty(v) - y0) / (y1 - y0);
    for (const s of this.series) {
      s.line?.geometry.dispose();
      s.line?.removeFromParent();
      s.line = null;
      s.points = [];
      const pts: number[] = [];
      for (let k = 0; k < s.xs.length; k++) {
        const x = nx(s.xs[k] ?? NaN), y = ny(s.ys[k] ?? NaN);
        if (Number.isFinite(x) && Number.isFinite(y)) pts.push(x, y, 0);
      }
      if (pts.length < 6) continue; // a line needs two points
      s.points = pts;
      const g = new LineGeometry();
      g.setPositions(pts);
      s.line = new Line2(g, s.material);
      if (s.material.dashed) s.line.computeLineDistances();
      s.line.frustumCulled = false;
      this.scene.add(s.line);
    }
    this.clearBands();
    this.bandRects = [];
    for (const b of this.bands) {
      const a = Math.max(0, nx(b.from)), z = Math.min(1, nx(b.to));
      if (!(z > a)) continue;
      this.bandRects.push({ from: a, to: z, colour: new THREE.Color(b.colour).getStyle(), opacity: b.opacity ?? 0.25 });
      const m = new THREE.Mesh(
        new THREE.PlaneGeometry(z - a, 1),
        new THREE.MeshBasicMaterial({ color: new THREE.Color(b.colour), transparent: true, opacity: b.opacity ?? 0.25, depthWrite: false }),
      );
      m.position.set((a + z) / 2, 0.5, -1);
      this.bandGroup.add(m);
    }
    this.layoutTicks(nx);
  }

  private clearBands(): void {
    for (const m of [...this.bandGroup.children] as THREE.Mesh[]) {
      m.geometry.dispose();
      (m.material as THREE.Material).dispose();
      m.removeFromParent();
    }
  }

  private layoutTicks(nx: (v: number) => number): void {
    const [y0, y1] = this.range.y;
    const tx = ticks(this.range.x[0], this.range.x[1], 6);
    const tyy = ticks(y0, y1, 4);
    const seg: number[] = [];
    this.tickLayer.replaceChildren();
    for (const v of tx.values) {
      const p = nx(v);
      seg.push(p, 0, 0, p, 1, 0);
      const t = el("span", "tick tick-x", tickLabel(v, tx.step));
      t.style.left = `${p * 100}%`;
      this.tickLayer.append(t);
    }
    for (const v of tyy.values) {
      const p = (v - y0) / (y1 - y0);
      seg.push(0, p, 0, 1, p, 0);
      const label = this.o.y.log ? tickLabel(10 ** v, 10 ** v) : tickLabel(v, tyy.step);
      const t = el("span", "tick tick-y", label);
      t.style.bottom = `${p * 100}%`;
      this.tickLayer.append(t);
    }
    for (const b of this.bands) {
      if (!b.label) continue;
      const a = Math.max(0, nx(b.from)), z = Math.min(1, nx(b.to));
      if (z - a < 0.06) continue;
      const t = el("span", "band-label", b.label);
      t.style.left = `${a * 100}%`;
      t.style.width = `${(z - a) * 100}%`;
      this.tickLayer.append(t);
    }
    this.gridSegments = seg.filter((_, i) => i % 3 !== 2); // x, y pairs
    this.grid.geometry.dispose();
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(seg, 3));
    this.grid.geometry = g;
  }
}

/** A number for the text alternative: 3 significant digits, powers of ten as 3.6e8. */
function num(v: number): string {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(1).replace("e+", "e");
  return String(Number(v.toPrecision(3)));
}

function axisTitle(a: AxisOptions): string {
  return a.unit ? t("plot.axis", { label: a.label, unit: a.unit }) : a.label;
}

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls: string, text?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}
