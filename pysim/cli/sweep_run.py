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

from ..engine.model import N_PAIRS


def run_point(point: dict) -> dict:
    """point: {"path", "config" (RunConfig.to_dict()), "checkpoint_every", "columns"
    (the row's parameter columns)}. Returns the summary row (see SUMMARY_COLUMNS)."""
    from ..results import files
    from ..evolution.run import Run, RunConfig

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


def summary(run) -> dict:
    """The row's results: fitness and per goal, k and b per pair (of the best genome;
    the model's where springs do not evolve), goal 0's reach time, the evolve seconds."""
    from ..engine.rollout import simulate_genome

    g = simulate_genome(run.model, run.layout, run.best_genome, goals=[0], record=False)
    step = int(g.rollout.reached_step[0])
    row = {"iteration": run.iteration, "fitness": float(run.best_fitness)}
    row.update({f"fitness_goal{i}": float(v) for i, v in enumerate(run.best_per_goal)})
    row.update({f"k{j}": float(g.decoded.k[0, j]) for j in range(N_PAIRS)})
    row.update({f"b{j}": float(g.decoded.b[0, j]) for j in range(N_PAIRS)})
    row["reach_time_goal0_s"] = None if step < 0 else step * run.model.dt
    row["evolve_seconds"] = float(sum(run.history["seconds"]))
    return row


def worker_name() -> str:
    """The Dask worker's address (host:port), else this host and process."""
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"
