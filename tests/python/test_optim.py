"""PSO and GA of SPEC §8: update rules, operators, benchmarks, state."""

import json

import numpy as np
import pytest

from pysim.errors import FieldError
from pysim.engine.genome import EXPERIMENTS, layout
from pysim.evolution.optim import GA, PSO, REGISTRY, GAParams, PSOParams, Space, from_state, make_params


def sphere(x):
    return np.sum(x**2, axis=1)


def rastrigin(x):
    return 10 * x.shape[1] + np.sum(x**2 - 10 * np.cos(2 * np.pi * x), axis=1)


class FixedRandom:
    """Stand-in RNG returning preset R1, R2 matrices."""

    def __init__(self, *draws):
        self.draws = list(draws)

    def random(self, shape):
        return np.broadcast_to(self.draws.pop(0), shape).astype(float)


# --- PSO ------------------------------------------------------------------------------


def test_pso_update_matches_a_hand_computed_case():
    sp = Space.box(2, -10, 10, -1, 1)  # clamp = 0.5 * 2 = 1.0
    opt = PSO(sp, PSOParams(population=2), np.random.default_rng(0))
    opt.x = np.array([[0.0, 0.0], [2.0, 2.0]])
    opt.v = np.array([[0.1, -0.1], [0.0, 0.0]])
    opt.pbest_x = np.array([[1.0, 0.0], [2.0, 2.0]])
    opt.pbest_f = np.array([5.0, 1.0])
    opt.rng = FixedRandom(0.5, 0.25)  # R1 = 0.5 I, R2 = 0.25 I
    opt.tell([3.0, 10.0])
    # particle 1 improves (10 > 1) and becomes the global best (2, 2); particle 0 keeps
    # its best (1, 0): v0 = 0.9*(0.1,-0.1) + 2*0.5*(1,0) + 2*0.25*(2,2) = (2.09, 0.91)
    # -> clamped to (1.0, 0.91); v1 = 0.
    np.testing.assert_allclose(opt.v, [[1.0, 0.91], [0.0, 0.0]], rtol=0, atol=1e-15)
    np.testing.assert_allclose(opt.x, [[1.0, 0.91], [2.0, 2.0]], rtol=0, atol=1e-15)
    assert opt.pbest_f.tolist() == [5.0, 10.0] and opt.best()[1] == 10.0
    np.testing.assert_array_equal(opt.gbest_x, [2.0, 2.0])


def test_pso_positions_are_clipped_to_bounds():
    opt = PSO(Space.box(1, -10, 10, -1, 1), PSOParams(population=1), np.random.default_rng(0))
    opt.x, opt.v = np.array([[9.8]]), np.array([[1.0]])
    opt.rng = FixedRandom(0.3, 0.7)
    opt.tell([1.0])  # pbest = gbest = x, so v = 0.9 and x = 10.7 -> 10
    assert opt.v[0, 0] == pytest.approx(0.9) and opt.x[0, 0] == 10.0


def test_pso_nan_fitness_never_becomes_a_best():
    opt = PSO(Space.box(3, -1, 1), PSOParams(population=4), np.random.default_rng(0))
    opt.tell([np.nan, 1.0, np.nan, 0.5])
    assert opt.best()[1] == 1.0 and np.isneginf(opt.pbest_f[0])


# --- GA -------------------------------------------------------------------------------


def _two_elite_ga(lay, P=40, **kw):
    """A GA whose two elites are known: rows 0 and 1 get the highest fitness."""
    rng = np.random.default_rng(3)
    ga = GA(lay, GAParams(population=P, elite_frac=2 / P, **kw), rng)
    f = np.zeros(P)
    f[:2] = [2.0, 1.0]
    parents = ga.ask()[:2]
    ga.tell(f)
    return ga, parents


def test_elites_survive_unchanged_in_fitness_order():
    ga = GA(layout(EXPERIMENTS[3]), GAParams(population=50), np.random.default_rng(1))
    x = ga.ask()
    f = np.random.default_rng(2).random(50)
    ga.tell(f)
    order = np.argsort(-f)[:10]  # 20% of 50
    np.testing.assert_array_equal(ga.ask()[:10], x[order])
    np.testing.assert_array_equal(ga.elite_f, f[order])


def test_crossover_keeps_neuron_blocks_whole():
    lay = layout(EXPERIMENTS[2])
    ga, (pa, pb) = _two_elite_ga(lay, P=202, crossover_prob=1.0, mutation_prob=0.0)
    kids = ga.ask()[2:]
    from_a = np.zeros((len(kids), 11), bool)
    for j, (s, e) in enumerate(lay.blocks[:11]):  # the 11 neurons
        is_a = np.all(kids[:, s:e] == pa[s:e], axis=1)
        is_b = np.all(kids[:, s:e] == pb[s:e], axis=1)
        assert np.all(is_a ^ is_b), f"neuron block {j} was split"
        from_a[:, j] = is_a
    # the two children of a pair are complementary, blocks swapped with probability 1/2
    assert np.all(from_a[0::2] ^ from_a[1::2])
    assert abs(from_a.mean() - 0.5) < 0.05  # 2200 draws: sd 0.011


def test_blx_children_lie_in_the_widened_interval():
    lay = layout(EXPERIMENTS[3])
    ga, (pa, pb) = _two_elite_ga(lay, P=402, crossover_prob=1.0, mutation_prob=0.0)
    kids = ga.ask()[2:, 126:]
    lo, hi = np.minimum(pa, pb)[126:], np.maximum(pa, pb)[126:]
    d = hi - lo
    inside_widened = (kids >= lo - 0.5 * d) & (kids <= hi + 0.5 * d)
    clipped = (kids == lay.lo[126:]) | (kids == lay.hi[126:])
    assert np.all(inside_widened | clipped)
    # uniform over [lo - d/2, hi + d/2]: half the mass lies outside [lo, hi]
    outside = ((kids < lo) | (kids > hi)).mean()
    assert abs(outside - 0.5) < 0.03  # 7200 draws: sd 0.006


def test_no_crossover_gives_copies():
    lay = layout(EXPERIMENTS[3])
    ga, (pa, pb) = _two_elite_ga(lay, P=22, crossover_prob=0.0, mutation_prob=0.0)
    kids = ga.ask()[2:]
    assert all(np.array_equal(k, pa) or np.array_equal(k, pb) for k in kids)


def test_mutation_rate_is_5_percent_and_draws_from_the_mutation_range():
    lay = layout(EXPERIMENTS[3])
    P = 1000
    ga = GA(lay, GAParams(population=P, crossover_prob=0.0), np.random.default_rng(4))
    x0 = ga.ask()[0]
    ga.x = np.tile(x0, (P, 1))  # every parent identical
    ga.tell(np.zeros(P))
    kids = ga.ask()[200:]
    mutated = kids != x0
    # 800 * 144 = 115200 Bernoulli(0.05) draws: sd 0.00064; tolerance 5 sd
    assert abs(mutated.mean() - 0.05) < 0.0032
    lo, hi = lay.mutate_lo, lay.mutate_hi
    vals = np.where(mutated, kids, (lo + hi) / 2)
    assert np.all((vals >= lo) & (vals <= hi))
    # spring genes mutate over their bounds: k reaches above its start range 4000-6000
    k = kids[:, lay.index["k0"]][mutated[:, lay.index["k0"]]]
    assert k.max() > 10000


def test_elite_count_rounds_and_keeps_two_parents():
    assert GAParams().n_elite(50) == 10
    assert GAParams(elite_frac=0.0).n_elite(50) == 2
    assert GAParams(elite_frac=1.0).n_elite(7) == 7


# --- all optimisers -------------------------------------------------------------------


def _run(name, fn, space, P, T, seed, **params):
    opt = REGISTRY[name](space, make_params(name, dict(population=P, **params)), np.random.default_rng(seed))
    best = np.inf
    for _ in range(T):
        x = opt.ask()
        v = fn(x)
        best = min(best, v.min())
        opt.tell(-v)
    return best


def _random_search(fn, space, evals, seed):
    x = np.random.default_rng(1000 + seed).uniform(space.start_lo, space.start_hi, size=(evals, space.n))
    return fn(x).min()


# Margins measured with P=30, T=200 in 30 dimensions, x in [-5.12, 5.12]^30 (the start
# range = the bounds): random search finds sphere ~125 and Rastrigin ~350.  GA and
# hybrid reach < 1 and < 40.  PSO with the paper's φw=0.9, φ1=φ2=2 hardly converges
# (outside the stable region); its clamp keeps it searching: sphere ~60, and on
# Rastrigin it only beats random search with the clamp the fish's network genes have
# relative to their bounds (±1 in [-10, 10] = 0.05 of the width): ~130.
CASES = [
    ("ga", sphere, {}, 0.05),
    ("ga", rastrigin, {}, 0.2),
    ("hybrid", sphere, {}, 0.05),
    ("hybrid", rastrigin, {}, 0.2),
    ("pso", sphere, {}, 0.7),
    ("pso", rastrigin, {"v_clamp": 0.05}, 0.6),
]


@pytest.mark.parametrize("name, fn, params, margin", CASES, ids=[f"{c[0]}-{c[1].__name__}" for c in CASES])
def test_beats_random_search_with_the_same_evaluations(name, fn, params, margin):
    space = Space.box(30, -5.12, 5.12)
    P, T = 30, 200
    for seed in range(3):
        ours = _run(name, fn, space, P, T, seed, **params)
        rand = _random_search(fn, space, P * T, seed)
        assert ours < margin * rand, (seed, ours, rand)


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_smoke_every_registered_optimiser(name):
    lay = layout(EXPERIMENTS[3])
    opt = REGISTRY[name](lay, make_params(name, {"population": 12}), np.random.default_rng(0))
    target = (lay.start_lo + lay.start_hi) / 2
    scale = lay.start_hi - lay.start_lo
    firsts = []
    for _ in range(15):
        x = opt.ask()
        assert x.shape == (12, 144)
        assert np.all((x >= lay.lo) & (x <= lay.hi))
        f = 1.0 / (1.0 + np.sum(((x - target) / scale) ** 2, axis=1))  # >= 0
        firsts.append(f.max())
        opt.tell(f)
    assert opt.best()[1] >= max(firsts) - 1e-12 and opt.best()[1] > firsts[0]
    state = json.loads(json.dumps(opt.state_dict(), allow_nan=False))
    assert state["name"] == name


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_resume_from_json_state_is_identical(name):
    lay = layout(EXPERIMENTS[2])
    fn = lambda x: 1.0 / (1.0 + rastrigin((x - lay.start_lo) / (lay.start_hi - lay.start_lo)))
    params = make_params(name, {"population": 10, "patience": 3} if name == "hybrid" else {"population": 10})
    a = REGISTRY[name](lay, params, np.random.default_rng(7))
    b = REGISTRY[name](lay, params, np.random.default_rng(7))
    for _ in range(12):
        a.tell(fn(a.ask()))
        b.tell(fn(b.ask()))
    b = from_state(lay, json.loads(json.dumps(b.state_dict(), allow_nan=False)))
    for _ in range(25):
        xa, xb = a.ask(), b.ask()
        np.testing.assert_array_equal(xa, xb)
        a.tell(fn(xa))
        b.tell(fn(xb))
    assert a.best()[1] == b.best()[1]


@pytest.mark.parametrize(
    "cls, kw, field, allowed",
    [
        (PSOParams, {"w": -1.0}, "w", "a number in [0, 10]"),
        (PSOParams, {"population": 2.5}, "population", "an integer in [1, 100000]"),
        (GAParams, {"mutation_prob": 1.5}, "mutation_prob", "a number in [0, 1]"),
        (GAParams, {"elite_frac": float("nan")}, "elite_frac", "a number in [0, 1]"),
    ],
)
def test_bad_params_name_the_field_and_range(cls, kw, field, allowed):
    with pytest.raises(FieldError) as e:
        cls(**kw)
    assert (e.value.field, e.value.allowed) == (field, allowed)


def test_unknown_optimizer_and_param_names_are_refused():
    with pytest.raises(FieldError, match="allowed: one of \\['ga', 'hybrid', 'pso'\\]"):
        make_params("cmaes")
    with pytest.raises(FieldError, match="unknown PSOParams field\\(s\\) \\['inertia'\\]"):
        make_params("pso", {"inertia": 0.5})


def test_every_optimiser_parameter_has_a_default_and_a_source():
    from pysim.evolution.optim import SOURCES, params_json

    d = json.loads(json.dumps(params_json()))
    assert d["defaults"]["pso"] == {"population": 50, "w": 0.9, "c1": 2.0, "c2": 2.0, "v_clamp": 0.5, "v_init": 0.0}
    assert d["defaults"]["ga"] == {
        "population": 50,
        "elite_frac": 0.2,
        "crossover_prob": 0.6,
        "mutation_prob": 0.05,
        "blx_alpha": 0.5,
    }
    assert d["defaults"]["hybrid"]["patience"] == 10
    for params in d["defaults"].values():
        for key in params:
            assert key in ("pso", "ga") or key in SOURCES, key
