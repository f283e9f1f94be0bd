"""The code cell's path under Pyodide and CPython alike (tests/python/test_pyodide_code.py):
the drive starter on two goals, an evolution step scored by the fitness starter, and a
syntax and a runtime error, as plain JSON-able numbers and messages."""

from __future__ import annotations

import json

from .. import api
from ..usercode import starters


def run() -> dict:
    t = api.code_drive({"code": starters.text("drive"), "goals": [0, 1], "steps": 60})
    cfg = {"population": 3, "iterations": 1, "seed": 4, "params": {"steps": 30}, "fitnessCode": starters.text("fitness")}
    a = api.evolution_start(cfg)
    rec = api.evolution_step(a)
    api.evolution_stop(a)
    syntax = json.loads(api.call("code_check", json.dumps({"entry": "drive", "code": "def drive(t, obs):\n    return [0,\n"})))
    runtime = api.call_arrays(
        "code_drive", json.dumps({"code": "def drive(t, obs):\n    print('x')\n    return 1 / 0\n", "steps": 3})
    )
    return dict(
        head=[float(v) for v in t["head"]],
        vectorised=bool(t["vectorised"]),
        notes=list(t["notes"]),
        per_goal=list(rec["perGoal"]),
        best=float(rec["best"]),
        fitness_notes=list(rec["codeOutput"]["notes"]),
        syntax={k: syntax["error"][k] for k in ("type", "kind", "line", "message")},
        runtime={k: runtime["error"][k] for k in ("type", "kind", "line", "message", "stdout")},
    )
