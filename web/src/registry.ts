// The notebook's cells, in the paper's order. To add a cell: write it in
// web/src/cells/<name>.ts (export a Cell) and list it here, one line.
import type { Cell } from "./cell";
import { fishCell } from "../cells/fish";
import { springsCell } from "../cells/springs";
import { waterCell } from "../cells/water";
import { brainCell } from "../cells/brain";
import { evolutionCell } from "../cells/evolution";
import { codeCell } from "../cells/code";
import { resultsCell } from "../cells/results";
import { raceCell } from "../cells/race";
import { shareCell } from "../cells/share";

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
