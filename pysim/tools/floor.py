"""What bounds the engine's speed: the unavoidable pieces of a sub-step, timed alone.

    python -m pysim bench --floor [--target 300000] [--substeps 4]     (CPython)
    node scripts/pyodide_run.mjs floor.text '{"target": 100000}'        (Pyodide in Node)

For a batch of B fish it times, in whichever runtime runs it (medians of interleaved
repeats): one small numpy call; one elementwise multiply per element of a (B, 30)
array (the 30 drag speeds); cos and sin of the headings; the batched 6x6 solve, by
LAPACK (np.linalg.solve) and by the fastest vectorised alternative measured (Gaussian
elimination with the batch last, ~26 calls); and the engine's own sub-step. It then
compares them with the time per sub-step a throughput target leaves (network and
fitness given nothing). `--write-docs` puts its output in docs/benchmarks.md.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..arrays import FloatArray, Json
from ..engine.drives import Network
from ..engine.fish import make_fish
from ..engine.model import Model, build_model
from ..engine.physics import step
from ..engine.rollout import simulate
from ..engine.state import State
from .bench import random_net

CALLS_PER_SUBSTEP = 48  # what 250 calls per step leave a sub-step at 4 sub-steps (network, fitness: ~46)


def _us(fn: Callable[[], object], number: int) -> float:
    """Mean µs of `number` calls of fn (measure takes the median over its repeats)."""
    t0 = time.perf_counter()
    for _ in range(number):
        fn()
    return (time.perf_counter() - t0) / number * 1e6


def eliminate(A: FloatArray) -> FloatArray:
    """Solve B symmetric positive definite 6x6 systems stored batch-last as [H | q],
    (6, 7, B) (overwritten), by Gaussian elimination without pivoting; returns (6, B)."""
    n = A.shape[0]
    for k in range(n):
        A[k, k + 1 :] /= A[k, k]
        if k < n - 1:
            A[k + 1 :, k + 1 :] -= A[k + 1 :, k, None] * A[k, None, k + 1 :]
    for k in range(n - 1, 0, -1):
        A[:k, n] -= A[:k, k] * A[k, n]
    return A[:, n]


def measure(model: Model | None = None, batch: int = 200, target: float | None = None, repeat: int = 7) -> Json:
    """The floor's numbers (µs) for `model` (default: the default model); target
    fish-steps/s defaults to the issue's: 300 000 in CPython, 100 000 in Pyodide."""

    pyodide = sys.platform == "emscripten"
    target = float(target or (100000.0 if pyodide else 300000.0))

    r = np.random.default_rng(0)
    B = int(batch)
    a6, b6, o6 = r.normal(size=(B, 6)), r.normal(size=(B, 6)), np.empty((B, 6))
    a30, b30, o30 = r.normal(size=(B, 30)), r.normal(size=(B, 30)), np.empty((B, 30))
    M = r.normal(size=(B, 6, 6))
    H = M @ M.transpose(0, 2, 1) + 6.0 * np.eye(6)
    q = r.normal(size=(B, 6, 1))
    Ab = np.ascontiguousarray(np.concatenate((H, q), axis=2).transpose(1, 2, 0))

    model = build_model() if model is None else model
    n_sub = int(model.params["substeps"])

    def engine(b: int) -> Callable[[], State]:
        fish = make_fish(model, b)
        s = simulate(model, fish, Network(random_net(b)), 0, steps=30).final  # mid-swim
        z = np.full((b, 3), 0.5)
        return lambda: step(model, fish, s, z)

    big, small = engine(B), engine(2)
    t: dict[str, list[float]] = {k: [] for k in ("call", "mul30", "sincos", "lapack", "elim", "step", "step2")}
    for _ in range(repeat):  # interleaved: the machine's noise hits every piece alike
        t["call"].append(_us(lambda: np.add(a6, b6, out=o6), 200))
        t["mul30"].append(_us(lambda: np.multiply(a30, b30, out=o30), 200))
        t["sincos"].append(_us(lambda: (np.cos(a6), np.sin(a6)), 100))
        t["lapack"].append(_us(lambda: np.linalg.solve(H, q), 50))
        t["elim"].append(_us(lambda: eliminate(Ab.copy()), 50))
        t["step"].append(_us(big, 5) / n_sub)
        t["step2"].append(_us(small, 20) / n_sub)
    m = {k: round(float(np.median(v)), 2) for k, v in t.items()}
    ns_per_element = round(1e3 * max(m["mul30"] - m["call"], 0.0) / (B * 30), 3)
    # the derived numbers from the printed (rounded) ones, so that the report adds up
    budget = round(1e6 * B / target / n_sub, 1)
    calls = CALLS_PER_SUBSTEP * m["call"]
    fixed = round(min(m["lapack"], m["elim"]) + m["sincos"] + calls, 1)
    left = round(budget - fixed, 1)
    rest = round(1e3 * (m["step"] - fixed) / B, 1)  # what the engine spends on the rest, ns per fish
    return dict(
        runtime="pyodide" if pyodide else "cpython",
        batch=B,
        substeps=n_sub,
        target_fish_steps_per_s=target,
        budget_us_per_substep=budget,
        call_us=m["call"],
        ns_per_element=ns_per_element,
        sincos_us=m["sincos"],
        solve_lapack_us=m["lapack"],
        solve_elimination_us=m["elim"],
        engine_substep_us=m["step"],
        engine_substep_batch2_us=m["step2"],
        calls_us=round(calls, 1),
        fixed_us=fixed,
        left_us=left,
        left_ns_per_fish=round(1e3 * left / B, 1),
        engine_rest_ns_per_fish=rest,
    )


def format_report(f: Json) -> str:
    return "\n".join(
        [
            f"speed floor ({f['runtime']}, batch {f['batch']}, {f['substeps']} sub-steps; medians)",
            f"target {f['target_fish_steps_per_s']:,.0f} fish-steps/s leaves {f['budget_us_per_substep']} us "
            f"per sub-step (nothing for network and fitness)",
            f"engine sub-step now: {f['engine_substep_us']} us (batch 2: {f['engine_substep_batch2_us']} us)",
            f"one numpy call {f['call_us']} us; one element of a multiply {f['ns_per_element']} ns",
            f"6x6 solve: LAPACK {f['solve_lapack_us']} us, vectorised elimination {f['solve_elimination_us']} us; "
            f"cos + sin {f['sincos_us']} us",
            f"solve + cos/sin + {CALLS_PER_SUBSTEP} calls ({f['calls_us']} us) = {f['fixed_us']} us, leaving "
            f"{f['left_us']} us ({f['left_ns_per_fish']} ns per fish) for springs, drag strips, mass matrix and limits",
            f"the engine spends {f['engine_rest_ns_per_fish']} ns per fish on those"
            + (
                f": {f['engine_rest_ns_per_fish'] / f['left_ns_per_fish']:.1f}x what is left" if f["left_ns_per_fish"] > 0 else ""
            ),
        ]
    )


def text(**kw: Any) -> str:
    """The report as text (for scripts/pyodide_run.mjs, which prints a function's JSON)."""
    return format_report(measure(**kw))
