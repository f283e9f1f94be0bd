// Small helpers shared by the setup scripts: logging, hashing, running commands.
import { createHash } from "node:crypto";
import { spawnSync } from "node:child_process";
import { existsSync, readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..", "..");

/** @param {string} step @param {string} msg */
export function log(step, msg) {
  console.log(`[setup:${step}] ${msg}`);
}

/** @param {string | Uint8Array} bytes @returns {string} */
export function sha256(bytes) {
  return createHash("sha256").update(bytes).digest("hex");
}

/** @param {string} path @returns {string} */
export function sha256File(path) {
  return sha256(readFileSync(path));
}

/**
 * Run a command with inherited stdio; its exit status (1 if it had none); throws if it could not start.
 * @param {string} cmd @param {string[]} args @param {import("node:child_process").SpawnSyncOptions} [opts]
 * @returns {number}
 */
export function run(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { stdio: "inherit", cwd: ROOT, ...opts });
  if (r.error) throw new Error(`${cmd} ${args.join(" ")}: ${r.error.message}`);
  return r.status ?? 1;
}

/** Run a command; throw with the command line if it fails.
 * @param {string} cmd @param {string[]} args @param {import("node:child_process").SpawnSyncOptions} [opts] */
export function mustRun(cmd, args, opts = {}) {
  const status = run(cmd, args, opts);
  if (status !== 0) throw new Error(`command failed (exit ${status}): ${cmd} ${args.join(" ")}`);
}

/**
 * A stamp file records the hash of the inputs a step was last run from, so a step
 * re-runs exactly when its inputs change (e.g. package-lock.json for `npm ci`).
 * @param {string} stampPath @param {string} value @returns {boolean}
 */
export function stampMatches(stampPath, value) {
  return existsSync(stampPath) && readFileSync(stampPath, "utf8").trim() === value;
}

/** @param {string} stampPath @param {string} value */
export function writeStamp(stampPath, value) {
  writeFileSync(stampPath, value + "\n");
}
