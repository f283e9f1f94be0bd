// A plot drawn with a 2D canvas, where WebGL cannot be created (render/webgl.ts): the
// same picture the hub's WebGL renderer draws from the plot's scene (background, phase
// bands, grid, lines with their widths and dashes, the cursor), from the plot's own
// normalised coordinates ([0, 1] on both axes, y up).

export interface FlatPicture {
  background: string;
  /** shaded x-intervals, under everything else */
  bands: { from: number; to: number; colour: string; opacity: number }[];
  grid: { colour: string; segments: number[] }; // x0, y0, x1, y1, ...
  lines: { points: number[]; colour: string; width: number; dash: readonly [number, number] | null }[]; // x, y, z, ...
  /** the cursor's x, or null */
  cursor: number | null;
}

/** Draw `pic` over the whole of `ctx`'s canvas (w × h device pixels). */
export function drawFlat(ctx: CanvasRenderingContext2D, w: number, h: number, pic: FlatPicture): void {
  const X = (x: number): number => x * w, Y = (y: number): number => (1 - y) * h;
  ctx.save();
  ctx.globalAlpha = 1;
  ctx.setLineDash([]);
  ctx.fillStyle = pic.background;
  ctx.fillRect(0, 0, w, h);
  for (const b of pic.bands) {
    ctx.globalAlpha = b.opacity;
    ctx.fillStyle = b.colour;
    ctx.fillRect(X(b.from), 0, X(b.to) - X(b.from), h);
  }
  ctx.globalAlpha = 1;
  ctx.strokeStyle = pic.grid.colour;
  ctx.lineWidth = 1;
  ctx.beginPath();
  const g = pic.grid.segments;
  for (let i = 0; i + 3 < g.length; i += 4) {
    ctx.moveTo(X(g[i] ?? 0), Y(g[i + 1] ?? 0));
    ctx.lineTo(X(g[i + 2] ?? 0), Y(g[i + 3] ?? 0));
  }
  ctx.stroke();
  ctx.lineJoin = "round";
  for (const l of pic.lines) {
    ctx.strokeStyle = l.colour;
    ctx.lineWidth = l.width;
    // dash lengths are in the plot's units, as three.js measures them along the line
    ctx.setLineDash(l.dash ? [l.dash[0] * w, l.dash[1] * w] : []);
    ctx.beginPath();
    for (let i = 0; i + 2 < l.points.length; i += 3) {
      const x = X(l.points[i] ?? 0), y = Y(l.points[i + 1] ?? 0);
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
  }
  ctx.setLineDash([]);
  if (pic.cursor !== null) {
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(X(pic.cursor), 0);
    ctx.lineTo(X(pic.cursor), h);
    ctx.stroke();
  }
  ctx.restore();
}
