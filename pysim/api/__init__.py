"""The functions the web worker calls (web/src/worker/), and the one way it calls them.

The dispatch contract (the worker's TypeScript implements exactly this):

- `FUNCTIONS`: name -> (function, transport) for every function the worker may call;
  transport is "json" or "arrays". Each function takes one argument, the request (plain
  data; None when the worker sends null), and returns plain data.
- `call(name, arg_json) -> str` for "json" functions: `arg_json` is the argument as JSON
  text; the result is JSON text, `{"ok": <result>}`, or, when the function raises
  pysim.errors.FieldError (bad input),
  `{"error": {"type": "FieldError", "field": ..., "allowed": ..., "got": ..., "message": ...}}`
  (FieldError.to_json() plus the type). An error in a student's code (the code cell) is
  a UserCodeError: type "UserCodeError", with line, kind, traceback, stdout and stderr
  too (docs/python-cell.md). Strict JSON: null stays null, NaN is refused.
- `call_arrays(name, arg_json) -> dict` for "arrays" functions, those whose results hold
  numpy trajectory arrays (simulate): the Python dict `{"ok": result}` with the 1-D numpy
  arrays inside (the worker converts it with toJs; the arrays become typed arrays), or
  `{"error": {...}}` as above.
- A name not in FUNCTIONS, or called through the other transport, is a FieldError on
  field "function". Any other exception propagates: it is a bug, and the worker shows
  its traceback.

Field names in requests and results are the protocol's (web/src/protocol.ts), camelCase,
because this package is the web's side of the engine; the engine keeps its own names.

Modules: checks (argument checks), describe, simulate (and bench_iteration), runs
(evolution runs), files (run and genome files, genome analysis), code (the code cell),
exports (CSV), race (several genomes towards one goal).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Literal

from .. import __version__
from ..arrays import Json, JsonValue
from ..errors import FieldError, UserCodeError
from .code import code_bench, code_check, code_drive
from .describe import describe, layouts_by_groups
from .exports import export_statistics, export_trajectory
from .files import MATCH_RTOL, file_check, genome_analyse, genome_file
from .race import race_score, race_trajectory
from .runs import (
    evaluate_genomes,
    evolution_ask,
    evolution_best,
    evolution_check,
    evolution_checkpoint,
    evolution_restore,
    evolution_start,
    evolution_step,
    evolution_stop,
    evolution_tell,
)
from .simulate import MAX_STEPS, bench_iteration, simulate

VERSION = __version__  # read by the worker at boot

Transport = Literal["json", "arrays"]


def _layouts_by_groups(_arg: JsonValue = None) -> Json:
    return layouts_by_groups()


FUNCTIONS: dict[str, tuple[Callable[[JsonValue], Json], Transport]] = {
    "describe": (describe, "json"),
    "simulate": (simulate, "arrays"),
    "evolution_start": (evolution_start, "json"),
    "evolution_step": (evolution_step, "json"),
    "evolution_ask": (evolution_ask, "arrays"),
    "evaluate_genomes": (evaluate_genomes, "arrays"),
    "evolution_tell": (evolution_tell, "json"),
    "evolution_best": (evolution_best, "json"),
    "evolution_stop": (evolution_stop, "json"),
    "bench_iteration": (bench_iteration, "json"),
    "evolution_check": (evolution_check, "json"),
    "evolution_checkpoint": (evolution_checkpoint, "json"),
    "file_check": (file_check, "json"),
    "evolution_restore": (evolution_restore, "json"),
    "genome_file": (genome_file, "json"),
    "layouts_by_groups": (_layouts_by_groups, "json"),
    "genome_analyse": (genome_analyse, "json"),
    "code_check": (code_check, "json"),
    "code_drive": (code_drive, "arrays"),
    "code_bench": (code_bench, "json"),
    "export_statistics": (export_statistics, "json"),
    "export_trajectory": (export_trajectory, "json"),
    "race_score": (race_score, "json"),
    "race_trajectory": (race_trajectory, "arrays"),
}


def _function(name: object, transport: Transport) -> Callable[[JsonValue], Json]:
    entry = FUNCTIONS.get(name) if isinstance(name, str) else None
    if entry is None or entry[1] != transport:
        names = sorted(n for n, (_, t) in FUNCTIONS.items() if t == transport)
        raise FieldError("function", f"a pysim.api {transport} function: {', '.join(names)}", name)
    return entry[0]


def _error(e: FieldError) -> Json:
    kind = "UserCodeError" if isinstance(e, UserCodeError) else "FieldError"
    return {"error": {"type": kind, **e.to_json()}}


def _apply(name: str, arg_json: str, transport: Transport) -> Json:
    """{"ok": FUNCTIONS[name](json.loads(arg_json))} or {"error": ...} for a FieldError."""
    try:
        fn = _function(name, transport)
        try:
            arg = json.loads(arg_json)
        except (TypeError, json.JSONDecodeError):
            raise FieldError("argument", "JSON text", arg_json) from None
        return {"ok": fn(arg)}
    except FieldError as e:
        return _error(e)


def call(name: str, arg_json: str) -> str:
    """Call a "json" function: JSON text in, JSON text out (see the module docstring)."""
    return json.dumps(_apply(name, arg_json, "json"), allow_nan=False, separators=(",", ":"))


def call_arrays(name: str, arg_json: str) -> Json:
    """Call an "arrays" function: JSON text in, a dict holding numpy arrays out."""
    return _apply(name, arg_json, "arrays")


def as_json(d: JsonValue) -> str:
    """Transitional, for the worker before it uses `call`: {fn, arg} -> the JSON text of
    fn(arg) for a "json" function (a FieldError raises). Delete once web/src/worker calls
    `call` and `call_arrays`."""
    d = d if isinstance(d, dict) else {}
    return json.dumps(_function(d.get("fn"), "json")(d.get("arg")), allow_nan=False, separators=(",", ":"))


__all__ = [
    "FUNCTIONS",
    "MATCH_RTOL",
    "MAX_STEPS",
    "VERSION",
    "bench_iteration",
    "call",
    "call_arrays",
    "code_bench",
    "code_check",
    "code_drive",
    "describe",
    "evaluate_genomes",
    "evolution_ask",
    "evolution_best",
    "evolution_check",
    "evolution_checkpoint",
    "evolution_restore",
    "evolution_start",
    "evolution_step",
    "evolution_stop",
    "evolution_tell",
    "export_statistics",
    "export_trajectory",
    "file_check",
    "genome_analyse",
    "genome_file",
    "layouts_by_groups",
    "race_score",
    "race_trajectory",
    "simulate",
]
