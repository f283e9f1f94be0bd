// The evolution cell's worker control: how many Pyodide workers evaluate each iteration
// (1..8; the default from the device, see pool.ts), "using N workers", each worker's state
// (starting / ready / busy / failed) and why fewer are used than asked for.
import { el } from "../../notebook/dom";
import { MAX_WORKERS, poolText, type EvaluationPool, type PoolStatus } from "./pool";

export class PoolControl {
  readonly el = el("div", "evo-pool");
  private readonly input = el("input", "");
  private readonly using = el("span", "evo-pool-using");
  private readonly states = el("ol", "evo-pool-states");
  private readonly note = el("span", "evo-pool-note");

  constructor(private readonly pool: EvaluationPool) {
    const label = el("label", "evo-field");
    const text = el("span", "label");
    text.textContent = "workers";
    label.title = "Pyodide workers that evaluate each iteration, each with its own Python (memory and start-up paid per worker); the results do not depend on it";
    Object.assign(this.input, { type: "number", name: "workers", min: "1", max: String(MAX_WORKERS), step: "1" });
    this.input.value = String(pool.status.target);
    this.input.addEventListener("change", () => {
      const w = Number(this.input.value);
      if (Number.isInteger(w) && w >= 1 && w <= MAX_WORKERS) { pool.setTarget(w); this.note.textContent = ""; }
      else {
        this.note.textContent = `workers = ${this.input.value}: allowed an integer in [1, ${MAX_WORKERS}]`;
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
      li.textContent = `${i + 1}${i === 0 ? " (notebook)" : ""}: ${st}`;
      return li;
    }));
    if (s.note) this.note.textContent = s.note;
  }
}
