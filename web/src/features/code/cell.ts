// Cell "Your own drive / fitness": the student writes Python, `drive(t, obs) -> z` (a
// hand-written controller, replayed in a scene with the joint angles) or
// `fitness(trace) -> float` (offered to the evolution cell as "use my fitness"). The code
// runs in the worker against pysim's public API (pysim.usercode via code.drive /
// code.check), never on this thread. Starters, what each must return and the link's code
// limit come from pysim (describe().code). Code from a link or a run file is shown with a
// notice and never runs before Run. Stop interrupts Python where the page is cross-origin
// isolated, and otherwise ends the worker (the page replaces it, as after a crash).
import { PythonError, UserCodeError, WorkerDiedError, problemText } from "../../client";
import "./code.css";
import { decodeCode, encodeCode } from "./link";
import type { Cell, CellContext } from "../../notebook/cell";
import type { Plot } from "../../plot/plot";
import type { FishView } from "../../render/view";
import type { CodeEditor } from "./editor";
import { el, namedButton } from "../../notebook/dom";
import { para } from "../../notebook/math";
import { fmt } from "../../notebook/params";
import { cellScene, topDown } from "../../notebook/scene";
import { column, headDistance, times } from "../../notebook/sim";
import { OKABE_ITO } from "../../plot/palette";
import type { CodeBench, CodeDrive, CodeEntry, CodeOutput, Description } from "../../protocol";
import { cycle } from "../../must";

const ENTRIES: readonly CodeEntry[] = ["drive", "fitness"];
const JOINT_COLOURS = [OKABE_ITO.vermillion, OKABE_ITO.skyBlue, OKABE_ITO.yellow, OKABE_ITO.bluishGreen, OKABE_ITO.reddishPurple] as const;
/** How long an interrupted run may take to answer before its worker is ended (ms). */
// How long Stop waits for Python to answer an interrupt before it ends the worker: the
// code's request may be queued behind other work (idle-time simulations), so the
// interrupt is written again every INTERRUPT_REPEAT_MS until the request settles.
const INTERRUPT_GRACE_MS = 10_000;
const INTERRUPT_REPEAT_MS = 200;
/** Random genomes the fitness is tried on (× 4 goals) to measure its slowdown. */
const BENCH_POPULATION = 4;

/** What the Python cell exposes (window.fishApp.cells.code). */
export interface CodeApi {
  editor: CodeEditor;
  view: FishView;
  angles: Plot;
  run: () => Promise<void>;
  stop: () => void;
  readonly last: CodeDrive | null;
  choose: (e: CodeEntry) => void;
}

export const codeCell: Cell<CodeApi> = {
  id: "code", title: "Your own drive / fitness", covers: "Python",
  eager: (url) => Boolean(url.get("code")),
  async mount({ prose: proseEl, widget, status }, ctx) {
    prose(proseEl);
    const ui = frame(widget);
    widget.dataset["state"] = "loading";
    const d = await ctx.description;
    const spec = d.code;
    const starters = Object.fromEntries(ENTRIES.map((e) => [e, spec.entries[e]?.starter ?? ""])) as Record<CodeEntry, string>;
    // CodeMirror comes with this cell (its own chunk), not with the page's first load
    const { CodeEditor } = await import("./editor");
    const editor = new CodeEditor(ui.editorBox, starters, "Python code");
    const limit = el("small", "code-limit");
    limit.textContent = `A share link carries at most ${spec.maxLinkChars} characters of code.`;
    ui.buttons.append(limit);
    const py = new PythonCell(ui, d, ctx, editor, starters, status);
    py.entrySwitch();
    py.foreignCode();
    py.evolutionOutput();
    ui.runButton.addEventListener("click", () => { void py.run(); });
    ui.stopButton.addEventListener("click", py.stop);
    widget.dataset["state"] = "idle";
    return {
      api: { editor, view: py.view, angles: py.angles, run: py.run, stop: py.stop, get last() { return py.last; }, choose: py.choose },
      dispose() { editor.dispose(); py.view.dispose(); },
    };
  },
};

function prose(box: HTMLElement): void {
  box.append(
    para("Write the fish's brain or its reward yourself, in Python. `drive(t, obs)` gets the time (s) and the network's inputs (SPEC §6, by name) and returns three values $z \\in [-1, 1]$, one per spring pair. `fitness(trace)` gets one trial's recorded quantities (head position, distances, $f_D$, $f_T$, joint angles, spring forces) and returns a number; the evolution cell can use it in place of eq. 10."),
    para("Reward only speed, only facing the goal, or punish bending, and watch what evolves: an optimiser finds whatever your fitness pays for, including what you did not mean (“specification gaming”)."),
  );
}

/** The cell's elements: the tabs, a notice for foreign code, the editor, the buttons, the output, the drive's box. */
interface CodeUi {
  widget: HTMLElement; tabs: HTMLElement; notice: HTMLElement; editorBox: HTMLElement; buttons: HTMLElement;
  runButton: HTMLButtonElement; stopButton: HTMLButtonElement; starterButton: HTMLButtonElement;
  result: HTMLElement; problem: HTMLElement; stdout: HTMLElement; stderr: HTMLElement; notes: HTMLElement; driveBox: HTMLElement;
}

function frame(widget: HTMLElement): CodeUi {
  const tabs = el("div", "code-tabs");
  tabs.setAttribute("role", "radiogroup");
  tabs.setAttribute("aria-label", "which function to write");
  const notice = el("p", "code-notice");
  notice.setAttribute("role", "note");
  notice.hidden = true;
  const editorBox = el("div", "code-editor");
  const buttons = el("div", "button-row code-buttons");
  const runButton = namedButton("▶ Run", "code-run");
  const stopButton = namedButton("■ Stop", "code-stop");
  stopButton.disabled = true;
  const starterButton = namedButton("starter", "code-starter");
  starterButton.title = "put the starter back (Ctrl+Z undoes it)";
  buttons.append(runButton, stopButton, starterButton);
  const out = el("div", "code-output");
  out.setAttribute("aria-live", "polite");
  const result = el("p", "code-result");
  const problem = el("p", "code-error");
  problem.setAttribute("role", "alert");
  problem.hidden = true;
  const stdout = el("pre", "code-stdout");
  const stderr = el("pre", "code-stderr");
  const notes = el("ul", "code-notes");
  out.append(problem, result, notes, stdout, stderr);
  const driveBox = el("div", "code-drive");
  widget.append(tabs, notice, editorBox, buttons, out, driveBox);
  return { widget, tabs, notice, editorBox, buttons, runButton, stopButton, starterButton, result, problem, stdout, stderr, notes, driveBox };
}

/** The Python cell at work: which function is written, running it, stopping it, showing what it did. */
class PythonCell {
  entry: CodeEntry = "drive";
  /** the drive last run (its trajectory) */
  last: CodeDrive | null = null;
  readonly view: FishView;
  readonly angles: Plot;
  private running = 0; // id of the run in progress (0: none)
  private nextRun = 1;
  private radios: HTMLInputElement[] = [];

  constructor(private readonly ui: CodeUi, private readonly d: Description, private readonly ctx: CellContext,
    private readonly editor: CodeEditor, private readonly starters: Record<CodeEntry, string>, private readonly status: HTMLElement) {
    // the drive's scene and joint-angle plot (like the springs cell)
    const { view } = cellScene(ui.driveBox);
    view.setModel(d.model);
    topDown(view, d.model, 4.5);
    view.follow = true;
    const joints = Array.from({ length: d.model.bodies.length - 1 }, (_, j) => `joint ${j + 1}`);
    this.angles = ctx.plots.create(ui.driveBox, {
      title: "joint angles φ_j", x: { label: "time", unit: "s", min: 0 }, y: { label: "angle", unit: "°" },
      series: joints.map((name, j) => ({ name, colour: cycle(JOINT_COLOURS, j) })), height: "8rem",
    });
    view.onFrame((f) => { if (this.last) this.angles.setCursor(f * this.last.dt); });
    this.view = view;
  }

  /** The entry switch (drive or fitness) and the starter button. */
  entrySwitch(): void {
    const spec = this.d.code;
    this.radios = ENTRIES.map((e) => {
      const label = el("label", "code-tab");
      const r = document.createElement("input");
      r.type = "radio";
      r.name = "code-entry";
      r.value = e;
      r.checked = e === this.entry;
      r.addEventListener("change", () => { if (r.checked) this.choose(e); });
      label.append(r, ` ${spec.entries[e]?.signature ?? e}`);
      label.title = spec.entries[e]?.returns ?? "";
      this.ui.tabs.append(label);
      return r;
    });
    this.choose("drive");
    this.ui.starterButton.addEventListener("click", () => { this.editor.setText(this.entry, this.starters[this.entry]); this.editor.markLine(null); });
  }

  readonly choose = (e: CodeEntry): void => {
    const { ui } = this;
    this.entry = e;
    for (const r of this.radios) r.checked = r.value === e;
    this.editor.show(e);
    this.editor.markLine(null);
    ui.driveBox.hidden = e !== "drive";
    ui.widget.dataset["entry"] = e;
    ui.runButton.textContent = e === "drive" ? "▶ Run (swim)" : "▶ Run (try on one trial)";
  };

  /** Code that came from elsewhere (this page's link, or a link or run file via showCode): shown, never run before Run. */
  foreignCode(): void {
    const spec = this.d.code;
    const showForeign = (e: CodeEntry, code: string, from: string): void => {
      this.editor.setText(e, code);
      this.choose(e);
      this.ui.notice.textContent = `${from} carries Python code (${spec.entries[e]?.signature ?? e}). It runs only when you press Run: read it first.`;
      this.ui.notice.hidden = false;
      this.ui.widget.dataset["foreign"] = "true";
    };
    const linked = this.ctx.url.get("code");
    if (linked) {
      try {
        const c = decodeCode(linked, spec.maxLinkChars);
        showForeign(c.entry, c.code, "This link");
      } catch (e) {
        this.status.classList.add("is-error");
        this.status.textContent = `The link's code could not be read: ${(e as Error).message}. The starters are shown instead.`;
      }
    }
    this.ctx.events.on("showCode", (c) => showForeign(c.entry, c.code, c.from));
  }

  private setOutput(o: Partial<CodeOutput> | null): void {
    const { stdout, stderr, notes } = this.ui;
    stdout.textContent = o?.stdout ?? "";
    stdout.hidden = !o?.stdout;
    stderr.textContent = o?.stderr ?? "";
    stderr.hidden = !o?.stderr;
    notes.replaceChildren(...(o?.notes ?? []).map((n) => { const li = el("li", ""); li.textContent = n; return li; }));
  }

  private fail(text: string, line: number | null, kind: string): void {
    const { problem } = this.ui;
    problem.textContent = text;
    problem.hidden = false;
    problem.dataset["kind"] = kind;
    if (line === null) delete problem.dataset["line"];
    else problem.dataset["line"] = String(line);
    this.editor.markLine(line);
    this.ui.widget.dataset["state"] = kind === "stopped" ? "stopped" : "error";
  }

  readonly run = async (): Promise<void> => {
    if (this.running) return;
    const { ui, ctx } = this;
    const id = (this.running = this.nextRun++);
    const code = this.editor.text;
    const which = this.entry;
    ui.runButton.disabled = true;
    ui.stopButton.disabled = false;
    ui.problem.hidden = true;
    ui.result.textContent = which === "drive" ? "running your drive…" : "trying your fitness on one trial…";
    this.setOutput(null);
    this.editor.markLine(null);
    ui.widget.dataset["state"] = "running";
    ui.notice.hidden = true;
    delete ui.widget.dataset["foreign"];
    this.shareable(which, code);
    try {
      // compile first (nothing runs): a syntax error comes back at once, with its line
      await ctx.client.call("code_check", { entry: which, code });
      if (which === "drive") this.showDrive(await ctx.client.call("code_drive", { code }));
      else this.showFitness(await ctx.client.call("code_bench", { code, population: BENCH_POPULATION }), code);
      ui.widget.dataset["state"] = "done";
    } catch (e) {
      ui.result.textContent = "";
      this.explain(e);
    } finally {
      if (this.running === id) this.running = 0;
      ui.runButton.disabled = false;
      ui.stopButton.disabled = true;
    }
  };

  private explain(e: unknown): void {
    if (e instanceof UserCodeError) {
      const where = e.line === null ? "" : ` (line ${e.line})`;
      const what = e.kind === "syntax" ? "Syntax error" : e.kind === "return" ? "Refused return" : "Error";
      this.fail(`${what}${where}: ${e.message}`, e.line, e.kind);
      this.setOutput({ stdout: e.stdout, stderr: [e.codeTraceback, e.stderr].filter(Boolean).join("\n") });
    } else if (e instanceof WorkerDiedError) {
      this.fail(`Stopped. ${e.message}. The page started a new Python worker; the other cells wait for it`
        + " (an evolution run that was in the old one can be resumed from its checkpoint).", null, "stopped");
    } else if (e instanceof PythonError && e.pythonType === "KeyboardInterrupt") {
      this.fail("Stopped: your code was interrupted (KeyboardInterrupt).", null, "stopped");
    } else {
      this.fail(problemText(e), null, "runtime");
    }
  }

  private showDrive(t: CodeDrive): void {
    this.last = t;
    this.setOutput(t);
    this.view.setTrajectory(t);
    this.view.player.play();
    const time = times(t);
    for (let j = 0; j < t.bodies - 1; j++) this.angles.setData(j, time, column(t.jointAngle, t, t.bodies - 1, j, 0, 180 / Math.PI));
    const moved = headDistance(t);
    this.ui.widget.dataset["headMoved"] = String(moved);
    this.ui.result.textContent = `your drive: head moved ${moved.toFixed(2)} m in ${((t.frames - 1) * t.dt).toFixed(1)} s.`;
    this.ctx.events.emit("trajectory", { cell: "code", trajectory: t });
  }

  private showFitness(b: CodeBench, code: string): void {
    this.setOutput(null);
    const how = b.vectorised ? "once over the whole batch (vectorised)" : "once per fish (not vectorised: slower)";
    this.ui.result.textContent = `your fitness ran on ${b.population} random genomes × 4 goals, ${how}: `
      + `${fmt(b.customSeconds)} s against ${fmt(b.builtinSeconds)} s for SPEC §9's, ${b.slowdown.toFixed(1)}× its time. `
      + "The evolution cell can now use it (“use my fitness”).";
    this.ui.widget.dataset["slowdown"] = String(b.slowdown);
    this.ctx.events.emit("fitnessCode", { code, slowdown: b.slowdown });
  }

  /** An evolution with the student's fitness: its output and errors show here. */
  evolutionOutput(): void {
    this.ctx.client.onProgress(({ record }) => {
      const o = record.codeOutput;
      if (!o || this.entry !== "fitness" || this.running) return;
      this.setOutput(o);
      this.ui.result.textContent = `your fitness in the evolution, iteration ${record.iteration}: ${fmt(o.seconds.fitness)} s in it `
        + `(${o.vectorised ? "vectorised" : "per fish"}).`;
    });
    this.ctx.client.onError((e) => {
      if (!(e instanceof UserCodeError) || e.field !== "config.fitnessCode") return;
      this.choose("fitness");
      this.explain(e);
    });
  }

  /** The code just run goes into the page's URL (so into share links), within pysim's limit. */
  private shareable(which: CodeEntry, code: string): void {
    const { ctx } = this;
    const max = this.d.code.maxLinkChars;
    if (code === this.starters[which]) { ctx.url.set("code", ""); return; }
    if (code.length > max) {
      ctx.url.set("code", "");
      this.status.textContent = `Your code (${code.length} characters) is longer than a link may carry (${max}); share links will not include it.`;
      return;
    }
    ctx.url.set("code", encodeCode({ entry: which, code }));
  }

  readonly stop = (): void => {
    if (!this.running) return;
    const { ctx } = this;
    const id = this.running;
    this.ui.stopButton.disabled = true;
    if (ctx.client.interrupt()) {
      this.ui.result.textContent = "stopping (KeyboardInterrupt sent to Python)…";
      const again = setInterval(() => {
        if (this.running === id) ctx.client.interrupt();
        else clearInterval(again);
      }, INTERRUPT_REPEAT_MS);
      setTimeout(() => {
        clearInterval(again);
        if (this.running === id) ctx.client.stopPython("it did not answer an interrupt, so it was ended");
      }, INTERRUPT_GRACE_MS);
      return;
    }
    this.ui.result.textContent = "stopping…";
    ctx.client.stopPython("it was ended to stop your code (this page is not cross-origin isolated, so Python cannot be interrupted in place)");
  };
}
