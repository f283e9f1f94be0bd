// Cell 2, Springs as muscles (eqs. 1–3): drive each spring pair by hand or with a
// travelling wave; the worker simulates the drive; the fish bends and swims; spring
// lengths and forces are plotted; k and b are editable. Ranges come from pysim.
import type { Cell } from "../notebook/cell";
import { button, fieldset, numberControl, type NumberControl } from "../notebook/controls";
import { equation, para } from "../notebook/math";
import { fmt } from "../notebook/params";
import { cellScene, topDown } from "../notebook/scene";
import { column, driveSpec, headDistance, times } from "../notebook/sim";
import type { DriveSpec, Trajectory } from "../protocol";
import { OKABE_ITO } from "../plot/palette";

// One colour per spring pair (colour-blind safe); the right spring of a pair is dashed.
const PAIR_COLOURS = [OKABE_ITO.vermillion, OKABE_ITO.skyBlue, OKABE_ITO.yellow];
const springSeries = (names: string[]) => names.map((n, s) => ({ name: n, colour: PAIR_COLOURS[s % 3]!, dash: s < 3 ? "solid" as const : "dash" as const }));

export const springsCell: Cell = {
  id: "springs", title: "Springs as muscles", covers: "eqs. 1–3",
  async mount({ prose, widget, controls, status }, ctx) {
    prose.append(
      para("Real animals bend their joints through muscles. Here a muscle is a spring with a damper, pulling on the two bodies it joins with"),
      equation("F = -k\\,x - b\\,\\dot x", "1"),
      para("where $x$ is how far the spring is stretched past its natural length. The brain never pushes a joint: it sets one value $z \\in (-1, 1)$ per left–right pair, which lengthens one spring and shortens the other,"),
      equation("l_1 = l_0\\,(1 + \\sigma z), \\qquad l_2 = l_0\\,(1 - \\sigma z)", "2, 3"),
      para("Each spring spans three joints, so one pair bends three joints at once. A wave of $z$ running from head to tail makes the fish swim."),
    );
    const { view } = cellScene(widget);
    const plotRow = document.createElement("div");
    plotRow.className = "plot-pair";
    widget.append(plotRow);
    const out = document.createElement("output");
    out.id = "swim-result";

    const d = await ctx.description;
    const params = await ctx.params;
    view.setModel(d.model);
    topDown(view, d.model, 4.5);
    view.follow = true;
    const raw = d.model.raw;
    const pairs = raw.springs.frontBody.map((f, j) => `${f + 1}–${raw.springs.backBody[j]! + 1}`);
    const names = ["left", "right"].flatMap((side) => pairs.map((p, j) => `${side} ${j + 1}`));

    const lengths = ctx.plots.create(plotRow, {
      title: "spring lengths", x: { label: "time", unit: "s", min: 0 }, y: { label: "length", unit: "m" },
      series: springSeries(names), height: "7rem",
    });
    const forces = ctx.plots.create(plotRow, {
      title: "spring forces (> 0 pulls)", x: { label: "time", unit: "s", min: 0 }, y: { label: "force", unit: "N" },
      series: springSeries(names), height: "7rem",
    });

    // ---- controls (every range from pysim)
    const mode = { kind: "wave" as "wave" | "hand" };
    let timer: ReturnType<typeof setTimeout> | null = null;
    const later = (f: () => void): void => { if (timer) clearTimeout(timer); timer = setTimeout(f, 150); };

    const hand = fieldset("by hand: z per spring pair");
    const zSpec = driveSpec(d.drives, "z");
    const zs: NumberControl[] = pairs.map((p, j) => numberControl({ ...zSpec, name: `z${j + 1}` }, {
      symbol: `z${sub(j + 1)}`, label: `pair ${j + 1} (bodies ${p})`, step: 0.05,
      onChange: () => { mode.kind = "hand"; later(() => { run().catch(() => {}); }); },
    }));
    hand.append(...zs.map((c) => c.el));

    const wave = fieldset("travelling wave: z_j = A sin(2π f t − j φ)");
    const wv = (name: string, symbol: string, label: string) => numberControl(driveSpec(d.drives, name), {
      symbol, label, onChange: () => { mode.kind = "wave"; later(() => { run().catch(() => {}); }); },
    });
    const amplitude = wv("amplitude", "A", "amplitude");
    const frequency = wv("frequency", "f", "frequency");
    const phaseLag = wv("phaseLag", "φ", "phase lag per pair");
    const swimButton = button("swim", () => { mode.kind = "wave"; run().catch(() => {}); });
    swimButton.id = "swim";
    const speed = document.createElement("select");
    speed.setAttribute("aria-label", "playback speed");
    for (const [v, t] of [["0.25", "¼×"], ["0.5", "½×"], ["1", "1×"], ["2", "2×"]]) speed.add(new Option(t, v, v === "1", v === "1"));
    speed.addEventListener("change", () => { view.player.speed = Number(speed.value); });
    const row = document.createElement("div");
    row.className = "button-row";
    row.append(swimButton, speed, out);
    wave.append(amplitude.el, frequency.el, phaseLag.el, row);

    const spring = fieldset("the springs (all six)");
    const k = numberControl(params.get("k"), { symbol: "k", label: "stiffness", onChange: () => later(() => { run().catch(() => {}); }) });
    const b = numberControl(params.get("b"), { symbol: "b", label: "viscosity", sliderRange: [0, 50], onChange: () => later(() => { run().catch(() => {}); }) });
    spring.append(k.el, b.el);
    controls.append(wave, hand, spring);

    let last: Trajectory | null = null;
    view.onFrame((f) => {
      if (!last) return;
      lengths.setCursor(f * last.dt);
      forces.setCursor(f * last.dt);
    });

    async function run(): Promise<Trajectory> {
      const drive: DriveSpec = mode.kind === "wave"
        ? { kind: "wave", amplitude: amplitude.value, frequency: frequency.value, phaseLag: phaseLag.value }
        : { kind: "constant", z: [zs[0]!.value, zs[1]!.value, zs[2]!.value] };
      swimButton.disabled = true;
      status.classList.remove("is-error");
      try {
        const t = await ctx.client.call("simulate", { source: { kind: "drive", drive }, params: { k: k.value, b: b.value }, ...(mode.kind === "hand" ? { steps: 90 } : {}) });
        last = t;
        view.setTrajectory(t);
        view.player.speed = Number(speed.value);
        view.player.play();
        ctx.events.emit("trajectory", { cell: "springs", trajectory: t });
        if (performance.getEntriesByName("first-swim").length === 0) performance.mark("first-swim");
        const time = times(t);
        for (let s = 0; s < t.springs; s++) {
          lengths.setData(s, time, column(t.springLength, t, t.springs, s));
          forces.setData(s, time, column(t.springForce, t, t.springs, s));
        }
        const secs = ((t.frames - 1) * t.dt).toFixed(1);
        out.value = `head moved ${headDistance(t).toFixed(2)} m in ${secs} s`;
        status.textContent = mode.kind === "wave"
          ? `travelling wave A = ${fmt(amplitude.value)}, f = ${fmt(frequency.value)} Hz, φ = ${fmt(phaseLag.value)} rad; k = ${fmt(k.value)} N/m, b = ${fmt(b.value)} N·s/m`
          : `held at z = (${zs.map((c) => fmt(c.value)).join(", ")}): the fish bends and stays bent`;
        return t;
      } catch (e) {
        ctx.report(e);
        throw e;
      } finally {
        swimButton.disabled = false;
      }
    }

    const swim = (): Promise<Trajectory> => {
      mode.kind = "wave";
      return run();
    };
    run().catch(() => {}); // show a swim straight away
    return { api: { view, swim, run, lengths, forces, controls: { zs, amplitude, frequency, phaseLag, k, b } } };
  },
};

function sub(n: number): string {
  return String(n).replace(/\d/g, (c) => "₀₁₂₃₄₅₆₇₈₉"[Number(c)]!);
}
