// Shows the worker's start-up stages ("loading Python… numpy… engine…") with progress,
// and, in plain words, that a worker died and a new one is starting (or took over). The
// worker says each stage in English (its log); the page says it from the catalogue.
import type { StageEvent, WorkerClient } from "../client";
import type { LoadStage } from "../protocol";
import { lang, t } from "../i18n";
import { problemText } from "../fields/error";

const ORDER: LoadStage[] = ["python", "numpy", "engine", "ready"];

export function showStage(root: HTMLElement, s: StageEvent): void {
  const at = ORDER.indexOf(s.stage);
  root.querySelectorAll<HTMLLIElement>("#stages li").forEach((li) => {
    const i = ORDER.indexOf(li.dataset["stage"] as LoadStage);
    li.classList.toggle("done", i < at || (i === at && s.progress >= 1));
    li.classList.toggle("active", i === at && s.progress < 1);
  });
  const bar = root.querySelector<HTMLProgressElement>("#load-progress");
  // Three stages share the bar; "ready" fills it.
  if (bar) bar.value = s.stage === "ready" ? 1 : Math.min(1, (at + s.progress) / 3);
  const text = root.querySelector<HTMLElement>("#status-text");
  if (text) text.textContent = stageText(s);
  root.dataset["stage"] = s.stage;
}

/** A stage line in the page's language: the worker's known lines from the catalogue (the
 *  "ready" line keeps pysim's version), any other as the worker wrote it. */
export function stageText(s: Pick<StageEvent, "stage" | "progress" | "text">): string {
  if (s.stage === "ready") {
    const version = /pysim ([^;)]+)/.exec(s.text)?.[1];
    if (version === undefined) return s.text;
    return s.text.includes("snapshot") ? t("loading.readySnapshot", { version }) : t("loading.ready", { version });
  }
  const line = STAGE_LINES[s.text];
  return line ? line() : s.text;
}

/** The worker's stage texts (worker/boot.ts), each the catalogue's line. */
const STAGE_LINES: Record<string, (() => string) | undefined> = {
  "loading Python…": () => t("loading.python"),
  "Python ready": () => t("loading.pythonReady"),
  "loading numpy…": () => t("loading.numpy"),
  "numpy ready": () => t("loading.numpyReady"),
  "loading engine…": () => t("loading.engine"),
  "unpacking engine…": () => t("loading.unpacking"),
  "engine ready": () => t("loading.engineReady"),
};

export function showError(el: HTMLElement, e: unknown): void {
  el.hidden = false;
  el.textContent = problemText(e);
}

/** The header's note on worker deaths: what happened, then that a new worker took over. */
export function watchDeaths(el: HTMLElement, client: WorkerClient): void {
  let last: { reason: string; at: string } | null = null;
  client.onDeath((d) => {
    last = { reason: d.reason, at: new Date().toLocaleTimeString(lang()) };
    el.hidden = false;
    el.dataset["state"] = d.restarting ? "restarting" : "gone";
    el.textContent = d.restarting ? t("loading.diedRestarting", last) : t("loading.diedGone", last);
  });
  client.onStage((s) => {
    if (s.stage !== "ready" || !last) return;
    el.dataset["state"] = "recovered";
    el.textContent = t("loading.recovered", last);
  });
}
