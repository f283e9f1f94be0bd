// The notebook's cells, in the paper's order. To add a cell: write it in
// web/src/features/<name>/cell.ts (export a Cell) and list it here, one line.
import type { Cell } from "./notebook/cell";
import { fishCell } from "./features/fish/cell";
import { springsCell } from "./features/springs/cell";
import { waterCell } from "./features/water/cell";
import { brainCell } from "./features/brain/cell";
import { evolutionCell } from "./features/evolution/cell";
import { codeCell } from "./features/code/cell";
import { resultsCell } from "./features/results/cell";
import { raceCell } from "./features/race/cell";
import { shareCell } from "./features/share/cell";

export const CELLS: readonly Cell[] = [
  fishCell, // 1 The fish (Table 1)
  springsCell, // 2 Springs as muscles (eqs. 1–3)
  waterCell, // 3 Water (eqs. 4–5)
  brainCell, // 4 Brain (eqs. 6–7)
  evolutionCell, // 5 Evolution (eqs. 8–12, Table 2)
  resultsCell, // 6 Results
  raceCell, // 7 Race (several genomes, one goal; the class race)
  shareCell, // 8 Share and save
  codeCell, // 9 Your own drive / fitness (Python): the evolution cell's "use my fitness"
];

export const CELL_IDS: readonly string[] = CELLS.map((c) => c.id);
