// The 10-8-3 network (16-8-6 with the body plan) as an SVG: edges coloured by the weight's sign and drawn thicker
// and stronger the larger it is; neurons filled by their activation in (−1, 1).
import type { Weights } from "./weights";
import { t } from "../../i18n";

const NS = "http://www.w3.org/2000/svg";
const POS = [255, 140, 66], NEG = [76, 201, 240], MID = [20, 50, 75];

export function colourOf(v: number): string {
  const c = Math.max(-1, Math.min(1, v));
  const [a, b] = c >= 0 ? [MID, POS] : [MID, NEG];
  const u = Math.abs(c);
  return `rgb(${a.map((x, i) => Math.round(x + ((b[i] ?? NaN) - x) * u)).join(",")})`;
}

export class NetworkDiagram {
  readonly svg: SVGSVGElement;
  private readonly nodes: SVGCircleElement[][] = [[], [], []];
  private readonly edges = document.createElementNS(NS, "g");
  private readonly cols = [95, 215, 330] as const;
  private readonly counts: number[];
  /** the hidden layer's neurons */
  get hidden(): number { return this.counts[1] ?? 0; }

  constructor(container: HTMLElement, inputs: string[], hidden: number, outputs: string[]) {
    this.counts = [inputs.length, hidden, outputs.length];
    this.svg = document.createElementNS(NS, "svg");
    this.svg.setAttribute("viewBox", "0 0 400 250");
    this.svg.setAttribute("class", "network");
    this.svg.setAttribute("role", "img");
    this.svg.setAttribute("aria-label", t("brain.diagram.label", { shape: `${inputs.length}-${hidden}-${outputs.length}` }));
    this.svg.append(this.edges);
    this.counts.forEach((n, layer) => {
      for (let i = 0; i < n; i++) {
        const c = document.createElementNS(NS, "circle");
        c.setAttribute("cx", String(this.cols[layer]));
        c.setAttribute("cy", String(this.y(layer, i)));
        c.setAttribute("r", layer === 0 ? "7" : "9");
        c.setAttribute("fill", colourOf(0));
        c.setAttribute("stroke", "#cfe3f3");
        c.setAttribute("stroke-width", "1");
        c.dataset["layer"] = String(layer);
        this.svg.append(c);
        this.nodes[layer]?.push(c);
      }
    });
    const [inX, hiddenX, outX] = this.cols;
    inputs.forEach((name, i) => this.text(inX - 12, this.y(0, i) + 4, inputName(name), "end"));
    outputs.forEach((name, i) => this.text(outX + 14, this.y(2, i) + 4, name, "start"));
    this.text(inX, 12, t("brain.diagram.inputs"), "middle", true);
    this.text(hiddenX, 12, t("brain.diagram.hidden"), "middle", true);
    this.text(outX, 12, t("brain.diagram.outputs"), "middle", true);
    container.append(this.svg);
  }

  setWeights(w: Weights): void {
    this.edges.replaceChildren();
    let max = 1e-9;
    for (const row of [...w.w1, ...w.w2]) for (const v of row) max = Math.max(max, Math.abs(v));
    const draw = (layer: number, m: number[][]): void => {
      m.forEach((row, i) => row.forEach((v, j) => {
        const l = document.createElementNS(NS, "line");
        l.setAttribute("x1", String(this.cols[layer])); l.setAttribute("y1", String(this.y(layer, i)));
        l.setAttribute("x2", String(this.cols[layer + 1])); l.setAttribute("y2", String(this.y(layer + 1, j)));
        const u = Math.abs(v) / max;
        l.setAttribute("stroke", v >= 0 ? "rgb(255,140,66)" : "rgb(76,201,240)");
        l.setAttribute("stroke-width", (0.3 + 3.2 * u).toFixed(2));
        l.setAttribute("stroke-opacity", (0.15 + 0.75 * u).toFixed(2));
        l.dataset["sign"] = v >= 0 ? "+" : "-";
        this.edges.append(l);
      }));
    };
    draw(0, w.w1);
    draw(1, w.w2);
  }

  /** Activations per layer (inputs, hidden, outputs), each in (−1, 1). */
  setActivations(layers: ArrayLike<number>[]): void {
    layers.forEach((a, layer) => this.nodes[layer]?.forEach((c, i) => {
      const v = a[i];
      c.setAttribute("fill", colourOf(v ?? 0));
    }));
  }

  private y(layer: number, i: number): number {
    const total = this.counts[layer] ?? 1;
    const top = 30, bottom = 240;
    return total === 1 ? (top + bottom) / 2 : top + ((bottom - top) * i) / (total - 1);
  }

  private text(x: number, y: number, s: string, anchor: string, bold = false): void {
    const el = document.createElementNS(NS, "text");
    el.setAttribute("x", String(x)); el.setAttribute("y", String(y));
    el.setAttribute("text-anchor", anchor);
    el.setAttribute("fill", "#e8f1f8");
    el.setAttribute("font-size", bold ? "12" : "11");
    if (bold) el.setAttribute("font-weight", "600");
    el.textContent = s;
    this.svg.append(el);
  }
}

/** An input's name from pysim (describe().network.inputs) in the page's language: "spring 3"
 *  is words, "cos θ1" is maths and stays. */
function inputName(name: string): string {
  const spring = /^spring (\d+)$/.exec(name);
  return spring ? t("brain.diagram.spring", { n: Number(spring[1]) }) : name;
}
