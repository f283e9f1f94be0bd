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
import { lang, t } from "../../i18n/index";
import { DEFAULT_LANGUAGE } from "../../i18n/languages";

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
  id: "code", title: t("code.title"), covers: t("code.covers"),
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
    const editor = new CodeEditor(ui.editorBox, starters, t("code.editorLabel"));
    const limit = el("small", "code-limit");
    limit.textContent = t("code.limit", { max: spec.maxLinkChars });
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
    para(t("code.prose1")),
    para(t("code.prose2")),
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
  tabs.setAttribute("aria-label", t("code.tabsLabel"));
  const notice = el("p", "code-notice");
  notice.setAttribute("role", "note");
  notice.hidden = true;
  const editorBox = el("div", "code-editor");
  const buttons = el("div", "button-row code-buttons");
  const runButton = namedButton(t("code.run"), "code-run");
  const stopButton = namedButton(t("code.stop"), "code-stop");
  stopButton.disabled = true;
  const starterButton = namedButton(t("code.starter"), "code-starter");
  starterButton.title = t("code.starterTitle");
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
  /** why Stop ended the worker, in the page's language (null: it was not ended by Stop) */
  private stopReason: string | null = null;

  constructor(private readonly ui: CodeUi, private readonly d: Description, private readonly ctx: CellContext,
    private readonly editor: CodeEditor, private readonly starters: Record<CodeEntry, string>, private readonly status: HTMLElement) {
    // the drive's scene and joint-angle plot (like the springs cell)
    const { view } = cellScene(ui.driveBox);
    view.setModel(d.model);
    topDown(view, d.model, 4.5);
    view.follow = true;
    const joints = Array.from({ length: d.model.bodies.length - 1 }, (_, j) => t("results.plots.joint", { n: j + 1 }));
    this.angles = ctx.plots.create(ui.driveBox, {
      title: t("code.plotTitle"), x: { label: t("results.plots.time"), unit: "s", min: 0 }, y: { label: t("code.plotAngle"), unit: "°" },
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
      // what it must return: pysim's words in English, the catalogue's in another language
      label.title = lang() === DEFAULT_LANGUAGE ? spec.entries[e]?.returns ?? "" : e === "drive" ? t("code.returnsDrive") : t("code.returnsFitness");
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
    ui.runButton.textContent = e === "drive" ? t("code.runDrive") : t("code.runFitness");
  };

  /** Code that came from elsewhere (this page's link, or a link or run file via showCode): shown, never run before Run. */
  foreignCode(): void {
    const spec = this.d.code;
    const showForeign = (e: CodeEntry, code: string, from: string): void => {
      this.editor.setText(e, code);
      this.choose(e);
      this.ui.notice.textContent = t("code.foreign", { from, signature: spec.entries[e]?.signature ?? e });
      this.ui.notice.hidden = false;
      this.ui.widget.dataset["foreign"] = "true";
    };
    const linked = this.ctx.url.get("code");
    if (linked) {
      try {
        const c = decodeCode(linked, spec.maxLinkChars);
        showForeign(c.entry, c.code, t("code.thisLink"));
      } catch (e) {
        this.status.classList.add("is-error");
        this.status.textContent = t("code.linkUnreadable", { problem: problemText(e) });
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
    this.stopReason = null;
    const code = this.editor.text;
    const which = this.entry;
    ui.runButton.disabled = true;
    ui.stopButton.disabled = false;
    ui.problem.hidden = true;
    ui.result.textContent = which === "drive" ? t("code.runningDrive") : t("code.runningFitness");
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
      const what = e.kind === "syntax" ? t("code.syntaxError") : e.kind === "return" ? t("code.refusedReturn") : t("code.error");
      const text = e.line === null ? t("code.failed", { what, message: e.message }) : t("code.failedAt", { what, line: e.line, message: e.message });
      this.fail(text, e.line, e.kind);
      this.setOutput({ stdout: e.stdout, stderr: [e.codeTraceback, e.stderr].filter(Boolean).join("\n") });
    } else if (e instanceof WorkerDiedError) {
      // the worker was ended by Stop: its reason in the page's words (the client's message is English)
      const reason = this.stopReason === null ? problemText(e) : t("code.workerStopped", { reason: this.stopReason });
      this.fail(t("code.workerEnded", { reason }), null, "stopped");
    } else if (e instanceof PythonError && e.pythonType === "KeyboardInterrupt") {
      this.fail(t("code.interrupted"), null, "stopped");
    } else {
      this.fail(problemText(e), null, "runtime");
    }
  }

  private showDrive(traj: CodeDrive): void {
    this.last = traj;
    this.setOutput(traj);
    this.view.setTrajectory(traj);
    this.view.player.play();
    const time = times(traj);
    for (let j = 0; j < traj.bodies - 1; j++) this.angles.setData(j, time, column(traj.jointAngle, traj, traj.bodies - 1, j, 0, 180 / Math.PI));
    const moved = headDistance(traj);
    this.ui.widget.dataset["headMoved"] = String(moved);
    this.ui.result.textContent = t("code.driveResult", { m: moved.toFixed(2), s: ((traj.frames - 1) * traj.dt).toFixed(1) });
    this.ctx.events.emit("trajectory", { cell: "code", trajectory: traj });
  }

  private showFitness(b: CodeBench, code: string): void {
    this.setOutput(null);
    const how = b.vectorised ? t("code.vectorised") : t("code.perFish");
    this.ui.result.textContent = t("code.fitnessResult", {
      population: b.population, how, custom: fmt(b.customSeconds), builtin: fmt(b.builtinSeconds), slowdown: b.slowdown.toFixed(1),
    });
    this.ui.widget.dataset["slowdown"] = String(b.slowdown);
    this.ctx.events.emit("fitnessCode", { code, slowdown: b.slowdown });
  }

  /** An evolution with the student's fitness: its output and errors show here. */
  evolutionOutput(): void {
    this.ctx.client.onProgress(({ record }) => {
      const o = record.codeOutput;
      if (!o || this.entry !== "fitness" || this.running) return;
      this.setOutput(o);
      this.ui.result.textContent = t("code.inEvolution", {
        iteration: record.iteration, s: fmt(o.seconds.fitness), how: o.vectorised ? t("code.vectorisedShort") : t("code.perFishShort"),
      });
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
      this.status.textContent = t("code.tooLong", { n: code.length, max });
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
      this.ui.result.textContent = t("code.stoppingInterrupt");
      const again = setInterval(() => {
        if (this.running === id) ctx.client.interrupt();
        else clearInterval(again);
      }, INTERRUPT_REPEAT_MS);
      setTimeout(() => {
        clearInterval(again);
        if (this.running === id) { this.stopReason = t("code.endedNoAnswer"); ctx.client.stopPython(this.stopReason); }
      }, INTERRUPT_GRACE_MS);
      return;
    }
    this.ui.result.textContent = t("code.stopping");
    this.stopReason = t("code.endedNotIsolated");
    ctx.client.stopPython(this.stopReason);
  };
}
