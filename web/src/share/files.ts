// Saving and opening JSON files in the browser: a download of a run or genome file,
// and reading a chosen file as JSON with a clear message when it is not JSON.
import type { Json } from "../protocol";

/** Largest file accepted for import (a paper-scale run file is ≈ 1 MB). */
export const MAX_FILE_BYTES = 50_000_000;

export function download(name: string, value: Json): void {
  const blob = new Blob([JSON.stringify(value)], { type: "application/json" });
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

export async function readJsonFile(file: File): Promise<Json> {
  if (file.size > MAX_FILE_BYTES) {
    throw new Error(`${file.name}: ${file.size} bytes; allowed at most ${MAX_FILE_BYTES} (a run or genome file)`);
  }
  const text = await file.text();
  try {
    return JSON.parse(text) as Json;
  } catch (e) {
    throw new Error(`${file.name}: not a JSON file (${(e as Error).message})`, { cause: e });
  }
}
