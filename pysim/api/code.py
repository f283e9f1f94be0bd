"""The code cell's functions: code_check (compile only), code_drive (a student's drive
on the fish, "arrays" transport like simulate) and code_bench (a student's fitness
against SPEC §9's). Shapes: docs/python-cell.md. Errors in the student's code are
pysim.errors.UserCodeError ({type: "UserCodeError", field, allowed, got, message, line,
kind, traceback, stdout, stderr} through the transport).
"""

from __future__ import annotations

import ast

from ..errors import UserCodeError
from ..engine.model import N_GOALS
from ..usercode.drive import simulate_drive
from ..usercode.fitness import bench as bench_fitness
from ..usercode.load import ENTRIES, MAX_CODE_CHARS, MAX_LINK_CODE_CHARS, check_text, compile_code, load_drive
from . import checks
from .codeinfo import code_info
from .simulate import MAX_STEPS, _trajectory

MAX_BENCH_POPULATION = 50


def _entry(req: dict) -> str:
    return checks.string(req, "entry", None, tuple(ENTRIES), "request")


def _defines(tree: ast.Module, entry: str) -> int | None:
    """The line of the top-level definition of `entry` (def, or an assignment), or None."""
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name == entry:
            return node.lineno
        targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target", None)]
        if any(isinstance(t, ast.Name) and t.id == entry for t in targets):
            return node.lineno
    return None


def code_check(req) -> dict:
    """Compile only (nothing of the code runs): {entry, chars, lines, line (of its def),
    linkable (fits in a share link), maxChars, maxLinkChars}; null: code_info()."""
    if req is None:
        return code_info()
    req = checks.obj(req, "request")
    entry = _entry(req)
    code = check_text(req.get("code"))
    compile_code(code)
    line = _defines(ast.parse(code), entry)
    if line is None:
        sig = ENTRIES[entry]["signature"]
        raise UserCodeError(f"Python that defines {sig}", kind="syntax", line=None, message=f"the code defines no function {sig}")
    return dict(
        entry=entry,
        chars=len(code),
        lines=code.count("\n") + (0 if code.endswith("\n") or not code else 1),
        line=line,
        linkable=len(code) <= MAX_LINK_CODE_CHARS,
        maxChars=MAX_CODE_CHARS,
        maxLinkChars=MAX_LINK_CODE_CHARS,
    )


def code_drive(req) -> dict:
    """The student's drive(t, obs) on one fish per goal (protocol `Trajectory`, as
    simulate), plus {stdout, stderr, notes, vectorised}."""
    req = checks.obj(req, "request")
    model = checks.model(req.get("params"))
    steps = checks.integer(req, "steps", int(model.params["steps"]), 1, MAX_STEPS, "request")
    goals = checks.goals(req.get("goals", [0]), "request.goals", N_GOALS)
    fn = load_drive(check_text(req.get("code")))
    fish, r, info = simulate_drive(model, fn, goals, steps)
    return dict(**_trajectory(model, fish, r, None), **info)


def code_bench(req) -> dict:
    """Seconds of one evaluation of `population` random genomes (default 10) on the 4 goals
    with SPEC §9's fitness and with the student's, and the slowdown (their ratio); the
    fastest of `repeats` (default 1) after one untimed evaluation of each."""
    req = checks.obj(req, "request")
    model = checks.model(req.get("params"))
    population = checks.integer(req, "population", 10, 1, MAX_BENCH_POPULATION, "request")
    steps = checks.integer(req, "steps", int(model.params["steps"]), 1, MAX_STEPS, "request")
    repeats = checks.integer(req, "repeats", 1, 1, 10, "request")
    b = bench_fitness(model, check_text(req.get("code")), population, steps, repeats=repeats)
    return dict(
        population=int(b["population"]),
        builtinSeconds=float(b["builtin_seconds"]),
        customSeconds=float(b["custom_seconds"]),
        slowdown=float(b["slowdown"]),
        vectorised=bool(b["vectorised"]),
        parts={k: float(v) for k, v in b["parts"].items()},
    )
