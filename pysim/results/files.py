"""Versioned JSON files for runs and genomes (docs/run-file-schema.md), validated on load.

Two kinds, told apart by "format":
  pysim-run     a run: configuration, seed, iteration, fitness history, best genome and the
                optimiser state (RNG included) to resume it.
  pysim-genome  one genome with its gene groups, model parameters and fitness.
Every load checks every field (version, missing or unknown fields, types, lengths, ranges,
NaN, integer sizes, the optimiser's state) before anything uses it, and raises
FileFormatError (a pysim.errors.FieldError) whose `.field` names the field. A file that
loads resumes or replays without an exception (tests/python/test_files_fuzz.py).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, TypeAlias, TypeVar

import numpy as np

from .. import __version__
from ..arrays import ArrayLike, FloatArray, Json, JsonValue
from ..engine import genome
from ..engine.model import N_GOALS
from ..engine.params import make_model_params
from ..errors import FieldError, short_repr
from ..evolution.run import PHASES, Run, RunConfig
from ..usercode.load import MAX_CODE_CHARS
from . import filecheck as fc
from .filecheck import FileFormatError
from .statecheck import check_optimiser_state

if TYPE_CHECKING:
    from ..engine.model import Model
    from ..evolution.run import Evaluate

Path: TypeAlias = str | os.PathLike[str]  # a file name
_T = TypeVar("_T")

VERSION = 2  # the newest; a file is written with the lowest version that can hold it
VERSIONS = (1, 2)  # read: 1, and 2 (the body plan of experiment 4 needs 2)
BODYPLAN_VERSION = 2


def version_for(groups: object) -> int:
    """The version a file of these gene groups is written with: 1 unless the body plan
    evolves, so a reader from before experiment 4 still opens experiments 1-3's files."""
    return BODYPLAN_VERSION if "bodyplan" in genome.normalise_groups(groups) else 1


FORMATS = ("pysim-run", "pysim-genome")
RUN_FIELDS = ("format", "version", "pysim_version", "config", "iteration", "history", "best", "optimizer_state")
GENOME_FIELDS = ("format", "version", "pysim_version", "groups", "model_params", "names", "values", "fitness", "per_goal")
# a genome evolved with a student's fitness says so, and carries the code its fitness is of
CUSTOM_GENOME_FIELDS = ("custom_fitness", "fitness_code")
CONFIG_FIELDS = ("experiment", "groups", "optimizer", "population", "iterations", "seed", "optimizer_params", "model_params")
# a run evolved with a student's fitness (pysim/usercode/fitness.py) has both; others neither
CUSTOM_RUN_FIELDS = ("custom_fitness",)
CUSTOM_CONFIG_FIELDS = ("fitness_code",)
BEST_FIELDS = ("names", "values", "fitness", "per_goal")
HISTORY_FIELDS = ("iteration", "phase", "best", "mean", "seconds")
# per iteration, the per-goal fitness of its best genome (null: not finite); files written
# before it existed lack it (docs/run-file-schema.md)
OPTIONAL_HISTORY_FIELDS = ("best_per_goal",)


# -- writing ------------------------------------------------------------------------------


def run_to_dict(run: Run) -> Json:
    return {"format": "pysim-run", "version": version_for(run.config.groups), "pysim_version": __version__, **run.state_dict()}


def genome_to_dict(
    groups: object,
    values: ArrayLike,
    model_params: Mapping[str, object] | None = None,
    fitness: float | None = None,
    per_goal: ArrayLike | None = None,
    fitness_code: str | None = None,
) -> Json:
    """A pysim-genome file; `fitness_code`: the student's fitness that `fitness` is of
    (marked custom_fitness), or None for SPEC §9's."""
    lay = genome.layout(groups)
    custom: Json = {} if fitness_code is None else {"custom_fitness": True, "fitness_code": fitness_code}
    return custom | {
        "format": "pysim-genome",
        "version": version_for(lay.groups),
        "pysim_version": __version__,
        "groups": list(lay.groups),
        "model_params": make_model_params(model_params),
        "names": list(lay.names),
        "values": np.asarray(values, float).tolist(),
        "fitness": None if fitness is None else float(fitness),
        "per_goal": None if per_goal is None else np.asarray(per_goal, float).tolist(),
    }


def write_json(path: Path, d: Json) -> None:
    """Write atomically (a Ctrl-C mid-write leaves the old file whole)."""
    text = json.dumps(d, allow_nan=False, separators=(",", ":"))
    tmp = f"{path}.tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def save_run(path: Path, run: Run) -> None:
    write_json(path, run_to_dict(run))


# -- reading ------------------------------------------------------------------------------


def read_json(path: Path) -> JsonValue:
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as e:
        reason = e.strerror if isinstance(e, OSError) else "not UTF-8 text"
        raise FileFormatError("file", "a readable UTF-8 file", message=f"{path}: cannot read ({reason})") from None
    return parse_json(text, path)


def parse_json(text: str, path: Path = "file") -> JsonValue:
    """JSON text -> value. NaN / Infinity parse to floats so the range checks can name
    their field; nesting too deep for the parser and integers of more than 4300 digits
    (Python's limit) are refused as not JSON."""
    try:
        return json.loads(text, parse_constant=float)
    except (ValueError, RecursionError) as e:  # JSONDecodeError is a ValueError
        why = "nested too deeply" if isinstance(e, RecursionError) else str(e)
        raise FileFormatError("file", "a JSON text", message=f"{path}: not a JSON file ({why})") from None


def _header(d: JsonValue, fmt: str | None, where: str) -> None:
    if not isinstance(d, dict):
        raise FileFormatError(
            "file", "a JSON object (a pysim-run or pysim-genome file)", d, message="file: expected a JSON object"
        )
    f = d.get("format")
    if f not in FORMATS:
        raise FileFormatError(
            f"{where}format", f"{list(FORMATS)}", f, message=f"format = {short_repr(f)}; allowed: {list(FORMATS)}"
        )
    if fmt is not None and f != fmt:
        raise FileFormatError(f"{where}format", repr(fmt), f, message=f"format = {f!r}; expected {fmt!r}")
    v = d.get("version")
    if v not in VERSIONS or isinstance(v, bool) or not isinstance(v, int):
        allowed = ", ".join(map(str, VERSIONS))
        raise FileFormatError(
            f"{where}version",
            f"[{allowed}]",
            d.get("version"),
            message=f"version = {short_repr(d.get('version'))} is not supported; allowed: [{allowed}]",
        )
    fc.string(d.get("pysim_version"), f"{where}pysim_version")


def _genome_values(lay: genome.Layout, names: JsonValue, values: JsonValue, where: str) -> FloatArray:
    fc.listed(names, f"{where}names", lay.n, f"gene names of groups {list(lay.groups)}")
    for i, (a, b) in enumerate(zip(names, lay.names)):
        if a != b:
            raise FileFormatError(f"{where}names[{i}]", repr(b), a)
    fc.listed(values, f"{where}values", lay.n, f"numbers for groups {list(lay.groups)}")
    if fc.all_fit([values], lay.lo, lay.hi):
        return np.array(values, dtype=float)
    for i, (v, g) in enumerate(zip(values, lay.genes)):
        fc.number(v, f"{where}values[{i}]", g.lo, g.hi, "" if g.unit == "1" else g.unit, f"gene {g.name}")
    return np.array(values, dtype=float)


def _groups(v: JsonValue, field: str, version: JsonValue = BODYPLAN_VERSION, where: str = "") -> tuple[str, ...]:
    """Gene groups as a file stores them: a list of known group names (the body plan
    only in a file of version 2 or later)."""
    fc.listed(v, field, None, f"gene groups from {list(genome.GROUPS)}")
    for i, g in enumerate(v):
        fc.string(g, f"{field}[{i}]", genome.GROUPS)
    groups = genome.normalise_groups(v)
    if "bodyplan" in groups and isinstance(version, int) and version < BODYPLAN_VERSION:
        raise FileFormatError(f"{where}version", f"[{BODYPLAN_VERSION}] for a file with the body plan", version)
    return groups


def _model_params(v: JsonValue, field: str) -> dict[str, float]:
    fc.plain_numbers(v, f"{field}.", depth=0)
    return fc.wrapped(f"{field}.", field, "engine parameters (python -m pysim model)", make_model_params, v)


def _config(c: JsonValue, where: str, version: JsonValue = BODYPLAN_VERSION) -> RunConfig:
    fc.fields(c, CONFIG_FIELDS, where, CUSTOM_CONFIG_FIELDS)
    if c.get("fitness_code") is not None:
        fc.string(c["fitness_code"], f"{where}fitness_code")
    if c["experiment"] is not None:
        fc.integer(c["experiment"], f"{where}experiment", min(genome.EXPERIMENTS), max(genome.EXPERIMENTS))
    groups = _groups(c["groups"], f"{where}groups", version, where.removesuffix("config."))
    fc.string(c["optimizer"], f"{where}optimizer")
    fc.plain_numbers(c["optimizer_params"], f"{where}optimizer_params.")
    _model_params(c["model_params"], f"{where}model_params")
    # RunConfig owns the ranges (population, iterations, seed, optimiser parameters)
    return fc.wrapped(
        where, fc.root(where), "a run configuration (docs/run-file-schema.md)", RunConfig, **{**c, "groups": groups}
    )


def validate_run(d: Json, where: str = "") -> Json:
    """Check a run file dict; returns it (unchanged) or raises FileFormatError."""
    _header(d, "pysim-run", where)
    fc.fields(d, RUN_FIELDS, where, CUSTOM_RUN_FIELDS)
    cfg = _config(d["config"], f"{where}config.", d["version"])
    if d.get("custom_fitness", False) is not cfg.custom_fitness:
        allowed = "true with config.fitness_code, else absent or false"
        raise FileFormatError(f"{where}custom_fitness", allowed, d.get("custom_fitness"))
    lay = cfg.layout
    it = d["iteration"]
    if isinstance(it, bool) or not isinstance(it, int) or not 0 <= it <= cfg.iterations:
        raise FileFormatError(f"{where}iteration", f"an integer in [0, {cfg.iterations}] (config.iterations)", it)
    h = fc.fields(d["history"], HISTORY_FIELDS, f"{where}history.", OPTIONAL_HISTORY_FIELDS)
    for key in HISTORY_FIELDS + tuple(k for k in OPTIONAL_HISTORY_FIELDS if k in h):
        fc.listed(h[key], f"{where}history.{key}", it, "entries (one per iteration done)")
    for i, goals in enumerate(h.get("best_per_goal", ())):
        if goals is not None:
            fc.numbers(goals, f"{where}history.best_per_goal[{i}]", N_GOALS, 0.0)
    for i, v in enumerate(h["iteration"]):
        fc.integer(v, f"{where}history.iteration[{i}]", i + 1, i + 1)
    for i, p in enumerate(h["phase"]):
        fc.string(p, f"{where}history.phase[{i}]", PHASES)
    for key in ("best", "mean", "seconds"):
        fc.numbers(h[key], f"{where}history.{key}", it, 0.0)
    best = d["best"]
    if best is None:
        if it:
            raise FileFormatError(f"{where}best", f"the best genome (after {it} iterations)", None)
    else:
        fc.fields(best, BEST_FIELDS, f"{where}best.")
        _genome_values(lay, best["names"], best["values"], f"{where}best.")
        fc.number(best["fitness"], f"{where}best.fitness", 0.0)
        fc.numbers(best["per_goal"], f"{where}best.per_goal", N_GOALS, 0.0)
    check_optimiser_state(d["optimizer_state"], cfg, it, f"{where}optimizer_state.")
    return d


def validate_genome(d: Json, where: str = "") -> Json:
    _header(d, "pysim-genome", where)
    fc.fields(d, GENOME_FIELDS, where, CUSTOM_GENOME_FIELDS)
    if ("custom_fitness" in d) != ("fitness_code" in d) or d.get("custom_fitness", True) is not True:
        raise FileFormatError(f"{where}custom_fitness", "true with fitness_code, or both absent", d.get("custom_fitness"))
    if "fitness_code" in d:
        code = d["fitness_code"]
        if not isinstance(code, str) or len(code) > MAX_CODE_CHARS:
            got = f"{len(code)} characters" if isinstance(code, str) else code
            raise FileFormatError(f"{where}fitness_code", f"Python source text of at most {MAX_CODE_CHARS} characters", got)
    lay = genome.layout(_groups(d["groups"], f"{where}groups", d["version"], where))
    _model_params(d["model_params"], f"{where}model_params")
    values = _genome_values(lay, d["names"], d["values"], where)
    fc.wrapped(where, f"{where}values", "a body plan with a spring pair", genome.check_plan, lay, values)
    if d["fitness"] is not None:
        fc.number(d["fitness"], f"{where}fitness", 0.0)
    if d["per_goal"] is not None:
        fc.numbers(d["per_goal"], f"{where}per_goal", N_GOALS, 0.0)
    return d


def _in_file(path: Path, check: Callable[[Json], _T], d: Json) -> _T:
    try:
        return check(d)
    except FieldError as e:
        raise fc.prefixed(e, "", f"{path}: ") from None


def load_run(path: Path) -> Json:
    """Read and validate a run file."""
    return _in_file(path, validate_run, read_json(path))


def resume_run(path: Path, evaluate: Evaluate | None = None, model: Model | None = None) -> Run:
    return Run.from_state(load_run(path), evaluate=evaluate, model=model)


def load_genome(path: Path) -> Json:
    """Read a genome from a genome file or a run file's best, validated.

    Returns {"groups", "model_params", "values" (n,) array, "fitness", "per_goal",
    "fitness_code"} (fitness_code: a run's custom fitness, which scored it, or None).
    """
    d = read_json(path)
    _in_file(path, lambda d: _header(d, None, ""), d)
    if d["format"] == "pysim-run":
        _in_file(path, validate_run, d)
        if d["best"] is None:
            raise FileFormatError(
                "best",
                "a run with a best genome (1 iteration or more)",
                None,
                message=f"{path}: best: the run has no genome yet (0 iterations)",
            )
        cfg = d["config"]
        return {
            "groups": genome.normalise_groups(cfg["groups"]),
            "model_params": make_model_params(cfg["model_params"]),
            "values": np.array(d["best"]["values"], float),
            "fitness": d["best"]["fitness"],
            "per_goal": d["best"]["per_goal"],
            "fitness_code": cfg.get("fitness_code"),
        }
    _in_file(path, validate_genome, d)
    return {
        "groups": tuple(genome.normalise_groups(d["groups"])),
        "model_params": make_model_params(d["model_params"]),
        "values": np.array(d["values"], float),
        "fitness": d["fitness"],
        "per_goal": d["per_goal"],
        "fitness_code": None,
    }
