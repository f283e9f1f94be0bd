// The evolution run's checkpoint in the browser (IndexedDB, plain API): one slot, the
// run as a pysim-run file (pysim.files, validated again by pysim on resume), saved
// after every iteration and offered for resume when the page opens again.
import type { Json } from "../protocol";

export interface Checkpoint {
  /** Date.now() when saved */
  savedAt: number;
  iteration: number;
  iterations: number;
  /** the pysim-run file (docs/run-file-schema.md) */
  file: Json;
}

const DB = "fish-swim";
const STORE = "checkpoints";
const KEY = "current";

let opening: Promise<IDBDatabase> | null = null;

function open(): Promise<IDBDatabase> {
  opening ??= new Promise<IDBDatabase>((resolve, reject) => {
    if (typeof indexedDB === "undefined") throw new Error("this browser has no IndexedDB");
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error("IndexedDB: cannot open"));
    req.onblocked = () => reject(new Error("IndexedDB: blocked by another tab"));
  });
  opening.catch(() => { opening = null; });
  return opening;
}

function run<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then((db) => new Promise<T>((resolve, reject) => {
    const tx = db.transaction(STORE, mode);
    const req = f(tx.objectStore(STORE));
    tx.oncomplete = () => resolve(req.result);
    tx.onerror = () => reject(tx.error ?? new Error("IndexedDB: transaction failed"));
    tx.onabort = () => reject(tx.error ?? new Error("IndexedDB: transaction aborted (storage full?)"));
  }));
}

function isCheckpoint(v: unknown): v is Checkpoint {
  if (typeof v !== "object" || v === null) return false;
  const c = v as Record<string, unknown>;
  return typeof c["savedAt"] === "number" && typeof c["iteration"] === "number"
    && typeof c["iterations"] === "number" && typeof c["file"] === "object" && c["file"] !== null;
}

/** The saved checkpoint, or null if there is none (or it is not one of ours). */
export async function loadCheckpoint(): Promise<Checkpoint | null> {
  const v = await run<unknown>("readonly", (s) => s.get(KEY));
  return isCheckpoint(v) ? v : null;
}

export function clearCheckpoint(): Promise<void> {
  return run("readwrite", (s) => s.delete(KEY)).then(() => undefined);
}

/**
 * Saves checkpoints one at a time, newest wins: while a save is in flight only the
 * latest waiting checkpoint is kept, so a fast run never queues stale copies.
 */
export class CheckpointWriter {
  private pending: Checkpoint | null = null;
  private busy: Promise<void> | null = null;
  /** the last error, if the last save failed (quota, private mode); shown by the cell */
  lastError: Error | null = null;
  saved = 0;

  save(cp: Checkpoint): Promise<void> {
    this.pending = cp;
    this.busy ??= this.drain();
    return this.busy;
  }

  /** Resolves when nothing is waiting to be written. */
  flush(): Promise<void> {
    return this.busy ?? Promise.resolve();
  }

  private async drain(): Promise<void> {
    while (this.pending) {
      const cp = this.pending;
      this.pending = null;
      try {
        await run("readwrite", (s) => s.put(cp, KEY));
        this.saved++;
        this.lastError = null;
      } catch (e) {
        this.lastError = e instanceof Error ? e : new Error(String(e));
      }
    }
    this.busy = null;
  }
}
