// The genome service in Node, with a fake worker that counts what it is asked: one
// genome_view per genome however often it is asked, and forget() lets the answers go (the
// evolution bench empties it before each run, so that each run pays its replays).
import { expect, test } from "@playwright/test";
import type { WorkerClient } from "../../web/src/client";
import { GenomeService } from "../../web/src/genome/service";

function countingClient(): { client: WorkerClient; asked: string[] } {
  const asked: string[] = [];
  const fake = {
    call(fn: string): Promise<unknown> {
      asked.push(fn);
      return Promise.resolve({ trajectory: { frames: asked.length }, analysis: { n: asked.length } });
    },
  };
  return { client: fake as unknown as WorkerClient, asked };
}

test("one genome_view per genome until forget(); after it, the same genome is simulated again", async () => {
  const { client, asked } = countingClient();
  const s = new GenomeService(client);
  const g = { genome: [0.5, -0.25], groups: ["network"], fitness: 3 };
  const first = await s.trajectory(g);
  expect(await s.trajectory(g)).toBe(first);
  expect(await s.analysis(g, 3)).toEqual({ n: 1 });
  expect(asked).toEqual(["genome_view"]);
  s.forget();
  const again = await s.trajectory(g);
  expect(again).not.toBe(first);
  expect(asked).toEqual(["genome_view", "genome_view"]);
});
