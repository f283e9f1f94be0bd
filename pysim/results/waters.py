"""The paper's water against the reactive water (issue 27 item 3), over evolution runs.

`compare(rows, experiment)` takes the analysed runs of both waters (rows: analysis.analyse
output plus experiment, seed, water) and gives, for the seeds both waters ran, each
measure's median with its bootstrap 95 % interval (pysim.results.intervals) in each water,
and the issue's three questions answered from them:

- does the evolved Strouhal number move towards the real-fish range 0.2-0.4?
- does the stride (body lengths per tail beat) lengthen?
- is the head steadier (less head amplitude per metre swum each second)?

Each answer compares the two medians and says whether the intervals are apart: with five
seeds a shift inside overlapping intervals is a hint, not a finding. Choice: medians
within SAME (1 %) of each other are "about the same", neither a yes nor a no (experiment
2's head amplitude per speed moved by 0.2 %: 0.2324 s against 0.2319 s).  docs/results.md lays
it out (scripts/results_md.py); the real-fish ranges are pysim.results.realfish's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..arrays import Json
from . import realfish
from .intervals import median_interval

WATERS = ("paper", "reactive")
# The reactive water's grid of scripts/reproduce.py (issue 27 item 3): the experiments that
# evolve the springs, on seeds 0..REACTIVE_SEEDS-1
REACTIVE_EXPERIMENTS = (2, 3)
REACTIVE_SEEDS = 5
SAME = 0.01  # relative difference of two medians below which an answer is "about the same"


@dataclass(frozen=True)
class Measure:
    key: str
    name: str
    unit: str
    fmt: str
    value: Callable[[Json], float | None]


def _number(x: object) -> float | None:
    return None if x is None else float(x)  # type: ignore[arg-type]


def _get(key: str) -> Callable[[Json], float | None]:
    return lambda r: _number(r[key])


def _reached(r: Json) -> float | None:
    return _number(r["reach_time"][0])


MEASURES = (
    Measure("fitness", "fitness (product over the 4 goals)", "", ".4g", _get("stored_fitness")),
    Measure("reach", "time to reach goal 0", " s", ".2f", _reached),
    Measure("speed", "speed", " m/s", ".3g", _get("speed")),
    Measure("tail_frequency", "tail beat", " Hz", ".3g", _get("tail_frequency")),
    Measure("tail_amplitude", "tail amplitude (peak to peak)", " m", ".3f", _get("tail_amplitude")),
    Measure("head_amplitude", "head amplitude (peak to peak)", " m", ".3f", _get("head_amplitude")),
    Measure("head_amplitude_per_speed", "head amplitude / speed", " s", ".3f", _get("head_amplitude_per_speed")),
    *(Measure(x.key, x.name, "", ".3g", _get(x.key)) for x in realfish.RANGES),
)


def _runs(rows: list[Json], experiment: int, water: str) -> list[Json]:
    return sorted(
        (r for r in rows if r["experiment"] == experiment and r.get("water", "paper") == water), key=lambda r: r["seed"]
    )


def _apart(a: tuple[float, float, float] | None, b: tuple[float, float, float] | None) -> bool | None:
    """The two 95 % intervals do not overlap (None: a median is missing)."""
    if a is None or b is None:
        return None
    return a[2] < b[1] or b[2] < a[1]


def _distance(x: float | None, r: realfish.Range) -> float | None:
    """How far x lies outside the range (0 inside)."""
    if x is None:
        return None
    if r.lo is not None and x < r.lo:
        return r.lo - x
    if r.hi is not None and x > r.hi:
        return x - r.hi
    return 0.0


def compare(rows: list[Json], experiment: int) -> Json | None:
    """Both waters' runs of `experiment` on their common seeds; None when a water has none.

    {experiment, seeds, measures: [{key, name, unit, fmt, paper, reactive (median, lo, hi
    or None), apart, inside: {water: runs inside the real-fish range} (real-fish measures
    only)}], answers: {strouhal, stride, head: {paper, reactive, better (None where the same or
    not measurable), same, apart}}}
    """
    by = {w: {r["seed"]: r for r in _runs(rows, experiment, w)} for w in WATERS}
    seeds = sorted(set(by["paper"]) & set(by["reactive"]))
    if not seeds:
        return None
    runs = {w: [by[w][s] for s in seeds] for w in WATERS}
    ranges = {x.key: x for x in realfish.RANGES}
    measures = []
    for m in MEASURES:
        med = {w: median_interval(m.value(r) for r in runs[w]) for w in WATERS}
        row: Json = {"key": m.key, "name": m.name, "unit": m.unit, "fmt": m.fmt, **med, "apart": _apart(*med.values())}
        if m.key in ranges:
            row["inside"] = {w: sum(realfish.where(m.value(r), ranges[m.key]) == "inside" for r in runs[w]) for w in WATERS}
        measures.append(row)
    got = {row["key"]: row for row in measures}

    def answer(key: str, better: Callable[[float, float], bool]) -> Json:
        a, b = got[key]["paper"], got[key]["reactive"]
        if a is None or b is None:
            return {"paper": a, "reactive": b, "better": None, "same": None, "apart": got[key]["apart"]}
        same = abs(b[0] - a[0]) <= SAME * abs(a[0])
        ok = None if same else better(a[0], b[0])
        return {"paper": a, "reactive": b, "better": ok, "same": same, "apart": got[key]["apart"]}

    st = ranges["strouhal"]

    def nearer(paper: float, reactive: float) -> bool:
        dp, dr = _distance(paper, st), _distance(reactive, st)
        return dp is not None and dr is not None and dr < dp

    return {
        "experiment": experiment,
        "seeds": seeds,
        "runs": len(seeds),
        "measures": measures,
        "answers": {
            "strouhal": answer("strouhal", nearer),
            "stride": answer("stride_length", lambda p, r: r > p),
            "head": answer("head_amplitude_per_speed", lambda p, r: r < p),
        },
    }
