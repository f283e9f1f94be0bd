// The notebook's cells, in the paper's order, and what each exposes. To add a cell: write
// it in web/src/features/<name>/cell.ts (export a Cell<ItsApi>), add its id -> api type
// to CellApis and its cell to CELLS, one line each.
import type { Cell } from "./notebook/cell";
import { brainCell, type BrainApi } from "./features/brain/cell";
import { codeCell, type CodeApi } from "./features/code/cell";
import { evolutionCell, type EvolutionApi } from "./features/evolution/cell";
import { fishCell, type FishApi } from "./features/fish/cell";
import { raceCell, type RaceApi } from "./features/race/cell";
import { resultsCell, type ResultsApi } from "./features/results/cell";
import { shareCell, type ShareApi } from "./features/share/cell";
import { springsCell, type SpringsApi } from "./features/springs/cell";
import { waterCell, type WaterApi } from "./features/water/cell";

/** Each cell's id and the api its mount hands back (window.fishApp.cells[id]). */
export interface CellApis {
  fish: FishApi;
  springs: SpringsApi;
  water: WaterApi;
  brain: BrainApi;
  evolution: EvolutionApi;
  results: ResultsApi;
  race: RaceApi;
  share: ShareApi;
  code: CodeApi;
}

export type CellId = keyof CellApis;

/** One cell per id, its api the one CellApis names (the compiler checks each pair). */
const REGISTERED: { [K in CellId]: Cell<CellApis[K]> } = {
  fish: fishCell, springs: springsCell, water: waterCell, brain: brainCell, evolution: evolutionCell,
  results: resultsCell, race: raceCell, share: shareCell, code: codeCell,
};

/** The paper's order. */
const ORDER: readonly CellId[] = [
  "fish", // 1 The fish (Table 1)
  "springs", // 2 Springs as muscles (eqs. 1–3)
  "water", // 3 Water (eqs. 4–5)
  "brain", // 4 Brain (eqs. 6–7)
  "evolution", // 5 Evolution (eqs. 8–12, Table 2)
  "results", // 6 Results
  "race", // 7 Race (several genomes, one goal; the class race)
  "share", // 8 Share and save
  "code", // 9 Your own drive / fitness (Python): the evolution cell's "use my fitness"
];

export const CELLS: readonly Cell[] = ORDER.map((id) => {
  const cell: Cell = REGISTERED[id];
  if (cell.id !== id) throw new Error(`registry: the cell listed as "${id}" has id "${cell.id}"`);
  return cell;
});

export const CELL_IDS: readonly string[] = ORDER;
