// The host page: start the Python worker and show its load stages, read the URL state,
// and build the notebook from the registered cells. Wiring only.
import "./style.css";
import { languageMenu, translateStatic } from "./i18n/menu";
import { elem, fillRich } from "./i18n/rich";
import { t } from "./i18n";
import type { FishApp } from "./app";
import { client } from "./early";
import { GenomeService } from "./genome/service";
import { buildNotebook, showUrlProblems } from "./notebook/layout";
import { createEventHub } from "./notebook/events";
import { idleAfter } from "./notebook/idle";
import { startLesson } from "./notebook/lesson";
import { ParamTable } from "./notebook/params";
import { openScenes } from "./notebook/scene";
import { CELLS, CELL_IDS, type CellApis, type CellId } from "./registry";
import { keepForNextVisit } from "./offline";
import { PlotHub } from "./plot/hub";
import type { SpringsApi } from "./features/springs/cell";
import { showError, showStage, watchDeaths } from "./ui/loading";
import { showStartNotices } from "./ui/notice";
import { announceReleases } from "./ui/update-note";
import { UrlState } from "./url/state";
import { teacherGuide } from "./features/teacher/guide";

import { paletteButton } from "./ui/palette";
import { lessonBuilderButton } from "./features/lesson-builder/button";

const $ = (sel: string): HTMLElement => {
  const el = document.querySelector<HTMLElement>(sel);
  if (!el) throw new Error(`page is missing ${sel}`);
  return el;
};

// The page's static text (web/index.html) in the page's language, before anything else shows.
translateStatic();
fillRich($("#intro"), t("page.intro"), {
  title: elem("i", t("page.paperTitle")), paper: elem("span", t("page.paper"), "source source-paper"),
  choice: elem("span", t("page.choice"), "source source-choice"),
});

const header = $("header");
const errorBox = $("#error");
// The worker started before this chunk loaded (./start.ts): show the stages so far.
for (const s of client.stages) showStage(header, s);
client.onStage((s) => showStage(header, s));
client.onError((e) => showError(errorBox, e));
watchDeaths($("#worker-note"), client);
showStartNotices(); // a page that is not a secure context (plain http on a LAN) says what is off

const url = new UrlState(location.search, { cellIds: CELL_IDS });
showUrlProblems($("#url-problems"), url);

const large = $("#large-toggle");
const showLarge = (): void => large.setAttribute("aria-pressed", String(url.get("large")));
large.addEventListener("click", () => { url.set("large", !url.get("large")); });
url.onChange(showLarge);
showLarge();
paletteButton($("#teacher"), url, large.nextElementSibling); // ?palette=projector, beside large type
languageMenu($("#teacher"), {
  busy: () => running(),
  choose: (tag) => { url.set("lang", tag); location.reload(); },
});

teacherGuide($("#teacher"), $("#notebook")); // "For teachers" and the guide (#teachers)

const description = client.ready.then(() => client.call("describe", {}));
void description.then(() => performance.mark("described"), () => {});
description.catch((e: unknown) => showError(errorBox, e));
lessonBuilderButton($("#teacher"), { cells: CELLS, description }); // "Make a lesson link"
const params = description.then((d) => new ParamTable(d.params));
params.catch(() => {});
const plots = new PlotHub();
const events = createEventHub();
const genomes = new GenomeService(client);

// Resolved once body[data-ready] is set; cells' idle() work waits for it.
let pageIsReady!: () => void;
const pageReady = new Promise<void>((r) => { pageIsReady = r; });
const idle = idleAfter(pageReady);
// Kept for next time (offline use, a faster start), in idle time after ready; a new
// release is announced, never reloaded under a running evolution.
const running = (): boolean => events.last("run")?.state === "running";
const snapshot = idle().then(() => keepForNextVisit(client, {
  busy: running, registered: (r) => { announceReleases(r, header, events); },
}));
void idle().then(openScenes);
plots.holdUntil(idle());

const notebook = buildNotebook($("#notebook"), CELLS, { client, genomes, description, params, url, plots, events, idle });
// A lesson link (?lock=, ?run=): locked controls and "Reset to the lesson".
startLesson({ url, description, events, notebook: $("#notebook"), header, mount: (id) => notebook.mount(id) });

const springs = (): SpringsApi => {
  const s = app.cells.springs;
  if (!s) throw new Error("the springs cell is hidden (?hide=springs) or not mounted yet");
  return s;
};
const app: FishApp = {
  client, genomes, url, plots, description: null, trajectory: null, snapshot, requests: client.sent,
  // Cells mount as they come near the viewport: this is whatever has mounted so far. Each
  // cell's api has the type CellApis names for its id (registry.ts checks the pairs), so
  // the notebook's map of handles is read as that map.
  get cells() { return Object.fromEntries([...notebook.mounted].map(([id, m]) => [id, m.api])) as Partial<CellApis>; },
  async cell<K extends CellId>(id: K): Promise<CellApis[K] | undefined> { return (await notebook.mount(id))?.api as CellApis[K] | undefined; },
  get view() { return springs().view; },
  async swim() {
    const s = await app.cell("springs");
    if (!s) throw new Error("the springs cell is hidden (?hide=springs)");
    return s.swim();
  },
};
window.fishApp = app;
events.on("trajectory", ({ trajectory }) => { app.trajectory = trajectory; });

// Ready: Python answered describe() and the cells near the viewport have mounted (their
// IntersectionObserver callbacks came long before Python, which takes seconds).
description
  .then(async (d) => {
    await notebook.settled();
    app.description = d;
    performance.mark("python-ready");
    document.body.dataset["ready"] = "true";
    pageIsReady();
  })
  .catch((e: unknown) => showError(errorBox, e));
