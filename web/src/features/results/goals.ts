// Names the results, race and share cells show alike, in the page's language: the four
// goals ("goal 0 (ahead)") and the gene groups ("network + springs").
import { t } from "../../i18n/index";

/** Goal i's direction: "ahead", "left", "behind", "right". */
export function goalName(i: number): string {
  const names = [t("results.goals.ahead"), t("results.goals.left"), t("results.goals.behind"), t("results.goals.right")];
  return names[i] ?? String(i);
}

/** "goal 0 (ahead)". */
export function goalLabel(i: number): string {
  return t("results.goalOption", { i, name: goalName(i) });
}

/** Gene groups as the cells list them: "network + springs" (pysim's names in English). */
export function groupsText(groups: readonly string[]): string {
  const names: Record<string, string> = {
    network: t("results.groups.network"), springs: t("results.groups.springs"), attachments: t("results.groups.attachments"),
    bodyplan: t("results.groups.bodyplan"), // experiment 4: the evolved body plan
  };
  return groups.map((g) => names[g] ?? g).join(t("results.groups.join"));
}
