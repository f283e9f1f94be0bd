"""A persistent pool of evaluation processes: `python -m pysim evolve --workers N`.

    with EvaluationPool(run.config.model_params, workers=2) as pool:
        run.evaluate = pool          # Run.step: decoded genomes out, fitness back
        for rec in run: ...

Each process builds the model once (its initializer) and runs with one BLAS thread
(threadpoolctl), so N processes use N cores without oversubscribing them. Every iteration
splits the population into N chunks of whole genomes; a genome scores the same bits alone
as in any batch (tests/python/test_physics.py), so the run is bit-identical to N = 1. The
optimiser, its RNG and the checkpoints stay in the calling process. The processes ignore
SIGINT: Ctrl-C reaches the caller, which checkpoints and closes the pool.

CPython only (Pyodide has no processes; the page has its own worker pool). The processes
are spawned: a script that makes a pool needs the `if __name__ == "__main__":` guard
(`python -m pysim` has it).
"""

from __future__ import annotations

import multiprocessing
import signal
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from ..errors import FieldError
from ..engine.genome import Decoded
from ..engine.model import Model

MAX_WORKERS = 64

_model: Model | None = None  # in a pool process: the model its initializer built
_blas_limit = None  # in a pool process: threadpoolctl's limit, kept alive


def _start(model_params: dict) -> None:
    """Pool process initializer: one BLAS thread, the model built once, no SIGINT."""
    global _model, _blas_limit
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from threadpoolctl import threadpool_limits

    _blas_limit = threadpool_limits(limits=1)
    from ..engine.model import build_model

    _model = build_model(model_params)


def _evaluate(decoded: Decoded):
    from ..engine.rollout import evaluate

    assert _model is not None, "the pool's initializer builds the model"
    cpu = time.process_time()
    e = evaluate(_model, decoded)
    return e.fitness, e.per_goal, e.flags, e.reached_step, time.process_time() - cpu


def blas_threads() -> int:
    """This process's BLAS threads (for tests and the bench)."""
    from threadpoolctl import threadpool_info

    return max((i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"), default=1)


def _pool_blas_threads(_) -> int:
    return blas_threads()


def chunks(n: int, parts: int) -> list[tuple[int, int]]:
    """[start, stop) of `parts` near-equal chunks of range(n) (the first ones one larger)."""
    parts = max(1, min(parts, n))
    q, r = divmod(n, parts)
    out, start = [], 0
    for i in range(parts):
        stop = start + q + (i < r)
        out.append((start, stop))
        start = stop
    return out


class EvaluationPool:
    """`workers` processes evaluating chunks of a population for one model; callable as
    Run's `evaluate(model, decoded) -> Evaluation`."""

    def __init__(self, model_params: dict, workers: int):
        if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
            raise FieldError("--workers", f"an integer in [1, {MAX_WORKERS}]", workers)
        self.params = dict(model_params)
        self.workers = workers
        self.last_cpu_seconds: list[float] = []  # each chunk's CPU time in the last call
        # spawn: fresh interpreters (no forked threads or BLAS state from the caller)
        self._ex = ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("spawn"), initializer=_start, initargs=(self.params,)
        )

    def __call__(self, model, decoded: Decoded):
        from ..engine.rollout import Evaluation

        if model is not None and dict(model.params) != self.params:
            raise ValueError("EvaluationPool: the model's parameters differ from the pool's")
        chunk = chunks(decoded.population, self.workers)
        futures = [self._ex.submit(_evaluate, decoded.take(a, b)) for a, b in chunk]
        try:
            parts = [f.result() for f in futures]
        except BaseException:  # Ctrl-C or a failed chunk: drop the rest of this iteration
            for f in futures:
                f.cancel()
            raise
        self.last_cpu_seconds = [float(p[4]) for p in parts]
        return Evaluation(*(np.concatenate([p[i] for p in parts]) for i in range(4)))

    def warm_up(self) -> list[int]:
        """Start every process (model built) now; returns each one's BLAS threads."""
        return list(self._ex.map(_pool_blas_threads, range(self.workers)))

    def close(self) -> None:
        self._ex.shutdown(wait=True, cancel_futures=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
