// "A run was saved in this browser": offered when the page opens (issue 5, item 9).
// Resume hands the saved pysim-run file to pysim (validated again); Discard deletes it.
import { clearCheckpoint, loadCheckpoint } from "../store/checkpoints";
import type { EvolutionSession } from "./session";

export function resumeOffer(
  banner: HTMLElement, session: EvolutionSession, restored: () => Promise<void>,
  say: (text: string, error?: boolean) => void,
): void {
  loadCheckpoint().then((cp) => {
    if (!cp) return;
    const when = new Date(cp.savedAt).toLocaleString();
    const text = document.createElement("span");
    text.textContent = `A run was saved in this browser (${when}): iteration ${cp.iteration} of ${cp.iterations}. `;
    const resume = document.createElement("button");
    resume.type = "button";
    resume.name = "resume";
    resume.textContent = cp.iteration >= cp.iterations ? "Show it" : "Resume";
    const discard = document.createElement("button");
    discard.type = "button";
    discard.name = "discard";
    discard.textContent = "Discard";
    banner.replaceChildren(text, resume, " ", discard);
    banner.hidden = false;
    resume.addEventListener("click", () => {
      resume.disabled = true;
      session.restore(cp.file)
        .then(restored)
        .then(() => {
          banner.hidden = true;
          say(`Resumed the saved run at iteration ${cp.iteration} of ${cp.iterations}${session.active ? "; press Continue to go on" : ""}.`);
        })
        .catch((e: unknown) => {
          resume.disabled = false;
          say(`The saved run could not be resumed: ${(e as Error).message}`, true);
        });
    });
    discard.addEventListener("click", () => {
      clearCheckpoint().catch(() => {});
      banner.hidden = true;
    });
  }).catch(() => { /* no IndexedDB (private mode): nothing to offer */ });
}
