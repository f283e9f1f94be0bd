"""genome_view requests riding in an iteration's batch (evaluate_genomes' `views`): each
answer is genome_view's bit for bit, and the iteration's numbers are those without them."""

import numpy as np
import pytest

from pysim import api
from pysim.engine.rollout import GOALS, evaluate, evaluate_recorded, simulate_genome
from pysim.errors import FieldError
from pysim.evolution.run import Run, RunConfig
from test_api_split import _wire

CFG = {"optimiser": "hybrid", "groups": ["network", "springs"], "population": 5, "iterations": 3, "seed": 7}


def _same_view(a: dict, b: dict) -> None:
    assert a["trajectory"].keys() == b["trajectory"].keys()
    for k, v in a["trajectory"].items():
        assert np.array_equal(np.asarray(v), np.asarray(b["trajectory"][k])), k
    assert a["analysis"] == b["analysis"]


@pytest.mark.parametrize("experiment", [1, 2, 3, 4])
def test_a_genome_recorded_in_a_batch_is_the_genome_simulated_alone(experiment):
    run = Run(RunConfig(experiment=experiment, population=7, iterations=2, seed=3))
    x = run.ask()
    d = run.decode(x)
    alone = evaluate(run.model, d)
    ev, runs = evaluate_recorded(run.model, d, [2, 6])  # 7 genomes: an odd batch of 28 fish
    for f in ("fitness", "per_goal", "flags", "reached_step"):
        assert np.array_equal(getattr(ev, f), getattr(alone, f)), f
    for j, one in zip([2, 6], runs):
        ref = simulate_genome(run.model, run.layout, x[j], GOALS, record=True)
        assert np.array_equal(one.rollout.fitness, ref.rollout.fitness)
        assert one.rollout.record.keys() == ref.rollout.record.keys()
        for k, v in ref.rollout.record.items():
            assert np.array_equal(one.rollout.record[k], v), k
    with pytest.raises(ValueError, match="rows"):
        evaluate_recorded(run.model, d, [7])


def test_views_ride_in_the_batch_and_answer_as_genome_view():
    rid = api.evolution_start(CFG)["runId"]
    api.evolution_step({"runId": rid})
    best = api.evolution_best({"runId": rid})
    asked = api.evolution_ask({"runId": rid})
    P = asked["population"]
    req = {"genome": best["genome"], "groups": best["groups"], "params": {}, "fitness": best["fitness"]}
    other = {**req, "params": {"k": 6000}}  # other engine parameters than the run's: cannot ride
    plain = api.evaluate_genomes({"runId": rid, "genomes": _wire(asked["genomes"]), "population": P})
    rode = api.evaluate_genomes({"runId": rid, "genomes": _wire(asked["genomes"]), "population": P, "views": [req, other]})
    for k in ("fitness", "perGoal", "flags"):
        assert np.array_equal(rode[k], plain[k]), k
    assert rode["views"][1] is None
    _same_view(rode["views"][0], api.genome_view(req))
    assert rode["views"][0]["analysis"]["fitnessMatches"] is True
    with pytest.raises(FieldError, match="views"):
        api.evaluate_genomes({"config": asked["config"], "genomes": _wire(asked["genomes"]), "population": P, "views": [req]})
    with pytest.raises(FieldError, match="views"):
        api.evaluate_genomes({"runId": rid, "genomes": _wire(asked["genomes"]), "population": P, "views": []})
    api.evolution_stop({"runId": rid})


def test_a_students_fitness_lets_no_view_ride():
    from pysim.usercode.starters import __file__ as starters

    with open(starters.replace("__init__.py", "fitness.py")) as fh:
        code = fh.read()
    cfg = {**CFG, "fitnessCode": code}
    rid = api.evolution_start(cfg)["runId"]
    api.evolution_step({"runId": rid})
    best = api.evolution_best({"runId": rid})
    asked = api.evolution_ask({"runId": rid})
    req = {"genome": best["genome"], "groups": best["groups"], "fitness": best["fitness"]}
    ref = {"runId": rid, "genomes": _wire(asked["genomes"]), "population": asked["population"]}
    rode = api.evaluate_genomes({**ref, "views": [req]})
    assert rode["views"] == [None]
    api.evolution_stop({"runId": rid})
