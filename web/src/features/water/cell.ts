// Cell 3, Water (eqs. 4–5): buoyancy and drag; the fish's density (it sinks or floats),
// the drag coefficients and water on/off, each changing what the same travelling wave
// does (distance swum, depth), beside the defaults' swim.
import type { Cell } from "../../notebook/cell";
import type { ParamTable } from "../../notebook/params";
import type { Plot } from "../../plot/plot";
import type { FishView } from "../../render/view";
import { button, fieldset, numberControl, toggleControl, type NumberControl } from "../../notebook/controls";
import { equation, para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene } from "../../notebook/scene";
import { column, headDistance, times } from "../../notebook/sim";
import type { Description, SolverPreset, Trajectory } from "../../protocol";

const NOW = 0x4cc9f0, DEFAULTS = 0xbcbcbc;

/** pysim's solver preset `name` (describe().solvers), e.g. params {substeps: 1,
 * integrator: 1}; throws naming it if pysim has no such preset. */
function solverPreset(solvers: SolverPreset[], name: string): SolverPreset {
  const s = solvers.find((x) => x.name === name);
  if (!s) throw new Error(`describe().solvers: pysim has no solver preset "${name}"`);
  return s;
}

type Toggle = ReturnType<typeof toggleControl>;

/** The cell's inputs (every range from pysim). */
interface WaterControls {
  density: NumberControl;
  rho: NumberControl;
  cAxial: NumberControl;
  cLateral: NumberControl;
  on: Toggle;
  paperSolver: Toggle;
}

/** What the water cell exposes (window.fishApp.cells.water). */
export interface WaterApi {
  view: FishView;
  run(): Promise<Trajectory>;
  distance: Plot;
  depth: Plot;
  controls: WaterControls;
}

export const waterCell: Cell<WaterApi> = {
  id: "water", title: "Water", covers: "eqs. 4–5",
  async mount({ prose: proseEl, widget, controls, status }, ctx) {
    prose(proseEl);
    const { view } = cellScene(widget);
    view.follow = false;
    const plotRow = document.createElement("div");
    plotRow.className = "plot-pair";
    widget.append(plotRow);

    const d = await ctx.description;
    const params = await ctx.params;
    view.setModel(d.model);
    view.camera.position.set(2.5, 0.8, 8.5);
    view.controls.target.set(2.5, -0.6, 0);
    view.controls.update();
    const plot = (title: string, y: { label: string; unit: string }): Plot => ctx.plots.create(plotRow, {
      title, x: { label: "time", unit: "s", min: 0 }, y,
      series: [{ name: "these settings", colour: NOW }, { name: "defaults", colour: DEFAULTS, width: 1.5 }], height: "6.5rem",
    });
    const distance = plot("distance swum (head, along x)", { label: "distance", unit: "m" });
    const depth = plot("depth (+ down)", { label: "depth", unit: "m" });

    let timer: ReturnType<typeof setTimeout> | null = null;
    const later = (): void => { if (timer) clearTimeout(timer); timer = setTimeout(() => { run().catch(() => {}); }, 150); };
    const ui = waterControls(d, params, later);
    controls.append(...ui.fieldsets);
    const c = ui.controls;

    const simulate = (p: Record<string, number>): Promise<Trajectory> =>
      ctx.client.call("simulate", { source: { kind: "drive", drive: { kind: "wave" } }, params: p });
    const show = (i: number, t: Trajectory): void => {
      const time = times(t);
      const x0 = t.head[0] ?? NaN;
      distance.setData(i, time, column(t.head, t, 2, 0).map((x) => x - x0));
      depth.setData(i, time, column(t.depth, t, 1, 0));
    };
    let defaults: Trajectory | null = null;
    let last: Trajectory | null = null;
    view.onFrame((f) => {
      if (!last) return;
      distance.setCursor(f * last.dt);
      depth.setCursor(f * last.dt);
    });

    async function run(): Promise<Trajectory> {
      status.classList.remove("is-error");
      try {
        if (!defaults) {
          defaults = await simulate({});
          show(1, defaults);
        }
        const before = defaults;
        const t = await simulate(settings(c, ui.physx));
        last = t;
        show(0, t);
        view.setTrajectory(t);
        view.player.play();
        status.textContent = swumText(t, before, c);
        return t;
      } catch (e) {
        ctx.report(e);
        throw e;
      }
    }
    run().catch(() => {});
    return { api: { view, run, distance, depth, controls: c } };
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para("The paper's physics engine has no fluid, so the water is two forces on every body. Buoyancy pushes up with the weight of the water the body displaces,"),
    equation("F_B = \\rho\\, V g", "4"),
    para("and drag resists motion through the water, growing with the square of the speed $v$ relative to it, the area $S$ facing the flow and a drag coefficient $C_D$:"),
    equation("F_D = \\tfrac12\\,\\rho\\, v^2 S\\, C_D", "5"),
    para("We split drag into a part along each body and a part side-on, with their own coefficients. Side-on drag is much larger: that difference is what lets a wriggling body push itself forward. With the water off, the springs only shake the fish in place."),
  );
}

/** The fish, the water and the solver fieldsets and the defaults button; `later` re-runs. */
function waterControls(d: Description, params: ParamTable, later: () => void): { controls: WaterControls; fieldsets: HTMLElement[]; physx: SolverPreset } {
  const body = fieldset("the fish");
  const density = numberControl(params.get("fish_density"), { label: "fish density", sliderRange: [800, 1200], step: 5, onChange: later });
  body.append(density.el);
  const water = fieldset("the water");
  const on = toggleControl(params.get("water"), { label: "water (drag) on", onChange: later });
  const rho = numberControl(params.get("rho"), { symbol: "ρ", label: "water density", sliderRange: [800, 1200], step: 5, onChange: later });
  const cAxial = numberControl(params.get("c_axial"), { symbol: "C", label: "drag along the body", onChange: later });
  const cLateral = numberControl(params.get("c_lateral"), { symbol: "C", label: "drag side-on", onChange: later });
  water.append(on.el, rho.el, cAxial.el, cLateral.el);
  // issue 16: the paper's PhysX-like step, pysim's "physx-like" preset (its parameters
  // and their ranges come from pysim; docs/results-why.md has what it does to evolution)
  const physx = solverPreset(d.solvers, "physx-like");
  const solver = fieldset("the solver");
  const paperSolver = toggleControl(
    { ...params.get("integrator"), name: "solver", default: 0, source: physx.source },
    { label: "the paper's solver (one step per frame)", onChange: later },
  );
  const solverNote = document.createElement("p");
  solverNote.className = "small";
  solverNote.textContent = "One semi-implicit Euler step per 1/60 s frame instead of four finer leapfrog sub-steps: "
    + "the springs are integrated more coarsely, so the same wave swims a little less far here, and above about "
    + "k = 8 000 N/m the fast tail outruns the step and the fish can blow up, which stops evolution from stiffening the springs.";
  solver.append(paperSolver.el, solverNote);
  const reset = button("defaults", () => {
    for (const c of [density, rho, cAxial, cLateral]) c.set(c.spec.default);
    on.set(params.get("water").default !== 0);
    paperSolver.set(false);
    later();
  });
  return { controls: { density, rho, cAxial, cLateral, on, paperSolver }, fieldsets: [body, water, solver, reset], physx };
}

/** The engine parameters the controls set (pysim names). */
function settings(c: WaterControls, physx: SolverPreset): Record<string, number> {
  return {
    fish_density: c.density.value, rho: c.rho.value, c_axial: c.cAxial.value, c_lateral: c.cLateral.value, water: c.on.value ? 1 : 0,
    ...(c.paperSolver.value ? physx.params : {}),
  };
}

/** What the swim did, beside the defaults' swim. */
function swumText(t: Trajectory, defaults: Trajectory, c: WaterControls): string {
  const dz = (t.depth[t.frames - 1] ?? NaN) - (t.depth[0] ?? NaN);
  const secs = ((t.frames - 1) * t.dt).toFixed(1);
  const vertical = Math.abs(dz) < 0.01 ? "stays at its depth" : dz > 0 ? `sinks ${fmt(dz)} m` : `floats up ${fmt(-dz)} m`;
  return `In ${secs} s the head swims ${headDistance(t).toFixed(2)} m (defaults: ${headDistance(defaults).toFixed(2)} m) and the fish ${vertical}${c.on.value ? "" : " (water off: no drag)"}${c.paperSolver.value ? " (the paper's solver)" : ""}.`;
}
