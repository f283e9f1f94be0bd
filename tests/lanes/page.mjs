// The smoke steps' code that runs inside the page (each engine's driver serialises a
// function and runs it there): every function here is self-contained (no outer variable)
// and takes one JSON argument. Long waits are polled from Node (smoke.mjs), so no single
// script call outlasts a driver's script timeout.
/** @typedef {import("./page").LaneOutcome} LaneOutcome */
/** @typedef {import("./page").LaneEvolutionApi} LaneEvolutionApi */
/** @typedef {import("./page").LaneWindow} LaneWindow */

/** The page's ready state: body[data-ready] (as tests/e2e/wait.ts waits for) and fishApp. */
export function readyState() {
  return document.body.dataset["ready"] === "true" && typeof /** @type {Partial<LaneWindow>} */ (window).fishApp === "object";
}

/** What this engine offers the app, and how Python started. */
export function engineFacts() {
  const gl = document.createElement("canvas").getContext("webgl2") ?? document.createElement("canvas").getContext("webgl");
  return {
    userAgent: navigator.userAgent,
    cores: navigator.hardwareConcurrency,
    webgl: gl !== null,
    serviceWorker: "serviceWorker" in navigator,
    isolated: crossOriginIsolated,
    pythonStart: /** @type {LaneWindow} */ (window).fishApp.client.pythonStart,
    controlled: navigator.serviceWorker.controller !== null,
  };
}

/** A key press, as a student's: a page touched before its service worker takes control is
 * not reloaded into cross-origin isolation (web/src/offline.ts), so the lane's steps keep
 * their page; the second visit, controlled from its start, shows whether the engine honours
 * the worker's COOP/COEP. */
export function touchPage() {
  window.dispatchEvent(new KeyboardEvent("keydown", { key: "Shift" }));
  return true;
}

/** Mount the springs cell and bring its scene on screen (scenes off screen are not drawn);
 * its draws so far and whether it has drawn once (its canvas is see-through until then). */
export async function showSprings() {
  await /** @type {LaneWindow} */ (window).fishApp.cell("springs");
  const view = /** @type {LaneWindow} */ (window).fishApp.view;
  view.canvas.scrollIntoView({ block: "center" });
  return { renders: view.renders, drawn: view.canvas.style.opacity === "" && view.renders > 0 };
}

/** Draw the springs scene now and read its pixels back (through a 2D canvas, in the same
 * task as the draw: the WebGL canvas keeps no drawing buffer): the share of the most
 * common colour and the number of colours (4 bits a channel). */
export function scenePixels() {
  const view = /** @type {LaneWindow} */ (window).fishApp.view;
  const before = view.renders;
  view.render();
  // The notebook's scene skips a draw while it thinks it is off screen (its
  // IntersectionObserver has not caught up yet): then there is nothing to read back.
  const drew = view.renders > before;
  const { width, height } = view.canvas;
  const c = document.createElement("canvas");
  c.width = width;
  c.height = height;
  const ctx = c.getContext("2d", { willReadFrequently: true });
  if (!ctx) throw new Error("no 2d context to read the scene back");
  ctx.drawImage(view.canvas, 0, 0);
  const px = ctx.getImageData(0, 0, width, height).data;
  /** @type {Map<number, number>} */
  const counts = new Map();
  for (let i = 0; i < px.length; i += 4) {
    const [r = 0, g = 0, b = 0] = px.subarray(i, i + 3);
    const key = ((r >> 4) << 8) | ((g >> 4) << 4) | (b >> 4);
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  const n = px.length / 4;
  return { drew, width, height, top: Math.max(...counts.values()) / n, colours: counts.size };
}

/** Swim the travelling wave (it plays at once); its frames, how far the head went, and
 * where the playback is. */
export async function swim() {
  const t = await /** @type {LaneWindow} */ (window).fishApp.swim();
  const view = /** @type {LaneWindow} */ (window).fishApp.view;
  view.player.speed = 1;
  view.player.play();
  const last = (t.frames - 1) * t.fish;
  return { frames: t.frames, moved: (t.head[last * 2] ?? NaN) - (t.head[0] ?? NaN), frame: view.player.frame, renders: view.renders, at: performance.now() };
}

/** Where the springs scene's playback is now, and how many times it has drawn. */
export function playback() {
  const view = /** @type {LaneWindow} */ (window).fishApp.view;
  return { frame: view.player.frame, renders: view.renders, playing: view.player.playing, at: performance.now() };
}

/** Mount the evolution cell (and scroll to it: the scene and the chart draw when seen). */
export async function showEvolution() {
  await /** @type {LaneWindow} */ (window).fishApp.cell("evolution");
  document.querySelector("#cell-evolution")?.scrollIntoView();
  return document.querySelector("#cell-evolution")?.getAttribute("data-mount") ?? null;
}

/** Type `value` into the evolution cell's box `name` and commit it (a change event). */
export function setEvolutionField(/** @type {{ name: string; value: string }} */ { name, value }) {
  const box = document.querySelector(`#cell-evolution input[name="${name}"]`);
  if (!(box instanceof HTMLInputElement)) throw new Error(`no input[name="${name}"] in the evolution cell`);
  box.value = value;
  box.dispatchEvent(new Event("change", { bubbles: true }));
}

/** The evolution cell's box `name`, as it shows now (the form redraws after pysim checks it). */
export function evolutionField(/** @type {string} */ name) {
  const box = document.querySelector(`#cell-evolution input[name="${name}"]`);
  return box instanceof HTMLInputElement ? box.value : null;
}

/** The pool's state: how many workers are asked for and in use, and each one's state. */
export function poolStatus() {
  const s = /** @type {LaneEvolutionApi} */ (/** @type {LaneWindow} */ (window).fishApp.cells["evolution"]).pool.status;
  return { using: s.using, target: s.target, states: s.states };
}

/** Press the evolution cell's button `name` (reset, run) if it is enabled; whether it was. */
export function pressEvolution(/** @type {string} */ name) {
  const b = document.querySelector(`#cell-evolution button[name="${name}"]`);
  if (!(b instanceof HTMLButtonElement)) throw new Error(`the evolution cell has no ${name} button`);
  if (b.disabled) return false;
  b.click();
  return true;
}

/** The run's state ("running", "done", ...). */
export function evolutionState() {
  return /** @type {LaneEvolutionApi} */ (/** @type {LaneWindow} */ (window).fishApp.cells["evolution"]).session.state;
}

/** The finished run's numbers, each as text (so -0 and NaN compare as the bits they are). */
export function evolutionBits() {
  const s = /** @type {LaneEvolutionApi} */ (/** @type {LaneWindow} */ (window).fishApp.cells["evolution"]).session;
  if (!s.best) throw new Error("no best individual after the run");
  const text = (/** @type {number[]} */ xs) => xs.map((x) => (Object.is(x, -0) ? "-0" : String(x)));
  return {
    best: text(s.history.best), mean: text(s.history.mean), phase: s.history.phase, bestSoFar: text(s.bestSoFar),
    genome: text(s.best.genome), perGoal: text(s.best.perGoal), fitness: text([s.best.fitness]),
  };
}

/** Mount the share cell, press "Copy link" and read the link it shows (its ?run= part). */
export async function copyLink() {
  await /** @type {LaneWindow} */ (window).fishApp.cell("share");
  const cell = document.querySelector("#cell-share");
  const copy = cell?.querySelector('button[name="copy"]');
  const field = cell?.querySelector('input[name="link"]');
  if (!(copy instanceof HTMLButtonElement) || !(field instanceof HTMLInputElement)) throw new Error("the share cell has no Copy link button or link field");
  copy.click();
  const link = field.value;
  const at = link.indexOf("?");
  if (at < 0) throw new Error(`the link field shows no link: "${link}" (${cell?.querySelector(".share-message")?.textContent ?? ""})`);
  return link.slice(at);
}

/** Note the snapshot's outcome once the page has kept it (it resolves in idle time). */
export function watchSnapshot() {
  void /** @type {LaneWindow} */ (window).fishApp.snapshot.then((o) => { /** @type {LaneWindow} */ (window).__laneSnapshot = o; });
}

/** The snapshot's outcome, or null while the page is still keeping it. */
export function snapshotOutcome() {
  return /** @type {LaneWindow} */ (window).__laneSnapshot ?? null;
}

/** The share cell's check of an opened link: "true" once its genome re-simulated to the
 * stored fitness, "false" if not, null while it runs; and the line it shows. */
export function shareCheck() {
  const check = document.querySelector("#cell-share .share-check");
  const message = document.querySelector("#cell-share .share-message")?.textContent ?? "";
  return { match: check?.getAttribute("data-match") ?? null, text: check?.textContent ?? "", message };
}
