// The header's "Make a lesson link" button: the builder (./builder.ts, with the qrcode
// package) is loaded at the first click, not with the page.
import { t } from "../../i18n";
import type { BuilderOptions, LessonBuilder } from "./builder";

/** Add the button to `parent` (the header's teacher area); resolves the builder on click. */
export function lessonBuilderButton(parent: HTMLElement, o: BuilderOptions): HTMLButtonElement {
  const b = document.createElement("button");
  b.type = "button";
  b.id = "lesson-builder-open";
  b.textContent = t("builder.open");
  b.title = t("builder.openTitle");
  b.setAttribute("aria-haspopup", "dialog");
  let builder: Promise<LessonBuilder> | null = null;
  b.addEventListener("click", () => {
    builder ??= import("./builder").then((m) => new m.LessonBuilder(o));
    void builder.then((lb) => { lb.show(); }, (e: unknown) => { console.error("lesson builder", e); builder = null; });
  });
  parent.append(b);
  return b;
}
