// Notices: what this browser or this connection turns off, and what that costs, said
// once per page in plain words in the header (#notices). Every notice's words are here,
// in one place (a locale catalogue comes later, issue 25).

/** Each notice, as the page says it. */
export const NOTICES = {
  insecure:
    "This page came over a plain http connection (a classroom network, not https), so the browser turns three things off: "
    + "it keeps no copy of the app for offline use, no snapshot of Python, and no shared memory. "
    + "What that costs: every visit starts Python from scratch, so the page takes longer to get ready; "
    + "it does not open without the network; and Stop in the Python cell restarts Python instead of interrupting it "
    + "(a run in that cell starts over). Everything else works.",
  webgl:
    "The 3D views are off: this browser could not start WebGL, which draws them (its graphics are turned off or "
    + "blocked). Every number, table and plot still works.",
} as const;

export type NoticeKind = keyof typeof NOTICES;

/** Written where a 3D view would be when WebGL is off. */
export const VIEW_OFF = "3D view off (see the note at the top of the page)";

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
