"""One task of `python -m pysim sweep`: one evolution run to its run file, and its summary
row. Runs wherever Dask puts it (a worker process); imports no Dask itself.

A task finds its run file as it is when it starts: missing (evolve from the start), partial
(resume from its checkpoint: also after a lost worker, whose task Dask starts again) or
complete (only the row). Checkpoints every `checkpoint_every` iterations, atomically
(pysim.results.files.write_json), so a killed worker loses at most that many iterations.
"""

from __future__ import annotations

import os
import socket
from typing import TYPE_CHECKING

from ..arrays import Json
from ..engine.model import MAX_PAIRS
from ..engine.rollout import simulate_genome
from ..evolution.run import Run, RunConfig
from ..results import files, plans

if TYPE_CHECKING:  # a sweep task imports the engine when it runs
    from ..evolution.run import Run


def run_point(point: Json) -> Json:
    """point: {"path", "config" (RunConfig.to_dict()), "checkpoint_every", "columns"
    (the row's parameter columns)}. Returns the summary row (see SUMMARY_COLUMNS)."""

    path, cfg = point["path"], dict(point["config"])
    status = "ran"
    if os.path.exists(path):
        state = files.load_run(path)
        if state["iteration"] >= cfg["iterations"]:
            status = "complete"
        else:
            status = "resumed"
            state["config"] = {**state["config"], "iterations": cfg["iterations"]}
        run = Run.from_state(state)
    else:
        run = Run(RunConfig(**{**cfg, "groups": tuple(cfg["groups"])}))
    every = int(point["checkpoint_every"])
    for rec in run:
        if every and rec["iteration"] % every == 0:
            files.save_run(path, run)
    if status != "complete":
        files.save_run(path, run)
    return {**point["columns"], "status": status, **summary(run), "worker": worker_name()}


def summary(run: Run) -> Json:
    """The row's results: fitness and per goal, k and b per pair slot (of the best genome;
    the model's where springs do not evolve; None for a slot the layout lacks or a pair
    the fish does not have), its body plan (pairs, plan, spans: pysim.results.plans'
    texts; the paper's plan in experiments 1-3), goal 0's reach time, the evolve seconds."""

    g = simulate_genome(run.model, run.layout, run.best_genome, goals=[0], record=False)
    step = int(g.rollout.reached_step[0])
    pairs = plans.pairs_of(g.fish)
    exists = {j for j, _, _ in pairs}
    row: Json = {"iteration": run.iteration, "fitness": float(run.best_fitness)}
    row.update({f"fitness_goal{i}": float(v) for i, v in enumerate(run.best_per_goal)})
    for kind, values in (("k", g.decoded.k[0]), ("b", g.decoded.b[0])):
        row.update({f"{kind}{j}": float(values[j]) if j in exists else None for j in range(MAX_PAIRS)})
    row.update(pairs=len(pairs), plan=plans.plan_text(pairs), spans=plans.spans_text(pairs))
    row["reach_time_goal0_s"] = None if step < 0 else step * run.model.dt
    row["evolve_seconds"] = float(sum(run.history["seconds"]))
    return row


def worker_name() -> str:
    """The Dask worker's address (host:port), else this host and process."""
    try:
        from distributed import get_worker  # lazy: the optional "sweep" extra; absent outside a Dask worker

        address: str = get_worker().address
        return address
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"
