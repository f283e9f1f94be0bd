"""The PSO/GA hybrid of SPEC §8: stall detection and how each population is built."""

import json

import numpy as np

from pysim.engine.genome import EXPERIMENTS, layout
from pysim.evolution.optim import GA, PSO, Hybrid, HybridParams, from_state

LAY = layout(EXPERIMENTS[2])


def _hybrid(P=20, patience=4, seed=0):
    return Hybrid(LAY, HybridParams(population=P, patience=patience), np.random.default_rng(seed))


def test_pso_stall_switches_to_a_ga_of_the_personal_bests():
    h = _hybrid()
    assert h.phase == "PSO"
    first = h.ask()
    f0 = np.linspace(1.0, 2.0, 20)  # distinct; never beaten later
    h.tell(f0)
    pbest_x, pbest_f = first, f0
    for _ in range(4):  # 4 = patience iterations without improvement
        assert h.phase == "PSO"
        h.tell(np.zeros(20))
    assert h.phase == "GA" and h.switches == [[5, "PSO", "GA"]]
    # the GA's population was the personal bests (the first positions, fitness f0):
    # its elites are the best 20% of them, already bred into the first GA generation
    ga = h.inner
    assert isinstance(ga, GA)
    top = np.argsort(-pbest_f)[:4]
    np.testing.assert_array_equal(ga.elite_x, pbest_x[top])
    np.testing.assert_array_equal(ga.elite_f, pbest_f[top])
    np.testing.assert_array_equal(h.ask()[:4], pbest_x[top])
    assert h.best()[1] == 2.0
    np.testing.assert_array_equal(h.best()[0], first[-1])


def test_ga_stall_switches_back_to_a_swarm_drawn_from_the_elites():
    h = _hybrid()
    for _ in range(5):
        h.tell(np.ones(20))  # PSO: first tell sets the reference, 4 stall
    assert h.phase == "GA"
    x = h.ask()
    h.tell(np.arange(20.0))  # GA phase reference
    elites_x = h.inner.elite_x.copy()
    np.testing.assert_array_equal(elites_x, x[[19, 18, 17, 16]])
    for _ in range(3):
        h.tell(np.zeros(20))
        assert h.phase == "GA"
    before = [e.copy() for e in (h.inner.elite_x, h.inner.elite_f)]
    h.tell(np.zeros(20))  # 4th stalled GA iteration -> PSO
    assert h.phase == "PSO" and h.switches[-1] == [10, "GA", "PSO"]
    pso = h.inner
    assert isinstance(pso, PSO) and pso.pbest_x.shape == (20, LAY.n)
    # every particle starts at (and has as personal best) one of the GA's elites
    ex, ef = before
    for px, pf in zip(pso.pbest_x, pso.pbest_f):
        j = [k for k in range(len(ex)) if np.array_equal(ex[k], px)]
        assert j and ef[j[0]] == pf
    # drawn at random, with replacement: more than one distinct elite, some repeated
    n_distinct = len({tuple(p) for p in pso.pbest_x})
    assert 1 < n_distinct <= len(ex)


def test_improving_mean_alone_prevents_a_switch():
    h = _hybrid(patience=3)
    for i in range(20):
        f = np.full(20, 0.1 * i)  # the mean rises every iteration ...
        f[1] = 5.0 if i == 0 else 0.0  # ... the best stays 5.0 from iteration 0
        h.tell(f)
    assert h.phase == "PSO" and h.switches == []


def test_phases_alternate_on_a_constant_fitness():
    h = _hybrid(patience=2)
    phases = []
    for _ in range(12):
        h.tell(np.ones(20))
        phases.append(h.phase)
    # each phase: one tell sets the reference, then 2 stalled tells -> switch
    assert phases == ["PSO", "PSO", "GA", "GA", "GA", "PSO"] * 2
    assert [s[0] for s in h.switches] == [3, 6, 9, 12]
    assert [s[2] for s in h.switches] == ["GA", "PSO", "GA", "PSO"]


def test_resume_across_a_switch_is_identical():
    a, b = _hybrid(seed=5), _hybrid(seed=5)
    fn = lambda x: 1.0 / (1.0 + np.sum(((x - LAY.start_lo) / (LAY.hi - LAY.lo)) ** 2, 1))
    for _ in range(3):
        a.tell(fn(a.ask()))
        b.tell(fn(b.ask()))
    b = from_state(LAY, json.loads(json.dumps(b.state_dict(), allow_nan=False)))
    for _ in range(40):
        xa, xb = a.ask(), b.ask()
        np.testing.assert_array_equal(xa, xb)
        fa = np.round(fn(xa), 2)  # rounding forces stalls and switches
        a.tell(fa)
        b.tell(fa)
    assert a.switches == b.switches and len(a.switches) >= 2
