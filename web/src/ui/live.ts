// Screen-reader announcements. A cell's status line is a polite live region (progress,
// results); when it turns into an error (class is-error) the text is copied into a
// hidden role=alert region next to it, so errors are announced at once (assertive).
export function announceErrors(status: HTMLElement): HTMLElement {
  const alert = document.createElement("div");
  alert.className = "sr-only";
  alert.setAttribute("role", "alert");
  status.after(alert);
  let said = "";
  new MutationObserver(() => {
    const text = status.classList.contains("is-error") ? status.textContent : "";
    if (text === said) return;
    said = text;
    alert.textContent = text;
  }).observe(status, { attributes: true, attributeFilter: ["class"], childList: true, characterData: true, subtree: true });
  return alert;
}
