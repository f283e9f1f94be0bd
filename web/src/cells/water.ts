// Cell: Water (eqs. 4–5). Placeholder (being written).
import { comingCell } from "./coming";

export const waterCell = comingCell("water", "Water", "eqs. 4–5", "");
