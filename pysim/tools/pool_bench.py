"""`python -m pysim bench`'s last lines: one paper-scale evolution iteration (hybrid,
experiment 1, 50 genomes x 4 goals x the trial's steps: ask, evaluate, tell) in this
process as today (OpenBLAS with its default threads), in this process with one BLAS thread,
and on a pool of N evaluation processes (pysim/evolution/parallel.py, one BLAS thread each).

The three runs have the same seed and so evaluate the same populations (the pool is
bit-identical); their iterations are interleaved so that a machine whose load changes
slows them alike. Medians of `repeat` iterations after one warm-up iteration each. The
CPU seconds of the single-threaded iteration against those of the busiest pool process
bound the speed-up on free cores, whatever else the machine runs.
CPython only.
"""

from __future__ import annotations

import time

import numpy as np

from ..engine.model import Model


def measure(model: Model, workers: int = 2, repeat: int = 3) -> dict:
    from threadpoolctl import threadpool_limits

    from ..evolution.run import Run, RunConfig
    from ..evolution.parallel import EvaluationPool, blas_threads

    cfg = RunConfig(experiment=1, population=50, iterations=repeat + 1, seed=0, model_params=dict(model.params))
    default, single, pooled = (Run(cfg, model=model) for _ in range(3))
    times: dict[str, list[float]] = {"default": [], "one_thread": [], "pool": []}
    cpu_one: list[float] = []  # CPU seconds of the single-threaded iteration
    cpu_chunk: list[float] = []  # the busiest pool process's CPU seconds per iteration
    with EvaluationPool(cfg.model_params, workers) as pool:
        pool_threads = pool.warm_up()
        pooled.evaluate = pool

        def one_thread_step():
            with threadpool_limits(limits=1):
                c0 = time.process_time()
                single.step()
                cpu_one.append(time.process_time() - c0)

        steps = {"default": default.step, "one_thread": one_thread_step, "pool": pooled.step}
        for i in range(repeat + 1):
            for name, step in steps.items():
                t0 = time.perf_counter()
                step()
                if i:  # the first iteration warms up (caches, the pool's first chunks)
                    times[name].append(time.perf_counter() - t0)
                    if name == "pool":
                        cpu_chunk.append(max(pool.last_cpu_seconds))
    assert default.best_fitness == pooled.best_fitness == single.best_fitness  # the same bits
    med = {k: float(np.median(v)) for k, v in times.items()}
    return dict(
        workers=workers,
        repeat=repeat,
        population=50,
        goals=4,
        steps=int(model.params["steps"]),
        blas_threads_default=blas_threads(),
        blas_threads_pool=pool_threads,
        default_s=round(med["default"], 4),
        one_thread_s=round(med["one_thread"], 4),
        pool_s=round(med["pool"], 4),
        speedup=round(med["default"] / med["pool"], 3),
        speedup_vs_one_thread=round(med["one_thread"] / med["pool"], 3),
        cpu_one_thread_s=round(float(np.median(cpu_one[1:])), 4),
        cpu_busiest_process_s=round(float(np.median(cpu_chunk)), 4),
        cpu_bound=round(float(np.median(cpu_one[1:]) / np.median(cpu_chunk)), 3),
    )


def format_report(r: dict) -> str:
    n = r["workers"]
    return "\n".join(
        [
            f"one paper-scale iteration ({r['population']} genomes x {r['goals']} goals x {r['steps']} "
            f"steps), median of {r['repeat']}, interleaved:",
            f"  N = 1, this process, {r['blas_threads_default']} BLAS thread(s) (today's default): {r['default_s']:.3f} s",
            f"  N = 1, this process, 1 BLAS thread:                  {r['one_thread_s']:.3f} s",
            f"  N = {n}, evolve --workers {n} (1 BLAS thread each):     {r['pool_s']:.3f} s",
            f"  ratio N = 1 / N = {n}: x{r['speedup']:.2f} against the default, "
            f"x{r['speedup_vs_one_thread']:.2f} against one single-threaded process",
            f"  CPU seconds (robust to other load): the single-threaded iteration {r['cpu_one_thread_s']:.3f}, "
            f"the busiest of the {n} processes {r['cpu_busiest_process_s']:.3f}: on {n} free cores at most "
            f"x{r['cpu_bound']:.2f} against one single-threaded process",
        ]
    )
