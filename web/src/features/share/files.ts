// Saving and opening files in the browser: a download of a run or genome file or a CSV
// (the evolution run's export, used by the share and evolution cells), and reading a
// chosen file as JSON with a clear message when it is not JSON.
import type { WorkerClient } from "../../client";
import type { RunSnapshot } from "../evolution/events";
import type { Json } from "../../protocol";
import { loadCheckpoint } from "../../store/checkpoints";
import { t } from "../../i18n/index";

/** Largest file accepted for import (a paper-scale run file is ≈ 1 MB). */
export const MAX_FILE_BYTES = 50_000_000;

export function download(name: string, value: Json): void {
  downloadText(name, JSON.stringify(value), "application/json");
}

/** Download `text` as a file named `name` (e.g. a CSV export: type "text/csv"). */
export function downloadText(name: string, text: string, type: string): void {
  const blob = new Blob([text], { type });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

/** The checkpoint saved in this browser, if any (null without storage). */
export async function savedRunFile(): Promise<Json | null> {
  return (await loadCheckpoint().catch(() => null))?.file ?? null;
}

/**
 * Download the evolution run as a pysim-run file: from the worker while it holds the
 * run, else `fallback` (by default the checkpoint saved in this browser). Throws a
 * message for the user when there is no run.
 */
export async function exportRunFile(
  client: WorkerClient, run: RunSnapshot | undefined, fallback: () => Promise<Json | null> = savedRunFile,
): Promise<void> {
  const file = run?.runId ? await client.call("evolution_checkpoint", { runId: run.runId }) : await fallback();
  if (!file) throw new Error(t("share.files.noRun"));
  const it = (file as { iteration?: number }).iteration ?? 0;
  download(`fish-run-seed${run?.config.seed ?? 0}-it${it}.json`, file);
}

export async function readJsonFile(file: File): Promise<Json> {
  if (file.size > MAX_FILE_BYTES) {
    throw new Error(t("share.files.tooLarge", { name: file.name, size: file.size, max: MAX_FILE_BYTES }));
  }
  const text = await file.text();
  try {
    return JSON.parse(text) as Json;
  } catch (e) {
    throw new Error(t("share.files.notJson", { name: file.name, problem: (e as Error).message }), { cause: e });
  }
}
