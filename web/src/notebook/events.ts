// The notebook's events, one typed map (NotebookEvents): a cell publishes, others listen.
// Each event's payload type lives with the feature that publishes it; this map is the
// one list of what travels between cells. Add an event here.
import type { FitnessCode, ShowCode } from "../features/code/events";
import type { LoadRequest, RunSnapshot } from "../features/evolution/events";
import type { Trajectory } from "../protocol";
import type { EngineParams } from "../genome/service";

/** A genome some cell has and others may show (the brain replays it; results use it). */
export interface SharedGenome {
  genome: number[];
  groups: string[];
  fitness: number | null;
  /** where it came from, shown to the user ("random weights", "evolution run-1, iteration 40") */
  label: string;
  /** engine parameter overrides the genome was evolved with (pysim names) */
  params?: EngineParams;
  perGoal?: number[] | null;
  /** evolved with a student's fitness (the Python cell): `fitness` is of this code */
  fitnessCode?: string;
}

export interface NotebookEvents {
  /** a genome to replay (evolution's current best, a gallery pick, a shared link) */
  genome: SharedGenome;
  /** a trajectory a cell has just simulated (cell id and the trajectory) */
  trajectory: { cell: string; trajectory: Trajectory };
  /** published by the evolution cell whenever its configuration or best changes */
  run: RunSnapshot;
  /** asks the evolution cell to take a link's configuration or an imported run file */
  load: LoadRequest;
  /** published by the Python cell after the user ran a fitness(trace) */
  fitnessCode: FitnessCode;
  /** asks the Python cell to show code (a run file or link brought it); it is not run */
  showCode: ShowCode;
}

export type EventName = keyof NotebookEvents;

export interface EventHub {
  on<K extends EventName>(name: K, f: (v: NotebookEvents[K]) => void): () => void;
  emit<K extends EventName>(name: K, v: NotebookEvents[K]): void;
  /** the last value emitted for `name`, if any (a cell mounted later can catch up) */
  last<K extends EventName>(name: K): NotebookEvents[K] | undefined;
}

/** Listeners and last values, one entry per event name (typed by the map, no casts). */
type Table = { [K in EventName]: { listeners: Set<(v: NotebookEvents[K]) => void>; last?: NotebookEvents[K] } };

export function createEventHub(): EventHub {
  const table: Partial<Table> = {};
  const entry = <K extends EventName>(name: K): Table[K] => (table[name] ??= { listeners: new Set() } as Table[K]);
  return {
    on(name, f) {
      const set = entry(name).listeners;
      set.add(f);
      return () => set.delete(f);
    },
    emit(name, v) {
      const e = entry(name);
      e.last = v;
      for (const f of e.listeners) f(v);
    },
    last(name) {
      return table[name]?.last;
    },
  };
}
