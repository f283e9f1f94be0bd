// The notebook's typed event hub (see NotebookEvents in ./cell.ts).
import type { EventHub, NotebookEvents } from "./cell";

export function createEventHub(): EventHub {
  const listeners = new Map<keyof NotebookEvents, Set<(v: never) => void>>();
  const last = new Map<keyof NotebookEvents, unknown>();
  return {
    on(name, f) {
      let set = listeners.get(name);
      if (!set) listeners.set(name, (set = new Set()));
      set.add(f);
      return () => set.delete(f);
    },
    emit(name, v) {
      last.set(name, v);
      for (const f of listeners.get(name) ?? []) (f as (x: unknown) => void)(v);
    },
    last<K extends keyof NotebookEvents>(name: K) {
      return last.get(name) as NotebookEvents[K] | undefined;
    },
  };
}
