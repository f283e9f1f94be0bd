// The page pool's two rules, in Node: the default number of workers from the device, and
// the chunks of whole genomes (the same as pysim.parallel.chunks).
import { expect, test } from "@playwright/test";
import { chunks, defaultWorkers } from "../../web/src/features/evolution/pool";

test("default W: min(cores - 1, 4), at least 1; 1 below 4 GB of device memory", () => {
  const w = (hardwareConcurrency?: number, deviceMemory?: number): number =>
    defaultWorkers({ ...(hardwareConcurrency === undefined ? {} : { hardwareConcurrency }), ...(deviceMemory === undefined ? {} : { deviceMemory }) });
  expect([w(1), w(2), w(4), w(5), w(16), w(undefined)]).toEqual([1, 1, 3, 4, 4, 1]);
  expect([w(8, 2), w(8, 0.5), w(8, 4), w(8, 8), w(8)]).toEqual([1, 1, 4, 4, 4]);
});

test("chunks: near-equal, whole genomes, in order, the first ones one larger", () => {
  expect(chunks(50, 2)).toEqual([[0, 25], [25, 50]]);
  expect(chunks(50, 3)).toEqual([[0, 17], [17, 34], [34, 50]]);
  expect(chunks(5, 8)).toEqual([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5]]); // no empty chunk
  expect(chunks(4, 1)).toEqual([[0, 4]]);
});
