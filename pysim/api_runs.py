"""The web page's run files: check a configuration, checkpoint a run, restore one, and
validate an imported run or genome file (part of pysim.api; re-exported there).

Everything comes back in the protocol's names (web/src/protocol.ts): an evolution
configuration as the page writes it ({optimiser, groups, population, iterations, seed,
optimiserParams, params}), where `params` holds only the engine parameters that differ
from their defaults (what a share link carries). Every bad input raises a ValueError
whose message names the field and what is allowed; for files it is pysim.files'
FileFormatError, unchanged.
"""
from __future__ import annotations

import numpy as np

from . import files, genome
from .params import PARAMS


def _api():
    from . import api  # imported on use: pysim.api imports this module at its end
    return api


def _overrides(model_params: dict) -> dict:
    """Engine parameters that differ from their defaults (pysim.params)."""
    return {k: v for k, v in model_params.items() if k in PARAMS and v != PARAMS[k].default}


def _run_config(c) -> "object":
    """A protocol EvolutionConfig -> a validated pysim.evolution.RunConfig."""
    from .evolution import ConfigError, RunConfig

    api = _api()
    c = api._dict(c, "config")
    known = {"optimiser", "groups", "population", "iterations", "seed", "params", "optimiserParams"}
    unknown = sorted(set(c) - known)
    if unknown:
        raise api.ApiError(f"config: unknown field(s) {unknown}; allowed: {sorted(known)}")
    groups = c.get("groups", ["network"])
    if not isinstance(groups, (list, tuple)) or not all(isinstance(g, str) for g in groups):
        raise api.ApiError(f"config.groups: expected a list of {list(genome.GROUPS)}")
    optimiser = c.get("optimiser", "hybrid")
    if not isinstance(optimiser, str):
        raise api.ApiError("config.optimiser: expected a string")
    try:
        return RunConfig(
            experiment=None, groups=tuple(groups), optimizer=optimiser,
            population=api._integer(c, "population", 50, 2, 10000, "config"),
            iterations=api._integer(c, "iterations", 500, 1, 10**7, "config"),
            seed=api._integer(c, "seed", 0, 0, 2**53, "config"),
            optimizer_params=dict(api._dict(c.get("optimiserParams"), "config.optimiserParams")),
            model_params=dict(api._dict(c.get("params"), "config.params")))
    except ConfigError as e:
        raise api.ApiError(f"config.{e}") from None


def _protocol_config(cfg) -> dict:
    """A RunConfig (or a run file's config dict) in the protocol's names."""
    d = cfg if isinstance(cfg, dict) else cfg.to_dict()
    return dict(optimiser=d["optimizer"], groups=list(d["groups"]), population=int(d["population"]),
                iterations=int(d["iterations"]), seed=int(d["seed"]),
                optimiserParams=d["optimizer_params"], params=_overrides(d["model_params"]))


def _experiment(groups) -> int | None:
    groups = genome.normalise_groups(groups)
    return next((k for k, v in genome.EXPERIMENTS.items() if v == groups), None)


def evolution_check(config) -> dict:
    """Validate a configuration without starting a run: the normalised configuration
    (every optimiser parameter filled in), its genome length and preset."""
    cfg = _run_config(config)
    return dict(config=_protocol_config(cfg), genomeLength=int(cfg.layout.n),
                experiment=_experiment(cfg.groups))


def evolution_checkpoint(d) -> dict:
    """The run as a pysim-run file (docs/run-file-schema.md): checkpoint and export."""
    return files.run_to_dict(_api()._run(d))


def _best(best) -> dict | None:
    if best is None:
        return None
    return dict(genome=[float(v) for v in best["values"]], fitness=float(best["fitness"]),
                perGoal=[float(v) for v in best["per_goal"]])


def _run_summary(d: dict) -> dict:
    h = d["history"]
    return dict(kind="run", config=_protocol_config(d["config"]), iteration=int(d["iteration"]),
                experiment=_experiment(d["config"]["groups"]),
                history=dict(iteration=list(h["iteration"]), phase=list(h["phase"]),
                             best=[float(v) for v in h["best"]], mean=[float(v) for v in h["mean"]],
                             seconds=[float(v) for v in h["seconds"]]),
                best=_best(d["best"]))


def file_check(d) -> dict:
    """Validate an imported run or genome file (a parsed JSON value) with pysim.files.

    Returns {kind: "run", config, iteration, experiment, history, best} or
    {kind: "genome", groups, params, experiment, genome, fitness, perGoal}.
    """
    f = _api()._dict(d, "request").get("file")
    if not isinstance(f, dict):
        raise files.FileFormatError("file", "a JSON object (a pysim-run or pysim-genome file)", f,
                                    message="file: expected a JSON object (a pysim-run or pysim-genome file)")
    fmt = f.get("format")
    if fmt == "pysim-run":
        return _run_summary(files.validate_run(f))
    if fmt == "pysim-genome":
        files.validate_genome(f)
        groups = genome.normalise_groups(f["groups"])
        from .params import make_params
        return dict(kind="genome", groups=list(groups), experiment=_experiment(groups),
                    params=_overrides(make_params(f["model_params"])),
                    genome=[float(v) for v in f["values"]],
                    fitness=None if f["fitness"] is None else float(f["fitness"]),
                    perGoal=None if f["per_goal"] is None else [float(v) for v in f["per_goal"]])
    raise files.FileFormatError("format", f"{list(files.FORMATS)}", fmt,
                                message=f"format = {fmt!r}; allowed: {list(files.FORMATS)}")


def evolution_restore(d) -> dict:
    """Continue a run from a pysim-run file (a checkpoint or an imported file).

    The file is validated first; the restored run then steps exactly as the original
    would have. Returns {runId, genomeLength} and the file's summary (see file_check).
    """
    from .evolution import Run

    api = _api()
    f = api._dict(d, "request").get("file")
    if not isinstance(f, dict) or f.get("format") != "pysim-run":
        raise files.FileFormatError("format", "'pysim-run'", f.get("format") if isinstance(f, dict) else f,
                                    message="format: expected a 'pysim-run' file to resume")
    files.validate_run(f)
    run = Run.from_state(f)
    run_id = f"run-{next(api._IDS)}"
    api._RUNS[run_id] = run
    return dict(runId=run_id, genomeLength=int(run.layout.n), **_run_summary(f))


def genome_file(d) -> dict:
    """A pysim-genome file for a genome the page holds (export of the best)."""
    api = _api()
    d = api._dict(d, "request")
    lay, g = api.checked_genome(d)
    out = files.genome_to_dict(lay.groups, g, api._dict(d.get("params"), "params"),
                               d.get("fitness"), d.get("perGoal"))
    return files.validate_genome(out)


def layouts_by_groups() -> dict:
    """Gene layout (pysim.genome.layout_json) of every mix of groups, keyed "network,springs"."""
    extra = [g for g in genome.GROUPS if g != "network"]
    out = {}
    for mask in range(2 ** len(extra)):
        groups = ("network",) + tuple(g for i, g in enumerate(extra) if mask >> i & 1)
        lay = genome.layout_json(groups)
        out[",".join(lay["groups"])] = lay
    return out


# How close a re-simulation must come to a stored fitness to "match". Measured on the
# experiment-1 gallery genome (300 steps, 4 goals): CPython and Pyodide under Node agree
# to 4e-15 (tests/python/test_pyodide.py), but Pyodide in Chromium's worker lands 5.3e-8
# away (the browser's engine computes some libm results in other last bits, and the
# chaotic trial grows them). 1e-6 accepts that and still flags a genome that is not the
# stored one.
MATCH_RTOL = 1e-6


def genome_analyse(d) -> dict:
    """Re-simulate a genome towards the 4 goals (pysim.analysis.replay, as evolution
    evaluates it) and measure it (pysim.analysis.analyse: per-goal fitness, reach times,
    head and tail amplitudes, the joint wave, the spring genes).

    d = {groups, genome, params (overrides), fitness (the stored one, or None)}.
    The result adds `fitnessMatches`: whether the re-simulated fitness equals the stored
    one to a relative MATCH_RTOL (None when nothing was stored), and `fitnessRelDiff`.
    """
    from . import analysis
    from .params import make_params

    api = _api()
    d = api._dict(d, "request")
    lay, g = api.checked_genome(d)
    stored = d.get("fitness")
    if stored is not None and (isinstance(stored, bool) or not isinstance(stored, (int, float))):
        raise api.ApiError("fitness: expected a number or null")
    m = analysis.analyse({"groups": lay.groups, "values": g, "fitness": stored,
                          "model_params": make_params(api._dict(d.get("params"), "params"))})
    out = api._plain(m)
    out["fitnessMatches"] = None if stored is None else bool(
        np.isclose(m["fitness"], float(stored), rtol=MATCH_RTOL, atol=0.0))
    out["fitnessRelDiff"] = None if not stored else float(abs(m["fitness"] / float(stored) - 1.0))
    return out


# The worker calls these through `as_json`: their results hold None (null), which
# pyodide's toJs would turn into `undefined` (and JSON.stringify would then drop the
# field from an exported file). Strict JSON text keeps every null and refuses NaN.
JSON_FUNCTIONS = ("evolution_check", "evolution_checkpoint", "evolution_restore", "file_check",
                  "genome_file", "genome_analyse")


def as_json(d) -> str:
    """{fn, arg} -> json.dumps(fn(arg)) for fn in JSON_FUNCTIONS."""
    import json

    api = _api()
    d = api._dict(d, "request")
    fn = d.get("fn")
    if fn not in JSON_FUNCTIONS:
        raise api.ApiError(f"fn: {fn!r} is not allowed; allowed: {list(JSON_FUNCTIONS)}")
    return json.dumps(globals()[fn](d.get("arg")), allow_nan=False, separators=(",", ":"))
