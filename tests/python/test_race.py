"""pysim.api.race: several genomes scored and swum towards one goal (the Race cell)."""

import json
from pathlib import Path

import numpy as np
import pytest

from pysim import api
from pysim.api.files import file_check
from pysim.api.race import LANE, race_score, race_trajectory
from pysim.errors import FieldError

GENOMES = Path(__file__).resolve().parents[2] / "public" / "genomes"


def gallery(name: str) -> dict:
    s = file_check({"file": json.loads((GENOMES / f"{name}.json").read_text())})
    return {"genome": s["genome"], "groups": s["groups"], "params": s["params"], "fitness": s["fitness"]}


@pytest.fixture(scope="module")
def three():
    return [gallery(n) for n in ("exp1", "exp2", "exp3")]


def test_gallery_race_order_and_verified_fitness(three):
    s = race_score({"racers": three, "goal": 0})
    # pinned: tests/e2e/race.spec.ts expects the same order in the browser
    assert s["rank"] == [2, 1, 0]
    assert s["order"] == [2, 1]  # experiment 1 does not reach goal 0 in its 5 s trial
    r = s["racers"]
    assert [x["reachTime"] for x in r] == [None, pytest.approx(185 / 60), pytest.approx(146 / 60)]
    assert all(x["verified"] for x in r) and s["problems"] == []
    assert r[2]["fitness"] == pytest.approx(24080288405.578247, rel=1e-9)
    assert r[0]["perGoal"] == pytest.approx([379.2656577852054, 282.080913651689, 84.87070326709807, 269.6967415340979])
    json.dumps(s, allow_nan=False)  # plain JSON for the "json" transport


def test_a_batch_scores_each_genome_as_it_scores_alone(three):
    alone = [race_score({"racers": [g]})["racers"][0]["fitness"] for g in three]
    together = race_score({"racers": three + three})["racers"]
    assert [x["fitness"] for x in together] == alone + alone


def test_bad_racers_are_listed_and_the_rest_still_scored(three):
    bad_gene = {**three[1], "genome": [*three[1]["genome"][:130], 1e9, *three[1]["genome"][131:]]}
    wrong_claim = {**three[2], "fitness": 1.0}
    s = race_score({"racers": [three[0], bad_gene, {"groups": ["gills"]}, wrong_claim]})
    assert [p["index"] for p in s["problems"]] == [1, 2]
    assert s["problems"][0]["field"] == "racers[1].genome[130]"
    assert s["problems"][0]["allowed"].startswith("k2: a number in [")
    assert s["problems"][1]["field"] == "racers[2].groups"
    assert [x["index"] for x in s["racers"]] == [0, 3]
    assert s["racers"][1]["verified"] is False and s["racers"][1]["relDiff"] > 1
    assert s["rank"] == [3, 0]


def test_the_request_itself_is_checked(three):
    with pytest.raises(FieldError, match=r"^race\.racers = \[\]: allowed a list of 1 to 200 racers"):
        race_score({"racers": []})
    reply = json.loads(api.call("race_score", json.dumps({"racers": three, "goal": 4})))
    assert reply["error"]["field"] == "race.goal"
    reply = json.loads(api.call("race_score", json.dumps({"racers": [{**three[0], "params": {"dt": -1}}]})))
    assert reply["ok"]["problems"][0]["field"].startswith("racers[0].params")


def test_race_trajectory_puts_each_trial_in_its_lane(three):
    t = race_trajectory({"racers": three, "goal": 0})
    T, F = t["frames"], t["fish"]
    assert (T, F) == (301, 3)
    goals = t["goals"].reshape(F, 2)
    assert goals.tolist() == [[10.0, -LANE], [10.0, 0.0], [10.0, LANE]]
    head = t["head"].reshape(T, F, 2)
    # each lane is its fish's own trial, translated: the same as simulate() towards goal 0
    for f, g in enumerate(three):
        alone = api.simulate(
            {"params": g["params"], "source": {"kind": "genome", "genome": g["genome"], "groups": g["groups"], "goals": [0]}}
        )
        own = alone["head"].reshape(T, 1, 2)[:, 0]
        assert np.allclose(head[:, f] - [0.0, (f - 1) * LANE], own, rtol=0, atol=1e-12)
        assert t["fitness"][f] == alone["fitness"][0]
    assert t["springEnds"].dtype == np.float32 and t["pose"].shape == (T * F * 6 * 3,)


def test_racers_with_other_time_steps_share_one_clock(three):
    short = {**three[2], "params": {**three[2]["params"], "steps": 150}, "fitness": None}
    t = race_trajectory({"racers": [three[1], short]})
    assert t["frames"] == 301
    pose = t["pose"].reshape(301, 2, 6, 3)
    assert np.array_equal(pose[150:, 1], np.broadcast_to(pose[150, 1], pose[150:, 1].shape))  # held at its end
    with pytest.raises(FieldError, match=r"race\.racers"):
        race_trajectory({"racers": three + three[:2]})
