// A text alternative refreshed at most once a second: streaming plots and playing scenes
// change every frame, and a screen reader must not be flooded. A trailing call catches
// the last change; `now` runs at once (a new model, trajectory or pause).

export class OncePerSecond {
  private ranAt = -Infinity;
  private timer: ReturnType<typeof setTimeout> | null = null;

  constructor(private readonly run: () => void, private readonly ms = 1000) {}

  request(now = false): void {
    const wait = this.ms - (performance.now() - this.ranAt);
    if (!now && wait > 0) {
      this.timer ??= setTimeout(() => { this.timer = null; this.request(true); }, wait);
      return;
    }
    this.ranAt = performance.now();
    this.run();
  }

  dispose(): void {
    if (this.timer) clearTimeout(this.timer);
  }
}
