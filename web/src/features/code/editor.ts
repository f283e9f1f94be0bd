// The Python cell's editor: CodeMirror 6 (bundled, no CDN) with Python highlighting, line
// numbers, undo, and one highlighted line where the student's code failed. Each entry
// point keeps its own document and undo history (its own EditorState).
import { python } from "@codemirror/lang-python";
import { EditorState, StateEffect, StateField, type Extension } from "@codemirror/state";
import { Decoration, type DecorationSet } from "@codemirror/view";
import { EditorView, basicSetup } from "codemirror";
import { must } from "../../must";

/** Set (a 1-based line) or clear (null) the highlighted error line. */
const setErrorLine = StateEffect.define<number | null>();

const errorLine = StateField.define<DecorationSet>({
  create: () => Decoration.none,
  update(deco, tr) {
    // an edit clears the mark: the line may no longer be the one that failed
    let out = tr.docChanged ? Decoration.none : deco.map(tr.changes);
    for (const e of tr.effects) {
      if (!e.is(setErrorLine)) continue;
      if (e.value === null || e.value < 1 || e.value > tr.state.doc.lines) { out = Decoration.none; continue; }
      const line = tr.state.doc.line(e.value);
      out = Decoration.set([Decoration.line({ class: "cm-error-line", attributes: { "data-error-line": String(e.value) } }).range(line.from)]);
    }
    return out;
  },
  provide: (f) => EditorView.decorations.from(f),
});

export class CodeEditor {
  readonly view: EditorView;
  private readonly states = new Map<string, EditorState>();
  private current: string;
  private readonly listeners = new Set<(text: string) => void>();

  /** `docs`: entry name -> its starting text; the first is shown. */
  constructor(parent: HTMLElement, docs: Record<string, string>, label: string) {
    const [first] = Object.keys(docs);
    if (first === undefined) throw new Error("CodeEditor: no document");
    this.current = first;
    for (const [name, text] of Object.entries(docs)) this.states.set(name, this.newState(text));
    this.view = new EditorView({ state: this.stateOf(first), parent });
    this.view.contentDOM.setAttribute("aria-label", label);
  }

  private newState(text: string): EditorState {
    const extensions: Extension[] = [
      basicSetup, python(), errorLine, EditorState.tabSize.of(4),
      EditorView.updateListener.of((u) => { if (u.docChanged) for (const f of this.listeners) f(this.text); }),
    ];
    return EditorState.create({ doc: text, extensions });
  }

  get entry(): string { return this.current; }
  get text(): string { return this.view.state.doc.toString(); }

  /** Show entry `name`'s document (keeping the other's text and undo history). */
  show(name: string): void {
    if (name === this.current) return;
    const next = this.states.get(name);
    if (!next) throw new Error(`CodeEditor: no document "${name}"`);
    this.states.set(this.current, this.view.state);
    this.current = name;
    this.view.setState(next);
    for (const f of this.listeners) f(this.text);
  }

  /** Replace entry `name`'s text (a starter, a link's code); undo can bring the old one back. */
  setText(name: string, text: string): void {
    if (name === this.current) {
      this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: text } });
      return;
    }
    const s = this.stateOf(name);
    this.states.set(name, s.update({ changes: { from: 0, to: s.doc.length, insert: text } }).state);
  }

  textOf(name: string): string {
    return name === this.current ? this.text : this.stateOf(name).doc.toString();
  }

  private stateOf(name: string): EditorState {
    return must(this.states.get(name), `the editor's document "${name}"`);
  }

  /** Highlight `line` (1-based; null clears) and scroll it into view. */
  markLine(line: number | null): void {
    const effects: StateEffect<unknown>[] = [setErrorLine.of(line)];
    if (line !== null && line >= 1 && line <= this.view.state.doc.lines) {
      effects.push(EditorView.scrollIntoView(this.view.state.doc.line(line).from, { y: "center" }));
    }
    this.view.dispatch({ effects });
  }

  onChange(f: (text: string) => void): () => void {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }

  dispose(): void { this.view.destroy(); }
}
