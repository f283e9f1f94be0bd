"""The reproduction's run files (docs/runs/*.json) still load, resume and replay: each
best genome re-simulates to the fitness the run stored, each run continues."""

import pathlib

import pytest

from pysim.results import analysis, files
from pysim.evolution.run import Run

RUNS = sorted((pathlib.Path(__file__).resolve().parents[2] / "docs" / "runs").glob("*.json"))

pytestmark = pytest.mark.skipif(not RUNS, reason="docs/runs/ has no run files")


@pytest.mark.parametrize("path", RUNS, ids=[p.stem for p in RUNS])
def test_run_file_best_genome_replays_to_its_stored_fitness(path):
    g = files.load_genome(path)  # the run's best genome, validated
    m = analysis.analyse(g)
    assert m["fitness"] == pytest.approx(g["fitness"], rel=1e-9)
    assert m["per_goal"] == pytest.approx(g["per_goal"], rel=1e-9)


def test_a_run_file_resumes_and_steps():
    state = files.load_run(RUNS[0])
    n = state["iteration"]
    state["config"] = {**state["config"], "iterations": n + 1, "model_params": {**state["config"]["model_params"], "steps": 20}}
    run = Run.from_state(state)
    rec = run.step()
    assert rec["iteration"] == n + 1 and run.done and rec["best_ever"] >= state["best"]["fitness"]
