// Typeset equations with KaTeX (bundled from npm with its fonts; nothing from a CDN).
import katex from "katex";
import "katex/dist/katex.min.css";

/** A display equation, optionally numbered like the paper's "(1)". */
export function equation(tex: string, number?: string): HTMLElement {
  const el = document.createElement("div");
  el.className = "equation";
  el.innerHTML = katex.renderToString(number ? `${tex} \\tag{${number}}` : tex, { displayMode: true, throwOnError: false });
  return el;
}

/** Inline maths inside prose. */
export function inline(tex: string): string {
  return katex.renderToString(tex, { displayMode: false, throwOnError: false });
}

/**
 * A paragraph from a small template: text with $…$ for inline maths. The text is
 * ours (not user input), but it is escaped anyway.
 */
export function para(text: string): HTMLParagraphElement {
  const p = document.createElement("p");
  p.innerHTML = text.split(/(\$[^$]+\$)/).map((part) =>
    part.startsWith("$") && part.endsWith("$") && part.length > 2 ? inline(part.slice(1, -1)) : escapeHtml(part)).join("");
  return p;
}

function escapeHtml(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]!);
}
