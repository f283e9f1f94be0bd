// Python's memory after start-up, kept in this browser so a later visit skips that
// start-up (docs/choices.md, "Python snapshot"). Pyodide 0.27's memory snapshot: its
// Wasm heap (~20 MB) right after loadPyodide, before numpy (a snapshot cannot hold loaded
// shared libraries). Made by ./snapshot-maker.ts in idle time after a visit; read by
// ./boot.ts at the next start. It lives in Cache Storage under one key per Pyodide
// release, and any snapshot that fails to restore is deleted and Python starts as usual.

import type { PyodideInterface } from "pyodide";
import type { PyProxy } from "pyodide/ffi";

/** Cache Storage's cache for it (not the service worker's precache: Workbox owns that). */
export const SNAPSHOT_CACHE = "fish-python-snapshot";
/** Bumped when what goes into a snapshot changes (./boot.ts's pyodideOptions). */
const FORMAT = 1;
/** Response header holding the snapshot's length in bytes: a short read is refused. */
const LENGTH_HEADER = "x-snapshot-bytes";

/** The snapshot's cache key for this Pyodide release, under the app's base URL. */
export function snapshotKey(indexURL: string, pyodideVersion: string): string {
  return new URL(`../python-snapshot/pyodide-${pyodideVersion}-format${FORMAT}.bin`, indexURL).href;
}

/** What the page learns from ./snapshot-maker.ts (and waits for in tests and the bench). */
export type SnapshotOutcome =
  | { kind: "saved"; bytes: number; seconds: number; key: string } // key: where it is stored
  | { kind: "kept" } // a snapshot for this release was already stored
  | { kind: "off"; why: string }; // no Cache Storage, storage full, or Pyodide refused

/** The snapshot's cache where this context has Cache Storage (a secure context), else
 * null; with `create` false, also null while no snapshot was ever stored (a first visit
 * leaves no empty cache behind). */
async function openCache(create: boolean): Promise<Cache | null> {
  if (typeof caches === "undefined") return null;
  try {
    if (!create && !(await caches.has(SNAPSHOT_CACHE))) return null;
    return await caches.open(SNAPSHOT_CACHE);
  } catch {
    return null;
  }
}

// Pyodide 0.27's snapshot layout: a header (u32 magic, u32 header length, ...) then the
// Wasm heap, whole 64 KiB pages. Checked before Pyodide sees it: given a heap smaller
// than the module's initial memory (320 pages, 20 MiB, in 0.27.7), loadPyodide logs a
// LinkError and never settles.
const MAGIC = 1886286592;
const PAGE = 65536;
const MIN_HEAP = 320 * PAGE;

/** Why `bytes` cannot be a snapshot Pyodide would restore, or null if it may be one. */
export function snapshotProblem(bytes: Uint8Array): string | null {
  if (bytes.length < 8 + MIN_HEAP) return `${bytes.length} bytes, fewer than Pyodide's initial memory`;
  const head = new DataView(bytes.buffer, bytes.byteOffset, 8);
  if (head.getUint32(0, true) !== MAGIC) return "not a Pyodide snapshot (no magic number)";
  const heap = bytes.length - head.getUint32(4, true);
  if (heap < MIN_HEAP || heap % PAGE !== 0) return `its heap of ${heap} bytes is not whole Wasm pages of at least ${MIN_HEAP}`;
  return null;
}

/** The stored snapshot for `key`, or null if there is none or it cannot be read whole. */
export async function readSnapshot(key: string): Promise<Uint8Array | null> {
  const cache = await openCache(false);
  const res = await cache?.match(key).catch(() => undefined);
  if (!res) return null;
  const bytes = new Uint8Array(await res.arrayBuffer());
  if (String(bytes.length) !== res.headers.get(LENGTH_HEADER)) {
    await dropSnapshot(key);
    return null;
  }
  return bytes;
}

/** Whether a snapshot is stored under `key`, without reading it. */
export async function hasSnapshot(key: string): Promise<boolean> {
  const cache = await openCache(false);
  return Boolean(await cache?.match(key).catch(() => undefined));
}

/** Store `bytes` under `key`, deleting the snapshots of other releases first. Throws if
 * the browser refuses (no Cache Storage, quota). */
export async function writeSnapshot(key: string, bytes: Uint8Array<ArrayBuffer>): Promise<void> {
  const cache = await openCache(true);
  if (!cache) throw new Error("this browser gives the page no Cache Storage");
  for (const old of await cache.keys()) if (old.url !== key) await cache.delete(old);
  await cache.put(key, new Response(bytes, {
    headers: { "content-type": "application/octet-stream", [LENGTH_HEADER]: String(bytes.length) },
  }));
}

/** Forget the snapshot under `key` (it did not restore). */
export async function dropSnapshot(key: string): Promise<void> {
  const cache = await openCache(false);
  await cache?.delete(key).catch(() => false);
}

/** A snapshot freezes the random module's state if start-up imported it: every restored
 * visit would draw the same numbers. Reseed it from the OS (Python's own default). */
export function reseedRandom(py: PyodideInterface): void {
  type Modules = PyProxy & { get(name: string): (PyProxy & { seed(): void }) | undefined };
  const sys = py.pyimport("sys") as PyProxy & { modules: Modules };
  const modules = sys.modules;
  const random = modules.get("random");
  random?.seed();
  random?.destroy();
  modules.destroy();
  sys.destroy();
}
