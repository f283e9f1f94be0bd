"""pysim.results.plans: the body plan of a fish (which pairs exist, their bodies, the
joints they span), the similarity of plans and its chance level, and the experiment-4
measures over runs that docs/results.md prints."""

import math

import numpy as np
import pytest

from helpers import bodyplan_values
from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.results import analysis, plans

MODEL = build_model({"steps": 60})


def test_the_papers_fish_has_three_pairs_over_three_joints():
    pairs = plans.pairs_of(make_fish(MODEL, 1))
    assert pairs == [(0, 0, 3), (1, 1, 4), (2, 2, 5)]
    assert plans.plan_text(pairs) == "0:0-3,1:1-4,2:2-5" and plans.spans_text(pairs) == "3,3,3"
    assert plans.as_json(pairs)[1] == {"slot": 1, "front": 1, "back": 4, "joints": 3}


def test_a_body_plan_lists_only_the_pairs_the_fish_builds():
    front = np.array([[0, 1, 2, 4, 0, 3]])
    back = np.array([[3, 2, 5, 5, 1, 4]])
    on = np.array([[True, True, False, True, True, False]])
    u = np.full((1, 6, 2), 0.5)
    u[0, 4] = [1.0, 0.0]  # pair 4: the back end of body 0 to the front end of body 1, a point
    f = make_fish(MODEL, 1, front=front, back=back, on=on, u=u, v=1.0)
    pairs = plans.pairs_of(f)
    assert pairs == [(0, 0, 3), (1, 1, 2), (3, 4, 5)]  # 2, 5 off; 4 shorter than 1 cm
    assert plans.plan_text(pairs) == "0:0-3,1:1-2,3:4-5" and plans.spans_text(pairs) == "3,1,1"
    springs = plans.springs_json(f)
    assert [s["name"] for s in springs] == [f"{side}{j}" for side in "LR" for j in range(6)]
    assert springs[7] == {"name": "R1", "pair": 1, "side": "right", "exists": True, "front": 1, "back": 2, "joints": 1}
    assert springs[4] == {"name": "L4", "pair": 4, "side": "left", "exists": False, "front": None, "back": None, "joints": None}


def test_similarity_is_the_multiset_jaccard_index_of_the_body_pairs():
    a = [(0, 0, 3), (1, 1, 4)]
    assert plans.similarity(a, [(5, 1, 4), (2, 0, 3)]) == 1.0  # slots do not matter
    assert plans.similarity(a, [(3, 0, 3), (2, 2, 5)]) == pytest.approx(1 / 3)
    assert plans.similarity([(0, 0, 3), (1, 0, 3)], [(0, 0, 3)]) == 0.5  # a pair twice counts twice
    assert plans.similarity(a, [(0, 4, 5)]) == 0.0
    assert plans.mean_similarity([a, a, [(0, 4, 5)]]) == pytest.approx(1 / 3)  # (1 + 0 + 0) / 3
    assert plans.mean_similarity([a]) is None


def test_the_chance_levels_of_a_random_first_population():
    assert plans.chance_spans() == pytest.approx({1: 0.36, 2: 0.28, 3: 0.20, 4: 0.12, 5: 0.04})
    assert pytest.approx(2.2) == plans.CHANCE_MEAN_SPAN and pytest.approx(0.64) == plans.CHANCE_SEVERAL
    # two random plans (3 of 6 slots on, on average, among 15 body pairs) share about a seventh
    assert plans.chance_similarity() == pytest.approx(0.1398, abs=5e-4)


def test_the_replayed_fish_of_a_body_plan_genome_has_its_pairs():
    groups, g = bodyplan_values(((0, 0, 3), (2, 1, 5), (4, 3, 4)))
    rep = analysis.replay({"groups": groups, "values": g, "model_params": MODEL.params, "fitness": None})
    assert [plans.pairs_of(rep.fish, i) for i in range(4)] == [[(0, 0, 3), (2, 1, 5), (4, 3, 4)]] * 4  # every goal's fish
    assert plans.as_json(plans.pairs_of(rep.fish)) == [
        {"slot": 0, "front": 0, "back": 3, "joints": 3},
        {"slot": 2, "front": 1, "back": 5, "joints": 4},
        {"slot": 4, "front": 3, "back": 4, "joints": 1},
    ]
    m = analysis.analyse({"groups": groups, "values": g, "model_params": MODEL.params, "fitness": None}, rep)
    assert len(m["k"]) == 6 and "pairs" not in m  # every slot's gene; the page's analysis keeps its keys


def _row(e, seed, fitness, pairs=(), lag=1.0, ratio=2.0):
    return {
        "experiment": e,
        "seed": seed,
        "stored_fitness": fitness,
        "pairs": plans.as_json(pairs),
        "phase_lag": lag,
        "phase_lag_cycles": None if lag is None else lag / (2 * math.pi),
        "amplitude_ratio": ratio,
        "period": 0.5,
    }


def test_over_runs_answers_the_issues_questions():
    rows = [
        _row(3, 0, 100.0),
        _row(3, 1, 100.0),
        _row(3, 2, 100.0),
        _row(4, 0, 150.0, [(0, 0, 3), (1, 1, 4), (3, 2, 3)], lag=1.5, ratio=3.0),  # spans 3, 3, 1: wave
        _row(4, 1, 90.0, [(2, 0, 3), (5, 1, 4)], lag=0.5, ratio=3.0),  # lag below π/4: no wave
        _row(4, 2, 120.0, [(0, 4, 5), (1, 3, 4), (2, 0, 2)], lag=2.0, ratio=1.5),  # spans 1, 1, 2: wave
    ]
    m = plans.over_runs(rows)
    assert m["beats"] == (2, 3)
    assert [p["against"] for p in m["runs"]] == [100.0, 100.0, 100.0]
    assert m["pair_counts"] == [3, 2, 3]
    assert m["span_counts"] == {1: 3, 2: 1, 3: 4, 4: 0, 5: 0}
    assert m["mean_span"] == pytest.approx(17 / 8) and m["several"] == pytest.approx(5 / 8)
    # seeds 0 and 1 share 0-3 and 1-4 of 3 body pairs; seed 2 shares none with either
    assert m["similarity"] == pytest.approx((2 / 3 + 0 + 0) / 3)
    assert m["common"][:2] == [((0, 3), 2), ((1, 4), 2)]
    assert m["several_joints"] == (True, 2)  # runs 0 and 1: most pairs over 2+ joints; run 2 not
    assert m["wave"] == (True, 2)
    assert [p["wave"] for p in m["runs"]] == [True, False, True]
    assert m["wave_by_span"] == {"several": (1, 2), "short": (1, 1)}
    assert plans.over_runs([_row(3, 0, 1.0)]) is None


def test_pairs_pushed_to_a_gene_bound_are_counted():
    groups, g = bodyplan_values(((0, 0, 3), (2, 1, 5), (4, 3, 4)))
    from pysim.engine import genome

    lay = genome.layout(groups)
    g[lay.index["front2"]] = 0.0  # the lower bound: body 0 (slot 2 now 0-4)
    g[lay.index["span4"]] = 6.0  # the upper bound: to the tail
    g[lay.index["span1"]] = 1.0  # a bound, but slot 1 is off: not counted
    pairs = [(0, 0, 3), (2, 0, 4), (4, 3, 5)]
    assert plans.at_bounds({"groups": groups, "values": g}, pairs) == 2
    rows = [{**_row(4, 0, 1.0, pairs), "genome": {"groups": groups, "values": g}}]
    assert plans.over_runs(rows)["at_bounds"] == 2 and plans.over_runs([_row(4, 0, 1.0, pairs)])["at_bounds"] is None
