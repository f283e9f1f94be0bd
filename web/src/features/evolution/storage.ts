// The evolution cell's note on where its checkpoints live: in this browser only (Safari
// deletes a site's storage after 7 days without a visit), with the run file's export
// beside it; or, when the browser keeps nothing (no IndexedDB, storage full), that
// checkpoints are off and why, while the run goes on.
import { namedButton } from "../../notebook/dom";

export class StorageNote {
  readonly el = document.createElement("p");
  /** the run file's download (share/files.ts exportRunFile, wired by the cell) */
  readonly exportButton = namedButton("Export run file", "export-run");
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
    this.text.textContent = "Checkpoints live in this browser only (Safari deletes a site's storage after 7 days "
      + "without a visit, and so does clearing the browser's data): export the run file to keep a run.";
  }

  /** Checkpoints are off: `reason` in plain words. */
  off(reason: string): void {
    this.el.classList.add("is-error");
    this.el.dataset["checkpoints"] = "off";
    this.text.textContent = `Checkpoints are off: ${reason}. The run goes on without them; a reload or closing `
      + "the tab loses it, so export the run file to keep it.";
  }
}
