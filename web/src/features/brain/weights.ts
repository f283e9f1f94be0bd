// A network genome read through pysim's gene layout (names like "h3.w7", "o1.theta"):
// the weights, thresholds and gains by neuron. Nothing here knows the layout's order.
import type { Gene } from "../../protocol";

export interface Weights {
  /** w1[i][j]: input i -> hidden j */
  w1: number[][];
  /** w2[j][k]: hidden j -> output k */
  w2: number[][];
  theta1: number[]; gain1: number[]; theta2: number[]; gain2: number[];
}

export function weightsOf(genes: Gene[], genome: number[], nIn: number, nHidden: number, nOut: number): Weights {
  const w: Weights = {
    w1: grid(nIn, nHidden), w2: grid(nHidden, nOut),
    theta1: new Array<number>(nHidden).fill(0), gain1: new Array<number>(nHidden).fill(0),
    theta2: new Array<number>(nOut).fill(0), gain2: new Array<number>(nOut).fill(0),
  };
  genes.forEach((g, k) => {
    const v = genome[k];
    if (v === undefined) return;
    const m = /^([ho])(\d+)\.(?:w(\d+)|(theta)|(gain))$/.exec(g.name);
    if (!m) return; // spring or attachment genes
    const layer = m[1] === "h" ? 1 : 2, n = Number(m[2]);
    const row = m[3] === undefined ? undefined : (layer === 1 ? w.w1 : w.w2)[Number(m[3])];
    if (row) row[n] = v;
    else if (m[4]) (layer === 1 ? w.theta1 : w.theta2)[n] = v;
    else (layer === 1 ? w.gain1 : w.gain2)[n] = v;
  });
  return w;
}

/** A genome drawn uniformly from each gene's start range (seeded, reproducible). */
export function randomGenome(genes: Gene[], seed: number): number[] {
  let s = seed >>> 0 || 1;
  const rnd = (): number => { // mulberry32
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return genes.map((g) => g.startLo + (g.startHi - g.startLo) * rnd());
}

function grid(r: number, c: number): number[][] {
  return Array.from({ length: r }, () => new Array<number>(c).fill(0));
}
