// Tiny DOM helpers the cells share.

/** An element of `tag` with class `cls` and, if given, the text `text`. */
export function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls = "", text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  e.className = cls;
  if (text) e.textContent = text;
  return e;
}

/** A plain button with a `name` (tests and forms find it by name). */
export function namedButton(text: string, name: string): HTMLButtonElement {
  const b = document.createElement("button");
  b.type = "button";
  b.textContent = text;
  b.name = name;
  return b;
}
