// pysim's "allowed" phrases (FieldError.allowed: "an integer in [2, 10000]", "one of
// ['pso', 'ga']") in the page's language. pysim writes them in English; the page renders
// a refusal from its fields, so the phrase is matched against the forms pysim uses and
// said again from the catalogue. English stays exactly pysim's text.
import { DEFAULT_LANGUAGE } from "../i18n/languages";
import { lang, t } from "../i18n";

type Rule = [RegExp, (m: RegExpExecArray) => string];

const RULES: readonly Rule[] = [
  [/^an integer in \[([^,\]]+), ([^\]]+)\]( .+)?$/, (m) => t("errors.integerIn", { lo: m[1], hi: m[2], unit: m[3] ?? "" })],
  [/^a number in \[([^,\]]+), ([^\]]+)\]( .+)?$/, (m) => t("errors.numberIn", { lo: m[1], hi: m[2], unit: m[3] ?? "" })],
  [/^one of (.+)$/, (m) => t("errors.oneOf", { list: m[1] })],
  [/^0 or 1$/, () => t("errors.zeroOrOne")],
  [/^a number or null$/, () => t("errors.numberOrNull")],
  [/^a finite number or null$/, () => t("errors.finiteOrNull")],
  [/^an object$/, () => t("errors.object")],
  [/^JSON text$/, () => t("errors.jsonText")],
  [/^a list of numbers$/, () => t("errors.numberList")],
  [/^a list of numbers of length (\d+)$/, (m) => t("errors.numberListOf", { n: m[1] })],
  [/^an integer >= (\S+)$/, (m) => t("errors.integerAtLeast", { n: m[1] })],
  [/^Python source text of at most (\d+) characters$/, (m) => t("errors.sourceText", { n: m[1] })],
  [/^null or Python source text of at most (\d+) characters$/, (m) => t("errors.nullOrSource", { n: m[1] })],
  [/^a JSON object \(a pysim-run or pysim-genome file\)$/, () => t("errors.pysimFile")],
  [/^a 'pysim-run' file$/, () => t("errors.runFile")],
  [/^a field of ([\w.[\]]+): (.+)$/, (m) => t("errors.fieldOf", { where: m[1], list: m[2] })],
  [/^a non-empty list of goal indices in \[0, (\d+)\]$/, (m) => t("errors.goalIndices", { hi: m[1] })],
  // a body plan with no spring pair (pysim.engine.genome.check_plan)
  [/^at least one of (\S+) in \[([^,\]]+), ([^\]]+)\] \(a spring pair that exists\)$/, (m) => t("errors.onePairOn", { names: m[1], lo: m[2], hi: m[3] })],
  // a gene's range: "k2: a number in [1000, 20000] N/m"
  [/^([\w.[\]]+): (.+)$/, (m) => t("errors.named", { name: m[1], allowed: localAllowed(m[2] ?? "") })],
];

/** pysim's `allowed` phrase in the page's language (pysim's own text in English). A
 *  phrase of no known form is quoted inside a sentence of the page's language. */
export function localAllowed(text: string): string {
  if (lang() === DEFAULT_LANGUAGE) return text;
  for (const [re, say] of RULES) {
    const m = re.exec(text);
    if (m) return say(m);
  }
  return t("errors.unknownAllowed", { text });
}
