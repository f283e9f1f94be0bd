"""A fixed workload run identically under CPython and under Pyodide, to compare them.

`run()` returns plain JSON-able numbers: a travelling-wave swim and a batch of random
experiment-3 networks (per-fish springs and attachments) towards the four goals.
`scripts/pyodide_run.mjs` calls it inside Pyodide in Node; tests/python/test_pyodide.py
compares the two. `bench()` times the batch-200 workload in whichever runtime runs it.
"""

from __future__ import annotations

import numpy as np

from ..engine import genome
from ..engine.drives import Wave
from ..engine.fish import make_fish
from ..engine.model import build_model
from ..engine.rollout import evaluate, simulate


def run(steps: int = 120) -> dict:
    m = build_model(dict(k=10000))
    wave = simulate(m, make_fish(m, 1), Wave(1.0, 4.0, 1.0), 0, steps=steps, record=True)
    lay = genome.layout(genome.EXPERIMENTS[3])
    g = genome.random_genomes(lay, 6, np.random.default_rng(7))
    ev = evaluate(m, genome.decode(lay, g, genome.defaults_from_params(m.params)), steps=steps)
    assert wave.record is not None
    X = wave.record["X"][0]
    return dict(
        wave_x=X.real.tolist(),
        wave_y=X.imag.tolist(),
        wave_th=wave.final.th[0].tolist(),
        wave_fitness=float(wave.fitness[0]),
        per_goal=ev.per_goal.tolist(),
        fitness=ev.fitness.tolist(),
        flags=ev.flags.tolist(),
        numpy=np.__version__,
    )


def bench(batch: int = 200, steps: int = 60, repeat: int = 3) -> dict:
    from .bench import run_bench

    return run_bench(build_model(), [batch], steps, repeat)
