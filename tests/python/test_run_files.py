"""The reproduction's run files (docs/runs/*.json, and the reactive water's in
docs/runs-reactive/) still load, resume and replay: each best genome re-simulates to the
fitness the run stored, each run continues."""

import pathlib

import numpy as np
import pytest

from pysim.evolution.run import Run
from pysim.results import analysis, files

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"
RUNS = sorted((DOCS / "runs").glob("*.json"))
REACTIVE = sorted((DOCS / "runs-reactive").glob("*.json"))

pytestmark = pytest.mark.skipif(not RUNS, reason="docs/runs/ has no run files")


@pytest.mark.parametrize("path", RUNS + REACTIVE, ids=[f"{p.parent.name}/{p.stem}" for p in RUNS + REACTIVE])
def test_run_file_best_genome_replays_to_its_stored_fitness(path):
    """To 1e-9, or, where the processor that made the file rounded one product otherwise
    (BLAS kernels differ between processors in the last bit), the genome is shown to be
    chaotic: one ulp in some gene moves its fitness by more than 1e-6, and the replay
    still agrees to 1e-3 (docs/choices.md, "A fish's bits and the processor")."""
    g = files.load_genome(path)  # the run's best genome, validated
    m = analysis.analyse(g)
    if m["fitness"] == pytest.approx(g["fitness"], rel=1e-9):
        assert m["per_goal"] == pytest.approx(g["per_goal"], rel=1e-9)
        return

    def moved(i: int) -> float:  # relative change of the fitness when gene i moves one ulp
        values = list(g["values"])
        values[i] = np.nextafter(values[i], np.inf)
        return abs(analysis.analyse({**g, "values": values})["fitness"] / m["fitness"] - 1)

    assert any(moved(i) > 1e-6 for i in range(0, len(g["values"]), 7)), (path.stem, m["fitness"], g["fitness"])
    assert m["fitness"] == pytest.approx(g["fitness"], rel=1e-3)
    assert m["per_goal"] == pytest.approx(g["per_goal"], rel=1e-3)


def test_a_run_file_resumes_and_steps():
    state = files.load_run(RUNS[0])
    n = state["iteration"]
    state["config"] = {**state["config"], "iterations": n + 1, "model_params": {**state["config"]["model_params"], "steps": 20}}
    run = Run.from_state(state)
    rec = run.step()
    assert rec["iteration"] == n + 1 and run.done and rec["best_ever"] >= state["best"]["fitness"]
