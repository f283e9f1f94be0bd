// Cell 4, Brain (eqs. 6–7): the 10-8-3 network (16-8-6 for a genome with the body plan,
// experiment 4: its shape from the genome's layout) drawn with its weights, its activations
// live while a genome is replayed, and θ1, θ2 drawn on the fish as it sees the goal.
// The genome is random at first (a note says so), or a quick evolution's best, or
// whatever another cell publishes (events "genome": evolution's best, the gallery).
import { layoutFor } from "../../genome/layout";
import type { Cell, CellContext, CellParts, SharedGenome } from "../../notebook/cell";
import { button, fieldset, valueBadge } from "../../notebook/controls";
import { equation, para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene, topDown } from "../../notebook/scene";
import type { Description, ParamSpec, Trajectory } from "../../protocol";
import type { FishView } from "../../render/view";
import { NetworkDiagram } from "./diagram";
import { VisionLines } from "./vision";
import { randomGenome, weightsOf } from "./weights";
import { t } from "../../i18n";
import { fillRich } from "../../i18n/rich";
import { must } from "../../must";

const QUICK = { population: 12, iterations: 6 };

/** What the brain cell exposes (window.fishApp.cells.brain). */
export interface BrainApi {
  view: FishView;
  /** replay the current genome towards the chosen goal (the genome service simulates it) */
  replay(): Promise<Trajectory>;
  diagram: NetworkDiagram;
  current(): SharedGenome;
  last(): Trajectory | null;
}

export const brainCell: Cell<BrainApi> = {
  id: "brain", title: t("brain.title"), covers: t("brain.covers"),
  async mount(parts, ctx) {
    prose(parts.prose);
    const { netBox, key, view, readout } = layout(parts.widget);
    const d = await ctx.description;
    const params = await ctx.params;
    view.setModel(d.model);
    topDown(view, d.model, 7);
    view.follow = true;
    // the diagram of the shown genome's network: rebuilt when its shape changes (a body plan's)
    let net = d.network;
    let diagram = new NetworkDiagram(netBox, net.inputs, net.hidden, net.outputs);
    netBox.append(key);
    const genes = layoutFor(d, ["network"]).genes;
    const shapeFor = (groups: readonly string[]): { genes: typeof genes; net: typeof net } => {
      const lay = layoutFor(d, groups);
      const names = must(d.networks[String(lay.nPairs)], `describe().networks["${String(lay.nPairs)}"]`);
      return { genes: lay.genes, net: names };
    };
    const eye = params.get("eye_angle_deg");
    const vision = new VisionLines(view.scene);

    let seed = 1;
    const ui = brainControls(d, eye, genes.length, {
      random: () => { seed++; useRandom(); replay().catch(() => {}); },
      evolve: () => {
        ui.evolveButton.disabled = true;
        quickEvolve(seed, parts, ctx).then(async (best) => { useGenome(best); await replay(); })
          .catch((e: unknown) => ctx.report(e)).finally(() => { ui.evolveButton.disabled = false; });
      },
      replay: () => { replay().catch(() => {}); },
    });
    parts.controls.append(ui.el);

    let current!: SharedGenome;
    let last: Trajectory | null = null;
    const useGenome = (g: SharedGenome): void => {
      current = g;
      const shape = shapeFor(g.groups);
      if (shape.net.inputs.length !== net.inputs.length || shape.net.outputs.length !== net.outputs.length) {
        net = shape.net;
        diagram.svg.remove();
        diagram = new NetworkDiagram(netBox, net.inputs, net.hidden, net.outputs);
        netBox.append(key);
      }
      diagram.setWeights(weightsOf(shape.genes, g.genome, net.inputs.length, net.hidden, net.outputs.length));
      ui.source.textContent = g.fitness !== null ? t("brain.showingFitness", { label: g.label, fitness: fmt(g.fitness) }) : t("brain.showing", { label: g.label });
    };
    const useRandom = (): void => useGenome({
      genome: randomGenome(genes, seed), groups: ["network"], fitness: null,
      label: t("brain.randomLabel", { seed }),
    });
    view.onFrame((f) => { if (last) showActivations(last, f, diagram, vision, readout, eye.default); });

    async function replay(): Promise<Trajectory> {
      parts.status.classList.remove("is-error");
      ui.replayButton.disabled = true;
      try {
        // under the genome's own engine parameters (a link's changed k, water or solver)
        const goal = Number(ui.goal.value);
        const tr = await ctx.genomes.trajectory(current, [goal]);
        last = tr;
        view.setTrajectory(tr);
        view.player.play();
        const f = tr.fitness[0] ?? NaN;
        parts.status.textContent = t("brain.fitness", { goal: goal + 1, value: Number.isNaN(f) ? t("brain.diverged") : fmt(f), count: tr.frames - 1 });
        return tr;
      } catch (e) {
        ctx.report(e);
        throw e;
      } finally {
        ui.replayButton.disabled = false;
      }
    }

    ctx.events.on("genome", (g) => { useGenome(g); replay().catch(() => {}); });
    const shared = ctx.events.last("genome");
    if (shared) useGenome(shared); else useRandom();
    replay().catch(() => {});
    return { api: { view, replay, get diagram() { return diagram; }, current: () => current, last: () => last } };
  },
};

function prose(el: HTMLElement): void {
  el.append(
    para(t("brain.prose.network")),
    equation("z_j = \\varsigma\\Big(\\sum_i w_{ij}\\, y_i - \\theta_j\\Big)", "6"),
    equation("\\varsigma(x) = \\frac{1 - e^{-a x}}{1 + e^{-a x}} = \\tanh\\frac{a x}{2}", "7"),
    para(t("brain.prose.inputs")),
  );
}

/** The widget: the network's box (with its colour key) beside the fish's scene and its readout. */
function layout(widget: HTMLElement): { netBox: HTMLElement; key: HTMLElement; view: FishView; readout: HTMLElement } {
  const row = document.createElement("div");
  row.className = "brain-row";
  widget.append(row);
  const netBox = document.createElement("div");
  netBox.className = "network-box";
  row.append(netBox);
  const { view, el: sceneEl } = cellScene(row, "scene scene-brain");
  const readout = document.createElement("div");
  readout.className = "scene-note";
  sceneEl.append(readout);
  const key = document.createElement("p");
  key.className = "network-key";
  const swatch = (colour: string) => (): HTMLElement => {
    const sw = document.createElement("span");
    sw.style.color = colour;
    sw.textContent = "■";
    return sw;
  };
  fillRich(key, t("brain.key", { pos: "{{pos}}", neg: "{{neg}}" }), { pos: swatch("rgb(255,140,66)"), neg: swatch("rgb(76,201,240)") });
  netBox.append(key);
  return { netBox, key, view, readout };
}

interface BrainControls {
  el: HTMLElement;
  source: HTMLElement;
  goal: HTMLSelectElement;
  evolveButton: HTMLButtonElement;
  replayButton: HTMLButtonElement;
}

/** "the genome": where it came from, a new random one, a quick evolution, the goal, replay. */
function brainControls(d: Description, eye: ParamSpec, genes: number,
  on: { random: () => void; evolve: () => void; replay: () => void }): BrainControls {
  const source = document.createElement("p");
  source.className = "genome-source";
  const goal = document.createElement("select");
  goal.setAttribute("aria-label", t("brain.goal"));
  d.model.goals.forEach(([x, y], i) => goal.add(new Option(t("brain.goalOption", { n: i + 1, x: fmt(x), y: fmt(y) }), String(i))));
  const pick = fieldset(t("brain.genome"));
  const buttons = document.createElement("div");
  buttons.className = "button-row";
  const randomButton = button(t("brain.random"), on.random);
  const evolveButton = button(t("brain.evolve", { count: QUICK.iterations, population: QUICK.population }), on.evolve);
  const replayButton = button(t("brain.replay"), on.replay);
  buttons.append(randomButton, evolveButton);
  const goalRow = document.createElement("div");
  goalRow.className = "button-row";
  goalRow.append(goal, replayButton);
  const eyeNote = document.createElement("p");
  eyeNote.className = "small";
  fillRich(eyeNote, t("brain.eyeNote", { deg: fmt(eye.default), count: genes, eye: "{{eye}}", paper: "{{paper}}" }),
    { eye: () => valueBadge(eye.source), paper: () => valueBadge("paper") });
  pick.append(source, buttons, goalRow, eyeNote);
  goal.addEventListener("change", on.replay);
  return { el: pick, source, goal, evolveButton, replayButton };
}

/** Frame f: the network's activations, θ1 and θ2 drawn on the fish and read out. */
function showActivations(tr: Trajectory, f: number, diagram: NetworkDiagram, vision: VisionLines,
  readout: HTMLElement, eyeDeg: number): void {
  const [inputs, hidden, outputs] = [tr.inputs, diagram.hidden, tr.pairs]; // the trajectory's network (16-8-6: body plan)
  const { theta1, theta2 } = vision.show(tr, f, (eyeDeg * Math.PI) / 180);
  const o = tr.obs.subarray(f * tr.fish * inputs, f * tr.fish * inputs + inputs);
  const h = tr.hidden.length ? tr.hidden.subarray(f * tr.fish * hidden, f * tr.fish * hidden + hidden) : [];
  const z = tr.output.length ? tr.output.subarray(f * tr.fish * outputs, f * tr.fish * outputs + outputs) : [];
  diagram.setActivations([o, h, z]);
  const deg = (r: number): string => `${((r * 180) / Math.PI).toFixed(0)}°`;
  readout.innerHTML = `<span style="color:#4dd">θ₁ = ${deg(theta1)}</span> &nbsp; <span style="color:#f6c">θ₂ = ${deg(theta2)}</span> &nbsp; t = ${(f * tr.dt).toFixed(2)} s`;
}

/** A quick evolution (QUICK) of the network alone; its best, labelled. */
async function quickEvolve(seed: number, { status }: CellParts, ctx: CellContext): Promise<SharedGenome> {
  const { runId } = await ctx.client.call(
    "evolution_start",
    { optimiser: "hybrid", groups: ["network"], population: QUICK.population, iterations: QUICK.iterations, seed },
    { run: false },
  );
  for (let i = 0; i < QUICK.iterations; i++) {
    const r = await ctx.client.call("evolution_step", { runId });
    status.textContent = t("brain.evolving", { iteration: r.iteration, total: QUICK.iterations, best: fmt(r.best) });
  }
  const best = await ctx.client.call("evolution_best", { runId });
  await ctx.client.call("evolution_stop", { runId });
  return { ...best, label: t("brain.quickLabel", { count: QUICK.iterations, population: QUICK.population, seed }) };
}
