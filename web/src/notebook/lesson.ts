// Lesson links (?lock=genes,optimiser,k and/or ?run=…): the controls the link names are
// locked wherever they appear (notebook/controls.ts applyLocks, kept as cells mount), a
// bar above the notebook says so, and its "Reset to the lesson" button puts the link's
// state back after students changed things: the page flags the link set, and the
// evolution cell's configuration (and genome) from the link, or else the configuration
// the evolution cell started with.
import type { Description, EvolutionConfig } from "../protocol";
import { decodeLink } from "../features/share/link";
import { lockableNames, lockGroupText, LOCK_GROUPS, type FieldName, type LockGroup, type UrlState } from "../url/state";
import { t } from "../i18n";
import { problemText } from "../fields/error";
import type { EventHub } from "./cell";
import { keepLocked } from "./controls";
import "./lesson.css";

export interface LessonOptions {
  url: UrlState;
  description: Promise<Description>;
  events: EventHub;
  /** the notebook's root (cells mount under it) */
  notebook: HTMLElement;
  /** where the lesson bar goes (the page's sticky header: Reset stays in reach) */
  header: HTMLElement;
  /** mount a cell by id (the evolution cell must be there to take the configuration);
   *  undefined where the URL hides it */
  mount(id: string): Promise<unknown>;
}

/** A page opened from a lesson link: what is locked, and how to go back to it. */
export interface Lesson {
  readonly locks: ReadonlySet<string>;
  /** the link's state again (resolves when the evolution cell has taken it) */
  reset(): Promise<void>;
}

/** Start the lesson the URL asks for; null when the page was not opened from one. */
export function startLesson(o: LessonOptions): Lesson | null {
  const { url, events } = o;
  if (url.get("lock").length === 0 && !url.get("run")) return null;
  const locks = new Set(url.get("lock"));
  keepLocked(o.notebook, locks);
  // pysim's names arrive with describe: only then can unknown lock names be listed
  o.description.then((d) => url.recheck({ controlNames: lockableNames(d) }), () => {});

  // Without a run= configuration, the lesson's is the one the evolution cell started with.
  let started: EvolutionConfig | null = null;
  const first = events.on("run", (r) => { started ??= structuredClone(r.config); first(); });

  const bar = document.createElement("div");
  bar.className = "lesson-bar";
  const text = document.createElement("span");
  const button = document.createElement("button");
  button.type = "button";
  button.name = "lesson-reset";
  button.textContent = t("lesson.reset");
  const note = document.createElement("span");
  note.className = "lesson-note";
  note.setAttribute("role", "status");
  bar.append(text, " ", button, " ", note);
  o.header.append(bar);
  const describe = (): void => {
    const names = [...url.get("lock")];
    const shown = names.map((n) => (n in LOCK_GROUPS ? t("lesson.group", { name: n, what: lockGroupText(n as LockGroup) }) : n));
    text.textContent = names.length === 0
      ? t("lesson.shared")
      : t("lesson.locked", { count: names.length, names: shown.join(t("common.listSeparator")) });
  };
  describe();
  url.onProblems(describe); // unknown names dropped once pysim's names are known

  const reset = async (): Promise<void> => {
    // the page flags the link set (large type may have been toggled since)
    const initial = url.initial;
    for (const name of Object.keys(initial) as FieldName[]) {
      if (JSON.stringify(url.get(name)) !== JSON.stringify(initial[name])) url.set(name, initial[name]);
    }
    // a lesson that hides the evolution cell (?hide=evolution) has only its flags to reset
    if ((await o.mount("evolution")) === undefined) return;
    const d = await o.description;
    const linkText = initial.run;
    const run = linkText ? decodeLink(linkText, d) : started ? { config: started, best: null } : null;
    if (!run) return;
    // "Back to the lesson" is said once the evolution cell shows the link's values
    await new Promise<void>((resolve, reject) => {
      events.emit("load", { kind: "link", run, done: (e) => (e === undefined ? resolve() : reject(e)) });
    });
  };
  button.addEventListener("click", () => {
    note.textContent = "";
    reset().then(
      () => { note.textContent = t("lesson.back"); },
      (e: unknown) => { note.textContent = t("lesson.failed", { problem: problemText(e) }); },
    );
  });
  return { locks, reset };
}
