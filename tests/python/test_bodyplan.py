"""Experiment 4's body plan in the engine: any pairs, batched per fish (issue 26)."""

import numpy as np
import pytest

from pysim.engine import genome
from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.engine.rollout import evaluate, simulate_genome

MODEL = build_model({"steps": 90})
LAY3, LAY4 = genome.layout(genome.EXPERIMENTS[3]), genome.layout(genome.EXPERIMENTS[4])
DEFAULTS = genome.defaults_from_params(MODEL.params)


def _plans(n: int, seed: int = 3) -> np.ndarray:
    return genome.random_genomes(LAY4, n, np.random.default_rng(seed))


def test_fish_of_different_plans_step_together_and_alone_with_the_same_bits():
    g = _plans(12)
    d = genome.decode(LAY4, g, DEFAULTS)
    assert len({tuple(map(tuple, np.c_[d.front, d.back, d.on])) for d in [d.take(i, i + 1) for i in range(12)]}) == 12
    together = evaluate(MODEL, d)
    for i in (0, 5, 11):
        alone = evaluate(MODEL, d.take(i, i + 1))
        assert alone.per_goal[0].tolist() == together.per_goal[i].tolist()
    assert not together.flags.any() and (together.fitness > 0).all()


def test_an_absent_pair_exerts_nothing_whatever_its_other_genes():
    g = _plans(1)[0]
    ix = LAY4.index
    g[ix["on4"]] = 0.1  # pair 4 off
    h = g.copy()
    for name, value in (("k4", 19000.0), ("b4", 150.0), ("u4f", 0.9), ("v4b", -1.0), ("front4", 0.2), ("span4", 5.5)):
        h[ix[name]] = value
    for name in [f"h{j}.w{4 + 4}" for j in range(8)] + [f"h{j}.w{10 + 4}" for j in range(8)]:
        h[ix[name]] = 7.0  # the weights of its (silent) stretch inputs
    a, b = simulate_genome(MODEL, LAY4, g, goals=(0, 2)), simulate_genome(MODEL, LAY4, h, goals=(0, 2))
    np.testing.assert_array_equal(a.rollout.fitness, b.rollout.fitness)
    np.testing.assert_array_equal(a.rollout.record["th"], b.rollout.record["th"])
    assert not a.fish.on[0, [4, 10]].any() and a.fish.k[0, 4] == 0.0


def test_the_papers_plan_as_a_body_plan_swims_as_experiment_3():
    """Pairs 0-2 from body j across 3 joints, pairs 3-5 off, the network's extra inputs
    unweighted: the same fish as experiment 3's genome (up to the products' round-off)."""
    g3 = genome.random_genomes(LAY3, 1, np.random.default_rng(8))[0]
    d3 = genome.decode(LAY3, g3[None])
    g4 = np.zeros(LAY4.n)
    ix3, ix4 = LAY3.index, LAY4.index
    inputs = {i: i for i in range(4)} | {4 + j: 4 + j for j in range(3)} | {7 + j: 10 + j for j in range(3)}
    for h in range(8):
        for i3, i4 in inputs.items():
            g4[ix4[f"h{h}.w{i4}"]] = g3[ix3[f"h{h}.w{i3}"]]
        for kind in ("theta", "gain"):
            g4[ix4[f"h{h}.{kind}"]] = g3[ix3[f"h{h}.{kind}"]]
    for o in range(6):
        src = o if o < 3 else 0  # pairs 3-5 are off: their outputs drive nothing
        for name in [f"w{i}" for i in range(8)] + ["theta", "gain"]:
            g4[ix4[f"o{o}.{name}"]] = g3[ix3[f"o{src}.{name}"]]
    for j in range(3):
        for name in ("k", "b", "u", "v"):
            for end in ("f", "b") if name in "uv" else ("",):
                g4[ix4[f"{name}{j}{end}"]] = g3[ix3[f"{name}{j}{end}"]]
        g4[ix4[f"on{j}"]], g4[ix4[f"front{j}"]], g4[ix4[f"span{j}"]] = 1.0, j + 0.5, 3.5
    for j in range(3, 6):
        g4[ix4[f"on{j}"]], g4[ix4[f"front{j}"]], g4[ix4[f"span{j}"]] = 0.0, 0.5, 1.5
        g4[ix4[f"k{j}"]], g4[ix4[f"u{j}f"]] = 5000.0, 0.5
    d4 = genome.decode(LAY4, g4[None])
    assert d4.front[0, :3].tolist() == [0, 1, 2] and d4.back[0, :3].tolist() == [3, 4, 5] and d4.on[0].sum() == 3
    e3, e4 = evaluate(MODEL, d3), evaluate(MODEL, d4)
    np.testing.assert_allclose(e4.per_goal, e3.per_goal, rtol=1e-9)
    assert e3.fitness[0] > 0


def test_a_pair_of_no_length_is_not_built():
    # the back end of body 2 (u = 1) to the front end of body 3 (u = 0), both at the edge:
    # the same point in the straight pose, so no length (it would divide by zero)
    fish = make_fish(MODEL, 1, front=[[2, 0]], back=[[3, 5]], on=[[True, True]], u=[[[1.0, 0.0], [0.5, 0.5]]], v=1.0)
    assert fish.on[0].tolist() == [False, True, False, True] and fish.k[0, 0] == 0.0
    assert np.isfinite(fish.l0).all() and fish.l0.min() > 1.0  # the placeholder: head to tail


def test_a_spring_may_span_one_to_five_joints():
    fish = make_fish(MODEL, 1, front=[[0, 0, 4]], back=[[1, 5, 5]], on=[[True, True, True]])
    # the straight-pose lengths: mid-side to mid-side over the bodies in between, and across
    # the difference of the two sides' half-widths there (u = 0.5, v = 1)
    L, tab = MODEL.length, MODEL.tab
    half = 0.25 * (tab[:, 3] + tab[:, 4])
    expect = [np.hypot(L[a] / 2 + L[a + 1 : c].sum() + L[c] / 2, half[a] - half[c]) for a, c in ((0, 1), (0, 5), (4, 5))]
    np.testing.assert_allclose(fish.l0[0, :3], expect, rtol=1e-12)
    assert fish.ends[0, :3].tolist() == [[0, 1], [0, 5], [4, 5]]


def test_a_plan_without_springs_is_refused_naming_the_genes():
    g = _plans(1)[0]
    for j in range(6):
        g[LAY4.index[f"on{j}"]] = 0.49
    with pytest.raises(
        ValueError, match=r"no spring pair: on0\.\.on5 are all below 0\.5; allowed: at least one in \[0\.5, 1\]"
    ) as e:
        genome.check_plan(LAY4, g)
    assert e.value.field == f"values[{LAY4.index['on0']}]"
    g[LAY4.index["on3"]] = 0.5
    genome.check_plan(LAY4, g)  # one pair is enough


def test_the_bench_compares_the_two_experiments_in_one_run():
    from pysim.tools import bench_plan

    r = bench_plan.measure(MODEL, batch=8, steps=3, repeat=1)
    e3, e4 = r["experiments"]["3"], r["experiments"]["4"]
    # the same numpy calls per step: the body plan costs bigger arrays, not more calls
    assert e3["calls_per_step"] == e4["calls_per_step"] and r["calls_ratio"] == 1.0
    assert e3["mean_pairs"] == 3.0 and 0 < e4["mean_pairs"] <= 6
    text = bench_plan.format_report(r)
    assert "cost per fish-step, experiment 4 / 3: x" in text and "numpy calls x1.000" in text
