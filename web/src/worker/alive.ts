// The worker's life lock: while this worker lives it holds a Web Lock named after it
// (the page gives the name as the Worker's `name`). The page asks for the same lock and
// is granted it the moment the worker is gone, however it went (terminated, out of
// memory, closed), which is how the page learns of a death that sent no message.
/// <reference lib="webworker" />
declare const self: DedicatedWorkerGlobalScope;

/** Resolves once the lock is held (or at once where there are no Web Locks). */
export function holdLifeLock(): Promise<void> {
  const locks = self.navigator.locks as LockManager | undefined;
  if (!locks || !self.name) return Promise.resolve();
  return new Promise<void>((held) => {
    locks.request(self.name, () => {
      held();
      return new Promise<never>(() => {}); // kept until the worker ends
    }).catch(() => held());
  });
}

/** A fatal Pyodide error leaves Python unusable (every later call throws). */
export function isFatal(e: unknown): boolean {
  return typeof e === "object" && e !== null && (e as { pyodide_fatal_error?: unknown }).pyodide_fatal_error === true;
}

/** End this worker with an uncaught error the page sees (and replaces the worker). */
export function die(e: unknown): void {
  const text = e instanceof Error ? e.message : String(e);
  setTimeout(() => { throw new Error(`Python suffered a fatal error: ${text}`); }, 0);
}
