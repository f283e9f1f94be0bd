"""The functions the web worker calls (web/src/worker/), and the one way it calls them.

The dispatch contract (the worker's TypeScript implements exactly this):

- `FUNCTIONS` (pysim.api.table): name -> `Function` (the function, its argument's and
  result's keys as TypedDicts, its transport "json" or "arrays", whether the page may
  re-send it and interrupt it) for every function the worker may call. Each function
  takes one argument, the request (plain data; None when the worker sends null), and
  returns plain data. `table_json()` is the table as the worker compares it with its own
  (web/src/worker/functions.ts) at start-up.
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

Modules: table (the functions' table), checks (argument checks), describe, simulate (and
bench_iteration), runs (evolution runs), files (run and genome files, genome analysis),
code (the code cell), exports (CSV), race (several genomes towards one goal).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from .. import __version__
from ..arrays import Json
from ..errors import FieldError, UserCodeError
from .files import MATCH_RTOL
from .simulate import MAX_STEPS
from .table import FUNCTIONS, Function, Transport, table_json

VERSION = __version__  # read by the worker at boot


def _function(name: object, transport: Transport) -> Callable[[Any], Any]:
    entry = FUNCTIONS.get(name) if isinstance(name, str) else None
    if entry is None or entry.transport != transport:
        names = sorted(n for n, f in FUNCTIONS.items() if f.transport == transport)
        raise FieldError("function", f"a pysim.api {transport} function: {', '.join(names)}", name)
    return entry.fn


def _error(e: FieldError) -> Json:
    kind = "UserCodeError" if isinstance(e, UserCodeError) else "FieldError"
    return {"error": {"type": kind, **e.to_json()}}


def _apply(name: str, arg_json: str, transport: Transport) -> Json:
    """{"ok": FUNCTIONS[name].fn(json.loads(arg_json))} or {"error": ...} for a FieldError."""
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


# The table's functions as attributes too (pysim.api.simulate(...)), for Python callers;
# bound after the imports above, which bind the submodules of the same names (simulate).
for _name, _f in FUNCTIONS.items():
    globals()[_name] = _f.fn
del _name, _f


def __getattr__(name: str) -> Callable[[Any], Any]:
    """For the type checker: pysim.api.<name> of the table (bound above)."""
    raise AttributeError(f"module 'pysim.api' has no attribute {name!r}")


__all__ = ["FUNCTIONS", "MATCH_RTOL", "MAX_STEPS", "VERSION", "Function", "call", "call_arrays", "table_json", *FUNCTIONS]
