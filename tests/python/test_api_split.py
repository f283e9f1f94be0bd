"""The page pool's split of an iteration (evolution_ask, evaluate_genomes per chunk,
evolution_tell) gives evolution_step's records bit for bit, for any chunking."""

import json

import numpy as np
import pytest

from pysim import api
from pysim.errors import FieldError
from pysim.evolution.parallel import chunks

CFG = {"optimiser": "hybrid", "groups": ["network", "springs"], "population": 5, "iterations": 3, "seed": 7}


def _wire(a) -> list:
    """A float64 array as the page sends it: JSON text (non-finite as strings), parsed."""
    text = json.dumps([v if np.isfinite(v) else str(v).replace("inf", "Infinity").replace("nan", "NaN") for v in a.tolist()])
    return json.loads(text)


def _split_step(run_id: str, parts: int, by_config: bool, cfg: dict = CFG) -> dict:
    asked = api.evolution_ask({"runId": run_id})
    P, n = asked["population"], asked["genomeLength"]
    x = asked["genomes"].reshape(P, n)
    out = {"fitness": [], "perGoal": [], "flags": []}
    for a, b in chunks(P, parts):  # each chunk on "another worker": by config, not by run
        ref = {"config": asked["config"] if cfg is not CFG else CFG} if by_config else {"runId": run_id}
        r = api.evaluate_genomes({**ref, "genomes": _wire(x[a:b].reshape(-1)), "population": b - a})
        for k in out:
            out[k].append(r[k])
    joined = {k: _wire(np.concatenate(v)) for k, v in out.items()}
    return api.evolution_tell({"runId": run_id, **joined})


def _same(a: dict, b: dict) -> None:
    drop = lambda r: (
        {k: v for k, v in r.items() if k != "seconds"} | {"raw": {k: v for k, v in r["raw"].items() if k != "seconds"}}
    )
    assert drop(a) == drop(b)


@pytest.mark.parametrize(("parts", "by_config"), [(1, False), (2, True), (3, True), (5, False)])
def test_ask_evaluate_tell_gives_evolution_steps_records_bit_for_bit(parts, by_config):
    whole = api.evolution_start(CFG)["runId"]
    split = api.evolution_start(CFG)["runId"]
    for _ in range(CFG["iterations"]):
        _same(api.evolution_step({"runId": whole}), _split_step(split, parts, by_config))
    assert (
        api.evolution_checkpoint({"runId": whole})["optimizer_state"]
        == api.evolution_checkpoint({"runId": split})["optimizer_state"]
    )
    for r in (whole, split):
        api.evolution_stop({"runId": r})


def test_a_checkpoint_between_ask_and_tell_is_the_one_before_the_ask():
    rid = api.evolution_start(CFG)["runId"]
    api.evolution_step({"runId": rid})
    before = api.evolution_checkpoint({"runId": rid})
    asked = api.evolution_ask({"runId": rid})
    assert api.evolution_checkpoint({"runId": rid}) == before
    again = api.evolution_ask({"runId": rid})  # asked twice: the same population
    assert np.array_equal(asked["genomes"], again["genomes"])
    resumed = api.evolution_restore({"file": before})["runId"]
    assert np.array_equal(api.evolution_ask({"runId": resumed})["genomes"], asked["genomes"])
    # a step after an ask (a pool that fell back to one worker, or a failed evaluation)
    # evaluates the asked population: the record the split would have given
    _same(api.evolution_step({"runId": rid}), _split_step(resumed, 1, False))
    for r in (rid, resumed):
        api.evolution_stop({"runId": r})


def test_tell_and_evaluate_name_bad_fields():
    rid = api.evolution_start(CFG)["runId"]
    with pytest.raises(FieldError) as e:
        api.evolution_tell({"runId": rid, "fitness": [1.0] * 5, "perGoal": [1.0] * 20, "flags": [0] * 5})
    assert e.value.field == "runId"  # nothing asked yet
    api.evolution_ask({"runId": rid})
    for bad, field in [({"fitness": [1.0] * 4}, "fitness"), ({"perGoal": ["x"] * 20}, "perGoal"), ({"flags": None}, "flags")]:
        with pytest.raises(FieldError) as e:
            api.evolution_tell({"runId": rid, "fitness": [1.0] * 5, "perGoal": [1.0] * 20, "flags": [0] * 5, **bad})
        assert e.value.field == field
    with pytest.raises(FieldError) as e:
        api.evaluate_genomes({"config": CFG, "genomes": [0.0] * 10, "population": 1})
    assert e.value.field == "genomes"  # 132 genes per genome in this layout
    rec = api.evolution_tell(
        {"runId": rid, "fitness": ["NaN", "-Infinity", 1.0, 2.0, 0.5], "perGoal": [1.0] * 20, "flags": [0] * 5}
    )
    assert rec["iterationBest"] == 2.0 and rec["mean"] == pytest.approx(3.5 / 3)
    api.evolution_stop({"runId": rid})


def test_a_students_fitness_is_scored_alike_by_every_worker_of_the_pool():
    # a pool worker gets the run's configuration from evolution_ask, fitnessCode included,
    # and scores with the student's fitness, not SPEC §9's
    from pysim.usercode.starters import __file__ as starters

    code = open(starters.replace("__init__.py", "fitness.py")).read()
    cfg = {**CFG, "iterations": 2, "fitnessCode": code}
    whole = api.evolution_start(cfg)["runId"]
    split = api.evolution_start(cfg)["runId"]
    assert api.evolution_ask({"runId": split})["config"]["fitnessCode"] == code
    for _ in range(2):
        a, b = api.evolution_step({"runId": whole}), _split_step(split, 2, True, cfg)
        a.pop("codeOutput", None), b.pop("codeOutput", None)
        a["raw"].pop("code", None), b["raw"].pop("code", None)
        assert a["customFitness"] and b["customFitness"]
        _same(a, b)
    for r in (whole, split):
        api.evolution_stop({"runId": r})
