// Plot colours that colour-blind readers can tell apart (Okabe & Ito 2008, "Color
// Universal Design"; black swapped for white on the dark page), and dash patterns so
// that series also differ in greyscale: two series whose lightness (CIE L*) is closer
// than MIN_LIGHTNESS_GAP get different dashes (plot.ts assigns them).
import * as THREE from "three";

export const OKABE_ITO = {
  orange: 0xe69f00, skyBlue: 0x56b4e9, bluishGreen: 0x009e73, yellow: 0xf0e442,
  blue: 0x0072b2, vermillion: 0xd55e00, reddishPurple: 0xcc79a7, white: 0xffffff,
} as const;

/** Line patterns, in the plot's normalised units ([0, 1] across the area): dash, gap. */
export const DASHES = { solid: null, dash: [0.03, 0.018], dot: [0.006, 0.014], long: [0.07, 0.025] } as const;
export type Dash = keyof typeof DASHES;
const ORDER: Dash[] = ["solid", "dash", "dot", "long"];

/** Lightness below which two colours look alike in greyscale (CIE L*, 0–100). */
export const MIN_LIGHTNESS_GAP = 10;

/** CIE L* (0 black – 100 white) of a colour. */
export function lightness(colour: string | number): number {
  const c = new THREE.Color(colour); // three keeps linear-sRGB components
  const y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
  return y > 216 / 24389 ? 116 * Math.cbrt(y) - 16 : (24389 / 27) * y;
}

/**
 * A dash per series: the given one; else that of an earlier series of the same colour
 * (one group, e.g. "left springs"); else the first pattern no earlier series of a
 * similar lightness uses.
 */
export function assignDashes(series: readonly { colour: string | number; dash?: Dash }[]): Dash[] {
  const out: Dash[] = [];
  series.forEach((s, i) => {
    if (s.dash) { out.push(s.dash); return; }
    const hex = new THREE.Color(s.colour).getHex();
    const twin = series.findIndex((t, j) => j < i && new THREE.Color(t.colour).getHex() === hex);
    if (twin >= 0) { out.push(out[twin] ?? "solid"); return; }
    const L = lightness(s.colour);
    const taken = new Set(series.slice(0, i).flatMap((t, j) =>
      new THREE.Color(t.colour).getHex() !== hex && Math.abs(lightness(t.colour) - L) < MIN_LIGHTNESS_GAP ? [out[j] ?? "solid"] : []));
    out.push(ORDER.find((d) => !taken.has(d)) ?? "solid");
  });
  return out;
}

/** A legend swatch's CSS background for a colour and dash. */
export function swatchBackground(css: string, dash: Dash): string {
  if (dash === "solid") return css;
  const [on, off] = dash === "dot" ? [2, 3] : dash === "dash" ? [4, 3] : [7, 3];
  return `repeating-linear-gradient(90deg, ${css} 0 ${on}px, transparent ${on}px ${on + off}px)`;
}
