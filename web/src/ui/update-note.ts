// "A new version is ready": a new release's service worker (worker/sw.ts) waits instead of
// taking over an open page; this note says so in the header, with a Reload button that
// lets it take over and then reloads this tab. Never under a running evolution: while one
// runs, the button is off and says why (docs/choices.md, "Releases announce themselves").
import type { EventHub } from "../notebook/events";
import { t } from "../i18n";

/** How often a tab left open asks the host for a new release (and on coming back to it). */
const CHECK_EVERY_MS = 60 * 60_000;

/**
 * Watch `registration` for a new release and announce it in `header`. `events` tells
 * whether an evolution is running (its "run" event), when Reload must wait.
 */
export function announceReleases(registration: ServiceWorkerRegistration, header: HTMLElement, events: EventHub): void {
  const sw = navigator.serviceWorker;
  let asked = false; // this tab pressed Reload: the controller change that follows is ours
  let controlled = sw.controller !== null; // the first install's claim announces nothing
  const note = buildNote(header, events, () => {
    asked = true;
    if (registration.waiting) registration.waiting.postMessage({ type: "SKIP_WAITING" });
    else location.reload(); // another tab let the new release in already
  });
  const checkWaiting = (): void => { if (registration.waiting && sw.controller) note.show(); };
  checkWaiting();
  registration.addEventListener("updatefound", () => {
    const installing = registration.installing;
    installing?.addEventListener("statechange", () => { if (installing.state === "installed") checkWaiting(); });
  });
  sw.addEventListener("controllerchange", () => {
    if (asked) location.reload();
    else if (controlled) note.show(); // the new release took over from another tab: this one runs the old
    controlled = true;
  });
  const check = (): void => { registration.update().catch(() => { /* offline: next time */ }); };
  document.addEventListener("visibilitychange", () => { if (document.visibilityState === "visible") check(); });
  setInterval(check, CHECK_EVERY_MS);
}

/** The note (hidden until shown) and its button, off while an evolution runs. */
function buildNote(header: HTMLElement, events: EventHub, reload: () => void): { show(): void } {
  const box = document.createElement("div");
  box.id = "update-note";
  box.setAttribute("role", "status");
  box.hidden = true;
  const text = document.createElement("span");
  text.textContent = `${t("notices.update.ready")} `;
  const button = document.createElement("button");
  button.type = "button";
  button.name = "update-reload";
  button.textContent = t("notices.update.reload");
  button.title = t("notices.update.reloadTitle");
  const why = document.createElement("span");
  why.className = "update-busy";
  box.append(text, button, " ", why);
  header.append(box);
  const running = (): boolean => events.last("run")?.state === "running";
  const refresh = (): void => {
    const busy = running();
    if (!button.dataset["pressed"]) button.disabled = busy;
    why.textContent = busy ? t("notices.update.busy") : "";
  };
  events.on("run", refresh);
  button.addEventListener("click", () => {
    if (running()) return;
    button.dataset["pressed"] = "true";
    button.disabled = true;
    button.textContent = t("notices.update.reloading");
    reload();
  });
  return { show() { refresh(); box.hidden = false; } };
}
