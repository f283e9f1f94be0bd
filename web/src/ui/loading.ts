// Shows the worker's start-up stages ("loading Python… numpy… engine…") with progress,
// and, in plain words, that a worker died and a new one is starting (or took over).
import type { StageEvent, WorkerClient } from "../client";
import type { LoadStage } from "../protocol";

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
  if (text) text.textContent = s.text;
  root.dataset["stage"] = s.stage;
}

export function showError(el: HTMLElement, e: unknown): void {
  el.hidden = false;
  el.textContent = e instanceof Error ? e.message : String(e);
}

/** The header's note on worker deaths: what happened, then that a new worker took over. */
export function watchDeaths(el: HTMLElement, client: WorkerClient): void {
  let last: { reason: string; at: string } | null = null;
  client.onDeath((d) => {
    last = { reason: d.reason, at: new Date().toLocaleTimeString() };
    el.hidden = false;
    el.dataset["state"] = d.restarting ? "restarting" : "gone";
    el.textContent = d.restarting
      ? `The Python worker stopped at ${last.at}: ${last.reason}. A new one is starting; the cells wait for it.`
      : `The Python worker stopped at ${last.at}: ${last.reason}. It could not be started again: reload the page.`;
  });
  client.onStage((s) => {
    if (s.stage !== "ready" || !last) return;
    el.dataset["state"] = "recovered";
    el.textContent = `The Python worker stopped at ${last.at}: ${last.reason}. A new one took over.`;
  });
}
