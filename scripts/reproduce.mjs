#!/usr/bin/env node
// npm run reproduce [-- options of scripts/reproduce.py]
// Makes .venv-reproduce (numpy and the optional "figures" extra, matplotlib, exact pins from
// constraints-figures.txt) when missing or stale, then runs scripts/reproduce.py in it.
// A separate venv, so the test environment (.venv, requirements-dev.txt) stays as pinned.
// pysim is installed into it editable, as in .venv.
import { existsSync } from "node:fs";
import { join } from "node:path";
import { ROOT, log, mustRun, run, sha256File, stampMatches, writeStamp } from "./lib/util.mjs";

const constraints = join(ROOT, "constraints-figures.txt");
const venv = join(ROOT, ".venv-reproduce");
const py = join(venv, "bin", "python");
const stamp = join(venv, ".fish-swim-constraints.sha256");
const hash = sha256File(constraints) + sha256File(join(ROOT, "pyproject.toml"));
if (existsSync(py) && stampMatches(stamp, hash)) {
  log("reproduce", ".venv-reproduce matches constraints-figures.txt");
} else {
  if (!existsSync(py)) {
    log("reproduce", "creating .venv-reproduce");
    mustRun("python3", ["-m", "venv", venv]);
  }
  log("reproduce", "installing numpy and matplotlib (constraints-figures.txt, exact pins)");
  mustRun(py, ["-m", "pip", "install", "--disable-pip-version-check", "-q", "-c", constraints,
    "numpy", "matplotlib", "setuptools"]);
  mustRun(py, ["-m", "pip", "install", "--disable-pip-version-check", "-q", "--no-deps", "--no-build-isolation",
    "-e", ROOT]);
  writeStamp(stamp, hash);
}
process.exit(run(py, [join(ROOT, "scripts", "reproduce.py"), ...process.argv.slice(2)]));
