// The header's language menu, and the page's static text (web/index.html) in the page's
// language. Choosing a language keeps the choice (localStorage), writes ?lang= and reloads:
// every string is drawn once, in one language. A run in progress is asked about first
// (its checkpoint is offered again after the reload).
import { LANGUAGES } from "./languages";
import { lang, STORAGE_KEY, t, tKey } from "./index";

/** Fill every [data-i18n] element's text (and [data-i18n-<attr>] attributes) under `root`,
 *  and set <html lang> so screen readers switch voice. */
export function translateStatic(root: ParentNode = document): void {
  document.documentElement.lang = lang();
  for (const el of root.querySelectorAll<HTMLElement>("[data-i18n]")) {
    el.textContent = tKey(el.dataset["i18n"] ?? "");
  }
  for (const el of root.querySelectorAll<HTMLElement>("*")) {
    for (const [k, key] of Object.entries(el.dataset)) {
      if (!k.startsWith("i18n") || k === "i18n" || key === undefined) continue;
      const attr = k.slice(4).replace(/^[A-Z]/, (c) => c.toLowerCase()).replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`);
      el.setAttribute(attr, tKey(key));
    }
  }
  document.title = t("page.title");
}

/** The menu (a <select> with a visible label) in `parent`; `busy()` true while a run goes. */
export function languageMenu(parent: HTMLElement, o: { busy(): boolean; choose?(tag: string): void }): HTMLSelectElement {
  const label = document.createElement("label");
  label.className = "language-menu";
  const text = document.createElement("span");
  text.textContent = t("language.label");
  const select = document.createElement("select");
  select.id = "language";
  for (const l of LANGUAGES) {
    const opt = document.createElement("option");
    opt.value = l.tag;
    opt.textContent = l.name;
    opt.lang = l.tag;
    select.append(opt);
  }
  if (!LANGUAGES.some((l) => l.tag === lang())) {
    const opt = document.createElement("option"); // the pseudo-locale, when a test asks for it
    opt.value = lang();
    opt.textContent = lang();
    select.append(opt);
  }
  select.value = lang();
  select.addEventListener("change", () => {
    const tag = select.value;
    if (o.busy() && !confirm(t("language.confirmDuringRun"))) { select.value = lang(); return; }
    try { localStorage.setItem(STORAGE_KEY, tag); } catch { /* private window: ?lang= still carries it */ }
    if (o.choose) { o.choose(tag); return; }
    const u = new URL(location.href);
    u.searchParams.set("lang", tag);
    location.replace(u.href);
  });
  label.append(text, select);
  parent.append(label);
  return select;
}
