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


# -- experiment 4: a bad body plan (issue 26) ----------------------------------------------


def _plan_file(tmp_path, change):
    """A body-plan genome file (helpers.bodyplan_file) after change(dict, layout)."""
    from helpers import bodyplan_file
    from pysim.engine import genome

    p = tmp_path / "g.json"
    d = bodyplan_file(p, params={"steps": 30})
    change(d, genome.layout(d["groups"]))
    p.write_text(json.dumps(d))
    return p


def test_a_body_plan_gene_out_of_range_names_the_gene_and_its_bounds(tmp_path):
    def span_half(d, lay):  # span0 = 0.5: the pair would join body 0 to itself
        d["values"][lay.index["span0"]] = 0.5

    p = _plan_file(tmp_path, span_half)
    for command in ("replay", "export"):
        extra = ["--csv", str(tmp_path / "out")] if command == "export" else []
        line = _one_line_error(pysim(command, str(p), *extra), command, "values[242]")
        assert line.endswith("values[242] = 0.5: allowed a finite number in [1, 6] joints (gene span0)"), line

    def front_past(d, lay):  # a front body behind the last joint
        d["values"][lay.index["front2"]] = 5.5

    line = _one_line_error(pysim("replay", str(_plan_file(tmp_path, front_past))), "replay", "values[247]")
    assert line.endswith("values[247] = 5.5: allowed a finite number in [0, 5] body (gene front2)"), line


def test_a_body_plan_without_a_spring_pair_is_refused(tmp_path):
    def none_on(d, lay):
        for j in range(lay.n_pairs):
            d["values"][lay.index[f"on{j}"]] = 0.49

    line = _one_line_error(pysim("replay", str(_plan_file(tmp_path, none_on))), "replay", "values[240]")
    assert "the body plan has no spring pair: on0..on5 are all below 0.5; allowed: at least one in [0.5, 1]" in line


def test_a_version_1_file_with_the_body_plan_is_refused(tmp_path):
    def old(d, lay):
        d["version"] = 1

    line = _one_line_error(pysim("replay", str(_plan_file(tmp_path, old))), "replay", "version")
    assert line.endswith("version = 1: allowed [2] for a file with the body plan"), line
    run = Run(RunConfig(experiment=4, population=4, iterations=3, seed=0), evaluate=stand_in)
    run.step()
    d = files.run_to_dict(run)
    assert d["version"] == 2
    d["version"] = 1
    p = tmp_path / "r.json"
    files.write_json(p, d)
    line = _one_line_error(pysim("evolve", "--resume", str(p), "--quiet"), "evolve", "version")
    assert line.endswith("version = 1: allowed [2] for a file with the body plan"), line
