// Cell "Your own drive / fitness": the student writes Python, `drive(t, obs) -> z` (a
// hand-written controller, replayed in a scene with the joint angles) or
// `fitness(trace) -> float` (offered to the evolution cell as "use my fitness"). The code
// runs in the worker against pysim's public API (pysim.usercode via code.drive /
// code.check), never on this thread. Starters, what each must return and the link's code
// limit come from pysim (describe().code). Code from a link or a run file is shown with a
// notice and never runs before Run. Stop interrupts Python where the page is cross-origin
// isolated, and otherwise ends the worker (the page replaces it, as after a crash).
import { PythonError, UserCodeError, WorkerDiedError, problemText } from "../client";
import "../code/code.css";
import "../code/events";
import { decodeCode, encodeCode } from "../code/link";
import type { Cell } from "../notebook/cell";
import { el, namedButton } from "../notebook/dom";
import { para } from "../notebook/math";
import { fmt } from "../notebook/params";
import { cellScene, topDown } from "../notebook/scene";
import { column, headDistance, times } from "../notebook/sim";
import { OKABE_ITO } from "../plot/palette";
import type { CodeBench, CodeDrive, CodeEntry, CodeOutput } from "../protocol";

const ENTRIES: readonly CodeEntry[] = ["drive", "fitness"];
const JOINT_COLOURS = [OKABE_ITO.vermillion, OKABE_ITO.skyBlue, OKABE_ITO.yellow, OKABE_ITO.bluishGreen, OKABE_ITO.reddishPurple];
/** How long an interrupted run may take to answer before its worker is ended (ms). */
// How long Stop waits for Python to answer an interrupt before it ends the worker: the
// code's request may be queued behind other work (idle-time simulations), so the
// interrupt is written again every INTERRUPT_REPEAT_MS until the request settles.
const INTERRUPT_GRACE_MS = 10_000;
const INTERRUPT_REPEAT_MS = 200;
/** Random genomes the fitness is tried on (× 4 goals) to measure its slowdown. */
const BENCH_POPULATION = 4;

export const codeCell: Cell = {
  id: "code", title: "Your own drive / fitness", covers: "Python",
  eager: (url) => Boolean(url.get("code")),
  async mount({ prose, widget, status }, ctx) {
    prose.append(
      para("Write the fish's brain or its reward yourself, in Python. <code>drive(t, obs)</code> gets the time (s) and the network's inputs (SPEC §6, by name) and returns three values $z \\in [-1, 1]$, one per spring pair. <code>fitness(trace)</code> gets one trial's recorded quantities (head position, distances, $f_D$, $f_T$, joint angles, spring forces) and returns a number; the evolution cell can use it in place of eq. 10."),
      para("Reward only speed, only facing the goal, or punish bending, and watch what evolves: an optimiser finds whatever your fitness pays for, including what you did not mean (“specification gaming”)."),
    );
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
    widget.dataset["state"] = "loading";

    const d = await ctx.description;
    const spec = d.code;
    const starters = Object.fromEntries(ENTRIES.map((e) => [e, spec.entries[e]?.starter ?? ""])) as Record<CodeEntry, string>;
    // CodeMirror comes with this cell (its own chunk), not with the page's first load
    const { CodeEditor } = await import("../code/editor");
    const editor = new CodeEditor(editorBox, starters, "Python code");
    const limit = el("small", "code-limit");
    limit.textContent = `A share link carries at most ${spec.maxLinkChars} characters of code.`;
    buttons.append(limit);

    // ---- the drive's scene and joint-angle plot (like the springs cell)
    const { view } = cellScene(driveBox);
    view.setModel(d.model);
    topDown(view, d.model, 4.5);
    view.follow = true;
    const joints = Array.from({ length: d.model.bodies.length - 1 }, (_, j) => `joint ${j + 1}`);
    const angles = ctx.plots.create(driveBox, {
      title: "joint angles φ_j", x: { label: "time", unit: "s", min: 0 }, y: { label: "angle", unit: "°" },
      series: joints.map((name, j) => ({ name, colour: JOINT_COLOURS[j % JOINT_COLOURS.length]! })), height: "8rem",
    });
    let last: CodeDrive | null = null;
    view.onFrame((f) => { if (last) angles.setCursor(f * last.dt); });

    // ---- the entry switch
    let entry: CodeEntry = "drive";
    const radios = ENTRIES.map((e) => {
      const label = el("label", "code-tab");
      const r = document.createElement("input");
      r.type = "radio";
      r.name = "code-entry";
      r.value = e;
      r.checked = e === entry;
      r.addEventListener("change", () => { if (r.checked) choose(e); });
      label.append(r, ` ${spec.entries[e]?.signature ?? e}`);
      label.title = spec.entries[e]?.returns ?? "";
      tabs.append(label);
      return r;
    });
    const choose = (e: CodeEntry): void => {
      entry = e;
      for (const r of radios) r.checked = r.value === e;
      editor.show(e);
      editor.markLine(null);
      driveBox.hidden = e !== "drive";
      widget.dataset["entry"] = e;
      runButton.textContent = e === "drive" ? "▶ Run (swim)" : "▶ Run (try on one trial)";
    };
    choose("drive");
    starterButton.addEventListener("click", () => { editor.setText(entry, starters[entry]); editor.markLine(null); });

    /** Code that came from elsewhere: shown, never run before Run. */
    const showForeign = (e: CodeEntry, code: string, from: string): void => {
      editor.setText(e, code);
      choose(e);
      notice.textContent = `${from} carries Python code (${spec.entries[e]?.signature ?? e}). It runs only when you press Run: read it first.`;
      notice.hidden = false;
      widget.dataset["foreign"] = "true";
    };
    const linked = ctx.url.get("code");
    if (linked) {
      try {
        const c = decodeCode(linked, spec.maxLinkChars);
        showForeign(c.entry, c.code, "This link");
      } catch (e) {
        status.classList.add("is-error");
        status.textContent = `The link's code could not be read: ${(e as Error).message}. The starters are shown instead.`;
      }
    }
    ctx.events.on("showCode", (c) => showForeign(c.entry, c.code, c.from));

    // ---- running
    let running = 0; // id of the run in progress (0: none)
    let nextRun = 1;
    const setOutput = (o: Partial<CodeOutput> | null): void => {
      stdout.textContent = o?.stdout ?? "";
      stdout.hidden = !o?.stdout;
      stderr.textContent = o?.stderr ?? "";
      stderr.hidden = !o?.stderr;
      notes.replaceChildren(...(o?.notes ?? []).map((n) => { const li = el("li", ""); li.textContent = n; return li; }));
    };
    const fail = (text: string, line: number | null, kind: string): void => {
      problem.textContent = text;
      problem.hidden = false;
      problem.dataset["kind"] = kind;
      if (line === null) delete problem.dataset["line"];
      else problem.dataset["line"] = String(line);
      editor.markLine(line);
      widget.dataset["state"] = kind === "stopped" ? "stopped" : "error";
    };

    const run = async (): Promise<void> => {
      if (running) return;
      const id = (running = nextRun++);
      const code = editor.text;
      const which = entry;
      runButton.disabled = true;
      stopButton.disabled = false;
      problem.hidden = true;
      result.textContent = which === "drive" ? "running your drive…" : "trying your fitness on one trial…";
      setOutput(null);
      editor.markLine(null);
      widget.dataset["state"] = "running";
      notice.hidden = true;
      delete widget.dataset["foreign"];
      shareable(which, code);
      try {
        // compile first (nothing runs): a syntax error comes back at once, with its line
        await ctx.client.call("code_check", { entry: which, code });
        if (which === "drive") showDrive(await ctx.client.call("code_drive", { code }));
        else showFitness(await ctx.client.call("code_bench", { code, population: BENCH_POPULATION }), code);
        widget.dataset["state"] = "done";
      } catch (e) {
        result.textContent = "";
        explain(e);
      } finally {
        if (running === id) running = 0;
        runButton.disabled = false;
        stopButton.disabled = true;
      }
    };

    const explain = (e: unknown): void => {
      if (e instanceof UserCodeError) {
        const where = e.line === null ? "" : ` (line ${e.line})`;
        const what = e.kind === "syntax" ? "Syntax error" : e.kind === "return" ? "Refused return" : "Error";
        fail(`${what}${where}: ${e.message}`, e.line, e.kind);
        setOutput({ stdout: e.stdout, stderr: [e.codeTraceback, e.stderr].filter(Boolean).join("\n") });
      } else if (e instanceof WorkerDiedError) {
        fail(`Stopped. ${e.message}. The page started a new Python worker; the other cells wait for it`
          + " (an evolution run that was in the old one can be resumed from its checkpoint).", null, "stopped");
      } else if (e instanceof PythonError && e.pythonType === "KeyboardInterrupt") {
        fail("Stopped: your code was interrupted (KeyboardInterrupt).", null, "stopped");
      } else {
        fail(problemText(e), null, "runtime");
      }
    };

    const showDrive = (t: CodeDrive): void => {
      last = t;
      setOutput(t);
      view.setTrajectory(t);
      view.player.play();
      const time = times(t);
      for (let j = 0; j < t.bodies - 1; j++) angles.setData(j, time, column(t.jointAngle, t, t.bodies - 1, j, 0, 180 / Math.PI));
      const moved = headDistance(t);
      widget.dataset["headMoved"] = String(moved);
      result.textContent = `your drive: head moved ${moved.toFixed(2)} m in ${((t.frames - 1) * t.dt).toFixed(1)} s.`;
      ctx.events.emit("trajectory", { cell: "code", trajectory: t });
    };

    const showFitness = (b: CodeBench, code: string): void => {
      setOutput(null);
      const how = b.vectorised ? "once over the whole batch (vectorised)" : "once per fish (not vectorised: slower)";
      result.textContent = `your fitness ran on ${b.population} random genomes × 4 goals, ${how}: `
        + `${fmt(b.customSeconds)} s against ${fmt(b.builtinSeconds)} s for SPEC §9's, ${b.slowdown.toFixed(1)}× its time. `
        + "The evolution cell can now use it (“use my fitness”).";
      widget.dataset["slowdown"] = String(b.slowdown);
      ctx.events.emit("fitnessCode", { code, slowdown: b.slowdown });
    };

    // An evolution with the student's fitness: its output and errors show here.
    ctx.client.onProgress(({ record }) => {
      const o = record.codeOutput;
      if (!o || entry !== "fitness" || running) return;
      setOutput(o);
      result.textContent = `your fitness in the evolution, iteration ${record.iteration}: ${fmt(o.seconds.fitness)} s in it `
        + `(${o.vectorised ? "vectorised" : "per fish"}).`;
    });
    ctx.client.onError((e) => {
      if (!(e instanceof UserCodeError) || e.field !== "config.fitnessCode") return;
      choose("fitness");
      explain(e);
    });

    /** The code just run goes into the page's URL (so into share links), within pysim's limit. */
    const shareable = (which: CodeEntry, code: string): void => {
      if (code === starters[which]) { ctx.url.set("code", ""); return; }
      if (code.length > spec.maxLinkChars) {
        ctx.url.set("code", "");
        status.textContent = `Your code (${code.length} characters) is longer than a link may carry (${spec.maxLinkChars}); share links will not include it.`;
        return;
      }
      ctx.url.set("code", encodeCode({ entry: which, code }));
    };

    const stop = (): void => {
      if (!running) return;
      const id = running;
      stopButton.disabled = true;
      if (ctx.client.interrupt()) {
        result.textContent = "stopping (KeyboardInterrupt sent to Python)…";
        const again = setInterval(() => {
          if (running === id) ctx.client.interrupt();
          else clearInterval(again);
        }, INTERRUPT_REPEAT_MS);
        setTimeout(() => {
          clearInterval(again);
          if (running === id) ctx.client.stopPython("it did not answer an interrupt, so it was ended");
        }, INTERRUPT_GRACE_MS);
        return;
      }
      result.textContent = "stopping…";
      ctx.client.stopPython("it was ended to stop your code (this page is not cross-origin isolated, so Python cannot be interrupted in place)");
    };

    runButton.addEventListener("click", () => { void run(); });
    stopButton.addEventListener("click", stop);
    widget.dataset["state"] = "idle";
    return {
      api: { editor, view, angles, run, stop, get last() { return last; }, choose },
      dispose() { editor.dispose(); view.dispose(); },
    };
  },
};
