"""CSV exports for the page (pysim.results.export defines the columns; the CLI uses the same).

export_statistics({file, bestPerGoal, source}) and export_trajectory({groups, genome,
params, source}) return {text, filename, columns, rows}: the CSV text to download, a file
name for it, the column names and the number of data rows.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..arrays import Json, JsonValue
from ..engine.model import N_GOALS
from ..engine.params import make_model_params
from ..errors import FieldError
from ..results import export, files
from . import checks

MAX_SOURCE = 200  # characters of the source named in the header line


def _source(d: Json, default: str) -> str:
    s = d.get("source", default)
    if not isinstance(s, str) or not s.strip() or len(s) > MAX_SOURCE or "\n" in s or "\r" in s:
        raise FieldError("source", f"one line of text, 1 to {MAX_SOURCE} characters", s)
    return s.strip()


def _result(text: str, filename: str, columns: Sequence[export.Column]) -> Json:
    return dict(text=text, filename=filename, columns=export.names(columns), rows=text.count("\n") - 3)


def _per_goal(value: JsonValue, iterations: int) -> list[list[float] | None] | None:
    """bestPerGoal: null, or per iteration null or 4 finite numbers >= 0."""
    if value is None:
        return None
    allowed = f"null or a list of {iterations} entries (one per iteration done), each null or {N_GOALS} numbers >= 0"
    if not isinstance(value, list) or len(value) != iterations:
        raise FieldError("bestPerGoal", allowed, value)
    for i, row in enumerate(value):
        if row is None:
            continue
        ok = isinstance(row, list) and len(row) == N_GOALS
        ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) and v >= 0 for v in row)
        if not ok:
            raise FieldError(f"bestPerGoal[{i}]", f"null or {N_GOALS} numbers >= 0", row)
    return value


def export_statistics(d: JsonValue) -> Json:
    """The per-iteration statistics of a pysim-run file (validated first) as CSV."""
    d = checks.obj(d, "request")
    f = d.get("file")
    if not isinstance(f, dict) or f.get("format") != "pysim-run":
        raise FieldError("file.format", "a 'pysim-run' file", f.get("format") if isinstance(f, dict) else f)
    run = files.validate_run(f)
    source = _source(d, "the page's evolution run")
    text = export.statistics_csv(run, source, _per_goal(d.get("bestPerGoal"), int(run["iteration"])))
    cfg = run["config"]
    return _result(text, f"statistics-{cfg['optimizer']}-seed{cfg['seed']}-it{run['iteration']}.csv", export.STATISTICS_COLUMNS)


def export_trajectory(d: JsonValue) -> Json:
    """A genome re-simulated towards the 4 goals, its trajectory as CSV."""
    d = checks.obj(d, "request")
    lay, g = checks.checked_genome(d)
    params = make_model_params(checks.obj(d.get("params"), "params"))
    text = export.trajectory_csv(
        {"groups": lay.groups, "values": g, "model_params": params, "fitness": None, "per_goal": None},
        _source(d, "a genome shown on the page"),
    )
    return _result(text, "trajectory.csv", export.trajectory_columns(lay.groups))
