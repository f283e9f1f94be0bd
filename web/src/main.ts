// The host page: start the Python worker and show its load stages, read the URL state,
// and build the notebook from the registered cells. Wiring only.
import "./style.css";
import type { FishApp } from "./app";
import { createPythonClient } from "./client";
import { buildNotebook, showUrlProblems } from "./notebook/layout";
import { createEventHub } from "./notebook/events";
import { ParamTable } from "./notebook/params";
import { CELLS, CELL_IDS } from "./notebook/registry";
import { PlotHub } from "./plot/hub";
import type { Trajectory } from "./protocol";
import type { FishView } from "./render/view";
import { showError, showStage, watchDeaths } from "./ui/loading";
import { UrlState } from "./url/state";

const $ = <T extends HTMLElement>(sel: string): T => {
  const el = document.querySelector<T>(sel);
  if (!el) throw new Error(`page is missing ${sel}`);
  return el;
};

const header = $<HTMLElement>("header");
const errorBox = $<HTMLElement>("#error");
const client = createPythonClient();
client.onStage((s) => showStage(header, s));
client.onError((e) => showError(errorBox, e));
watchDeaths($<HTMLElement>("#worker-note"), client);

const url = new UrlState(location.search, { cellIds: CELL_IDS });
showUrlProblems($<HTMLElement>("#url-problems"), url);

const large = $<HTMLButtonElement>("#large-toggle");
const showLarge = (): void => large.setAttribute("aria-pressed", String(url.get("large")));
large.addEventListener("click", () => { url.set("large", !url.get("large")); });
url.onChange(showLarge);
showLarge();

const description = client.ready.then(() => client.request({ type: "describe" }));
description.catch((e: unknown) => showError(errorBox, e));
const params = description.then((d) => new ParamTable(d.params));
params.catch(() => {});
const plots = new PlotHub();
const events = createEventHub();

const notebook = buildNotebook($<HTMLElement>("#notebook"), CELLS, { client, description, params, url, plots, events });

interface SwimApi { view: FishView; swim(): Promise<Trajectory> }
const springs = (): SwimApi => {
  const s = app.cells["springs"] as SwimApi | undefined;
  if (!s) throw new Error("the springs cell is hidden (?hide=springs) or not mounted yet");
  return s;
};
const app: FishApp = {
  client, url, plots, description: null, trajectory: null, cells: {},
  get view() { return springs().view; },
  async swim() { return springs().swim(); },
};
window.fishApp = app;
events.on("trajectory", ({ trajectory }) => { app.trajectory = trajectory; });

Promise.all([description, notebook.settled])
  .then(([d]) => {
    app.description = d;
    for (const [id, m] of notebook.mounted) app.cells[id] = m.api;
    performance.mark("python-ready");
    document.body.dataset["ready"] = "true";
  })
  .catch((e: unknown) => showError(errorBox, e));
