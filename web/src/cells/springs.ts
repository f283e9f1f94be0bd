// Cell 2, Springs as muscles (eqs. 1–3). (First cut: the travelling wave swims.)
import type { Cell } from "../notebook/cell";
import { button } from "../notebook/controls";
import { equation, para } from "../notebook/math";
import { cellScene } from "../notebook/scene";
import type { Trajectory } from "../protocol";

export const springsCell: Cell = {
  id: "springs", title: "Springs as muscles", covers: "eqs. 1–3",
  async mount({ prose, widget, controls, status }, ctx) {
    prose.append(
      para("Each muscle is a spring with a damper. Its force pulls the two bodies it joins:"),
      equation("F = -k\\,x - b\\,\\dot x", "1"),
      para("The brain does not push the joints; it changes the springs' natural lengths, one value $z$ per left–right pair:"),
      equation("l_1 = l_0\\,(1 + \\sigma z), \\qquad l_2 = l_0\\,(1 - \\sigma z)", "2, 3"),
    );
    const { view } = cellScene(widget);
    const out = document.createElement("output");
    out.id = "swim-result";
    const swimButton = button("swim", () => { swim().catch(() => {}); });
    swimButton.id = "swim";
    swimButton.disabled = true;
    controls.append(swimButton, out);

    async function swim(): Promise<Trajectory> {
      swimButton.disabled = true;
      try {
        const t = await ctx.client.request({ type: "simulate", req: { source: { kind: "drive", drive: { kind: "wave" } } } });
        view.setTrajectory(t);
        ctx.events.emit("trajectory", { cell: "springs", trajectory: t });
        view.player.play();
        if (performance.getEntriesByName("first-swim").length === 0) performance.mark("first-swim");
        const last = (t.frames - 1) * t.fish * 2;
        out.value = `head moved ${(t.head[last]! - t.head[0]!).toFixed(2)} m in ${((t.frames - 1) * t.dt).toFixed(1)} s`;
        return t;
      } catch (e) {
        ctx.report(e);
        throw e;
      } finally {
        swimButton.disabled = false;
      }
    }

    const d = await ctx.description;
    view.setModel(d.model);
    swimButton.disabled = false;
    void status;
    return { api: { view, swim } };
  },
};
