"""`python -m pysim ...`: the engine from the command line.

    python -m pysim model                       the model table and every parameter
    python -m pysim simulate --wave 1,4,1       a trajectory as JSON (docs/trajectory-schema.md)
    python -m pysim simulate --drive FILE       ... driven by FILE's drive(t, obs) (docs/python-cell.md)
    python -m pysim bench                       fish-steps per second and numpy calls per step
    python -m pysim bench --floor               what bounds that speed (pysim/tools/floor.py)
    python -m pysim evolve / replay             see pysim/cli/evolve.py
    python -m pysim figures                     see pysim/cli/figures.py (needs matplotlib)
    python -m pysim sweep                       see pysim/cli/sweep.py (needs Dask: ".[sweep]")
    python -m pysim export RUN.json --csv DIR   statistics.csv and trajectory.csv (docs/csv.md)

Each subcommand sets `func(args) -> exit status`. Wrong arguments or files raise
pysim.errors.FieldError; `main` prints it on one line (the field and what is allowed)
and exits with status 2, no traceback. An error in a student's code file (--drive,
--fitness) is a UserCodeError: its traceback, trimmed to the file's lines, and status 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from .. import __version__
from ..errors import FieldError, UserCodeError
from ..tools.allocator import keep_freed_memory
from .common import EXIT_CODE, EXIT_USAGE, Parser, print_code_output

# The modules that add subcommands (each has add_commands(subparsers)). Imported without
# a fallback: a missing module is an error, never a silently missing subcommand.
COMMAND_MODULES = ("engine", "evolve", "export", "figures", "sweep")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="python -m pysim", description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--version", action="version", version=f"pysim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").add_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    keep_freed_memory()
    try:
        return int(args.func(args) or 0)
    except UserCodeError as e:
        print_code_output(e.stdout, e.stderr)
        if e.traceback:
            sys.stderr.write(e.traceback if e.traceback.endswith("\n") else e.traceback + "\n")
        print(f"pysim {args.command}: error in {e.field}: {e}", file=sys.stderr)
        return EXIT_CODE
    except FieldError as e:
        print(f"pysim {args.command}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
