"""Versioned JSON files for runs and genomes (docs/run-file-schema.md), validated on load.

Two kinds, told apart by "format":
  pysim-run     a run: configuration, seed, iteration, fitness history, best genome and the
                optimiser state (RNG included) to resume it.
  pysim-genome  one genome with its gene groups, model parameters and fitness.
Every load checks every field (version, missing or unknown fields, lengths, ranges, NaN)
and raises FileFormatError naming the field and what is allowed.
"""
from __future__ import annotations

import json
import math
import os

import numpy as np

from . import __version__, genome
from .evolution import PHASES, N_GOALS, ConfigError, Run, RunConfig
from .optim import from_state as optimizer_from_state
from .params import make_params as make_model_params

VERSION = 1
FORMATS = ("pysim-run", "pysim-genome")
RUN_FIELDS = ("format", "version", "pysim_version", "config", "iteration", "history",
              "best", "optimizer_state")
GENOME_FIELDS = ("format", "version", "pysim_version", "groups", "model_params", "names",
                 "values", "fitness", "per_goal")
CONFIG_FIELDS = ("experiment", "groups", "optimizer", "population", "iterations", "seed",
                 "optimizer_params", "model_params")
BEST_FIELDS = ("names", "values", "fitness", "per_goal")
HISTORY_FIELDS = ("iteration", "phase", "best", "mean", "seconds")


class FileFormatError(ValueError):
    """A malformed run or genome file; the message names the field and the allowed values."""


# -- writing ------------------------------------------------------------------------------

def run_to_dict(run: Run) -> dict:
    return {"format": "pysim-run", "version": VERSION, "pysim_version": __version__,
            **run.state_dict()}


def genome_to_dict(groups, values, model_params=None, fitness=None, per_goal=None) -> dict:
    lay = genome.layout(groups)
    return {"format": "pysim-genome", "version": VERSION, "pysim_version": __version__,
            "groups": list(lay.groups), "model_params": make_model_params(model_params),
            "names": list(lay.names), "values": np.asarray(values, float).tolist(),
            "fitness": None if fitness is None else float(fitness),
            "per_goal": None if per_goal is None else np.asarray(per_goal, float).tolist()}


def write_json(path, d: dict) -> None:
    """Write atomically (a Ctrl-C mid-write leaves the old file whole)."""
    text = json.dumps(d, allow_nan=False, separators=(",", ":"))
    tmp = f"{path}.tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def save_run(path, run: Run) -> None:
    write_json(path, run_to_dict(run))


# -- reading ------------------------------------------------------------------------------

def read_json(path) -> dict:
    try:
        with open(path) as fh:
            text = fh.read()
    except OSError as e:
        raise FileFormatError(f"{path}: cannot read ({e.strerror})") from None
    try:
        # NaN / Infinity parse to floats so the range checks can name their field
        return json.loads(text, parse_constant=float)
    except json.JSONDecodeError as e:
        raise FileFormatError(f"{path}: not a JSON file ({e})") from None


# `where` is the field-path prefix of the object being checked: "" at the file's root,
# "config.", "best." ...; messages name fields by their full path.
def _root(where):
    return where.rstrip(".") or "file"


def _fields(d, allowed, where):
    if not isinstance(d, dict):
        raise FileFormatError(f"{_root(where)}: expected an object with fields {list(allowed)}")
    missing = [k for k in allowed if k not in d]
    unknown = sorted(set(d) - set(allowed))
    if missing:
        raise FileFormatError(f"{_root(where)}: missing field(s) {missing}")
    if unknown:
        raise FileFormatError(f"{_root(where)}: unknown field(s) {unknown}; allowed: {list(allowed)}")


def _number(v, where, lo=-math.inf, hi=math.inf):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
            or not lo <= v <= hi:
        raise FileFormatError(f"{where} = {v!r}: allowed a finite number in [{lo}, {hi}]")
    return float(v)


def _numbers(v, where, n, lo=-math.inf, hi=math.inf):
    if not isinstance(v, list) or len(v) != n:
        got = len(v) if isinstance(v, list) else type(v).__name__
        raise FileFormatError(f"{where}: expected a list of {n} numbers, got {got}")
    return [_number(x, f"{where}[{i}]", lo, hi) for i, x in enumerate(v)]


def _header(d, fmt, where):
    if not isinstance(d, dict):
        raise FileFormatError("file: expected a JSON object")
    if d.get("format") not in FORMATS:
        raise FileFormatError(f"format = {d.get('format')!r}; allowed: {list(FORMATS)}")
    if fmt is not None and d["format"] != fmt:
        raise FileFormatError(f"format = {d['format']!r}; expected {fmt!r}")
    if d.get("version") != VERSION:
        raise FileFormatError(f"version = {d.get('version')!r} is not supported; "
                              f"allowed: [{VERSION}]")
    if not isinstance(d.get("pysim_version"), str):
        raise FileFormatError("pysim_version: expected a string")


def _genome_values(lay, names, values, where):
    if names != list(lay.names):
        if not isinstance(names, list) or len(names) != lay.n:
            n = len(names) if isinstance(names, list) else type(names).__name__
            raise FileFormatError(f"{where}names: expected the {lay.n} gene names of groups "
                                  f"{list(lay.groups)}, got {n}")
        i = next(i for i, (a, b) in enumerate(zip(names, lay.names)) if a != b)
        raise FileFormatError(f"{where}names[{i}] = {names[i]!r}; expected {lay.names[i]!r}")
    if not isinstance(values, list) or len(values) != lay.n:
        n = len(values) if isinstance(values, list) else type(values).__name__
        raise FileFormatError(f"{where}values: expected {lay.n} numbers for groups "
                              f"{list(lay.groups)}, got {n}")
    for i, (v, g) in enumerate(zip(values, lay.genes)):
        _number(v, f"{where}values[{i}] ({g.name}, {g.unit})", g.lo, g.hi)
    return np.array(values, dtype=float)


def _config(c, where) -> RunConfig:
    _fields(c, CONFIG_FIELDS, where)
    for key in ("optimizer_params", "model_params"):
        if not isinstance(c[key], dict):
            raise FileFormatError(f"{where}{key}: expected an object")
    if not isinstance(c["groups"], list) or not all(isinstance(g, str) for g in c["groups"]):
        raise FileFormatError(f"{where}groups: expected a list of {list(genome.GROUPS)}")
    try:
        cfg = RunConfig(**{**c, "groups": tuple(c["groups"])})
    except (ConfigError, TypeError, ValueError) as e:
        raise FileFormatError(f"{where}{e}") from None
    return cfg


def validate_run(d: dict, where="") -> dict:
    """Check a run file dict; returns it (unchanged) or raises FileFormatError."""
    _header(d, "pysim-run", where)
    _fields(d, RUN_FIELDS, where)
    cfg = _config(d["config"], f"{where}config.")
    lay = cfg.layout
    it = d["iteration"]
    if isinstance(it, bool) or not isinstance(it, int) or not 0 <= it <= cfg.iterations:
        raise FileFormatError(f"{where}iteration = {it!r}: allowed an integer in "
                              f"[0, {cfg.iterations}] (config.iterations)")
    h = d["history"]
    _fields(h, HISTORY_FIELDS, f"{where}history.")
    for key in HISTORY_FIELDS:
        if not isinstance(h[key], list) or len(h[key]) != it:
            raise FileFormatError(f"{where}history.{key}: expected a list of {it} entries "
                                  f"(one per iteration done)")
    if h["iteration"] != list(range(1, it + 1)):
        raise FileFormatError(f"{where}history.iteration: expected 1, 2, ..., {it}")
    for i, p in enumerate(h["phase"]):
        if p not in PHASES:
            raise FileFormatError(f"{where}history.phase[{i}] = {p!r}; allowed: {list(PHASES)}")
    for key in ("best", "mean", "seconds"):
        for i, v in enumerate(h[key]):
            _number(v, f"{where}history.{key}[{i}]", 0.0)
    best = d["best"]
    if best is None:
        if it:
            raise FileFormatError(f"{where}best: null after {it} iterations; expected the "
                                  f"best genome")
    else:
        _fields(best, BEST_FIELDS, f"{where}best.")
        _genome_values(lay, best["names"], best["values"], f"{where}best.")
        _number(best["fitness"], f"{where}best.fitness", 0.0)
        _numbers(best["per_goal"], f"{where}best.per_goal", N_GOALS, 0.0)
    st = d["optimizer_state"]
    if not isinstance(st, dict) or st.get("name") != cfg.optimizer:
        name = st.get("name") if isinstance(st, dict) else None
        raise FileFormatError(f"{where}optimizer_state.name = {name!r}; expected "
                              f"{cfg.optimizer!r} (config.optimizer)")
    try:
        opt = optimizer_from_state(lay, st)
        x = opt.ask()
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        raise FileFormatError(f"{where}optimizer_state: corrupt ({type(e).__name__}: {e})") \
            from None
    if x.shape != (cfg.population, lay.n):
        raise FileFormatError(f"{where}optimizer_state: population of shape {x.shape}; "
                              f"expected ({cfg.population}, {lay.n})")
    bad = ~((x >= lay.lo) & (x <= lay.hi))
    if bad.any():
        r, c = map(int, np.argwhere(bad)[0])
        g = lay.genes[c]
        raise FileFormatError(f"{where}optimizer_state: genome {r} gene {c} ({g.name}) = "
                              f"{float(x[r, c])!r}; allowed [{g.lo}, {g.hi}]")
    return d


def validate_genome(d: dict, where="") -> dict:
    _header(d, "pysim-genome", where)
    _fields(d, GENOME_FIELDS, where)
    if not isinstance(d["groups"], list):
        raise FileFormatError(f"{where}groups: expected a list of {list(genome.GROUPS)}")
    try:
        lay = genome.layout(d["groups"])
    except ValueError as e:
        raise FileFormatError(f"{where}groups: {e}") from None
    try:
        make_model_params(d["model_params"])
    except (TypeError, ValueError) as e:
        raise FileFormatError(f"{where}model_params: {e}") from None
    _genome_values(lay, d["names"], d["values"], where)
    if d["fitness"] is not None:
        _number(d["fitness"], f"{where}fitness", 0.0)
    if d["per_goal"] is not None:
        _numbers(d["per_goal"], f"{where}per_goal", N_GOALS, 0.0)
    return d


def _in_file(path, check, d):
    try:
        return check(d)
    except FileFormatError as e:
        raise FileFormatError(f"{path}: {e}") from None


def load_run(path) -> dict:
    """Read and validate a run file."""
    return _in_file(path, validate_run, read_json(path))


def resume_run(path, evaluate=None, model=None) -> Run:
    return Run.from_state(load_run(path), evaluate=evaluate, model=model)


def load_genome(path) -> dict:
    """Read a genome from a genome file or a run file's best, validated.

    Returns {"groups", "model_params", "values" (n,) array, "fitness", "per_goal"}.
    """
    d = read_json(path)
    _in_file(path, lambda d: _header(d, None, ""), d)
    if d["format"] == "pysim-run":
        _in_file(path, validate_run, d)
        if d["best"] is None:
            raise FileFormatError(f"{path}: best: the run has no genome yet (0 iterations)")
        cfg = d["config"]
        return {"groups": tuple(cfg["groups"]),
                "model_params": make_model_params(cfg["model_params"]),
                "values": np.array(d["best"]["values"], float),
                "fitness": d["best"]["fitness"], "per_goal": d["best"]["per_goal"]}
    _in_file(path, validate_genome, d)
    return {"groups": tuple(genome.normalise_groups(d["groups"])),
            "model_params": make_model_params(d["model_params"]),
            "values": np.array(d["values"], float),
            "fitness": d["fitness"], "per_goal": d["per_goal"]}
