"""Issue 11's two bad files, through the real command line: exit status 2 and one line
naming the field, never a traceback (the class behind them is fuzzed in
test_files_fuzz.py)."""

import json
import pathlib
import subprocess
import sys

from pysim.evolution.run import Run, RunConfig
from pysim.results import files
from test_evolution import stand_in

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pysim(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], capture_output=True, text=True, cwd=ROOT, timeout=300)


def _one_line_error(r, command, field):
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"pysim {command}: error: "), r.stderr
    assert f": {field}" in lines[0], lines[0]
    return lines[0]


def test_replay_of_a_genome_file_whose_groups_hold_an_object(tmp_path):
    g = json.loads((ROOT / "public/genomes/exp2.json").read_text())
    g["groups"] = [{}]
    p = tmp_path / "g.json"
    p.write_text(json.dumps(g))
    line = _one_line_error(pysim("replay", str(p)), "replay", "groups[0]")
    assert " = {}: allowed one of ['network', 'springs', 'attachments', 'bodyplan']" in line


def test_resume_of_a_run_file_with_a_huge_integer_in_its_optimiser_state(tmp_path):
    run = Run(RunConfig(experiment=1, population=4, iterations=3, seed=0), evaluate=stand_in)
    run.step()
    d = files.run_to_dict(run)
    d["optimizer_state"]["rng"]["state"]["state"] = "int:" + "9" * 39  # > 2**128
    p = tmp_path / "r.json"
    files.write_json(p, d)
    line = _one_line_error(pysim("evolve", "--resume", str(p), "--quiet"), "evolve", "optimizer_state.rng.state.state")
    assert "allowed an integer in [0, 340282366920938463463374607431768211455]" in line
    d["optimizer_state"]["rng"]["state"]["state"] = 2**64 + 1  # fine for PCG64's 128 bits
    d["config"]["seed"] = 10**30  # a seed beyond 2**63 - 1
    files.write_json(p, d)
    _one_line_error(pysim("evolve", "--resume", str(p), "--quiet"), "evolve", "config.seed")
