// "Make a lesson link": a dialog where a teacher picks the cells to hide, the controls to
// lock, the language, large type, the projector palette, prose and controls on or off;
// a preview lists what the students will see (a list, not the app in a frame: that would
// boot a second Python); the link (./link.ts, from the URL schema) to copy and its QR code
// (the qrcode package, loaded with the dialog) for the projector.
import type { Description } from "../../protocol";
import { lang, t } from "../../i18n";
import { LANGUAGES } from "../../i18n/languages";
import { lockableNames, lockGroupText, LOCK_GROUPS, type LockGroup } from "../../url/state";
import { el } from "../../notebook/dom";
import { defaultChoices, lessonLink, preview, type LessonChoices, type Preview } from "./link";
import "./builder.css";

export interface BuilderOptions {
  /** the notebook's cells, in its order (web/src/registry.ts) */
  cells: readonly { id: string; title: string }[];
  /** pysim's description: its lockable names join the lock list once it is here */
  description: Promise<Description>;
}

function checkbox(name: string, value: string, label: string | Node, checked = false): HTMLLabelElement {
  const l = el("label", "lb-check");
  const box = el("input");
  box.type = "checkbox";
  box.name = name;
  box.value = value;
  box.checked = checked;
  l.append(box, " ", label);
  return l;
}

const code = (s: string): HTMLElement => el("code", "", s);
const groupText = (g: LockGroup): string => t("builder.groupEntry", { name: g, what: lockGroupText(g) });

/** The dialog, built on first use; later openings show it with the choices kept. */
export class LessonBuilder {
  readonly dialog = el("dialog", "lesson-builder");
  private readonly form = el("form", "lb-form");
  private readonly params = el("div", "lb-params");
  private readonly previewList = el("ul", "lb-preview-list");
  private readonly linkBox = el("input", "lb-link");
  private readonly status = el("span", "lb-status");
  private readonly qr = el("canvas", "lb-qr");
  private readonly open = el("a", "lb-open");
  private lockOrder: string[] = Object.keys(LOCK_GROUPS);
  private drawn = 0;

  constructor(private readonly o: BuilderOptions) {
    const d = this.dialog;
    d.id = "lesson-builder";
    d.setAttribute("aria-labelledby", "lesson-builder-title");
    const head = el("div", "lb-head");
    const h = el("h2", "", t("builder.title"));
    h.id = "lesson-builder-title";
    const close = el("button", "lb-close", t("builder.close"));
    close.type = "button";
    close.addEventListener("click", () => { d.close(); });
    head.append(h, close);

    this.form.addEventListener("submit", (e) => { e.preventDefault(); });
    this.form.append(this.pageField(), this.hideField(), this.lockField());
    this.form.addEventListener("change", () => { this.update(); });

    const result = el("div", "lb-result");
    const pv = el("section", "lb-preview");
    pv.setAttribute("aria-labelledby", "lb-preview-title");
    const pvh = el("h3", "", t("builder.previewTitle"));
    pvh.id = "lb-preview-title";
    pv.append(pvh, this.previewList);

    const linkLabel = el("label", "lb-link-label", t("builder.link"));
    this.linkBox.readOnly = true;
    this.linkBox.name = "lesson-link";
    this.linkBox.id = "lb-link";
    linkLabel.htmlFor = "lb-link";
    const copy = el("button", "lb-copy", t("builder.copy"));
    copy.type = "button";
    copy.addEventListener("click", () => { void this.copy(); });
    this.open.textContent = t("builder.openLink");
    this.open.target = "_blank";
    this.open.rel = "noopener";
    this.status.setAttribute("role", "status");
    const row = el("div", "lb-link-row");
    row.append(this.linkBox, copy, this.open);

    const fig = el("figure", "lb-qr-figure");
    this.qr.setAttribute("role", "img");
    this.qr.setAttribute("aria-label", t("builder.qrLabel"));
    fig.append(this.qr, el("figcaption", "", t("builder.qrNote")));
    result.append(pv, linkLabel, row, this.status, fig);

    const body = el("div", "lb-body");
    body.append(this.form, result);
    d.append(head, el("p", "lb-intro", t("builder.intro")), body);
    document.body.append(d);
    this.update();
    void o.description.then((desc) => { this.addParams(lockableNames(desc)); }, () => {});
  }

  show(): void {
    if (!this.dialog.open) this.dialog.showModal();
  }

  private hideField(): HTMLFieldSetElement {
    const f = el("fieldset", "lb-hide");
    f.dataset["choice"] = "hide";
    f.append(el("legend", "", t("builder.hideLegend")));
    this.o.cells.forEach((c, i) => f.append(checkbox("hide", c.id, `${i + 1} ${c.title}`)));
    return f;
  }

  private lockField(): HTMLFieldSetElement {
    const f = el("fieldset", "lb-lock");
    f.dataset["choice"] = "lock";
    f.append(el("legend", "", t("builder.lockLegend")));
    for (const g of Object.keys(LOCK_GROUPS) as LockGroup[]) f.append(checkbox("lock", g, groupText(g)));
    const sub = el("fieldset", "lb-params-set");
    sub.append(el("legend", "", t("builder.paramsLegend")), this.params);
    this.params.append(el("p", "lb-waiting", t("builder.paramsWaiting")));
    f.append(sub);
    return f;
  }

  /** pysim's lockable names (engine parameters, drives, optimiser parameters). */
  private addParams(names: readonly string[]): void {
    this.params.replaceChildren(...names.map((n) => checkbox("lock", n, code(n))));
    this.lockOrder = [...Object.keys(LOCK_GROUPS), ...names];
  }

  private pageField(): HTMLFieldSetElement {
    const f = el("fieldset", "lb-page");
    f.dataset["choice"] = "page";
    f.append(el("legend", "", t("builder.pageLegend")));
    const l = el("label", "lb-lang", t("builder.language"));
    const select = el("select");
    select.name = "lang";
    for (const lg of LANGUAGES) {
      const opt = el("option", "", lg.name);
      opt.value = lg.tag;
      opt.lang = lg.tag;
      select.append(opt);
    }
    // the page's language first (a pseudo-locale page offers English)
    select.value = LANGUAGES.some((lg) => lg.tag === lang()) ? lang() : defaultChoices("en").lang;
    l.append(" ", select);
    f.append(l,
      checkbox("large", "1", t("builder.large")),
      checkbox("palette", "projector", t("builder.palette")),
      checkbox("prose", "1", t("builder.prose"), true),
      checkbox("controls", "1", t("builder.controls"), true));
    return f;
  }

  /** The form's choices now. */
  choices(): LessonChoices {
    const data = new FormData(this.form);
    const picked = (name: string): string[] => data.getAll(name).filter((v) => typeof v === "string");
    const tag = data.get("lang");
    const hide = new Set(picked("hide"));
    const lock = new Set(picked("lock"));
    return {
      hide: this.o.cells.map((c) => c.id).filter((id) => hide.has(id)),
      lock: this.lockOrder.filter((n) => lock.has(n)),
      lang: typeof tag === "string" ? tag : lang(),
      large: data.has("large"), palette: data.has("palette") ? "projector" : "normal",
      prose: data.has("prose"), controls: data.has("controls"),
    };
  }

  /** The link for the choices now (the page's own address). */
  link(): string {
    return lessonLink(location.origin + location.pathname, this.choices());
  }

  private update(): void {
    const c = this.choices();
    const link = this.link();
    this.linkBox.value = link;
    this.open.href = link;
    this.status.textContent = "";
    this.drawPreview(preview(this.o.cells, c));
    void this.drawQr(link);
  }

  private drawPreview(p: Preview): void {
    const list = this.previewList;
    list.replaceChildren();
    const item = (kind: string, value: string, text: string): HTMLLIElement => {
      const li = el("li", "", text);
      li.dataset["preview"] = kind;
      li.dataset["value"] = value;
      list.append(li);
      return li;
    };
    const cells = (kind: "shown" | "hidden", entries: Preview["shown"]): void => {
      const li = item(kind, entries.map((e) => e.id).join(","), "");
      li.append(el("strong", "", t(kind === "shown" ? "builder.shown" : "builder.hidden")), ": ");
      if (entries.length === 0) { li.append(t("builder.none")); return; }
      const ul = el("ul");
      for (const e of entries) {
        const c = el("li", "", `${e.n} ${e.title}`);
        c.dataset["cell"] = e.id;
        ul.append(c);
      }
      li.append(ul);
    };
    cells("shown", p.shown);
    cells("hidden", p.hidden);
    if (p.shown.length === 0) item("warning", "", t("builder.allHidden")).className = "lb-warning";
    const locked = item("locked", p.locked.join(","), "");
    locked.append(el("strong", "", t("builder.locked")), ": ");
    if (p.locked.length === 0) locked.append(t("builder.none"));
    else {
      const ul = el("ul");
      for (const n of p.locked) {
        const li = el("li");
        li.dataset["lock"] = n;
        li.append(n in LOCK_GROUPS ? groupText(n as LockGroup) : code(n));
        ul.append(li);
      }
      locked.append(ul);
    }
    const name = LANGUAGES.find((l) => l.tag === p.lang)?.name ?? p.lang;
    item("lang", p.lang, t("builder.previewLanguage", { name }));
    item("large", p.large ? "1" : "0", t(p.large ? "builder.typeLarge" : "builder.typeNormal"));
    item("palette", p.palette, t(p.palette === "projector" ? "builder.paletteProjector" : "builder.paletteNormal"));
    item("prose", p.prose ? "1" : "0", t(p.prose ? "builder.proseShown" : "builder.proseHidden"));
    item("controls", p.controls ? "1" : "0", t(p.controls ? "builder.controlsShown" : "builder.controlsHidden"));
  }

  /** Draw the link's QR code (the last link asked for wins); data-link says which. */
  private async drawQr(link: string): Promise<void> {
    const n = ++this.drawn;
    try {
      const { toCanvas } = await import("qrcode");
      if (n !== this.drawn) return;
      // a quiet zone of 4 modules and black on white: what phone cameras read best
      await toCanvas(this.qr, link, { errorCorrectionLevel: "M", margin: 4, width: 320, color: { dark: "#000000", light: "#ffffff" } });
      if (n === this.drawn) this.qr.dataset["link"] = link;
    } catch (e) {
      if (n === this.drawn) this.status.textContent = t("builder.qrFailed", { message: e instanceof Error ? e.message : String(e) });
    }
  }

  private async copy(): Promise<void> {
    const link = this.linkBox.value;
    try {
      await navigator.clipboard.writeText(link);
      this.status.textContent = t("builder.copied");
    } catch {
      // no clipboard (plain http on a LAN, or refused): the link selected for Ctrl+C
      this.linkBox.focus();
      this.linkBox.select();
      this.status.textContent = t("builder.copyFailed");
    }
  }
}
