// The checks a stored Python snapshot passes before Pyodide sees it (web/src/worker/
// snapshot.ts), in Node: a real snapshot of this Pyodide (made here by Pyodide under Node,
// as the page's snapshot worker makes it) passes, and each kind of spoilt one is refused
// with what is wrong with it.
import { join } from "node:path";
import { expect, test } from "@playwright/test";
import { reseedRandom, snapshotKey, snapshotProblem } from "../../web/src/worker/snapshot";
import { must } from "./must";

const INDEX = join(process.cwd(), "node_modules", "pyodide") + "/";

test("a real snapshot passes; short, foreign and ragged ones are refused", async () => {
  const { loadPyodide, version } = (await import(join(INDEX, "pyodide.mjs"))) as typeof import("pyodide");
  const py = await loadPyodide({ indexURL: INDEX, _makeSnapshot: true, stdout: () => {}, stderr: () => {} });
  const real = py.makeMemorySnapshot();
  expect(snapshotProblem(real)).toBeNull();
  const heap = real.length - new DataView(real.buffer, real.byteOffset).getUint32(4, true);
  // Pyodide 0.27.7's initial memory is 320 pages (20 MiB): what snapshotProblem requires
  expect(heap % 65536).toBe(0);
  expect(heap).toBeGreaterThanOrEqual(320 * 65536);

  expect(snapshotProblem(real.subarray(0, 4096))).toBe("4096 bytes, fewer than Pyodide's initial memory");
  const foreign = real.slice();
  foreign[0] = must(foreign[0], "the first byte") ^ 0xff;
  expect(snapshotProblem(foreign)).toBe("not a Pyodide snapshot (no magic number)");
  const ragged = real.subarray(0, real.length - 100);
  expect(snapshotProblem(ragged)).toMatch(/^its heap of \d+ bytes is not whole Wasm pages of at least 20971520$/);

  expect(snapshotKey("https://example.org/fish/pyodide/", version))
    .toBe("https://example.org/fish/python-snapshot/pyodide-0.27.7-format1.bin");
});

test("restored twice, Python draws the same random numbers until reseedRandom reseeds it", async () => {
  const { loadPyodide } = (await import(join(INDEX, "pyodide.mjs"))) as typeof import("pyodide");
  const quiet = { indexURL: INDEX, stdout: () => {}, stderr: () => {} };
  const snapshot = (await loadPyodide({ ...quiet, _makeSnapshot: true })).makeMemorySnapshot();
  const draws = [];
  for (let i = 0; i < 2; i++) {
    const py = await loadPyodide({ ...quiet, _loadSnapshot: snapshot.slice() });
    const frozen = py.runPython("import random; random.random()") as number;
    reseedRandom(py);
    draws.push({ frozen, reseeded: py.runPython("random.random()") as number });
  }
  // start-up imports random, so its state is in the snapshot
  expect(draws[0]?.frozen).toBe(draws[1]?.frozen);
  expect(draws[0]?.reseeded).not.toBe(draws[1]?.reseeded);
});
