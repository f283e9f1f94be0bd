// Typeset equations with KaTeX (bundled from npm with its fonts; nothing from a CDN).
// Typesetting is queued and done a few equations per task (TYPESET_BUDGET_MS), not in
// the cell's mount: a cell's prose of a dozen formulas took ~100 ms of one task on a slow
// laptop, and the page must never block for long while it loads. Until its turn an
// equation shows its TeX source, dimmed (.tex-pending).
// KaTeX itself is a chunk of its own, loaded with the first formula: parsing it with the
// rest of the notebook's code made that one task ~100 ms longer.
import type katexModule from "katex";
import "katex/dist/katex.min.css";
import { must } from "../must";
import { t } from "../i18n";

let katex: typeof katexModule | null = null;
const loading = import("katex").then((m) => { katex = m.default; });

const TYPESET_BUDGET_MS = 15;
const queue: (() => void)[] = [];
let scheduled = false;

function typesetLater(job: () => void): void {
  queue.push(job);
  if (scheduled) return;
  scheduled = true;
  void loading.then(() => setTimeout(drain, 0));
}

function drain(): void {
  const start = performance.now();
  for (let job = queue.shift(); job; job = performance.now() - start < TYPESET_BUDGET_MS ? queue.shift() : undefined) job();
  scheduled = queue.length > 0;
  if (scheduled) setTimeout(drain, 0);
}

/** A display equation, optionally numbered like the paper's "(1)". */
export function equation(tex: string, number?: string): HTMLElement {
  const el = document.createElement("div");
  el.className = "equation tex-pending";
  el.textContent = tex;
  typesetLater(() => {
    el.innerHTML = loaded().renderToString(number ? `${tex} \\tag{${number}}` : tex, { displayMode: true, throwOnError: false });
    el.classList.remove("tex-pending");
    scrollsByKeyboard(el);
  });
  return el;
}

/** An equation wider than its column scrolls sideways (a phone, long words beside it):
 *  then its scroller takes the keyboard focus too, so arrow keys can scroll it (WCAG
 *  2.1.1; axe's scrollable-region-focusable). Only while it overflows: no extra tab stops. */
function scrollsByKeyboard(el: HTMLElement): void {
  const box = el.querySelector<HTMLElement>(".katex-display");
  if (!box || typeof ResizeObserver === "undefined") return;
  new ResizeObserver(() => {
    const wide = box.scrollWidth > box.clientWidth + 1;
    if (wide === box.hasAttribute("tabindex")) return;
    if (wide) {
      box.tabIndex = 0;
      box.setAttribute("role", "group");
      box.setAttribute("aria-label", t("notebook.equation"));
    } else {
      for (const a of ["tabindex", "role", "aria-label"]) box.removeAttribute(a);
    }
  }).observe(box);
}

/** Inline maths inside prose (only once KaTeX has loaded: called from the typeset queue). */
function inline(tex: string): string {
  return loaded().renderToString(tex, { displayMode: false, throwOnError: false });
}

/** KaTeX, which the typeset queue waits for before it runs a job. */
function loaded(): typeof katexModule {
  return must(katex, "KaTeX (typeset jobs run once it has loaded)");
}

/**
 * A paragraph from a small template: text with $…$ for inline maths and `…` for code
 * (a name the student types, shown as <code>). The text is ours (not user input), but
 * it is escaped anyway: markup in it shows as text, never as tags.
 */
export function para(text: string): HTMLParagraphElement {
  const p = document.createElement("p");
  const parts = text.split(/(\$[^$]+\$|`[^`]+`)/);
  const isMath = (part: string): boolean => part.startsWith("$") && part.endsWith("$") && part.length > 2;
  p.append(...parts.map((part) => (isCode(part) ? codeSpan(part) : part)));
  if (!parts.some(isMath)) return p;
  p.classList.add("tex-pending");
  typesetLater(() => {
    p.innerHTML = parts.map((part) => (isMath(part) ? inline(part.slice(1, -1))
      : isCode(part) ? `<code>${escapeHtml(part.slice(1, -1))}</code>` : escapeHtml(part))).join("");
    p.classList.remove("tex-pending");
  });
  return p;
}

const isCode = (part: string): boolean => part.startsWith("`") && part.endsWith("`") && part.length > 2;

function codeSpan(part: string): HTMLElement {
  const c = document.createElement("code");
  c.textContent = part.slice(1, -1);
  return c;
}

function escapeHtml(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c] ?? c);
}
