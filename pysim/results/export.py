"""CSV exports: a run's per-iteration statistics and a genome's trajectory.

The columns are defined once, here (`STATISTICS_COLUMNS`, `trajectory_columns(groups)`:
name, unit, meaning; 12 spring columns with the body plan, 6 without); docs/csv.md
documents them and `python -m pysim export` and the page
(pysim.api.export_statistics / export_trajectory, through the worker) both call
`statistics_csv` and `trajectory_csv`. Every file starts with two comment lines:

    # pysim 0.1.0 export of exp1-seed0.json, schema csv-1, statistics
    # units: 1,-,1,1,1,s,1,1,1,1

then the header row and one row per iteration (statistics) or per goal and sample
(trajectory). Numbers are written with Python's repr (the shortest text that reads back
to the same float), so a statistic equals the run file's value exactly; an empty field
is a value the source did not record.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .. import __version__
from ..arrays import Json
from ..engine.model import MAX_PAIRS, N_GOALS, N_PAIRS
from . import plans
from .analysis import Replay, replay

SCHEMA = "csv-1"

Column = tuple[str, str, str]  # name, unit ("1": dimensionless, "-": not a number), meaning

STATISTICS_COLUMNS: tuple[Column, ...] = (
    ("iteration", "1", "iteration number, 1 to the iterations done"),
    ("phase", "-", "optimiser that made that iteration's population: PSO or GA"),
    ("best", "1", "best fitness of that iteration's population (product over the 4 goals, eq. 10)"),
    ("best_so_far", "1", "best fitness of the run up to that iteration (never decreases)"),
    ("mean", "1", "mean fitness of that iteration's population"),
    ("seconds", "s", "wall time of that iteration (not reproducible; everything else is)"),
    *(
        (f"best_goal{g}", "1", f"fitness towards goal {g} of that iteration's best genome; empty when not recorded")
        for g in range(N_GOALS)
    ),
)

_JOINTS = 5


def spring_names(n_pairs: int = N_PAIRS) -> tuple[str, ...]:
    """L0..L{n-1}, R0..R{n-1}: pysim.engine.trajectory's spring order (left pairs, then right)."""
    return tuple(f"{side}{j}" for side in "LR" for j in range(n_pairs))


def _spring_columns(n_pairs: int) -> tuple[Column, ...]:
    if n_pairs == N_PAIRS:  # the paper's plan: every pair joins body j and j + 3
        joins = "pair j joins body j and j+3"
    else:  # a body plan: its pairs' bodies are in line 1 (pysim.results.plans.plan_text)
        joins = "pair slot j; the bodies it joins: line 1's body plan; empty when the pair does not exist"
    return (
        *((f"spring_length_{s}", "m", f"length of spring {s} (L: left, R: right; {joins})") for s in spring_names(n_pairs)),
        *(
            (f"spring_force_{s}", "N", f"tension of spring {s}, k x + b x' (eq. 1), positive when stretched")
            for s in spring_names(n_pairs)
        ),
    )


def trajectory_columns(groups: Iterable[str] = ("network",)) -> tuple[Column, ...]:
    """The trajectory CSV's columns for a genome of these gene groups: 6 springs (3 pairs),
    or 12 (MAX_PAIRS pair slots) when the body plan evolves."""
    n_pairs = MAX_PAIRS if "bodyplan" in groups else N_PAIRS
    return (
        *_TRAJECTORY_HEAD,
        *_spring_columns(n_pairs),
        ("f_D", "1", "distance term of eq. 11 after the step that ends at t; empty at t = 0"),
        ("f_T", "1", "facing term of eq. 12 after the step that ends at t; empty at t = 0"),
    )


_TRAJECTORY_HEAD: tuple[Column, ...] = (
    ("goal", "1", "goal index: 0 ahead, 1 left, 2 behind, 3 right (one fish per goal)"),
    ("t", "s", "time since the start"),
    ("com_x", "m", "centre of mass of the whole fish, x (the fish's initial heading)"),
    ("com_y", "m", "centre of mass of the whole fish, y (its left)"),
    ("head_x", "m", "head tip, x"),
    ("head_y", "m", "head tip, y"),
    *(
        (f"joint{j + 1}", "rad", f"angle of joint {j + 1} (the paper's numbering, head to tail): theta_{j} - theta_{j + 1}")
        for j in range(_JOINTS)
    ),
)
TRAJECTORY_COLUMNS = trajectory_columns()  # experiments 1-3 (the paper's 3 pairs)
BODYPLAN_TRAJECTORY_COLUMNS = trajectory_columns(("bodyplan",))  # experiment 4: 6 pair slots


def names(columns: Sequence[Column]) -> list[str]:
    return [c[0] for c in columns]


def _cell(v: str | float | None) -> str:
    if v is None:
        return ""
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    return repr(float(v))


def _text(columns: Sequence[Column], rows: Iterable[Sequence[str | float | None]], source: str, what: str) -> str:
    """The CSV text: the two comment lines, the header, the rows (\\n line ends)."""
    lines = [
        f"# pysim {__version__} export of {source}, schema {SCHEMA}, {what}",
        "# units: " + ",".join(c[1] for c in columns),
        ",".join(names(columns)),
    ]
    lines.extend(",".join(_cell(v) for v in row) for row in rows)
    return "\n".join(lines) + "\n"


def statistics_rows(run: Json, best_per_goal: Sequence[Sequence[float] | None] | None = None) -> list[list[Any]]:
    """One row per iteration of a validated run file (pysim.results.files.validate_run), in
    STATISTICS_COLUMNS order. `best_per_goal`: per iteration, the 4 per-goal fitness
    values of that iteration's best genome, or None where not recorded; by default the run
    file's history.best_per_goal (files written before it existed leave the columns empty)."""
    h = run["history"]
    n = len(h["iteration"])
    if best_per_goal is None:  # the run file's own record (files since history.best_per_goal)
        best_per_goal = h.get("best_per_goal")
    per = list(best_per_goal) if best_per_goal is not None else []
    rows, so_far = [], -np.inf
    for i in range(n):
        so_far = max(so_far, float(h["best"][i]))
        goals = per[i] if i < len(per) and per[i] is not None else [None] * N_GOALS
        rows.append([h["iteration"][i], h["phase"][i], h["best"][i], so_far, h["mean"][i], h["seconds"][i], *goals])
    return rows


def statistics_csv(run: Json, source: str, best_per_goal: Sequence[Sequence[float] | None] | None = None) -> str:
    """The statistics CSV of a validated run file (see `statistics_rows`)."""
    return _text(STATISTICS_COLUMNS, statistics_rows(run, best_per_goal), source, "statistics")


def trajectory_rows(g: Json, rep: Replay | None = None) -> list[list[Any]]:
    """Re-simulate genome `g` (pysim.results.files.load_genome's dict) towards the 4 goals, as
    evolution scores it (pysim.results.analysis.replay; or take its replay `rep`), and
    return one row per goal and sample in trajectory_columns(g["groups"]) order (a spring
    the fish does not have: empty)."""
    rep = rep or replay(g)
    d = dict(rep.traj)
    absent = ~rep.fish.on[:, None, :]  # (goals, 1, springs)
    for key in ("spring_length", "spring_force"):
        d[key] = np.where(absent, np.nan, d[key])
    rows: list[list[Any]] = []
    for k in range(d["com"].shape[0]):
        com, head = d["com"][k], d["head"][k]
        fD = np.concatenate(([np.nan], d["f_D"][k]))  # T samples for steps 1..T; none at t = 0
        fT = np.concatenate(([np.nan], d["f_T"][k]))
        block = np.column_stack(
            (
                d["t"],
                com.real,
                com.imag,
                head.real,
                head.imag,
                d["joint_angle"][k],
                d["spring_length"][k],
                d["spring_force"][k],
                fD,
                fT,
            )
        )
        rows.extend([k, *(None if np.isnan(v) else v for v in r)] for r in block.tolist())
    return rows


def trajectory_csv(g: Json, source: str) -> str:
    """The trajectory CSV of genome `g` (see `trajectory_rows`); with the body plan, line 1
    ends with its plan (", body plan 0:0-3,2:1-5": pysim.results.plans.plan_text)."""
    rep = replay(g)
    what = "trajectory"
    if "bodyplan" in g["groups"]:
        what += f", body plan {plans.plan_text(plans.pairs_of(rep.fish)) or 'none'}"
    return _text(trajectory_columns(g["groups"]), trajectory_rows(g, rep), source, what)
