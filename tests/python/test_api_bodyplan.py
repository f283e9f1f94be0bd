"""pysim.api with the evolved body plan (experiment 4): describe's layouts and networks,
trajectories that say which springs exist and which bodies each joins, races of mixed body
plans, and a plan without any spring pair refused naming the field."""

import json
import pathlib

import numpy as np
import pytest

from pysim import api
from pysim.engine import genome
from pysim.errors import FieldError

EXP4 = pathlib.Path(__file__).resolve().parents[2] / "public" / "genomes" / "exp4.json"
GROUPS4 = list(genome.EXPERIMENTS[4])
GROUPS3 = list(genome.EXPERIMENTS[3])


def _exp4_genome() -> list[float]:
    return json.loads(EXP4.read_text())["values"]


def _mid_genome(groups: list[str]) -> np.ndarray:
    lay = genome.layout(groups)
    return np.array([(g.start_lo + g.start_hi) / 2 for g in lay.genes])


def _source(g, groups, goals=None) -> dict:
    s = {"kind": "genome", "genome": list(map(float, g)), "groups": groups}
    if goals is not None:
        s["goals"] = goals
    return {"source": s, "steps": 30}


def test_describe_has_experiment_4_and_its_network():
    d = api.describe()
    lay = d["genomeLayouts"]["4"]
    assert lay["n"] == 258 and lay["nPairs"] == 6
    assert lay["network"] == {"inputs": 16, "hidden": 8, "outputs": 6}
    assert d["network"] == d["networks"]["3"]  # the paper's, unchanged
    six = d["networks"]["6"]
    assert len(six["inputs"]) == 16 and six["inputs"][:4] == d["network"]["inputs"][:4]
    assert six["outputs"] == [f"z{j}" for j in range(1, 7)]


def test_a_body_plan_trajectory_says_which_springs_exist_and_what_they_join():
    g = _exp4_genome()
    t = api.simulate(_source(g, GROUPS4))
    F, T1, S = t["fish"], t["frames"], t["springs"]
    assert (S, t["pairs"], t["inputs"]) == (12, 6, 16)
    lay = genome.layout(GROUPS4)
    plan = genome.bodyplan(lay, np.array([g]))
    on = np.concatenate((plan["on"][0], plan["on"][0]))  # [left pairs, right pairs]
    got_on = np.reshape(t["springOn"], (F, S))
    assert (got_on == on).all()
    bodies = np.reshape(t["springBodies"], (F, S, 2))
    ends = np.stack((plan["front"][0], plan["back"][0]), -1)
    for s in np.flatnonzero(on):
        assert tuple(bodies[0, s]) == tuple(ends[s % 6])
    # an absent spring is never drawn: NaN ends and length; the others finite
    spring_ends = t["springEnds"].reshape(T1, F, S, 4)
    assert np.isnan(spring_ends[:, :, ~on]).all() and np.isfinite(spring_ends[:, :, on]).all()
    assert np.isnan(t["springLength"].reshape(T1, F, S)[:, :, ~on]).all()
    assert t["z"].size == T1 * F * 6 and t["output"].size == T1 * F * 6 and t["obs"].size == T1 * F * 16


def test_the_gallery_fish_of_experiment_4_swims():
    t = api.simulate({"source": {"kind": "genome", "genome": _exp4_genome(), "groups": GROUPS4, "goals": [0]}})
    head = t["head"].reshape(t["frames"], 2)
    assert np.hypot(*(head[-1] - head[0])) > 1.0  # m in the trial: it swims


def test_experiment_3_trajectories_keep_the_papers_springs():
    t = api.simulate(_source(_mid_genome(GROUPS3), GROUPS3, [0]))
    assert (t["springs"], t["pairs"], t["inputs"]) == (6, 3, 10)
    assert all(t["springOn"])
    assert t["springBodies"] == [0, 3, 1, 4, 2, 5] * 2
    assert np.isfinite(t["springEnds"]).all() and np.isfinite(t["springLength"]).all()


def test_a_plan_without_any_spring_pair_is_refused_naming_the_field():
    lay = genome.layout(GROUPS4)
    g = _mid_genome(GROUPS4)
    for j in range(lay.n_pairs):
        g[lay.index[f"on{j}"]] = 0.2
    with pytest.raises(FieldError) as e:
        api.simulate(_source(g, GROUPS4))
    assert e.value.field == f"source.genome[{lay.index['on0']}]"
    assert e.value.allowed == "at least one of on0..on5 in [0.5, 1] (a spring pair that exists)"
    assert str(e.value).startswith(f"source.genome[{lay.index['on0']}] = ")
    with pytest.raises(FieldError) as e:
        api.genome_file({"genome": g.tolist(), "groups": GROUPS4, "params": {}, "fitness": None, "perGoal": None})
    assert e.value.field == f"genome[{lay.index['on0']}]"
    # a body-plan gene out of range: the gene and its bounds
    g = _mid_genome(GROUPS4)
    g[lay.index["span2"]] = 7.0
    with pytest.raises(FieldError) as e:
        api.simulate(_source(g, GROUPS4))
    assert e.value.field == f"source.genome[{lay.index['span2']}]" and e.value.allowed.startswith("span2: a number in [1, 6]")


def test_genome_files_of_the_body_plan_are_version_2():
    f = api.genome_file({"genome": _exp4_genome(), "groups": GROUPS4, "params": {}, "fitness": None, "perGoal": None})
    assert f["version"] == 2
    f3 = api.genome_file(
        {"genome": _mid_genome(GROUPS3).tolist(), "groups": GROUPS3, "params": {}, "fitness": None, "perGoal": None}
    )
    assert f3["version"] == 1


def test_a_race_of_mixed_body_plans_pads_the_paper_fish():
    racers = [
        {"genome": _mid_genome(GROUPS3).tolist(), "groups": GROUPS3, "params": {}, "fitness": None},
        {"genome": _exp4_genome(), "groups": GROUPS4, "params": {}, "fitness": None},
    ]
    t = api.race_trajectory({"racers": racers})
    F, T1, S = t["fish"], t["frames"], t["springs"]
    assert (F, S, t["pairs"], t["inputs"]) == (2, 12, 6, 16)
    on = np.reshape(t["springOn"], (F, S))
    paper = [True] * 3 + [False] * 3
    assert on[0].tolist() == paper + paper  # left 1-3, right 1-3, the rest absent
    assert np.reshape(t["springBodies"], (F, S, 2))[0, :3].tolist() == [[0, 3], [1, 4], [2, 5]]
    ends = t["springEnds"].reshape(T1, F, S, 4)
    assert np.isnan(ends[:, 0, ~on[0]]).all() and np.isfinite(ends[:, 0, on[0]]).all()
    for name, width in (("z", 6), ("obs", 16), ("output", 6), ("hidden", 8)):
        assert t[name].size == T1 * F * width, name
