// A short-lived worker that makes this browser's Python snapshot (./snapshot.ts): it
// starts Pyodide in snapshot mode, copies its memory into Cache Storage, answers with a
// SnapshotOutcome and is ended, once the page has read the entry back (offline.ts). Its
// own Pyodide, never the notebook's: snapshot mode wraps the `js` module in
// path-recording proxies, which a session in use should not have.
/// <reference lib="webworker" />
import { importPyodide, pyodideOptions } from "./boot";
import { hasSnapshot, snapshotKey, writeSnapshot, type SnapshotOutcome } from "./snapshot";

declare const self: DedicatedWorkerGlobalScope;

async function make(): Promise<SnapshotOutcome> {
  const t0 = performance.now();
  const { mod, indexURL } = await importPyodide();
  const key = snapshotKey(indexURL, mod.version);
  if (await hasSnapshot(key)) return { kind: "kept" };
  const py = await mod.loadPyodide({ ...pyodideOptions(indexURL), _makeSnapshot: true });
  // A new Uint8Array of its own (a copy of the heap), never a view of shared memory.
  const bytes = py.makeMemorySnapshot() as Uint8Array<ArrayBuffer>;
  await writeSnapshot(key, bytes);
  return { kind: "saved", bytes: bytes.length, seconds: (performance.now() - t0) / 1000, key };
}

make().then(
  (outcome) => self.postMessage(outcome),
  (e: unknown) => self.postMessage({ kind: "off", why: e instanceof Error ? e.message : String(e) } satisfies SnapshotOutcome),
);
