// Cell 1, The fish (Table 1): the six bodies in 3D, their sizes and masses on hover (all
// from pysim's describe), and the ±60° joint limit shown by bending the fish hard.
import * as THREE from "three";
import type { Cell, CellContext, CellParts } from "../../notebook/cell";
import { button, valueBadge } from "../../notebook/controls";
import { equation, para } from "../../notebook/math";
import { fmt, prettyUnit } from "../../notebook/params";
import { cellScene } from "../../notebook/scene";
import type { Description, Trajectory } from "../../protocol";
import type { Plot } from "../../plot/plot";
import type { FishView } from "../../render/view";
import type { ParamTable } from "../../notebook/params";
import { planeToThree } from "../../render/coords";
import { OKABE_ITO } from "../../plot/palette";
import { must } from "../../must";
import { t } from "../../i18n";
import { fillRich } from "../../i18n/rich";

const JOINT_COLOURS = [OKABE_ITO.yellow, OKABE_ITO.skyBlue, OKABE_ITO.vermillion, OKABE_ITO.reddishPurple, OKABE_ITO.bluishGreen];

/** What the fish cell exposes (window.fishApp.cells.fish). */
export interface FishApi {
  view: FishView;
  plot: Plot;
  bend(z: [number, number, number], label: string): Promise<Trajectory>;
  /** client coordinates of body i's centre in the rest pose (tests hover there) */
  pointOf(i: number): { x: number; y: number };
  hovered(): number | null;
}

export const fishCell: Cell<FishApi> = {
  id: "fish", title: t("fish.title"), covers: t("fish.covers"),
  async mount(parts, ctx) {
    prose(parts.prose);
    const { widget, controls } = parts;
    const { view, el } = cellScene(widget);
    view.camera.position.set(-1.8, 1.9, 4.6);
    view.controls.target.set(0, 0, 0);
    view.controls.update();
    view.follow = false;
    const tip = document.createElement("div");
    tip.className = "tooltip";
    tip.hidden = true;
    el.append(tip);
    const table = document.createElement("table");
    table.className = "values";
    controls.append(table);
    const bendRow = document.createElement("div");
    bendRow.className = "button-row";
    controls.append(bendRow);
    const plotBox = document.createElement("div");
    widget.append(plotBox);

    const d = await ctx.description;
    const params = await ctx.params;
    view.setModel(d.model);
    const rows = bodyTable(table, d, params);
    const hovered = hoverTip(view, el, tip, rows, d);
    const bend = bender(view, plotBox, bendRow, d, params, parts, ctx);
    const pointOf = (i: number): { x: number; y: number } => {
      const p = planeToThree(d.model.restPose[i * 3] ?? NaN, d.model.restPose[i * 3 + 1] ?? NaN, 0, new THREE.Vector3()).project(view.camera);
      const r = view.canvas.getBoundingClientRect(); // the renderer's canvas (none where WebGL is off)
      return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
    };
    return { api: { view, plot: bend.plot, bend: bend.bend, pointOf, hovered } };
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para(t("fish.prose.chain")),
    para(t("fish.prose.taper")),
    equation("V = L\\left[\\tfrac{h_0 w_0 + h_1 w_1}{3} + \\tfrac{h_0 w_1 + h_1 w_0}{6}\\right], \\qquad m = \\rho V"),
    para(t("fish.prose.hover")),
  );
}

/** The table: Table 1's sizes (paper) and the masses that follow (our taper); its rows. */
function bodyTable(table: HTMLTableElement, d: Description, params: ParamTable): HTMLTableRowElement[] {
  const raw = d.model.raw;
  const bodies = raw.bodies;
  const m = prettyUnit(raw.units["mass"] ?? "kg"), len = raw.units["length"] ?? "m";
  const density = params.get("fish_density");
  const head = table.createTHead().insertRow();
  for (const h of [t("fish.table.body"), t("fish.table.length", { unit: len }), t("fish.table.height", { unit: len }),
    t("fish.table.width", { unit: len }), t("fish.table.mass", { unit: m })]) {
    const th = document.createElement("th");
    th.textContent = h;
    head.append(th);
  }
  const body = table.createTBody();
  const rows = bodies.map((b, i) => {
    const r = body.insertRow();
    r.dataset["body"] = String(i);
    const part = i === 0 ? t("fish.table.head") : i === bodies.length - 1 ? t("fish.table.tail") : "";
    for (const text of [t("fish.table.row", { n: i + 1, part }), fmt(b.length),
      `${fmt(b.heightFront)}→${fmt(b.heightBack)}`, `${fmt(b.widthFront)}→${fmt(b.widthBack)}`, fmt(b.mass)]) {
      r.insertCell().textContent = text;
    }
    return r;
  });
  const foot = table.createTFoot().insertRow();
  foot.insertCell().textContent = t("fish.table.all");
  foot.insertCell().textContent = fmt(bodies.reduce((s, b) => s + b.length, 0));
  foot.insertCell();
  foot.insertCell();
  foot.insertCell().textContent = fmt(raw.totalMass);
  const cap = table.createCaption();
  // the badges are elements: placeholders that t() passes through for fillRich to fill
  fillRich(cap, t("fish.table.caption", { density: fmt(density.default), unit: prettyUnit(density.unit), paper: "{{paper}}", choice: "{{choice}}", source: "{{source}}" }),
    { paper: () => valueBadge("paper"), choice: () => valueBadge("choice"), source: () => valueBadge(density.source) });
  return rows;
}

/** Hover: which body is under the pointer (its row lit, its numbers in a tip); the body hovered. */
function hoverTip(view: FishView, el: HTMLElement, tip: HTMLElement, rows: HTMLTableRowElement[], d: Description): () => number | null {
  const raw = d.model.raw;
  const bodies = raw.bodies;
  const m = prettyUnit(raw.units["mass"] ?? "kg"), len = raw.units["length"] ?? "m";
  let hover: number | null = null;
  const show = (i: number | null, x = 0, y = 0): void => {
    if (i !== hover) {
      hover = i;
      view.highlightBody(i);
      rows.forEach((r, k) => r.classList.toggle("is-hover", k === i));
    }
    tip.hidden = i === null;
    if (i === null) return;
    const b = must(bodies[i], `body ${i + 1}`);
    const name = document.createElement("b");
    name.textContent = i === 0 ? t("fish.tip.bodyHead", { n: i + 1 }) : i === bodies.length - 1 ? t("fish.tip.bodyTail", { n: i + 1 }) : t("fish.tip.body", { n: i + 1 });
    const lines = [
      t("fish.tip.length", { value: fmt(b.length), unit: len }),
      t("fish.tip.height", { front: fmt(b.heightFront), back: fmt(b.heightBack), unit: len }),
      t("fish.tip.width", { front: fmt(b.widthFront), back: fmt(b.widthBack), unit: len }),
      t("fish.tip.volume", { value: fmt(b.volume), unit: prettyUnit(raw.units["length"] === "m" ? "m^3" : "") }),
      t("fish.tip.mass", { value: fmt(b.mass), unit: m }),
    ];
    tip.replaceChildren(name, ...lines.flatMap((l) => [document.createElement("br"), l]));
    const r = el.getBoundingClientRect();
    tip.style.left = `${Math.min(r.width - 190, x - r.left + 14)}px`;
    tip.style.top = `${Math.max(0, y - r.top - 20)}px`;
  };
  el.addEventListener("pointermove", (e) => show(view.pickBody(e.clientX, e.clientY), e.clientX, e.clientY));
  el.addEventListener("pointerleave", () => show(null));
  return () => hover;
}

/** Joint limits: bend the fish hard (buttons) and plot the five joint angles. */
function bender(view: FishView, plotBox: HTMLElement, bendRow: HTMLElement, d: Description, params: ParamTable,
  { status }: CellParts, ctx: CellContext): { plot: Plot; bend: FishApi["bend"] } {
  const limit = params.get("joint_limit_deg");
  const plot = ctx.plots.create(plotBox, {
    title: t("fish.plot.title", { limit: fmt(limit.default), source: limit.source === "paper" ? t("page.paper") : t("page.choice") }),
    x: { label: t("fish.plot.time"), unit: "s", min: 0 },
    y: { label: t("fish.plot.angle"), unit: "°", min: -75, max: 75 },
    series: [...JOINT_COLOURS.map((c, j) => ({ name: t("fish.plot.joint", { n: j + 1 }), colour: c })),
      { name: t("fish.plot.limit"), colour: OKABE_ITO.white, width: 1, dash: "long" as const }, { name: "", colour: OKABE_ITO.white, width: 1, dash: "long" as const }],
    height: "7.5rem",
  });
  let last: Trajectory | null = null;
  const bend = async (z: [number, number, number], label: string): Promise<Trajectory> => {
    status.classList.remove("is-error");
    status.textContent = t("fish.bending", { z: z.join(", ") });
    const tr = await ctx.client.call("simulate", { source: { kind: "drive", drive: { kind: "constant", z } }, steps: 120 });
    last = tr;
    view.setTrajectory(tr);
    view.player.play();
    const J = tr.bodies - 1;
    const time = Array.from({ length: tr.frames }, (_, k) => k * tr.dt);
    let worst = 0;
    for (let j = 0; j < J; j++) {
      const ys = time.map((_, k) => ((tr.jointAngle[k * J + j] ?? NaN) * 180) / Math.PI);
      for (const y of ys) worst = Math.max(worst, Math.abs(y));
      plot.setData(j, time, ys);
    }
    const tEnd = time[time.length - 1] ?? NaN;
    plot.setData(J, [0, tEnd], [limit.default, limit.default]);
    plot.setData(J + 1, [0, tEnd], [-limit.default, -limit.default]);
    status.textContent = t("fish.bent", { label, worst: worst.toFixed(1), limit: fmt(limit.default) });
    return tr;
  };
  const wrap = (z: [number, number, number], label: string) => () => { bend(z, label).catch((e: unknown) => ctx.report(e)); };
  bendRow.append(button(t("fish.curl"), wrap([1, 1, 1], t("fish.curlName"))), button(t("fish.sBend"), wrap([1, -1, 1], t("fish.sBendName"))),
    button(t("fish.straighten"), () => { view.setModel(d.model); status.textContent = ""; }));
  view.onFrame((f) => { if (last) plot.setCursor(f * last.dt); });
  return { plot, bend };
}
