// The evolution cell's progress line: iteration, phase, best, mean, seconds per
// iteration, ETA, and whether the last checkpoint was saved.
import type { EvolutionSession, SessionState } from "./session";
import { fmt } from "../../notebook/params";
import { must } from "../../must";
import { t } from "../../i18n";
import { stateWord } from "./words";

export class ProgressLine {
  readonly el = document.createElement("div");
  private readonly cells: Partial<Record<string, HTMLElement>> = {};
  private readonly saved = document.createElement("span");

  constructor() {
    this.el.className = "evo-progress";
    this.el.setAttribute("aria-live", "polite");
    for (const key of ["state", "iteration", "phase", "best", "mean", "secs", "eta"] as const) {
      const box = document.createElement("span");
      box.className = "evo-stat";
      box.dataset["stat"] = key;
      const l = document.createElement("small");
      l.textContent = t(`evolution.progress.${key}`);
      const v = document.createElement("strong");
      v.textContent = "–";
      box.append(l, v);
      this.cells[key] = v;
      this.el.append(box);
    }
    this.saved.className = "evo-saved";
    this.el.append(this.saved);
  }

  state(s: SessionState, session: EvolutionSession): void {
    must(this.cells["state"], "the state field").textContent = stateWord(s);
    this.update(session);
  }

  update(session: EvolutionSession): void {
    const h = session.history;
    const n = h.iteration.length;
    const total = session.config?.iterations;
    const set = (k: string, v: string): void => { must(this.cells[k], `the ${k} field`).textContent = v; };
    set("state", stateWord(session.state));
    set("iteration", total ? `${n} / ${total}` : String(n));
    set("phase", h.phase.at(-1) ?? "–");
    set("best", n ? fmt(session.bestSoFar.at(-1) ?? NaN) : "–");
    set("mean", n ? fmt(h.mean.at(-1) ?? NaN) : "–");
    const recent = h.seconds.slice(-5);
    const secs = recent.length ? recent.reduce((a, b) => a + b, 0) / recent.length : NaN;
    set("secs", Number.isFinite(secs) ? secs.toFixed(2) : "–");
    const left = total ? total - n : 0;
    set("eta", Number.isFinite(secs) && left > 0 && session.active ? duration(secs * left) : "–");
  }

  /** After a checkpoint: `off` says why it was not saved (the storage note explains). */
  checkpoint(saved: number, off: string | null, iteration: number): void {
    this.saved.textContent = off ? t("evolution.progress.keptHere", { iteration })
      : saved ? t("evolution.progress.saved") : "";
    this.saved.classList.toggle("is-error", off !== null);
  }
}

export function duration(s: number): string {
  if (s < 90) return t("evolution.duration.s", { n: Math.round(s) });
  if (s < 5400) return t("evolution.duration.min", { n: Math.round(s / 60) });
  return t("evolution.duration.h", { n: (s / 3600).toFixed(1) });
}
