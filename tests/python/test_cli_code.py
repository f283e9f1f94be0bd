"""`python -m pysim simulate --drive FILE`, `evolve --fitness FILE`, `bench --fitness FILE`:
the code cell's functions, unchanged, in CPython (docs/python-cell.md)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pysim.results import files
from pysim.usercode import starters

ROOT = Path(__file__).resolve().parents[2]
DRIVE, FITNESS = str(starters.STARTERS["drive"]), str(starters.STARTERS["fitness"])


def run(*args, cwd=None):
    p = subprocess.run([sys.executable, "-m", "pysim", *args], cwd=cwd or ROOT, capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def test_the_drive_starter_through_simulate_drive(tmp_path):
    out = tmp_path / "t.json"
    rc, _, err = run("simulate", "--drive", DRIVE, "--goal", "1", "--out", str(out))
    assert rc == 0, err
    assert "note: drive ran vectorised: one call per step for all fish" in err
    t = json.loads(out.read_text())
    assert t["meta"]["source"] == "drive" and t["meta"]["drive"] == "python" and t["meta"]["file"] == DRIVE
    assert t["steps"] == 300 and len(t["joint_angle"]) == 301
    assert t["head"][-1][1] > 1.5  # goal 1 is to the left (+y): it swims and turns towards it


def test_the_fitness_starter_through_evolve_fitness_resume_and_replay(tmp_path):
    out = tmp_path / "run.json"
    small = ("--population", "4", "--param", "steps=30", "--seed", "5")
    rc, _, err = run("evolve", "--fitness", FITNESS, "--iterations", "2", *small, "--out", str(out))
    assert rc == 0, err
    assert f"fitness: {FITNESS}" in err and "note: fitness ran vectorised: one call per batch" in err
    d = files.load_run(out)
    assert d["custom_fitness"] is True and d["config"]["fitness_code"] == starters.text("fitness")
    rc, _, err = run("evolve", "--resume", str(out), "--iterations", "3")
    assert rc == 0 and "fitness: the run file's code" in err, err
    d = files.load_run(out)
    assert d["iteration"] == 3
    rc, _, err = run("replay", str(out), "--goal", "2", "--out", str(tmp_path / "r.json"))
    assert rc == 0, err
    fitness, stored = err.split("fitness ")[1].split(" (stored ")
    assert float(fitness) == float(stored.split(")")[0]) == pytest.approx(d["best"]["per_goal"][2], rel=1e-8)


def test_errors_in_a_code_file_print_the_trimmed_traceback_and_exit_1(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import numpy as np\n\n\ndef drive(t, obs):\n    print('t', t)\n    return np.full(3, np.inf if t > 0.02 else 0.0)\n"
    )
    rc, _, err = run("simulate", "--drive", str(bad), "--out", str(tmp_path / "t.json"))
    assert rc == 1
    assert "t 0.0\nt 0.016666666666666666\nt 0.03333333333333333\n" in err  # what it printed first
    assert (
        "pysim simulate: error in --drive: drive (line 4) returned a value that is not a finite number at t = 0.0333333 s" in err
    )
    bad.write_text("def fitness(trace):\n    return trace.head[0, 0] +\n")
    rc, _, err = run("evolve", "--fitness", str(bad), "--iterations", "1", "--population", "2", "--out", str(tmp_path / "r.json"))
    assert rc == 1 and f'File "{bad}", line 2' in err and "error in --fitness: line 2: SyntaxError: invalid syntax" in err
    bad.write_text("def fitness(trace):\n    return undefined_name\n")
    rc, _, err = run("evolve", "--fitness", str(bad), "--iterations", "1", "--population", "2", "--out", str(tmp_path / "r.json"))
    assert rc == 1 and f'File "{bad}", line 2, in fitness' in err and "error in --fitness: fitness: line 2: NameError" in err


def test_fitness_flags_that_cannot_go_together_are_refused(tmp_path):
    rc, _, err = run("evolve", "--fitness", FITNESS, "--workers", "2", "--out", str(tmp_path / "r.json"))
    assert rc == 2 and "--workers: 2 is not allowed; allowed: 1 with a custom fitness (--fitness)" in err
    rc, _, err = run("evolve", "--resume", str(tmp_path / "r.json"), "--fitness", FITNESS)
    assert rc == 2 and "--fitness: a resumed run keeps its configuration" in err
    rc, _, err = run("simulate", "--drive", str(tmp_path / "missing.py"))
    assert rc == 2 and "--drive: cannot read" in err


def test_bench_fitness_prints_the_slowdown():
    rc, out, err = run("bench", "--fitness", FITNESS, "--population", "2", "--repeat", "1", "--param", "steps=20", "--json")
    assert rc == 0, err
    b = json.loads(out)
    assert b["vectorised"] is True and b["slowdown"] == b["custom_seconds"] / b["builtin_seconds"]
