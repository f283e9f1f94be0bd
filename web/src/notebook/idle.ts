// Idle time after the page is ready: where work that no one waits for at load goes, so
// it never competes with start-up (one main thread, one worker).

/** Resolves once the browser is idle (requestIdleCallback; a short timeout where there is none). */
export function whenIdle(timeoutMs = 2000): Promise<void> {
  return new Promise((resolve) => {
    if (typeof requestIdleCallback === "function") requestIdleCallback(() => resolve(), { timeout: timeoutMs });
    else setTimeout(resolve, 50);
  });
}

/** idle() for CellContext: the first idle period after `ready` has resolved. */
export function idleAfter(ready: Promise<unknown>): () => Promise<void> {
  return () => ready.then(() => whenIdle());
}
