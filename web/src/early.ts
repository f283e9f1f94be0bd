// The Python worker, started before anything else on the page: the app's ready waits on
// Pyodide, so its boot begins while the notebook's code (three.js, KaTeX, cells: most of
// the bundle) is still being fetched and parsed (see ./start.ts).
import { createPythonClient } from "./client";

export const client = createPythonClient();
