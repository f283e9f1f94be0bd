// Cell 2, Springs as muscles (eqs. 1–3): drive each spring pair by hand or with a
// travelling wave; the worker simulates the drive; the fish bends and swims; spring
// lengths and forces are plotted; k and b are editable. Ranges come from pysim.
import type { Cell, CellContext, CellParts } from "../../notebook/cell";
import type { ParamTable } from "../../notebook/params";
import type { Plot } from "../../plot/plot";
import type { FishView } from "../../render/view";
import { button, fieldset, numberControl, type NumberControl } from "../../notebook/controls";
import { equation, para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene, topDown } from "../../notebook/scene";
import { column, driveSpec, headDistance, times } from "../../notebook/sim";
import type { Description, DriveSpec, Trajectory } from "../../protocol";
import { OKABE_ITO } from "../../plot/palette";
import { cycle, must } from "../../must";
import { t } from "../../i18n";

// One colour per spring pair (colour-blind safe); the right spring of a pair is dashed.
const PAIR_COLOURS = [OKABE_ITO.vermillion, OKABE_ITO.skyBlue, OKABE_ITO.yellow] as const;
const springSeries = (names: string[]) => names.map((n, s) => ({ name: n, colour: cycle(PAIR_COLOURS, s), dash: s < 3 ? "solid" as const : "dash" as const }));

/** The cell's inputs (every range from pysim). */
interface SpringControls {
  zs: NumberControl[];
  amplitude: NumberControl;
  frequency: NumberControl;
  phaseLag: NumberControl;
  k: NumberControl;
  b: NumberControl;
}

/** What the springs cell exposes (window.fishApp.cells.springs; fishApp.swim plays here). */
export interface SpringsApi {
  view: FishView;
  /** swim the travelling wave */
  swim(): Promise<Trajectory>;
  /** simulate what the controls say (wave or by hand) */
  run(): Promise<Trajectory>;
  lengths: Plot;
  forces: Plot;
  controls: SpringControls;
}

export const springsCell: Cell<SpringsApi> = {
  id: "springs", title: t("springs.title"), covers: t("springs.covers"),
  async mount(parts, ctx) {
    prose(parts.prose);
    const { view } = cellScene(parts.widget);
    const plotRow = document.createElement("div");
    plotRow.className = "plot-pair";
    parts.widget.append(plotRow);
    const out = document.createElement("output");
    out.id = "swim-result";

    const d = await ctx.description;
    const params = await ctx.params;
    view.setModel(d.model);
    topDown(view, d.model, 4.5);
    view.follow = true;
    const raw = d.model.raw;
    const pairs = raw.springs.frontBody.map((f, j) => `${f + 1}–${must(raw.springs.backBody[j], `the back body of spring ${j + 1}`) + 1}`);
    const names = [t("springs.plot.left"), t("springs.plot.right")].flatMap((side) => pairs.map((_p, j) => t("springs.plot.series", { side, n: j + 1 })));
    const plot = (title: string, y: { label: string; unit: string }): Plot => ctx.plots.create(plotRow, {
      title, x: { label: t("springs.plot.time"), unit: "s", min: 0 }, y, series: springSeries(names), height: "7rem",
    });
    const lengths = plot(t("springs.plot.lengths"), { label: t("springs.plot.length"), unit: "m" });
    const forces = plot(t("springs.plot.forces"), { label: t("springs.plot.force"), unit: "N" });
    const mode = { kind: "wave" as "wave" | "hand" };
    let timer: ReturnType<typeof setTimeout> | null = null;
    const later = (): void => { if (timer) clearTimeout(timer); timer = setTimeout(() => { run().catch(() => {}); }, 150); };
    const ui = springControls(d, params, pairs, mode, later, () => { run().catch(() => {}); });
    ui.speed.addEventListener("change", () => { view.player.speed = Number(ui.speed.value); });
    ui.row.append(out);
    parts.controls.append(...ui.fieldsets);
    let last: Trajectory | null = null;
    view.onFrame((f) => {
      if (!last) return;
      lengths.setCursor(f * last.dt);
      forces.setCursor(f * last.dt);
    });
    const show = (tr: Trajectory): void => {
      last = tr;
      view.setTrajectory(tr);
      view.player.speed = Number(ui.speed.value);
      view.player.play();
      showSwim(tr, lengths, forces, out);
    };
    const run = (): Promise<Trajectory> => simulate(ui, mode.kind, parts, ctx, show);
    const swim = (): Promise<Trajectory> => {
      mode.kind = "wave";
      return run();
    };
    run().catch(() => {}); // show a swim straight away
    return { api: { view, swim, run, lengths, forces, controls: ui.controls } };
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para(t("springs.prose.muscle")),
    equation("F = -k\\,x - b\\,\\dot x", "1"),
    para(t("springs.prose.pair")),
    equation("l_1 = l_0\\,(1 + \\sigma z), \\qquad l_2 = l_0\\,(1 - \\sigma z)", "2, 3"),
    para(t("springs.prose.wave")),
  );
}

/** The three fieldsets (wave, by hand, the springs); `changed` re-runs soon, `swim` at once. */
function springControls(d: Description, params: ParamTable, pairs: string[], mode: { kind: "wave" | "hand" },
  changed: () => void, swim: () => void): { controls: SpringControls; fieldsets: HTMLElement[]; swimButton: HTMLButtonElement; speed: HTMLSelectElement; row: HTMLElement } {
  const hand = fieldset(t("springs.hand"));
  const zSpec = driveSpec(d.drives, "z");
  const zs: NumberControl[] = pairs.map((p, j) => numberControl({ ...zSpec, name: `z${j + 1}` }, {
    symbol: `z${sub(j + 1)}`, label: t("springs.pair", { n: j + 1, bodies: p }), step: 0.05,
    onChange: () => { mode.kind = "hand"; changed(); },
  }));
  hand.append(...zs.map((c) => c.el));

  const wave = fieldset(t("springs.wave", { formula: "z_j = A sin(2π f t − j φ)" }));
  const wv = (name: string, symbol: string, label: string): NumberControl => numberControl(driveSpec(d.drives, name), {
    symbol, label, onChange: () => { mode.kind = "wave"; changed(); },
  });
  const amplitude = wv("amplitude", "A", t("springs.amplitude"));
  const frequency = wv("frequency", "f", t("springs.frequency"));
  const phaseLag = wv("phaseLag", "φ", t("springs.phaseLag"));
  const swimButton = button(t("springs.swim"), () => { mode.kind = "wave"; swim(); });
  swimButton.id = "swim";
  const speed = document.createElement("select");
  speed.setAttribute("aria-label", t("springs.speed"));
  for (const [v, text] of [["0.25", "¼×"], ["0.5", "½×"], ["1", "1×"], ["2", "2×"]] as const) speed.add(new Option(text, v, v === "1", v === "1"));
  const row = document.createElement("div");
  row.className = "button-row";
  row.append(swimButton, speed);
  wave.append(amplitude.el, frequency.el, phaseLag.el, row);

  const spring = fieldset(t("springs.springs"));
  const k = numberControl(params.get("k"), { symbol: "k", label: t("springs.stiffness"), onChange: changed });
  const b = numberControl(params.get("b"), { symbol: "b", label: t("springs.viscosity"), sliderRange: [0, 50], onChange: changed });
  spring.append(k.el, b.el);
  return { controls: { zs, amplitude, frequency, phaseLag, k, b }, fieldsets: [wave, hand, spring], swimButton, speed, row };
}

/** Simulate what the controls say (pysim), show it, and say what was swum. */
async function simulate(ui: ReturnType<typeof springControls>, mode: "wave" | "hand", { status }: CellParts, ctx: CellContext,
  show: (tr: Trajectory) => void): Promise<Trajectory> {
  const { zs, amplitude, frequency, phaseLag, k, b } = ui.controls;
  const drive: DriveSpec = mode === "wave"
    ? { kind: "wave", amplitude: amplitude.value, frequency: frequency.value, phaseLag: phaseLag.value }
    : { kind: "constant", z: [must(zs[0], "z₁").value, must(zs[1], "z₂").value, must(zs[2], "z₃").value] };
  ui.swimButton.disabled = true;
  status.classList.remove("is-error");
  try {
    const tr = await ctx.client.call(
      "simulate",
      { source: { kind: "drive", drive }, params: { k: k.value, b: b.value }, ...(mode === "hand" ? { steps: 90 } : {}) },
    );
    show(tr);
    ctx.events.emit("trajectory", { cell: "springs", trajectory: tr });
    if (performance.getEntriesByName("first-swim").length === 0) performance.mark("first-swim");
    status.textContent = mode === "wave"
      ? t("springs.statusWave", { A: fmt(amplitude.value), f: fmt(frequency.value), phi: fmt(phaseLag.value), k: fmt(k.value), b: fmt(b.value) })
      : t("springs.statusHand", { z: zs.map((c) => fmt(c.value)).join(", ") });
    return tr;
  } catch (e) {
    ctx.report(e);
    throw e;
  } finally {
    ui.swimButton.disabled = false;
  }
}

/** The spring plots and the distance line for a trajectory. */
function showSwim(tr: Trajectory, lengths: Plot, forces: Plot, out: HTMLOutputElement): void {
  const time = times(tr);
  for (let s = 0; s < tr.springs; s++) {
    lengths.setData(s, time, column(tr.springLength, tr, tr.springs, s));
    forces.setData(s, time, column(tr.springForce, tr, tr.springs, s));
  }
  const secs = ((tr.frames - 1) * tr.dt).toFixed(1);
  out.value = t("springs.moved", { distance: headDistance(tr).toFixed(2), secs });
}

function sub(n: number): string {
  return String(n).replace(/\d/g, (c) => "₀₁₂₃₄₅₆₇₈₉".charAt(Number(c)));
}
