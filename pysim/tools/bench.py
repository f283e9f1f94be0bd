"""`python -m pysim bench`: how fast the engine is, and how many numpy calls it makes.

Throughput is fish-steps per second (one fish advanced one 1/60 s control step, with its
network, its sub-steps and its fitness), the median of several timings, for a batch of
network-driven fish (random genomes of experiment 1, the paper's start ranges). Numpy
calls per control step are counted with pysim.tools.counting (not estimated), split into
physics, network and fitness/loop. The paper-scale estimate is 30 M fish-steps
(50 genomes × 4 goals × 300 steps × 500 iterations) at the batch-200 rate.
"""

from __future__ import annotations

import platform
import sys
import time

import numpy as np

from .. import __version__
from .counting import Counted, counted
from ..engine.drives import Network
from ..engine.fish import make_fish
from ..engine.model import Model
from ..engine.network import forward
from ..engine.physics import step
from ..engine.rollout import simulate

PAPER_FISH_STEPS = 50 * 4 * 300 * 500


def random_net(batch: int, seed: int = 0):
    """Networks drawn from the genome's start ranges (pysim.engine.genome.KINDS: weights and
    thresholds, gains), drawn layer by layer (the benchmarks' fixed workload)."""
    from ..engine.genome import KINDS
    from ..engine.network import N_HIDDEN, N_IN, N_OUT, make_net

    r = np.random.default_rng(seed)
    draw = lambda kind, *shape: r.uniform(KINDS[kind]["start"][0], KINDS[kind]["start"][1], shape)
    w = lambda *s: draw("w", *s)
    th = lambda *s: draw("theta", *s)
    g = lambda *s: draw("gain", *s)
    return make_net(
        w(batch, N_IN, N_HIDDEN),
        th(batch, N_HIDDEN),
        g(batch, N_HIDDEN),
        w(batch, N_HIDDEN, N_OUT),
        th(batch, N_OUT),
        g(batch, N_OUT),
    )


def count_calls(model: Model, batch: int = 200, steps: int = 20) -> dict:
    """Numpy calls per control step, counted on a network-driven batch mid-swim."""
    fish = make_fish(model, batch)
    ctrl = Network(random_net(batch))
    warm = simulate(model, fish, ctrl, 0, steps=30).final  # a state mid-swim (limits active)
    cm, cf, cs = counted(model), counted(fish), counted(warm)
    cnet = Network(counted(ctrl.net))

    def per_step(fn):
        Counted.calls = 0
        fn()
        return Counted.calls

    z = np.full((batch, 3), 0.5).view(Counted)
    from ..engine.fitness import observe, points_matrix, step_terms

    goal = np.full((batch, 1), model.goals[0]).view(Counted)
    pts = points_matrix(model).view(Counted)
    obs, d, facing = observe(cm, cf, cs, goal, pts, True)
    physics = per_step(lambda: step(cm, cf, cs, z))
    network = per_step(lambda: forward(cnet.net, obs))
    inv_d0 = np.full(batch, 0.1).view(Counted)
    fitness = per_step(
        lambda: (observe(cm, cf, cs, goal, pts, True), step_terms(cm, d, facing, inv_d0, np.zeros(batch, bool).view(Counted)))
    )

    # the whole loop, per step, by difference of two rollout lengths (removes set-up calls)
    def loop(n):
        Counted.calls = 0
        simulate(cm, cf, cnet, 0, steps=n, state=cs)
        return Counted.calls

    total = (loop(2 * steps) - loop(steps)) / steps
    return dict(physics=physics, network=network, fitness=fitness, total=total, substeps=int(model.params["substeps"]))


def _minor_faults() -> int | None:
    try:
        import resource
    except ImportError:  # Pyodide
        return None
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def time_batch(model: Model, batch: int, steps: int, repeat: int, faults: dict | None = None) -> float:
    """Median fish-steps per second of a network-driven batch; `faults`, if given, gets
    "per_step": the process's minor page faults per control step during the timings."""
    fish = make_fish(model, batch)
    ctrl = Network(random_net(batch))
    simulate(model, fish, ctrl, 0, steps=5)  # warm-up
    times = []
    f0 = _minor_faults()
    for _ in range(repeat):
        t0 = time.perf_counter()
        simulate(model, fish, ctrl, 0, steps=steps)
        times.append(time.perf_counter() - t0)
    f1 = _minor_faults()
    if faults is not None and f0 is not None and f1 is not None:
        faults["per_step"] = round((f1 - f0) / (repeat * steps), 1)
    return batch * steps / float(np.median(times))


def time_iteration(model: Model, repeat: int = 3) -> dict:
    """Seconds of one paper-scale evolution iteration (hybrid, experiment 1, 50 genomes x 4
    goals x the trial's steps: ask, evaluate, tell, bookkeeping) against the engine's
    evaluation of the same batch of 200 fish alone; medians of `repeat`."""
    from ..evolution.run import Run, RunConfig

    run = Run(RunConfig(experiment=1, population=50, iterations=repeat + 1, seed=0, model_params=dict(model.params)), model=model)
    x = run.opt.ask()
    decoded = run.decode(x)
    alone, whole = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        from ..engine.rollout import evaluate

        evaluate(model, decoded)
        alone.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        run.step()
        whole.append(time.perf_counter() - t0)
    a, w = float(np.median(alone)), float(np.median(whole))
    return dict(iteration_s=round(w, 4), batch_200_alone_s=round(a, 4), ratio=round(w / a, 4))


def run_bench(model: Model, batches=(1, 50, 200, 1000), steps: int = 60, repeat: int = 5, iteration: bool = True) -> dict:
    calls = count_calls(model)
    faults: dict[str, float] = {}
    rates = {int(b): time_batch(model, int(b), steps, repeat, faults if int(b) == 200 else None) for b in batches}
    ref = rates.get(200)
    return dict(
        pysim_version=__version__,
        python=sys.version.split()[0],
        numpy=np.__version__,
        platform=platform.platform(),
        runtime="pyodide" if sys.platform == "emscripten" else "cpython",
        substeps=int(model.params["substeps"]),
        integrator=int(model.params["integrator"]),
        steps=steps,
        repeat=repeat,
        calls_per_step=calls,
        page_faults_per_step=faults.get("per_step"),
        fish_steps_per_s={str(b): round(r) for b, r in rates.items()},
        paper_run_minutes=None if ref is None else round(PAPER_FISH_STEPS / ref / 60, 1),
        evolution_iteration=time_iteration(model) if iteration else None,
    )


def format_report(r: dict) -> str:
    c = r["calls_per_step"]
    lines = [
        f"pysim {r['pysim_version']} bench ({r['runtime']}, Python {r['python']}, numpy {r['numpy']}; "
        f"{r['substeps']} sub-steps, integrator {r['integrator']}; median of {r['repeat']} x {r['steps']} steps)",
        f"numpy calls per control step (batch 200): physics {c['physics']}, network {c['network']}, "
        f"fitness+sensing {c['fitness']}; whole loop {c['total']:.0f}",
        "batch   fish-steps/s",
    ]
    if r.get("page_faults_per_step") is not None:
        lines.insert(2, f"minor page faults per control step (batch 200): {r['page_faults_per_step']}")
    for b, v in r["fish_steps_per_s"].items():
        lines.append(f"{b:>5}   {v:>12,}")
    if r["paper_run_minutes"] is not None:
        lines.append(f"paper-scale run (30 M fish-steps at the batch-200 rate): {r['paper_run_minutes']} min")
    it = r.get("evolution_iteration")
    if it:
        lines.append(
            f"one paper-scale evolution iteration {it['iteration_s']:.3f} s against its batch of 200 fish "
            f"alone {it['batch_200_alone_s']:.3f} s: x{it['ratio']:.3f}"
        )
    return "\n".join(lines)
