// Cell: Brain (eqs. 6–7). Placeholder (being written).
import { comingCell } from "./coming";

export const brainCell = comingCell("brain", "Brain", "eqs. 6–7", "");
