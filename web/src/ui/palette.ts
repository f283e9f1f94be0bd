// The page's colour profiles: the normal one (deep-blue water) and "projector", a
// high-contrast one for a washed-out classroom projector (?palette=projector, the header's
// button beside "large type"). CSS follows the class on <html> (style.css's custom
// properties); the plots and the three.js scenes read their colours from colours() and
// redraw when onPalette() tells them it changed. Why black and white: docs/choices.md,
// "The projector palette".
import { t } from "../i18n";

/** What the button needs of the URL state (url/state.ts's UrlState; not imported: that
 *  module imports PALETTE_NAMES from here). */
export interface PaletteUrl {
  get(name: "palette"): PaletteName;
  set(name: "palette", value: PaletteName): void;
  onChange(f: (name: string) => void): unknown;
}

export const PALETTE_NAMES = ["normal", "projector"] as const;
export type PaletteName = (typeof PALETTE_NAMES)[number];

/** The colours the WebGL drawings use (CSS has its own copy in style.css, by class). */
export interface Colours {
  /** a scene's water: its clear colour and fog */
  water: number;
  floor: number;
  /** the floor's metre grid (its centre lines, the others) and its opacity */
  gridCentre: number;
  grid: number;
  gridOpacity: number;
  /** the fish's bodies, head to tail */
  bodies: readonly number[];
  /** springs: pulling, pushing, near zero force */
  pull: number;
  push: number;
  slack: number;
  /** the trails of head and tail */
  headTrail: number;
  tailTrail: number;
  /** plots: the canvas, the grid lines, the time cursor */
  plotBackground: number;
  plotGrid: number;
  plotCursor: number;
}

export const PALETTES: Record<PaletteName, Colours> = {
  normal: {
    water: 0x0b3d5c, floor: 0x3c6e6a, gridCentre: 0xbfe6ff, grid: 0x8fc0c8, gridOpacity: 0.25,
    bodies: [0xf2a541, 0xf08a3c, 0xe9703a, 0xd85d3a, 0xc64e3b, 0xb5433d],
    pull: 0xff3b30, push: 0x2f8cff, slack: 0xd8dde3, headTrail: 0xffffff, tailTrail: 0xffd166,
    plotBackground: 0x0a3550, plotGrid: 0x3b6f93, plotCursor: 0xffffff,
  },
  // Black is the projector's darkest and white or pure hues its brightest: the largest
  // differences a washed-out picture still keeps.
  projector: {
    water: 0x000000, floor: 0x262626, gridCentre: 0xffffff, grid: 0xffffff, gridOpacity: 0.45,
    bodies: [0xffd000, 0xffb000, 0xff9000, 0xff7000, 0xff5a00, 0xff4000],
    pull: 0xff2a2a, push: 0x3fa9ff, slack: 0xffffff, headTrail: 0xffffff, tailTrail: 0x00ff66,
    plotBackground: 0x000000, plotGrid: 0x8c8c8c, plotCursor: 0xffffff,
  },
};

let current: PaletteName = "normal";
const listeners = new Set<() => void>();

/** The palette in use now. */
export function paletteName(): PaletteName { return current; }

/** The WebGL colours of the palette in use now. */
export function colours(): Colours { return PALETTES[current]; }

/** Switch the palette: <html class="projector"> for CSS, then every listener redraws. */
export function setPalette(name: PaletteName): void {
  if (typeof document !== "undefined") document.documentElement.classList.toggle("projector", name === "projector");
  if (name === current) return;
  current = name;
  for (const f of listeners) f();
}

/** Call `f` whenever the palette changes; returns the function that stops it. */
export function onPalette(f: () => void): () => void {
  listeners.add(f);
  return () => listeners.delete(f);
}

/** The header's button: shows ?palette= and toggles it (the URL keeps the choice). */
export function paletteButton(parent: HTMLElement, url: PaletteUrl, before: Element | null = null): HTMLButtonElement {
  const b = document.createElement("button");
  b.type = "button";
  b.id = "palette-toggle";
  b.textContent = t("palette.button");
  b.title = t("palette.title");
  const show = (): void => {
    setPalette(url.get("palette"));
    b.setAttribute("aria-pressed", String(url.get("palette") === "projector"));
  };
  b.addEventListener("click", () => { url.set("palette", url.get("palette") === "projector" ? "normal" : "projector"); });
  url.onChange((name) => { if (name === "palette") show(); });
  show();
  parent.insertBefore(b, before);
  return b;
}
