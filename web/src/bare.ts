// The bare boot page (bare.html): a worker that only boots Python the way the app's worker
// does (./worker/boot.ts: Pyodide, numpy, pysim.zip, import pysim.api), with no notebook.
// It marks "python-ready" and sets body[data-ready] like the app, so scripts/bench-browser.mjs
// can time the app's ready against Pyodide's own speed on the same build and machine.
import type { WorkerMessage } from "./protocol";
import { must } from "./must";

const text = must(document.getElementById("status-text"), "#status-text");
/** [stage, progress, performance.now() in ms] as they arrive: the benchmark reads them. */
const stages: [string, number, number][] = [];
(window as unknown as { bareStages: typeof stages }).bareStages = stages;
const worker = new Worker(new URL("./worker/bare.ts", import.meta.url), { type: "module" });
worker.onmessage = (ev: MessageEvent<WorkerMessage>) => {
  const m = ev.data;
  if (m.kind === "stage") {
    stages.push([m.stage, m.progress, performance.now()]);
    text.textContent = m.text;
    if (m.stage === "ready") {
      performance.mark("python-ready");
      document.body.dataset["ready"] = "true";
    }
  } else if (m.kind === "error") {
    text.textContent = m.message;
    document.body.dataset["ready"] = "error";
  }
};
