// Text with elements inside (a title in italics, a badge, a link): the catalogue's string
// names each element by a placeholder ("… marked as {{paper}} or {{choice}}."), so a
// translation may put them in its own order; the elements are made here, never parsed
// from the catalogue (no HTML in locale files).

/** Replace `el`'s content with `template`, its {{name}} placeholders filled by `parts`. */
export function fillRich(el: HTMLElement, template: string, parts: Record<string, () => Node>): void {
  const nodes: (Node | string)[] = [];
  for (const [i, piece] of template.split(/\{\{(\w+)\}\}/).entries()) {
    if (i % 2 === 0) { if (piece) nodes.push(piece); continue; }
    const make = parts[piece];
    nodes.push(make ? make() : `{{${piece}}}`);
  }
  el.replaceChildren(...nodes);
}

/** An element with text, for fillRich's parts. */
export function elem(tag: string, text: string, className?: string): () => HTMLElement {
  return () => {
    const e = document.createElement(tag);
    e.textContent = text;
    if (className) e.className = className;
    return e;
  };
}
