"""What the page's run presets reach: median fitness and how often goal 0 is reached.

Runs `python -m pysim evolve` (CPython, --workers 1, one run at a time) for each preset at
a fixed reference size and each seed, then replays each run's best (pysim.results.analysis) for
the time it reaches goal 0. The page sizes its presets to the device
(web/src/evolution/estimate.ts); the reference sizes are what they give on the 2-core
development machine (see docs/teaching.md, "Runs sized to the device").

    python scripts/preset_outcomes.py [--quick 20x110] [--five 30x450] [--seeds 5]
        [--experiment 1] [--dir /tmp/preset-runs] [--only quick|five]

Complete run files already in --dir are reused (not re-run), so the table can be
reprinted. Prints a Markdown table; "run time" is the median over seeds of a run's wall
time (the sum of its iterations' `seconds` in the run file: on a shared machine, more
than its CPU time, which goes to stderr for the runs made by this call).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
from pathlib import Path

from pysim.results import analysis, files

PRESETS = {"quick": "quick demo (about 1 min)", "five": "5-minute"}


def size(text: str) -> tuple[int, int]:
    """'20x110' -> (population 20, iterations 110)."""
    p, i = text.lower().split("x")
    return int(p), int(i)


def run_one(path: Path, experiment: int, population: int, iterations: int, seed: int) -> float:
    """Evolve one run into `path` unless a complete one is there; CPU seconds spent (0 if reused)."""
    if path.exists():
        d = json.loads(path.read_text())
        if d.get("iteration") == iterations:
            return 0.0
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [sys.executable, "-m", "pysim", "evolve", "--experiment", str(experiment), "--population", str(population),
           "--iterations", str(iterations), "--seed", str(seed), "--workers", "1", "--quiet",
           "--checkpoint-every", "0", "--out", str(path)]  # fmt: skip
    subprocess.run(cmd, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def outcome(path: Path) -> dict:
    """The run's best: fitness (product of 4 goals), per-goal fitness, reach time of goal 0 (s or None)."""
    g = files.load_genome(path)
    rep = analysis.replay(g, goals=(0,))
    step = int(rep.rollout.reached_step[0])
    wall = float(sum(json.loads(path.read_text())["history"]["seconds"]))
    return {
        "fitness": float(g["fitness"]),
        "reach0": None if step < 0 else step * float(rep.model.dt),
        "wall": wall,
        "goal0": float(g["per_goal"][0]),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", type=size, default=(20, 110), help="population x iterations (default 20x110)")
    ap.add_argument("--five", type=size, default=(30, 450), help="population x iterations (default 30x450)")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--experiment", type=int, default=1)
    ap.add_argument("--dir", type=Path, default=Path("/tmp/preset-runs"))
    ap.add_argument("--only", choices=sorted(PRESETS), action="append")
    a = ap.parse_args(argv)
    a.dir.mkdir(parents=True, exist_ok=True)
    rows = []
    for key in a.only or list(PRESETS):
        population, iterations = getattr(a, key)
        outs = []
        for seed in range(a.seeds):
            path = a.dir / f"{key}-exp{a.experiment}-p{population}-i{iterations}-seed{seed}.json"
            cpu = run_one(path, a.experiment, population, iterations, seed)
            outs.append(outcome(path))
            o = outs[-1]
            ran = f", CPU {cpu:.0f} s" if cpu else " (run file reused)"
            print(
                f"{key} seed {seed}: fitness {o['fitness']:.4g}, goal 0 reached at {o['reach0']} s, wall {o['wall']:.0f} s{ran}",
                file=sys.stderr,
            )
        reached = [o["reach0"] for o in outs if o["reach0"] is not None]
        med = {k: statistics.median(o[k] for o in outs) for k in ("fitness", "goal0", "wall")}
        reach = f"{statistics.median(reached):.2f} s" if reached else "–"
        cells = [PRESETS[key], population, iterations, len(outs), f"{med['fitness']:.3g}", f"{med['goal0']:.0f}"]
        cells += [f"{len(reached)} of {len(outs)}", reach, f"{med['wall']:.0f} s"]
        rows.append("| " + " | ".join(map(str, cells)) + " |")
    print(f"experiment {a.experiment}, hybrid PSO/GA, seeds 0–{a.seeds - 1}, CPython, --workers 1")
    head = ["preset", "population", "iterations", "seeds", "median fitness", "median goal-0 fitness", "goal 0 reached"]
    head += ["median reach time", "run time"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
