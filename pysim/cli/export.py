"""`python -m pysim export RUN.json --csv DIR` (added to pysim.cli's parser).

    python -m pysim export docs/runs/exp1-seed0.json --csv out/

writes out/statistics.csv (one row per iteration) and out/trajectory.csv (the run's best
genome re-simulated towards the 4 goals); a genome file gives the trajectory only. The
columns and units: docs/csv.md (defined in pysim/results/export.py).
"""

from __future__ import annotations

import os
import sys

from ..errors import FieldError


def add_commands(subparsers) -> None:
    p = subparsers.add_parser(
        "export", help="a run's statistics and best trajectory as CSV", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("file", help="run file (or genome file: trajectory only), JSON")
    p.add_argument("--csv", required=True, metavar="DIR", help="directory to write statistics.csv and trajectory.csv into")
    p.set_defaults(func=cmd_export)


def cmd_export(a) -> int:
    from ..results import export, files
    from .evolve import _load

    d = _load(a.file, "FILE", files.read_json)
    source = os.path.basename(a.file)
    try:
        os.makedirs(a.csv, exist_ok=True)
    except OSError as e:
        raise FieldError(
            "--csv", "a directory that can be created or written", a.csv, message=f"--csv: {a.csv}: {e.strerror}"
        ) from None
    written = []
    if d.get("format") == "pysim-run":
        run = _load(a.file, "FILE", files.load_run)
        written.append(_write(a.csv, "statistics.csv", export.statistics_csv(run, source)))
    g = _load(a.file, "FILE", files.load_genome)
    written.append(_write(a.csv, "trajectory.csv", export.trajectory_csv(g, source)))
    for path, rows in written:
        print(f"export: wrote {path} ({rows} rows)", file=sys.stderr)
    return 0


def _write(directory: str, name: str, text: str) -> tuple[str, int]:
    path = os.path.join(directory, name)
    try:
        with open(path, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
    except OSError as e:
        raise FieldError("--csv", "a writable directory", directory, message=f"--csv: {path}: {e.strerror}") from None
    return path, text.count("\n") - 3
