// The bare page's worker (see ../bare.ts): boot() and nothing else, reporting the same
// stages as the app's worker. Used only to measure; the app never loads it.
/// <reference lib="webworker" />
import type { WorkerMessage } from "../protocol";
import { boot } from "./boot";

declare const self: DedicatedWorkerGlobalScope;
const post = (m: WorkerMessage): void => self.postMessage(m);

// Pyodide's own speed: never from a stored snapshot (worker/snapshot.ts).
boot((stage, progress, text) => post({ kind: "stage", stage, progress, text }), { useSnapshot: false }).then(
  (p) => post({ kind: "stage", stage: "ready", progress: 1, text: `Python ready (pysim ${p.version})` }),
  (e: unknown) => post({ kind: "error", id: null, message: String(e), pythonType: null, traceback: null, field: null }),
);
