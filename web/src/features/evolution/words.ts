// The reader's words for pysim's names in the evolution cell (a run's state, an optimiser,
// a gene group), from the catalogue. pysim's names stay in data- attributes, files and
// configurations; a name pysim adds later shows as itself until the catalogue has it.
import { hasKey, t, tEnglish, tKey } from "../../i18n";
import type { SessionState } from "./session";
import { groupsText } from "../results/goals";

/** "running", "paused", … in the page's language. */
export function stateWord(s: SessionState): string {
  return t(`evolution.state.${s}`);
}

/** An optimiser's short name for legends and messages ("PSO", "GA", "hybrid"); in
 * English whatever the page's language with `english` (a file's own words). */
export function optimiserShort(name: string, english = false): string {
  const key = `evolution.optimiserShort.${name}`;
  if (!hasKey(key)) return name;
  return english ? (tEnglish as unknown as (k: string) => string)(key) : tKey(key);
}

/** An optimiser's name in a run's settings (English: pysim's own, "pso"). */
export function optimiserName(name: string): string {
  return word(`evolution.optimiserName.${name}`, name);
}

/** Gene groups joined as "network + springs" (the words every cell uses: results/goals.ts). */
export const groupNames = groupsText;

/** Items joined as a list in the page's language ("PSO, GA, hybrid"). */
export function list(items: readonly string[]): string {
  return items.join(t("evolution.listSep"));
}

function word(key: string, fallback: string): string {
  return hasKey(key) ? tKey(key) : fallback;
}
