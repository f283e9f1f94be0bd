// The four goals' names in the page's language (the results and race cells name them
// alike: "goal 0 (ahead)").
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
