// Notices: what this browser or this connection turns off, and what that costs, said
// once per page in plain words in the header (#notices). Their words are the catalogue's
// ("notices" in web/locales/*.json).
import { t } from "../i18n";

/** Each notice, as the page says it (in the page's language, chosen before any module
 *  runs: i18n/index.ts initialises synchronously). */
export const NOTICES = {
  insecure: t("notices.insecure"),
  webgl: t("notices.webgl"),
} as const;

export type NoticeKind = keyof typeof NOTICES;

/** Written where a 3D view would be when WebGL is off. */
export const VIEW_OFF = t("notices.viewOff");

const shown = new Set<NoticeKind>();

/** Say notice `kind` in the header's #notices, once per page (later calls do nothing). */
export function showNotice(kind: NoticeKind): void {
  if (shown.has(kind)) return;
  const box = document.getElementById("notices");
  if (!box) return;
  shown.add(kind);
  const p = document.createElement("p");
  p.className = "notice";
  p.dataset["notice"] = kind;
  p.textContent = NOTICES[kind];
  box.append(p);
  box.hidden = false;
}

/** The notices that hold on this page from the start (main.ts): a page that is not a
 * secure context has no service worker, Cache Storage or SharedArrayBuffer. */
export function showStartNotices(): void {
  if (!window.isSecureContext) showNotice("insecure");
}
