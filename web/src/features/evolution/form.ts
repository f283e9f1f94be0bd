// The evolution cell's configuration: optimiser and Table 2's parameters, which gene
// groups evolve (with the genome length from pysim's layout), presets for the paper's
// experiments, population, iterations and seed. Every value is checked by pysim
// (evolve.check): a refused value shows pysim's message (field and allowed range) and
// the previous value stays. Defaults and paper|choice marks come from describe.
import { experimentOf, layoutFor } from "../../genome/layout";
import { FieldError, problemText } from "../../client";
import type { Description, EvolutionConfig, Json } from "../../protocol";
import type { Result } from "../../worker/functions";
import { must } from "../../must";
import { hasKey, t, tKey } from "../../i18n";
import { elem, fillRich } from "../../i18n/rich";
import { groupNames } from "./words";

type Checked = Result<"evolution_check">;
export type Check = (c: EvolutionConfig) => Promise<Checked>;

/** The catalogue's name for pysim's `name` under `section` (evolution.form.params.w, …),
 * or pysim's name itself where the catalogue has none (a parameter pysim added later). */
function named(section: "params" | "groupLabels" | "optimisers", name: string): string {
  const key = `evolution.form.${section}.${name}`;
  return hasKey(key) ? tKey(key) : name;
}

/** Where a value comes from: its badge's text and class (source-paper, source-choice). */
type Source = "paper" | "table2" | "choice";

type Obj = { [k: string]: Json };
const isObj = (v: unknown): v is Obj => typeof v === "object" && v !== null && !Array.isArray(v);

export class ConfigForm {
  readonly el = document.createElement("div");
  private cfg!: EvolutionConfig;
  private checked!: Checked;
  private readonly listeners = new Set<(c: EvolutionConfig) => void>();
  private readonly message = document.createElement("div");
  private locked = false;

  constructor(private readonly d: Description, private readonly check: Check) {
    this.el.className = "evo-form";
    this.message.className = "refused";
    this.message.setAttribute("role", "alert");
    this.message.hidden = true;
  }

  /** Start from pysim's defaults for `groups` (or a given configuration). */
  async init(start?: EvolutionConfig): Promise<void> {
    const c = await this.check(start ?? { optimiser: "hybrid", groups: ["network"], population: 50, iterations: 500, seed: 0 });
    this.accept(c, false);
  }

  get config(): EvolutionConfig { return this.cfg; }

  /** The configuration once every edit made so far is checked by pysim: what Run starts.
   * (A value typed just before Run is checked in the worker first; on a slow machine that
   * check may still be on its way when Run is pressed.) */
  async settled(): Promise<EvolutionConfig> {
    await this.queue;
    return this.cfg;
  }
  get genomeLength(): number { return this.checked.genomeLength; }

  onChange(f: (c: EvolutionConfig) => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  /** Take a configuration from a link or a file (checked by pysim; throws if refused).
   *  It waits behind the edits already on their way to pysim: an edit checked after it
   *  would otherwise put the student's value back over the link's (a lesson's Reset on a
   *  slow machine: the seed stayed 99). */
  set(c: EvolutionConfig): Promise<void> {
    const taken = this.queue.then(async () => { this.accept(await this.check(c), true); });
    this.queue = taken.catch(() => {}); // a refused configuration does not stop later edits
    return taken;
  }

  /** Population and iterations at once (the device-sized presets, ./sizing.ts); checked by pysim. */
  setSize(population: number, iterations: number): Promise<void> {
    return this.propose((cfg) => ({ ...cfg, population, iterations }));
  }

  /** While a run is going on its configuration cannot change. What a lesson link locked
   *  (data-locked, notebook/controls.ts applyLocks) stays locked after the run. */
  lock(on: boolean): void {
    this.locked = on;
    for (const i of this.el.querySelectorAll<HTMLInputElement | HTMLSelectElement | HTMLButtonElement>("input, select, button")) {
      i.disabled = on || i.dataset["fixed"] === "true" || i.dataset["locked"] === "true";
    }
  }

  // ---------------------------------------------------------------- editing

  private queue: Promise<void> = Promise.resolve();

  /** Edits run one after another, each on the configuration the previous one left. */
  private propose(edit: (c: EvolutionConfig) => EvolutionConfig): Promise<void> {
    this.queue = this.queue.then(async () => {
      const next = edit(structuredClone(this.cfg));
      try {
        this.accept(await this.check(next), true);
      } catch (e) {
        this.render(); // the previous value stays
        this.refuse(t("evolution.form.refused", { problem: problemText(e) }), e instanceof FieldError ? e.field : null);
      }
    });
    return this.queue;
  }

  private accept(c: Checked, notify: boolean): void {
    this.checked = c;
    this.cfg = c.config;
    this.render();
    if (notify) for (const f of this.listeners) f(this.cfg);
  }

  /** Show why a value was refused; `field`: pysim's name for it (data-field, for tests). */
  private refuse(text: string, field: string | null): void {
    this.message.textContent = text;
    if (field === null) delete this.message.dataset["field"];
    else this.message.dataset["field"] = field;
    this.message.hidden = false;
  }

  // ---------------------------------------------------------------- drawing

  private render(): void {
    const c = this.cfg;
    const typing = this.typing();
    this.message.hidden = true;
    this.el.replaceChildren(
      this.presets(), this.genes(), this.sizes(), this.optimiser(), this.optimiserParams(), this.engine(), this.fitness(),
      this.message,
    );
    typing();
    this.lock(this.locked);
    this.el.dataset["genomeLength"] = String(this.checked.genomeLength);
    this.el.dataset["optimiser"] = c.optimiser;
  }

  /**
   * The number boxes a student is typing in (text not yet committed by Enter or leaving
   * the box) and the focused box with its caret or selection: render() draws the form anew
   * when pysim's check of an earlier edit comes back, and without this the typing in the
   * old boxes is lost, and text selected to be typed over (Ctrl+A, a double click) loses
   * its selection, so the next keys are added to the old value ("500" became "5003" on a
   * fresh clone). Returns what puts them back into the new boxes.
   */
  private typing(): () => void {
    const boxes = [...this.el.querySelectorAll<HTMLInputElement>("input[data-committed]")];
    const typed = boxes.filter((i) => i.value !== i.dataset["committed"]).map((i) => [i.name, i.value] as const);
    const focused = boxes.find((i) => i === document.activeElement) ?? null;
    const caret = focused && { name: focused.name, start: focused.selectionStart, end: focused.selectionEnd,
      direction: focused.selectionDirection ?? undefined };
    const box = (name: string): HTMLInputElement | null => this.el.querySelector<HTMLInputElement>(`input[data-committed][name="${name}"]`);
    return () => {
      for (const [name, text] of typed) { const i = box(name); if (i) i.value = text; }
      const i = caret && box(caret.name);
      if (!caret || !i) return;
      i.focus();
      if (caret.start !== null && caret.end !== null) i.setSelectionRange(caret.start, caret.end, caret.direction);
    };
  }

  private presets(): HTMLElement {
    const box = fieldset(t("evolution.form.presets"));
    box.classList.add("evo-presets");
    box.dataset["lock"] = "genes optimiser population iterations"; // a preset sets them all
    const current = experimentOf(this.d, this.cfg.groups);
    const ex = layoutFor(this.d, ["network"]).experiments;
    for (const [n, groups] of Object.entries(ex)) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = t("evolution.form.experiment", { n });
      b.title = t("evolution.form.experimentTitle", { groups: groupNames(groups) });
      b.dataset["experiment"] = n;
      b.setAttribute("aria-pressed", String(current === Number(n)));
      b.addEventListener("click", () => {
        // the paper's population and iterations: RunConfig's defaults (Table 2: 50 and 500),
        // read from describe; the optimiser's parameters left out take pysim's defaults
        void this.propose((cfg) => ({
          optimiser: "hybrid", groups, seed: cfg.seed,
          population: this.configDefault("population"), iterations: this.configDefault("iterations"),
        }));
      });
      box.append(b);
    }
    return box;
  }

  /** A run configuration field's default, from pysim's spec (describe().config). */
  private configDefault(name: "population" | "iterations"): number {
    return must(this.d.config.find((f) => f.name === name), `describe().config's ${name}`).default;
  }

  private genes(): HTMLElement {
    const box = fieldset(t("evolution.form.genes"));
    box.dataset["lock"] = "genes"; // lock names: url/state.ts LOCK_GROUPS
    const all = layoutFor(this.d, ["network"]).allGroups;
    for (const g of all) {
      const label = document.createElement("label");
      const cb = document.createElement("input");
      cb.type = "checkbox";
      cb.name = `group-${g}`;
      cb.checked = this.cfg.groups.includes(g);
      if (g === "network") { cb.dataset["fixed"] = "true"; cb.disabled = true; }
      cb.addEventListener("change", () => {
        void this.propose((cfg) => ({
          ...cfg, groups: cb.checked ? [...cfg.groups, g] : cfg.groups.filter((x) => x !== g),
        }));
      });
      label.append(cb, ` ${named("groupLabels", g)} `);
      const n = layoutFor(this.d, [g]).genes.filter((x) => x.group === g).length;
      const small = document.createElement("small");
      small.textContent = t("evolution.form.geneCount", { n });
      label.append(small);
      box.append(label);
    }
    const total = document.createElement("p");
    total.className = "genome-length";
    const ex = experimentOf(this.d, this.cfg.groups);
    // the genome's length in bold, wherever the language puts it ({{n}})
    fillRich(total, ex === null ? t("evolution.form.genomeMix") : t("evolution.form.genome", { experiment: ex }),
      { n: elem("strong", String(this.checked.genomeLength)) });
    box.append(total);
    return box;
  }

  private sizes(): HTMLElement {
    const box = fieldset(t("evolution.form.run"));
    box.classList.add("evo-sizes");
    for (const key of ["population", "iterations", "seed"] as const) {
      const row = this.numberBox(key, t(`evolution.form.sizes.${key}`), this.cfg[key], (cfg, v) => ({ ...cfg, [key]: v }),
        key === "seed" ? "choice" : "table2");
      row.dataset["lock"] = key;
      box.append(row);
    }
    return box;
  }

  private optimiser(): HTMLElement {
    const box = fieldset(t("evolution.form.optimiser"));
    box.dataset["lock"] = "optimiser";
    const sel = document.createElement("select");
    sel.name = "optimiser";
    sel.setAttribute("aria-label", t("evolution.form.optimiserAria")); // axe select-name: the legend does not name a bare <select>
    const defaults = this.defaults();
    for (const name of Object.keys(defaults)) {
      const o = document.createElement("option");
      o.value = name;
      o.textContent = named("optimisers", name);
      sel.append(o);
    }
    sel.value = this.cfg.optimiser;
    sel.addEventListener("change", () => {
      void this.propose((cfg) => ({ ...cfg, optimiser: sel.value, optimiserParams: {} }));
    });
    box.append(sel);
    return box;
  }

  private optimiserParams(): HTMLElement {
    const box = fieldset(t("evolution.form.parameters"));
    box.classList.add("evo-params");
    const sources = this.d.optimisers.sources;
    const walk = (o: Obj, path: string[]): void => {
      for (const [k, v] of Object.entries(o)) {
        if (isObj(v)) {
          const h = document.createElement("div");
          h.className = "evo-param-group";
          h.textContent = k.toUpperCase();
          box.append(h);
          walk(v, [...path, k]);
        } else if (typeof v === "number") {
          const name = [...path, k].join(".");
          const src = sources[k] === "paper" ? "paper" : "choice";
          const row = this.numberBox(name, named("params", k), v, (cfg, x) => withParam(cfg, [...path, k], x), src);
          row.dataset["lock"] = `optimiser ${k}`;
          box.append(row);
        }
      }
    };
    walk((this.cfg.optimiserParams ?? {}), []);
    return box;
  }

  private engine(): HTMLElement {
    const p = document.createElement("p");
    p.className = "evo-engine";
    const o = this.cfg.params ?? {};
    const names = Object.keys(o);
    p.textContent = names.length === 0 ? t("evolution.form.engineDefaults")
      : t("evolution.form.engineChanged", { list: names.map((n) => `${n} = ${String(o[n])}`).join(", ") });
    if (names.length) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = t("evolution.form.useDefaults");
      b.dataset["lock"] = names.join(" ");
      b.addEventListener("click", () => { void this.propose((cfg) => ({ ...cfg, params: {} })); });
      p.append(b);
    }
    return p;
  }

  // ---------------------------------------------------------------- "use my fitness"

  /** The student's fitness(trace) from the Python cell, once they ran it (null: none). */
  private myFitness: { code: string; slowdown: number | null } | null = null;

  /** The Python cell ran a fitness: offer it; a run already set to use it takes the new code. */
  offerFitness(f: { code: string; slowdown: number | null }): void {
    this.myFitness = f;
    if (this.cfg.fitnessCode !== undefined && this.cfg.fitnessCode !== f.code && !this.locked) {
      void this.propose((cfg) => ({ ...cfg, fitnessCode: f.code }));
    } else this.render();
  }

  private fitness(): HTMLElement {
    const box = fieldset(t("evolution.form.fitness"));
    const label = document.createElement("label");
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.name = "use-my-fitness";
    const mine = this.cfg.fitnessCode !== undefined;
    cb.checked = mine;
    if (!mine && !this.myFitness) { cb.dataset["fixed"] = "true"; cb.disabled = true; }
    cb.addEventListener("change", () => {
      const code = this.myFitness?.code;
      void this.propose((cfg) => {
        const { fitnessCode: _old, ...rest } = cfg;
        return cb.checked && code !== undefined ? { ...rest, fitnessCode: code } : rest;
      });
    });
    label.append(cb, t("evolution.form.useMine"));
    const note = document.createElement("small");
    note.className = "evo-fitness-note";
    const slow = this.myFitness?.slowdown;
    note.textContent = mine
      ? (slow ? t("evolution.form.mineNoteSlow", { times: slow.toFixed(1) }) : t("evolution.form.mineNote"))
      : this.myFitness ? "" : t("evolution.form.writeFirst");
    box.append(label, note);
    box.dataset["fitness"] = mine ? "custom" : "paper";
    return box;
  }

  private defaults(): Obj {
    return this.d.optimisers.defaults;
  }

  private numberBox(name: string, label: string, value: number,
    edit: (c: EvolutionConfig, v: number) => EvolutionConfig, source: Source): HTMLElement {
    const row = document.createElement("label");
    row.className = "evo-field";
    row.dataset["field"] = name;
    const input = document.createElement("input");
    input.type = "text";
    input.inputMode = "decimal";
    input.name = name;
    input.value = String(value);
    input.dataset["committed"] = input.value;
    input.size = 7;
    const badge = document.createElement("span");
    badge.className = `source source-${source === "choice" ? "choice" : "paper"}`;
    badge.textContent = t(`evolution.form.source.${source}`);
    const commit = (): void => {
      if (input.value === input.dataset["committed"]) return; // Enter and change: once
      input.dataset["committed"] = input.value;
      const v = Number(input.value.trim());
      if (input.value.trim() === "" || !Number.isFinite(v)) {
        this.render();
        this.refuse(t("evolution.form.notNumber", { name, value: input.value, kept: value }), name);
        return;
      }
      if (v !== value) void this.propose((c) => edit(c, v));
    };
    input.addEventListener("change", commit);
    // Enter commits too: a box drawn anew with the student's text carried over (render)
    // has no change of its own to fire
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") commit(); });
    const text = document.createElement("span");
    text.className = "label";
    text.textContent = label;
    row.append(text, input, badge);
    return row;
  }
}

function withParam(cfg: EvolutionConfig, path: string[], v: number): EvolutionConfig {
  const root: Obj = structuredClone(cfg.optimiserParams ?? {});
  let o = root;
  for (const k of path.slice(0, -1)) o = o[k] as Obj;
  o[must(path.at(-1), "the parameter's path")] = v;
  return { ...cfg, optimiserParams: root };
}

function fieldset(legend: string): HTMLFieldSetElement {
  const f = document.createElement("fieldset");
  const l = document.createElement("legend");
  l.textContent = legend;
  f.append(l);
  return f;
}
