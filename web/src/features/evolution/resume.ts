// Offers to resume a run: "A run was saved in this browser" when the page opens (issue 5,
// item 9), and "the Python worker stopped" after a worker died under a run (issue 11).
// Resume hands the pysim-run file to pysim (validated again); Discard deletes it.
import { clearCheckpoint, loadCheckpoint, type Checkpoint } from "../../store/checkpoints";
import type { SessionEvent, EvolutionSession } from "./session";

type Say = (text: string, error?: boolean) => void;

export function resumeOffer(
  banner: HTMLElement, session: EvolutionSession, restored: () => Promise<void>, say: Say,
): void {
  loadCheckpoint().then((cp) => {
    if (!cp) return;
    const when = new Date(cp.savedAt).toLocaleString();
    offer(banner, session, cp, `A run was saved in this browser (${when}): iteration ${cp.iteration} of ${cp.iterations}. `,
      { label: cp.iteration >= cp.iterations ? "Show it" : "Resume", discard: true, goOn: false }, restored, say);
  }).catch(() => { /* no IndexedDB (private mode): nothing to offer */ });
}

/** After the worker died under the run: say so, and offer the newest checkpoint. */
export function crashOffer(
  banner: HTMLElement, session: EvolutionSession, e: Extract<SessionEvent, { kind: "crashed" }>,
  restored: () => Promise<void>, say: Say,
): void {
  const next = e.death.restarting ? "A new worker is starting; the other cells wait for it." : "Python could not start again: reload the page.";
  const head = `The Python worker stopped during iteration ${e.iteration + 1}: ${e.death.reason}. ${next} `;
  banner.dataset["kind"] = "crash";
  if (!e.checkpoint || !e.death.restarting) {
    const text = document.createElement("span");
    text.textContent = head + (e.checkpoint ? "" : "Nothing of the run was kept yet: press Run to start it again.");
    banner.replaceChildren(text);
    banner.hidden = false;
    return;
  }
  const lost = e.iteration + 1 - e.checkpoint.iteration;
  offer(banner, session, e.checkpoint,
    `${head}The run is kept up to iteration ${e.checkpoint.iteration} of ${e.checkpoint.iterations} `
    + `(${lost === 1 ? "only the iteration in progress is lost" : `${lost} iterations lost`}). `,
    { label: "Resume", discard: false, goOn: e.wasRunning }, restored, say);
}

function offer(
  banner: HTMLElement, session: EvolutionSession, cp: Checkpoint, message: string,
  how: { label: string; discard: boolean; goOn: boolean }, restored: () => Promise<void>, say: Say,
): void {
  const text = document.createElement("span");
  text.textContent = message;
  const resume = document.createElement("button");
  resume.type = "button";
  resume.name = "resume";
  resume.textContent = how.label;
  banner.replaceChildren(text, resume);
  banner.hidden = false;
  resume.addEventListener("click", () => {
    resume.disabled = true;
    session.restore(cp.file)
      .then(restored)
      .then(async () => {
        banner.hidden = true;
        delete banner.dataset["kind"];
        if (how.goOn && session.active) {
          await session.resume();
          say(`Resumed the run at iteration ${cp.iteration} of ${cp.iterations}; it goes on.`);
          return;
        }
        say(`Resumed the saved run at iteration ${cp.iteration} of ${cp.iterations}${session.active ? "; press Continue to go on" : ""}.`);
      })
      .catch((e: unknown) => {
        resume.disabled = false;
        say(`The saved run could not be resumed: ${(e as Error).message}`, true);
      });
  });
  if (!how.discard) return;
  const discard = document.createElement("button");
  discard.type = "button";
  discard.name = "discard";
  discard.textContent = "Discard";
  banner.append(" ", discard);
  discard.addEventListener("click", () => {
    clearCheckpoint().catch(() => {});
    banner.hidden = true;
  });
}
