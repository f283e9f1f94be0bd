// Cell 5, Evolution: a placeholder until the evolution cell replaces it.
import { comingCell } from "./coming";

export const evolutionCell = comingCell("evolution", "Evolution", "eqs. 8–12, Table 2",
  "PSO, a GA and their hybrid evolve the network (and the springs): Table 2's parameters, which genes evolve, a live fitness chart.");
