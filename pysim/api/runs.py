"""Evolution runs for the page: start (or check) a configuration, step, best, stop,
checkpoint, restore. The runs live here, keyed by runId, between the worker's calls.

An evolution configuration comes in the protocol's names (web/src/protocol.ts):
{optimiser, groups, population, iterations, seed, optimiserParams, params, fitnessCode?}, where
`params` holds only the engine parameters that differ from their defaults (what a share
link carries). It is parsed once, by `run_config`, into a pysim.evolution.run.RunConfig;
its errors name the protocol's fields ("config.optimiser", "config.optimiserParams.w").
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..arrays import FloatArray, Json, JsonValue
from ..engine import genome
from ..engine.model import N_GOALS
from ..engine.params import PARAMS
from ..engine.rollout import Evaluation
from ..errors import FieldError, UserCodeError
from ..evolution.optim import REGISTRY
from ..evolution.run import ConfigError, Run, RunConfig, decode, evaluator
from ..results import files
from ..spec import specs
from ..usercode.load import compile_code
from . import checks
from .names import camel_keys

if TYPE_CHECKING:
    from ..evolution.optim import GA, PSO, Hybrid

# protocol field -> RunConfig field (the engine keeps its own names)
CONFIG_FIELDS = {
    "optimiser": "optimizer",
    "groups": "groups",
    "population": "population",
    "iterations": "iterations",
    "seed": "seed",
    "optimiserParams": "optimizer_params",
    "params": "model_params",
    "fitnessCode": "fitness_code",  # a student's fitness(trace), docs/python-cell.md
}
_PROTOCOL_NAME = {v: k for k, v in CONFIG_FIELDS.items()}
DEFAULTS: dict[str, Any] = {
    f.name: f.default for f in dataclasses.fields(RunConfig) if f.name in ("optimizer", "population", "iterations", "seed")
}

_POPULATION = specs(RunConfig)["population"]

_RUNS: dict[str, Run] = {}
_IDS = itertools.count(1)


def run_config(c: JsonValue) -> RunConfig:
    """A protocol EvolutionConfig -> a validated RunConfig, or FieldError naming the
    protocol's field ("config.population", "config.optimiserParams.pso.w")."""
    c = checks.known_fields(checks.obj(c, "config"), "config", CONFIG_FIELDS)
    kw: dict[str, Any] = {
        "groups": checks.groups(c.get("groups", ["network"]), "config.groups"),
        "optimizer": checks.string(c, "optimiser", DEFAULTS["optimizer"], sorted(_optimisers()), "config"),
        "optimizer_params": dict(checks.obj(c.get("optimiserParams"), "config.optimiserParams")),
        "model_params": dict(checks.obj(c.get("params"), "config.params")),
        "fitness_code": c.get("fitnessCode"),
    }
    for name in ("population", "iterations", "seed"):
        v = c.get(name, DEFAULTS[name])
        kw[name] = int(v) if isinstance(v, float) and v.is_integer() else v  # JSON 50.0 is 50
    try:
        cfg = RunConfig(experiment=None, **kw)
    except ConfigError as e:  # RunConfig names its own fields; the page sent the protocol's
        head, dot, rest = e.field.partition(".")
        raise checks.renamed(e, "config." + _PROTOCOL_NAME.get(head, head) + dot + rest) from None
    if cfg.fitness_code is not None:  # compile only (nothing runs): a syntax error at once, with its line
        compile_code(cfg.fitness_code, field="config.fitnessCode")
    return cfg


def _optimisers() -> dict[str, type[Hybrid | PSO | GA]]:

    return REGISTRY


def _overrides(model_params: Json) -> Json:
    """Engine parameters that differ from their defaults (pysim.engine.params)."""
    return {k: v for k, v in model_params.items() if k in PARAMS and v != PARAMS[k].default}


def protocol_config(cfg: JsonValue) -> Json:
    """A RunConfig (or a run file's config dict) in the protocol's names."""
    d = cfg if isinstance(cfg, dict) else cfg.to_dict()
    return dict(
        optimiser=d["optimizer"],
        groups=list(d["groups"]),
        population=int(d["population"]),
        iterations=int(d["iterations"]),
        seed=int(d["seed"]),
        optimiserParams=d["optimizer_params"],
        params=_overrides(d["model_params"]),
        **({"fitnessCode": d["fitness_code"]} if d.get("fitness_code") is not None else {}),
    )


def experiment_of(groups: JsonValue) -> int | None:
    """The paper's experiment (1, 2, 3) whose preset these gene groups are, else None."""
    groups = genome.normalise_groups(groups)
    return next((k for k, v in genome.EXPERIMENTS.items() if v == groups), None)


def _register(run: Run) -> str:
    run_id = f"run-{next(_IDS)}"
    _RUNS[run_id] = run
    return run_id


def _run(d: JsonValue) -> Run:
    run_id = checks.obj(d, "request").get("runId")
    if run_id not in _RUNS:
        raise FieldError("runId", f"a running evolution: {', '.join(sorted(_RUNS)) or 'none'}", run_id)
    return _RUNS[run_id]


def evolution_check(config: JsonValue) -> Json:
    """Validate a configuration without starting a run: the normalised configuration
    (every optimiser parameter filled in), its genome length and preset."""
    cfg = run_config(config)
    return dict(config=protocol_config(cfg), genomeLength=int(cfg.layout.n), experiment=experiment_of(cfg.groups))


def evolution_start(config: JsonValue) -> Json:
    """Create a run from a protocol EvolutionConfig (checked as evolution_check does);
    the worker steps it."""
    run = Run(run_config(config))
    return dict(runId=_register(run), genomeLength=int(run.layout.n))


def _stepping(d: JsonValue) -> Run:
    run = _run(d)
    if run.done:
        raise FieldError("runId", f"a run with iterations left (it has finished its {run.config.iterations})", d.get("runId"))
    return run


def evolution_step(d: JsonValue) -> Json:
    """One iteration; the protocol's ProgressRecord, with pysim's own record as `raw`.
    The same as evolution_ask, evaluate_genomes of the whole population, evolution_tell."""
    run = _stepping(d)
    try:
        rec = run.step()  # a population asked and not told (a pool's) is the one evaluated
    except UserCodeError as e:  # the student's fitness failed: name the protocol's field
        raise e.renamed("config.fitnessCode") from None
    return _record(run, rec)


# -- the pool's split of evolution_step (web/src/evolution/pool.ts) ------------------------
# ask -> the population as one flat float64 array ("arrays" transport: a Float64Array in the
# page); evaluate_genomes(chunk) on any worker -> fitness, perGoal, flags as float64 arrays;
# tell(all chunks joined in order) -> the ProgressRecord evolution_step would have returned.
# Arrays go into Python as JSON text (shortest repr: exact; non-finite numbers as the
# strings "NaN", "Infinity", "-Infinity").


def evolution_ask(d: JsonValue) -> Json:
    """The next population of a run, flat (population x genomeLength, row-major), and the
    run's configuration. A run asked again before it is told gets the same population."""
    run = _stepping(d)
    x = run.pending if run.pending is not None else run.ask()
    x = np.ascontiguousarray(x, dtype=np.float64)
    return dict(
        genomes=x.reshape(-1),
        population=int(x.shape[0]),
        genomeLength=int(x.shape[1]),
        iteration=run.iteration + 1,
        config=protocol_config(run.config),  # what another worker evaluates it for
    )


def _floats(value: JsonValue, field: str, n: int | None = None) -> FloatArray:
    """A JSON list of numbers (or "NaN", "Infinity", "-Infinity") -> float64 array."""
    if not isinstance(value, list) or (n is not None and len(value) != n):
        raise FieldError(field, "a list of numbers" + ("" if n is None else f" of length {n}"), type(value).__name__)
    try:
        if any(isinstance(v, bool) for v in value):
            raise ValueError
        return np.array([float(v) for v in value], dtype=np.float64)
    except (TypeError, ValueError):
        raise FieldError(field, "numbers (or 'NaN', 'Infinity', '-Infinity')", "a list with other values") from None


# A pool worker evaluates a chunk of the same run every iteration: keep its student's
# fitness compiled (and its vectorised-or-per-fish choice made) across iterations.
_chunk_evaluator = functools.lru_cache(maxsize=4)(evaluator)


# evaluate_genomes' riding views: pysim.api.files.riding_views, passed in by the table's
# entry (files.evaluate_genomes_riding), since files imports this module
Ride = Callable[[Run, FloatArray, JsonValue], tuple[Evaluation, list[Json | None]]]


def evaluate_genomes(d: JsonValue, ride: Ride | None = None) -> Json:
    """Evaluate whole genomes: {genomes (flat, population x genomeLength), population, and
    runId (a run in this worker) or config (a protocol EvolutionConfig)} -> {fitness,
    perGoal (flat, population x 4), flags (1.0: some goal's fish diverged)} as float64
    arrays. A genome scores the same bits here as in its whole population.

    With runId, `views` (genome_view requests) ride in the same batch: the result adds
    `views`, each request's genome_view answer or None (pysim.api.files.riding_views). The
    worker sends an evolution's new best this way with the next iteration's genomes, where
    its 4 fish cost little, instead of simulating it alone."""
    d = checks.obj(d, "request")
    run = None
    if d.get("runId") is not None:
        run = _run(d)
        cfg, model, score = run.config, run.model, run.evaluate
    else:
        cfg = run_config(d.get("config"))
        model, score = checks.model(cfg.model_params), _chunk_evaluator(cfg.fitness_code)
    # a chunk: from one genome to a whole population (RunConfig's largest)
    population = int(checks.spec_value(d, "population", 1, dataclasses.replace(_POPULATION, lo=1), "request"))
    n = int(cfg.layout.n)
    x = _floats(d.get("genomes"), "genomes", population * n).reshape(population, n)
    views = d.get("views")
    if views is not None and (run is None or ride is None):
        raise FieldError("views", "only with runId (a run in this worker)", views)
    out: Json = {}
    try:
        if views is None or run is None or ride is None:
            res = score(model, decode(cfg, x))
        else:
            res, out["views"] = ride(run, x, views)
    except UserCodeError as e:
        raise e.renamed("config.fitnessCode") from None
    return dict(
        fitness=np.asarray(res.fitness, dtype=np.float64).reshape(-1),
        perGoal=np.asarray(res.per_goal, dtype=np.float64).reshape(-1),
        flags=np.asarray(res.flags, dtype=np.float64).reshape(-1),
        **out,
    )


def evolution_tell(d: JsonValue) -> Json:
    """Finish the asked iteration with its evaluation {runId, fitness, perGoal, flags}
    (every genome, in the asked order): the ProgressRecord evolution_step returns."""
    run = _stepping(d)
    x = run.pending
    if x is None:
        raise FieldError("runId", "a run with an asked population (evolution_ask first)", d.get("runId"))
    P = len(x)
    fitness = _floats(d.get("fitness"), "fitness", P)
    per_goal = _floats(d.get("perGoal"), "perGoal", P * N_GOALS).reshape(P, N_GOALS)
    flags = _floats(d.get("flags"), "flags", P) != 0
    # reached_step: not sent by the page, and Run.tell does not read it
    return _record(run, run.tell(Evaluation(fitness, per_goal, flags, np.zeros((P, N_GOALS), dtype=np.int64))))


def _record(run: Run, rec: Json) -> Json:
    return dict(
        iteration=int(rec["iteration"]),
        phase=str(rec["phase"]),
        best=float(rec["best_ever"]),
        iterationBest=float(rec["best"]),
        mean=float(rec["mean"]),
        seconds=float(rec["seconds"]),
        done=bool(run.done),
        genome=[float(v) for v in rec["genome"]],
        perGoal=[float(v) for v in rec["best_ever_per_goal"]],
        customFitness=bool(rec["custom_fitness"]),
        **({"codeOutput": camel_keys(checks.plain(rec["code"]))} if "code" in rec else {}),
        raw=checks.plain(rec),
    )


def evolution_best(d: JsonValue) -> Json:
    run = _run(d)
    if run.best_genome is None:
        raise FieldError("runId", "a run stepped at least once (it has no best genome yet)", d.get("runId"))
    return dict(genome=[float(x) for x in run.best_genome], fitness=float(run.best_fitness), groups=list(run.layout.groups))


def evolution_stop(d: JsonValue) -> Json:
    _RUNS.pop(str(checks.obj(d, "request").get("runId")), None)
    return dict(state="stopped")


def evolution_checkpoint(d: JsonValue) -> Json:
    """The run as a pysim-run file (docs/run-file-schema.md): checkpoint and export."""
    return files.run_to_dict(_run(d))


def _best(best: JsonValue) -> Json | None:
    if best is None:
        return None
    return dict(
        genome=[float(v) for v in best["values"]], fitness=float(best["fitness"]), perGoal=[float(v) for v in best["per_goal"]]
    )


def run_summary(d: Json) -> Json:
    """A validated run file in the protocol's names (see pysim.api.files.file_check)."""
    h = d["history"]
    return dict(
        kind="run",
        config=protocol_config(d["config"]),
        iteration=int(d["iteration"]),
        experiment=experiment_of(d["config"]["groups"]),
        history=dict(
            iteration=list(h["iteration"]),
            phase=list(h["phase"]),
            best=[float(v) for v in h["best"]],
            mean=[float(v) for v in h["mean"]],
            seconds=[float(v) for v in h["seconds"]],
        ),
        best=_best(d["best"]),
    )


def evolution_restore(d: JsonValue) -> Json:
    """Continue a run from a pysim-run file (a checkpoint or an imported file).

    The file is validated first; the restored run then steps exactly as the original
    would have. Returns {runId, genomeLength} and the file's summary (see file_check).
    """
    f = checks.obj(d, "request").get("file")
    if not isinstance(f, dict) or f.get("format") != "pysim-run":
        got = f.get("format") if isinstance(f, dict) else f
        raise FieldError("file.format", "a 'pysim-run' file to resume", got)
    files.validate_run(f)
    run = Run.from_state(f)
    return dict(runId=_register(run), genomeLength=int(run.layout.n), **run_summary(f))
