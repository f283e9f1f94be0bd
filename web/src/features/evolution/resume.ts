// Offers to resume a run: "A run was saved in this browser" when the page opens (issue 5,
// item 9), and "the Python worker stopped" after a worker died under a run (issue 11).
// Resume hands the pysim-run file to pysim (validated again); Discard deletes it.
import { clearCheckpoint, loadCheckpoint, type Checkpoint } from "../../store/checkpoints";
import type { SessionEvent, EvolutionSession } from "./session";
import { lang, t } from "../../i18n";

type Say = (text: string, error?: boolean) => void;

export function resumeOffer(
  banner: HTMLElement, session: EvolutionSession, restored: () => Promise<void>, say: Say,
): void {
  loadCheckpoint().then((cp) => {
    if (!cp) return;
    const when = new Date(cp.savedAt).toLocaleString(lang());
    offer(banner, session, cp, t("evolution.resume.saved", { when, iteration: cp.iteration, iterations: cp.iterations }),
      { label: cp.iteration >= cp.iterations ? t("evolution.resume.showIt") : t("evolution.resume.resume"), discard: true, goOn: false },
      restored, say);
  }).catch(() => { /* no IndexedDB (private mode): nothing to offer */ });
}

/** After the worker died under the run: say so, and offer the newest checkpoint. */
export function crashOffer(
  banner: HTMLElement, session: EvolutionSession, e: Extract<SessionEvent, { kind: "crashed" }>,
  restored: () => Promise<void>, say: Say,
): void {
  const next = e.death.restarting ? t("evolution.resume.restarting") : t("evolution.resume.noRestart");
  const head = t("evolution.resume.crash", { iteration: e.iteration + 1, reason: e.death.reason, next });
  banner.dataset["kind"] = "crash";
  if (!e.checkpoint || !e.death.restarting) {
    const text = document.createElement("span");
    text.textContent = head + (e.checkpoint ? "" : t("evolution.resume.nothingKept"));
    banner.replaceChildren(text);
    banner.hidden = false;
    return;
  }
  const lost = e.iteration + 1 - e.checkpoint.iteration;
  offer(banner, session, e.checkpoint,
    head + t("evolution.resume.kept", {
      iteration: e.checkpoint.iteration, iterations: e.checkpoint.iterations,
      lost: lost === 1 ? t("evolution.resume.lostCurrent") : t("evolution.resume.lost", { count: lost }),
    }),
    { label: t("evolution.resume.resume"), discard: false, goOn: e.wasRunning }, restored, say);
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
        const at = { iteration: cp.iteration, iterations: cp.iterations };
        if (how.goOn && session.active) {
          await session.resume();
          say(t("evolution.resume.goesOn", at));
          return;
        }
        say(session.active ? t("evolution.resume.resumedPaused", at) : t("evolution.resume.resumed", at));
      })
      .catch((e: unknown) => {
        resume.disabled = false;
        say(t("evolution.resume.failed", { message: (e as Error).message }), true);
      });
  });
  if (!how.discard) return;
  const discard = document.createElement("button");
  discard.type = "button";
  discard.name = "discard";
  discard.textContent = t("evolution.resume.discard");
  banner.append(" ", discard);
  discard.addEventListener("click", () => {
    clearCheckpoint().catch(() => {});
    banner.hidden = true;
  });
}
