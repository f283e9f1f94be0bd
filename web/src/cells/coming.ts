// A placeholder cell: its title, a line of what it will hold, and a "coming" mark.
import type { Cell } from "../notebook/cell";

export function comingCell(id: string, title: string, covers: string, what: string): Cell {
  return {
    id, title, covers, status: "coming",
    mount({ prose, widget }) {
      const p = document.createElement("p");
      p.textContent = what;
      prose.append(p);
      const note = document.createElement("p");
      note.className = "coming";
      note.textContent = "This cell is coming.";
      widget.append(note);
    },
  };
}
