// The evolution run's checkpoint in the browser (IndexedDB, plain API): one slot, the
// run as a pysim-run file (pysim.files, validated again by pysim on resume), saved
// after every iteration and offered for resume when the page opens again.
import type { Json } from "../protocol";
import { t } from "../i18n";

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
    if (typeof indexedDB === "undefined") throw new Error(t("evolution.checkpoints.missing"));
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error(t("evolution.checkpoints.cannotOpen")));
    req.onblocked = () => reject(new Error(t("evolution.checkpoints.blocked")));
  });
  opening.catch(() => { opening = null; });
  return opening;
}

function run<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then((db) => new Promise<T>((resolve, reject) => {
    const tx = db.transaction(STORE, mode);
    const req = f(tx.objectStore(STORE));
    tx.oncomplete = () => resolve(req.result);
    tx.onerror = () => reject(tx.error ?? new Error(t("evolution.checkpoints.failed")));
    tx.onabort = () => reject(tx.error ?? new Error(t("evolution.checkpoints.aborted")));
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
 * Why this page cannot keep checkpoints, in plain words, or null if it can: IndexedDB
 * missing or refusing to open (a private window, storage blocked for the site).
 */
export async function storageProblem(): Promise<string | null> {
  try {
    await open();
    return null;
  } catch (e) {
    return t("evolution.checkpoints.noStorage", { error: errorText(e) });
  }
}

/** A failed save in plain words: a full disk or quota named as such. */
export function saveProblem(e: unknown): string {
  const name = typeof e === "object" && e !== null ? (e as { name?: unknown }).name : undefined;
  if (name === "QuotaExceededError") return t("evolution.checkpoints.full");
  return t("evolution.checkpoints.refused", { error: errorText(e) });
}

function errorText(e: unknown): string {
  if (e instanceof Error || e instanceof DOMException) return e.name && e.name !== "Error" ? `${e.name}: ${e.message}` : e.message;
  return String(e);
}

/**
 * Saves checkpoints one at a time, newest wins: while a save is in flight only the
 * latest waiting checkpoint is kept, so a fast run never queues stale copies. After a
 * failed save checkpoints are off (`off` says why) until `restart()`: a full storage
 * stays full, and an older run's checkpoint is removed so no stale run is offered later.
 */
export class CheckpointWriter {
  private pending: Checkpoint | null = null;
  private busy: Promise<void> | null = null;
  /** why checkpoints are off, or null while they are saved */
  off: string | null = null;
  /** off for the whole page (no storage at all): restart() does not turn them on */
  private never = false;
  saved = 0;

  /** No storage in this browser: checkpoints stay off. */
  disable(reason: string): void {
    this.off = reason;
    this.never = true;
    this.pending = null;
  }

  /** A new run tries again (unless there is no storage at all). */
  restart(): void {
    if (!this.never) this.off = null;
  }

  save(cp: Checkpoint): Promise<void> {
    if (this.off) return Promise.resolve();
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
      } catch (e) {
        this.off = saveProblem(e);
        this.pending = null;
        await clearCheckpoint().catch(() => {});
      }
    }
    this.busy = null;
  }
}
