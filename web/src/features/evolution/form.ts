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

type Checked = Result<"evolution_check">;
export type Check = (c: EvolutionConfig) => Promise<Checked>;

/** Display names of the optimiser parameters (pysim's names are the keys). */
const LABELS: Record<string, string> = {
  w: "inertia φw", c1: "φ1 (to own best)", c2: "φ2 (to swarm best)",
  v_clamp: "velocity clamp (× start range)", v_init: "start velocity (× clamp)",
  elite_frac: "elite fraction", crossover_prob: "crossover rate", mutation_prob: "mutation rate (per gene)",
  blx_alpha: "BLX-α", patience: "stall after (iterations)", min_improvement: "least improvement",
};
const GROUP_LABELS: Record<string, string> = {
  network: "network (weights, thresholds, gains)", springs: "springs k, b", attachments: "attachment points u, v",
};
const OPTIMISER_LABELS: Record<string, string> = { hybrid: "hybrid PSO/GA (paper)", pso: "PSO only", ga: "GA only" };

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

  /** Take a configuration from a link or a file (checked by pysim; throws if refused). */
  async set(c: EvolutionConfig): Promise<void> {
    this.accept(await this.check(c), true);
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
        this.refuse(`Refused: ${problemText(e)}. Kept the previous value.`, e instanceof FieldError ? e.field : null);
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
   * the box) and the focused box: render() draws the form anew when pysim's check of an
   * earlier edit comes back, and without this the typing in the old boxes is lost. Returns
   * what puts them back into the new boxes.
   */
  private typing(): () => void {
    const boxes = [...this.el.querySelectorAll<HTMLInputElement>("input[data-committed]")];
    const typed = boxes.filter((i) => i.value !== i.dataset["committed"]).map((i) => [i.name, i.value] as const);
    const focused = boxes.find((i) => i === document.activeElement)?.name ?? null;
    const box = (name: string): HTMLInputElement | null => this.el.querySelector<HTMLInputElement>(`input[data-committed][name="${name}"]`);
    return () => {
      for (const [name, text] of typed) { const i = box(name); if (i) i.value = text; }
      if (focused !== null) box(focused)?.focus();
    };
  }

  private presets(): HTMLElement {
    const box = fieldset("Presets (SPEC §10)");
    box.classList.add("evo-presets");
    box.dataset["lock"] = "genes optimiser population iterations"; // a preset sets them all
    const current = experimentOf(this.d, this.cfg.groups);
    const ex = layoutFor(this.d, ["network"]).experiments;
    for (const [n, groups] of Object.entries(ex)) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = `Experiment ${n}`;
      b.title = `evolve ${groups.join(" + ")}; the paper's population and iterations (Table 2)`;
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
    const box = fieldset("Genes that evolve");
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
      label.append(cb, ` ${GROUP_LABELS[g] ?? g} `);
      const n = layoutFor(this.d, [g]).genes.filter((x) => x.group === g).length;
      const small = document.createElement("small");
      small.textContent = `${n} genes`;
      label.append(small);
      box.append(label);
    }
    const total = document.createElement("p");
    total.className = "genome-length";
    const ex = experimentOf(this.d, this.cfg.groups);
    total.innerHTML = `genome: <strong>${this.checked.genomeLength}</strong> genes`
      + (ex === null ? " (a mix the paper did not run)" : ` (experiment ${ex})`);
    box.append(total);
    return box;
  }

  private sizes(): HTMLElement {
    const box = fieldset("Run");
    box.classList.add("evo-sizes");
    for (const key of ["population", "iterations", "seed"] as const) {
      const row = this.numberBox(key, key, this.cfg[key], (cfg, v) => ({ ...cfg, [key]: v }),
        key === "seed" ? "our choice" : "paper: Table 2");
      row.dataset["lock"] = key;
      box.append(row);
    }
    return box;
  }

  private optimiser(): HTMLElement {
    const box = fieldset("Optimiser (Table 2, eqs. 8–9)");
    box.dataset["lock"] = "optimiser";
    const sel = document.createElement("select");
    sel.name = "optimiser";
    sel.setAttribute("aria-label", "optimiser"); // axe select-name: the legend does not name a bare <select>
    const defaults = this.defaults();
    for (const name of Object.keys(defaults)) {
      const o = document.createElement("option");
      o.value = name;
      o.textContent = OPTIMISER_LABELS[name] ?? name;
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
    const box = fieldset("Parameters");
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
          const src = sources[k] === "paper" ? "paper" : "our choice";
          const row = this.numberBox(name, LABELS[k] ?? k, v, (cfg, x) => withParam(cfg, [...path, k], x), src);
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
    p.textContent = names.length === 0 ? "Engine parameters: pysim's defaults."
      : `Engine parameters changed: ${names.map((n) => `${n} = ${String(o[n])}`).join(", ")}. `;
    if (names.length) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = "use defaults";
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
    const box = fieldset("Fitness");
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
    label.append(cb, " use my fitness(trace) (the Python cell) in place of SPEC §9's");
    const note = document.createElement("small");
    note.className = "evo-fitness-note";
    const slow = this.myFitness?.slowdown;
    note.textContent = mine
      ? ` A run with it is marked “your fitness”, not the paper's${slow ? `; it takes ${slow.toFixed(1)}× the built-in fitness's time` : ""}.`
      : this.myFitness ? "" : " Write one and press Run in the Python cell first.";
    box.append(label, note);
    box.dataset["fitness"] = mine ? "custom" : "paper";
    return box;
  }

  private defaults(): Obj {
    return this.d.optimisers.defaults;
  }

  private numberBox(name: string, label: string, value: number,
    edit: (c: EvolutionConfig, v: number) => EvolutionConfig, source: string): HTMLElement {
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
    badge.className = `source source-${source === "paper" || source.startsWith("paper") ? "paper" : "choice"}`;
    badge.textContent = source;
    const commit = (): void => {
      if (input.value === input.dataset["committed"]) return; // Enter and change: once
      input.dataset["committed"] = input.value;
      const v = Number(input.value.trim());
      if (input.value.trim() === "" || !Number.isFinite(v)) {
        this.render();
        this.refuse(`Refused: ${name} = "${input.value}" is not a number. Kept ${value}.`, name);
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
