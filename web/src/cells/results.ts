// Cell 6, Results: a placeholder until the results cell replaces it.
import { comingCell } from "./coming";

export const resultsCell = comingCell("results", "Results", "Figs. 3–8",
  "The best fish towards each of the four goals, head and tail paths, joint angles and spring attachments, beside the paper's claims.");
