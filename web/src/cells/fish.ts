// Cell: The fish (Table 1). Placeholder (being written).
import { comingCell } from "./coming";

export const fishCell = comingCell("fish", "The fish", "Table 1", "");
