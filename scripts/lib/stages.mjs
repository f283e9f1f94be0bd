// The stages of `npm test`, timed: each records how long it took and whether it passed,
// and `stageTable()` prints them at the end (also after a failure). Stages that do not
// depend on each other run at once (`parallel`), each as a child process whose output is
// held back and printed whole when it ends, so the log reads one stage at a time.
import { spawn } from "node:child_process";
import { ROOT, log } from "./util.mjs";

/** @typedef {{ name: string, seconds: number, ok: boolean, group: string | null }} StageTime */

/** @type {StageTime[]} */
const times = [];
const started = Date.now();

/**
 * Run `fn` as stage `name`, timed; rethrows its failure after recording it.
 * @template T @param {string} name @param {() => T | Promise<T>} fn @param {string | null} [group]
 * @returns {Promise<T>}
 */
export async function stage(name, fn, group = null) {
  const t0 = Date.now();
  let ok = false;
  try {
    const out = await fn();
    ok = true;
    return out;
  } finally {
    times.push({ name, seconds: (Date.now() - t0) / 1000, ok, group });
  }
}

/**
 * Run a command as a child process, its output (stdout and stderr, in order) held back and
 * printed when it ends; throws if it exits non-zero.
 * @param {string} what @param {string} cmd @param {string[]} args
 * @param {{ env?: NodeJS.ProcessEnv }} [opts] @returns {Promise<void>}
 */
export function runHeld(what, cmd, args, opts = {}) {
  return new Promise((resolve, reject) => {
    /** @type {Buffer[]} */
    const out = [];
    const child = spawn(cmd, args, { cwd: ROOT, env: opts.env ?? process.env, stdio: ["ignore", "pipe", "pipe"] });
    child.stdout.on("data", (/** @type {Buffer} */ b) => out.push(b));
    child.stderr.on("data", (/** @type {Buffer} */ b) => out.push(b));
    child.on("error", (e) => reject(new Error(`${what}: ${cmd} could not start: ${e.message}`)));
    child.on("close", (code, signal) => {
      const text = Buffer.concat(out).toString("utf8").trimEnd();
      log(what, code === 0 ? "done" : `FAILED (${signal ?? `exit ${String(code)}`})`);
      if (text !== "") console.log(text);
      if (code === 0) resolve();
      else reject(new Error(`${what} failed (${signal ?? `exit ${String(code)}`}): ${cmd} ${args.join(" ")}`));
    });
  });
}

/**
 * Run the tasks of a group at once, at most `limit` at a time in the order given (the
 * longest first), each timed as a stage of `group`. Every task runs to its end even when
 * another fails; then the group fails with all the failures.
 * @param {string} group @param {number} limit
 * @param {[string, () => Promise<void>][]} tasks @returns {Promise<void>}
 */
export async function parallel(group, limit, tasks) {
  log(group, `${tasks.map(([n]) => n).join(", ")}: at once, ${limit} at a time`);
  const queue = [...tasks];
  /** @type {string[]} */
  const failures = [];
  const lane = async () => {
    for (let next = queue.shift(); next; next = queue.shift()) {
      const [name, fn] = next;
      try {
        await stage(name, fn, group);
      } catch (e) {
        failures.push(e instanceof Error ? e.message : String(e));
      }
    }
  };
  await stage(group, async () => {
    await Promise.all(Array.from({ length: Math.min(limit, tasks.length) }, lane));
    if (failures.length > 0) throw new Error(failures.join("; "));
  });
}

/** The table of stages: each with its seconds and result, a group's members under it
 * (their seconds overlap), then the wall time since the start. */
export function stageTable() {
  const rows = times.filter((t) => t.group === null);
  const lines = ["", "stage                                  seconds  result", "-------------------------------------  -------  ------"];
  const line = (/** @type {string} */ name, /** @type {number} */ s, /** @type {string} */ result) =>
    lines.push(`${name.padEnd(38)} ${s.toFixed(1).padStart(7)}  ${result}`);
  for (const r of rows) {
    line(r.name, r.seconds, r.ok ? "ok" : "FAILED");
    for (const m of times.filter((t) => t.group === r.name)) line(`  ${m.name}`, m.seconds, m.ok ? "ok" : "FAILED");
  }
  const nested = new Set(rows.map((r) => r.name));
  for (const m of times.filter((t) => t.group !== null && !nested.has(t.group))) line(`  ${m.name}`, m.seconds, m.ok ? "ok" : "FAILED");
  lines.push("-------------------------------------  -------  ------");
  line("total (wall)", (Date.now() - started) / 1000, times.every((t) => t.ok) ? "ok" : "FAILED");
  return lines.join("\n");
}
