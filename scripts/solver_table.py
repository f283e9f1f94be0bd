"""Where k goes under each solver: the experiment-2 table of docs/results-why.md.

    python scripts/solver_table.py [DIR ...]     (default: docs/runs docs/runs-physx)

Each DIR holds run files expE-seedS.json (pysim-run). For every experiment-2 run it
re-simulates the best genome (pysim.results.analysis.analyse) and prints one Markdown row per
run, then per folder the claims on k and on goal 0 judged by pysim.results.claims over those runs.
"""

from __future__ import annotations

import glob
import os
import statistics
import sys

from pysim.results import analysis, claims, files

KEYS = ("k-twice", "reach")


def rows_of(folder: str, experiment: int = 2) -> list[dict]:
    out = []
    for path in sorted(glob.glob(os.path.join(folder, f"exp{experiment}-seed*.json"))):
        d = files.load_run(path)
        m = analysis.analyse(files.load_genome(path))
        out.append({"experiment": experiment, "seed": d["config"]["seed"], "iterations": d["iteration"], **m})
    return sorted(out, key=lambda r: r["seed"])


def _count(key: str, c: dict) -> str:
    """ "experiment 2: holds in n of m runs" out of a claim's evidence (the k claim's starts
    with the solver it was judged under)."""
    ev = c["evidence"].split(": ", 1)[-1] if key == "k-twice" else c["evidence"]
    return ev.split(" (")[0]


def main(argv: list[str]) -> int:
    folders = argv or ["docs/runs", "docs/runs-physx"]
    print(
        "| solver | seed | iterations | k per pair (N/m) | median k (N/m) | b per pair (N s/m) | "
        "fitness | goal 0 at (s) | speed (m/s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    verdicts = []
    for folder in folders:
        rows = rows_of(folder)
        for r in rows:
            reach = r["reach_time"][0]
            print(
                f"| {r['solver']} | {r['seed']} | {r['iterations']} | "
                f"{', '.join(f'{k:.0f}' for k in r['k'])} | {statistics.median(r['k']):.0f} | "
                f"{', '.join(f'{b:.3g}' for b in r['b'])} | {r['fitness']:.3g} | "
                f"{'not reached' if reach is None else f'{reach:.2f}'} | {r['speed'] or 0:.2f} |"
            )
        if rows:
            meds = [statistics.median(r["k"]) for r in rows]
            judged = {c["key"]: c for c in claims.over_runs(rows)}
            verdicts.append((folder, rows[0]["solver"], statistics.median(meds), [(key, judged[key]) for key in KEYS]))
    print()
    for folder, solver, med, cs in verdicts:
        print(
            f"- {solver} ({folder}): median over the runs of each run's median k {med:.0f} N/m; "
            + "; ".join(
                f"{c['paper'].rstrip('.')} {'holds' if c['verdict'] else 'does not hold'} ({_count(key, c)})" for key, c in cs
            )
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
