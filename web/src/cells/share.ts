// Cell 7, Share and save: a placeholder until the share cell replaces it.
import { comingCell } from "./coming";

export const shareCell = comingCell("share", "Share and save", "",
  "A link that carries the whole configuration and the best genome; export and import of run files; a gallery of evolved fish.");
