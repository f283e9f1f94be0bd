// The evolution cell's scene: the current best swims towards the four goals at once
// (one fish per goal, seen from above), looping, while the evolution goes on. A new
// best replaces the replay; simulations never pile up (only the latest is waited for).
import type { GenomeService } from "../../genome/service";
import type { BestGenome, Description, EvolutionConfig, Trajectory } from "../../protocol";
import type { FishView } from "../../render/view";

export class ReplayScene {
  /** the trajectory shown (tests) */
  trajectory: Trajectory | null = null;
  private busy = false;
  private next: { best: BestGenome; config: EvolutionConfig } | null = null;

  constructor(private readonly view: FishView, private readonly d: Description,
    private readonly genomes: GenomeService, private readonly report: (e: unknown) => void) {
    view.setModel(d.model);
    view.follow = false;
    overview(view, d);
  }

  show(best: BestGenome, config: EvolutionConfig): void {
    this.next = { best, config };
    if (!this.busy) void this.drain();
  }

  clear(): void {
    this.next = null;
    this.trajectory = null;
    this.view.player.pause();
    this.view.setModel(this.d.model);
    overview(this.view, this.d);
  }

  /** A best waiting to be shown. A call, not `this.next`: show() sets it while drain()
   *  awaits, which the type checker's narrowing (from before the await) does not see. */
  private pending(): boolean { return this.next !== null; }

  private async drain(): Promise<void> {
    this.busy = true;
    while (this.next) {
      const { best, config } = this.next;
      this.next = null;
      try {
        // with its fitness: the results cell's analysis of the same best comes with it (one genome_view)
        const t = await this.genomes.trajectory({
          genome: best.genome, groups: config.groups, params: config.params, fitness: best.fitness,
        });
        if (this.pending()) continue; // a newer best arrived meanwhile
        this.trajectory = t;
        this.view.setTrajectory(t);
        this.view.player.loop = true;
        this.view.player.play();
      } catch (e) {
        this.report(e);
      }
    }
    this.busy = false;
  }
}

/** Seen from above, high enough for all four goals (SPEC §9: 10 m away). */
export function overview(view: FishView, d: Description): void {
  const r = Math.max(...d.model.goals.map(([x, y]) => Math.hypot(x, y)));
  view.camera.position.set(0, r * 2.6, 0.01);
  view.controls.target.set(0, 0, 0);
  view.camera.lookAt(0, 0, 0);
  view.controls.update();
  view.requestRender();
}
