// The evolution cell's note on where its checkpoints live: in this browser only (Safari
// deletes a site's storage after 7 days without a visit), with the run file's export
// beside it; or, when the browser keeps nothing (no IndexedDB, storage full), that
// checkpoints are off and why, while the run goes on.
import { namedButton } from "../../notebook/dom";
import { t } from "../../i18n";

export class StorageNote {
  readonly el = document.createElement("p");
  /** the run file's download (share/files.ts exportRunFile, wired by the cell) */
  readonly exportButton = namedButton(t("evolution.storage.export"), "export-run");
  private readonly text = document.createElement("span");

  constructor() {
    this.el.className = "evo-storage";
    this.el.setAttribute("role", "status");
    this.el.append(this.text, " ", this.exportButton);
    this.on();
  }

  /** Checkpoints are being saved. */
  on(): void {
    this.el.classList.remove("is-error");
    this.el.dataset["checkpoints"] = "on";
    this.text.textContent = t("evolution.storage.on");
  }

  /** Checkpoints are off: `reason` in plain words. */
  off(reason: string): void {
    this.el.classList.add("is-error");
    this.el.dataset["checkpoints"] = "off";
    this.text.textContent = t("evolution.storage.off", { reason });
  }
}
