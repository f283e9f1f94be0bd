// The evolution cell's worker control: how many Pyodide workers evaluate each iteration
// (1..8; the default from the device, see pool.ts), "using N workers", each worker's state
// (starting / ready / busy / failed) and why fewer are used than asked for.
import { el } from "../../notebook/dom";
import { MAX_WORKERS, poolText, type EvaluationPool, type PoolStatus } from "./pool";
import { t } from "../../i18n";

export class PoolControl {
  readonly el = el("div", "evo-pool");
  private readonly input = el("input", "");
  private readonly using = el("span", "evo-pool-using");
  private readonly states = el("ol", "evo-pool-states");
  private readonly note = el("span", "evo-pool-note");

  constructor(private readonly pool: EvaluationPool) {
    const label = el("label", "evo-field");
    const text = el("span", "label");
    text.textContent = t("evolution.pool.label");
    label.title = t("evolution.pool.title");
    Object.assign(this.input, { type: "number", name: "workers", min: "1", max: String(MAX_WORKERS), step: "1" });
    this.input.value = String(pool.status.target);
    this.input.addEventListener("change", () => {
      const w = Number(this.input.value);
      if (Number.isInteger(w) && w >= 1 && w <= MAX_WORKERS) { pool.setTarget(w); this.note.textContent = ""; }
      else {
        this.note.textContent = t("evolution.pool.refused", { value: this.input.value, max: MAX_WORKERS });
        this.input.value = String(pool.status.target);
      }
    });
    label.append(text, this.input);
    this.el.append(label, this.using, this.states, this.note);
    pool.onChange((s) => this.show(s));
    this.show(pool.status);
  }

  private show(s: PoolStatus): void {
    this.el.dataset["using"] = String(s.using);
    this.el.dataset["target"] = String(s.target);
    this.using.textContent = poolText.using(s.using);
    this.states.replaceChildren(...s.states.map((st, i) => {
      const li = el("li", "evo-pool-worker");
      li.dataset["state"] = st;
      const state = t(`evolution.pool.states.${st}`);
      li.textContent = i === 0 ? t("evolution.pool.primary", { n: i + 1, state }) : t("evolution.pool.member", { n: i + 1, state });
      return li;
    }));
    if (s.note) this.note.textContent = s.note;
  }
}
