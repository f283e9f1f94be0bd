// docs/benchmarks.md is written by the bench scripts, never by hand: each script owns one
// section between `<!-- bench:NAME:start -->` and `<!-- bench:NAME:end -->` and rewrites
// only that (pysim/tools/benchdoc.py does the same for `python -m pysim bench`). A section
// says which machine measured it and how loaded it was; it holds no date and no commit.
import { existsSync, readFileSync, writeFileSync } from "node:fs";
import { cpus, loadavg, release, type } from "node:os";
import { join } from "node:path";
import { ROOT } from "./util.mjs";

export const BENCH_DOC = join(ROOT, "docs", "benchmarks.md");

/** "2 cores, Intel(R) Xeon(R) …, Debian GNU/Linux 12 (bookworm), Linux 6.1": from /proc/cpuinfo and /etc/os-release. */
/** @returns {string} */
export function machine() {
  let model = cpus()[0]?.model.trim() || "unknown CPU";
  try {
    const m = /^model name\s*:\s*(.+)$/m.exec(readFileSync("/proc/cpuinfo", "utf8"));
    if (m?.[1]) model = m[1].trim();
  } catch { /* not Linux: os.cpus() has it */ }
  let os = `${type()} ${release()}`;
  try {
    const m = /^PRETTY_NAME="?([^"\n]+)"?$/m.exec(readFileSync("/etc/os-release", "utf8"));
    if (m?.[1]) os = `${m[1]}, ${type()} ${release()}`;
  } catch { /* no os-release */ }
  return `${cpus().length} cores, ${model}, ${os}`;
}

/** The 1-minute load average now (0 where the OS has none). @returns {number} */
export const load = () => loadavg()[0] ?? 0;

/** One sentence on the machine's load during the run, from the load averages at its start and end.
 * @param {number} before @param {number} after @returns {string} */
export function loadNote(before, after) {
  const cores = cpus().length;
  const worst = Math.max(before, after);
  const busy = worst > 0.5 * cores
    ? "other work was running, so these figures are slower and more spread than an idle machine's"
    : "the machine was otherwise about idle";
  return `1-minute load average ${before.toFixed(1)} at the start and ${after.toFixed(1)} at the end, on ${cores} cores: ${busy}.`;
}

/** Replace section `name` of docs/benchmarks.md with `body` (Markdown), or append it; returns the file's path.
 * @param {string} name @param {string} body @returns {string} */
export function writeSection(name, body) {
  const start = `<!-- bench:${name}:start -->`, end = `<!-- bench:${name}:end -->`;
  const text = existsSync(BENCH_DOC) ? readFileSync(BENCH_DOC, "utf8") : "# Benchmarks\n";
  const block = `${start}\n${body.trim()}\n${end}`;
  const i = text.indexOf(start), j = text.indexOf(end);
  const out = i >= 0 && j > i ? text.slice(0, i) + block + text.slice(j + end.length) : `${text.trimEnd()}\n\n${block}\n`;
  writeFileSync(BENCH_DOC, out);
  return BENCH_DOC;
}
