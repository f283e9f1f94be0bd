// Inputs for named numbers (pysim parameters and drive settings): a slider and a number
// box kept in step, the unit, a "paper" or "our choice" badge, and refusal of values
// outside the allowed range with the range shown. The previous value stays in force.
// A lesson link (?lock=) locks controls by name: applyLocks / keepLocked at the end.
import { allowedText, parseNumber } from "../fields/check";
import { problemText } from "../fields/error";
import { t } from "../i18n";
import { fieldLabel, fmt, sourceText, unitText, type ParamSpec } from "./params";

export interface NumberControl {
  readonly el: HTMLElement;
  readonly spec: ParamSpec;
  value: number;
  /** set without firing onChange (e.g. from the URL or a reset) */
  set(v: number): void;
}

export interface ControlOptions {
  /** the label; defaults to the parameter's label in the catalogue (params.ts fieldLabel) */
  label?: string;
  /** a symbol typeset before the label, e.g. "k" (plain text) */
  symbol?: string;
  value?: number;
  /** slider step; defaults to 1 for integers, else (hi − lo)/200 */
  step?: number;
  /** narrower slider range than the allowed one (the number box still accepts the whole range) */
  sliderRange?: [number, number];
  onChange(v: number): void;
}

let nextId = 0;

export function numberControl(spec: ParamSpec, o: ControlOptions): NumberControl {
  const id = `ctl-${spec.name.replace(/[^a-z0-9_-]/gi, "")}-${nextId++}`;
  const el = document.createElement("div");
  el.className = "control";
  el.dataset["param"] = spec.name;
  const [slo, shi] = o.sliderRange ?? [spec.lo, spec.hi];
  const step = o.step ?? (spec.integer ? 1 : (shi - slo) / 200);
  const label = document.createElement("label");
  label.htmlFor = id;
  if (o.symbol) {
    const sym = document.createElement("var");
    sym.textContent = o.symbol;
    label.append(sym, " ");
  }
  const text = o.label ?? fieldLabel(spec);
  label.append(text);
  const badge = valueBadge(spec.source, true);
  const slider = document.createElement("input");
  slider.type = "range";
  slider.min = String(slo);
  slider.max = String(shi);
  slider.step = String(step);
  slider.setAttribute("aria-label", t("notebook.slider", { label: text }));
  const box = document.createElement("input");
  box.type = "text";
  box.inputMode = "decimal";
  box.id = id;
  box.className = "number";
  box.title = t("notebook.allowedTitle", { allowed: allowedText(spec) });
  const unit = document.createElement("span");
  unit.className = "unit";
  unit.textContent = spec.unit && spec.unit !== "1" ? unitText(spec.unit) : "";
  const msg = document.createElement("div");
  msg.className = "refused";
  msg.setAttribute("role", "alert");
  msg.hidden = true;
  const row = document.createElement("div");
  row.className = "control-row";
  row.append(slider, box, unit);
  el.append(label, badge, row, msg);

  let value = o.value ?? spec.default;
  const show = (): void => {
    slider.value = String(Math.min(shi, Math.max(slo, value)));
    box.value = fmt(value);
  };
  const ctl: NumberControl = {
    el, spec,
    get value() { return value; },
    set value(v: number) { ctl.set(v); },
    set(v: number) { value = v; show(); },
  };
  const accept = (text: string, fromSlider: boolean): void => {
    let v: number;
    try {
      v = parseNumber(text, spec, spec.name); // pysim's range (describe), the page's one check
    } catch (e) {
      msg.textContent = t("notebook.kept", { problem: problemText(e), value: fmt(value) });
      msg.hidden = false;
      el.classList.add("is-refused");
      show();
      return;
    }
    msg.hidden = true;
    el.classList.remove("is-refused");
    value = v;
    if (fromSlider) box.value = fmt(v); else show();
    o.onChange(v);
  };
  slider.addEventListener("input", () => accept(slider.value, true));
  box.addEventListener("change", () => accept(box.value, false));
  box.addEventListener("keydown", (e) => { if (e.key === "Enter") accept(box.value, false); });
  show();
  return ctl;
}

/** An on/off switch for a 0/1 integer parameter (e.g. water). */
export function toggleControl(spec: ParamSpec, o: { label?: string; value?: boolean; onChange(on: boolean): void }): {
  el: HTMLElement; value: boolean; set(v: boolean): void;
} {
  const el = document.createElement("label");
  el.className = "control toggle";
  el.dataset["param"] = spec.name;
  const box = document.createElement("input");
  box.type = "checkbox";
  box.checked = o.value ?? spec.default !== 0;
  const badge = valueBadge(spec.source);
  el.append(box, ` ${o.label ?? fieldLabel(spec)} `, badge);
  box.addEventListener("change", () => o.onChange(box.checked));
  return {
    el,
    get value() { return box.checked; },
    set(v: boolean) { box.checked = v; },
  };
}

/** A plain button. */
export function button(text: string, onClick: () => void, cls = ""): HTMLButtonElement {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  if (cls) b.className = cls;
  b.addEventListener("click", onClick);
  return b;
}

/** A "paper" or "our choice" badge (a number control's has its tooltip too). */
export function valueBadge(source: "paper" | "choice", withTitle = false): HTMLElement {
  const s = document.createElement("span");
  s.className = `source source-${source}`;
  s.textContent = sourceText(source);
  if (withTitle) s.title = source === "paper" ? t("common.paperTitle") : t("common.choiceTitle");
  return s;
}

/** A titled group of controls. */
export function fieldset(title: string): HTMLFieldSetElement {
  const f = document.createElement("fieldset");
  const l = document.createElement("legend");
  l.textContent = title;
  f.append(l);
  return f;
}

// ---------------------------------------------------------------- lesson locks

/** Why a locked control cannot be changed (shown beside it and as its tooltip; the page's
 *  language is chosen before any module runs). */
export const LOCK_REASON = t("notebook.lockReason");

/**
 * The names an element answers to for a lock: its data-lock (a space-separated list:
 * locked if any is locked, e.g. a preset that sets genes and population) or else its
 * data-param (a pysim name; "z2" also answers to "z").
 */
function lockNamesOf(el: HTMLElement): string[] {
  const own = el.dataset["lock"];
  if (own !== undefined) return own.split(" ").filter((s) => s !== "");
  const p = el.dataset["param"];
  if (p === undefined) return [];
  const family = /^([A-Za-z_]+)\d+$/.exec(p)?.[1];
  return family ? [p, family] : [p];
}

/** Lock one control: its inputs disabled (data-locked, which other code keeps), a mark. */
function lockElement(el: HTMLElement, reason: string): void {
  if (el.classList.contains("is-locked")) return;
  el.classList.add("is-locked");
  const inputs = el.matches("input, select, button, textarea")
    ? [el] : [...el.querySelectorAll<HTMLElement>("input, select, button, textarea")];
  for (const i of inputs) {
    (i as HTMLInputElement).disabled = true;
    i.dataset["locked"] = "true";
    i.title = reason;
  }
  const mark = document.createElement("span");
  mark.className = "lock-mark";
  mark.title = reason;
  const icon = document.createElement("span");
  icon.setAttribute("aria-hidden", "true");
  icon.textContent = "🔒 ";
  mark.append(icon, reason);
  if (el instanceof HTMLFieldSetElement && el.firstElementChild instanceof HTMLLegendElement) el.firstElementChild.append(" ", mark);
  else if (inputs[0] === el) el.after(mark);
  else el.append(mark);
}

/** Lock every control under `root` (and root itself) that answers to one of `locks`. */
export function applyLocks(root: Element, locks: ReadonlySet<string>, reason = LOCK_REASON): void {
  if (locks.size === 0) return;
  const all = root.matches("[data-lock], [data-param]") ? [root] : [];
  all.push(...root.querySelectorAll("[data-lock], [data-param]"));
  for (const el of all) {
    if (el instanceof HTMLElement && lockNamesOf(el).some((n) => locks.has(n))) lockElement(el, reason);
  }
}

/**
 * Keep `root`'s controls locked as cells mount and forms redraw: every element added
 * under it is checked (only added elements, so a status line's text costs nothing).
 */
export function keepLocked(root: HTMLElement, locks: ReadonlySet<string>): () => void {
  applyLocks(root, locks);
  if (locks.size === 0) return () => {};
  const obs = new MutationObserver((records) => {
    for (const r of records) for (const n of r.addedNodes) if (n instanceof Element) applyLocks(n, locks);
  });
  obs.observe(root, { childList: true, subtree: true });
  return () => obs.disconnect();
}
