// The host page for now: start the Python worker, show its load stages, build the
// scene from pysim's model, and swim a prescribed travelling wave. The notebook
// (issue 5) grows from here; keep this file to wiring only.
import "./style.css";
import type { FishApp } from "./app";
import { createPythonClient } from "./client";
import type { Trajectory } from "./protocol";
import { FishView } from "./render/view";
import { showError, showStage } from "./ui/loading";

const $ = <T extends HTMLElement>(sel: string): T => {
  const el = document.querySelector<T>(sel);
  if (!el) throw new Error(`page is missing ${sel}`);
  return el;
};

const header = $<HTMLElement>("header");
const errorBox = $<HTMLElement>("#error");
const swimButton = $<HTMLButtonElement>("#swim");
const speed = $<HTMLSelectElement>("#speed");
const result = $<HTMLOutputElement>("#swim-result");

const client = createPythonClient();
const view = new FishView($<HTMLElement>("#scene"));
const app: FishApp = { client, view, description: null, trajectory: null, swim };
window.fishApp = app;

client.onStage((s) => showStage(header, s));
client.onError((e) => showError(errorBox, e));

async function swim(): Promise<Trajectory> {
  swimButton.disabled = true;
  try {
    const t = await client.request({ type: "simulate", req: { source: { kind: "drive", drive: { kind: "wave" } } } });
    app.trajectory = t;
    view.setTrajectory(t);
    view.player.speed = Number(speed.value);
    view.player.play();
    // Performance marks (relative to navigation start) for scripts/bench-browser.mjs.
    if (performance.getEntriesByName("first-swim").length === 0) performance.mark("first-swim");
    const last = (t.frames - 1) * t.fish * 2;
    result.value = `head moved ${(t.head[last]! - t.head[0]!).toFixed(2)} m in ${((t.frames - 1) * t.dt).toFixed(1)} s`;
    return t;
  } catch (e) {
    showError(errorBox, e);
    throw e;
  } finally {
    swimButton.disabled = false;
  }
}

swimButton.addEventListener("click", () => { swim().catch(() => {}); });
speed.addEventListener("change", () => { view.player.speed = Number(speed.value); });

client.ready
  .then(() => client.request({ type: "describe" }))
  .then((d) => {
    app.description = d;
    view.setModel(d.model);
    swimButton.disabled = false;
    performance.mark("python-ready");
    document.body.dataset["ready"] = "true";
  })
  .catch((e: unknown) => showError(errorBox, e));
