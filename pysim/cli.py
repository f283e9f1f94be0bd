"""`python -m pysim ...` command line (placeholder until the engine's CLI lands).

Each subcommand sets `func(args) -> exit status`; evolve and replay come from
pysim.cli_evolve.add_commands.
"""
from __future__ import annotations

import argparse

from . import __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m pysim")
    parser.add_argument("--version", action="version", version=f"pysim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    from .cli_evolve import add_commands
    add_commands(sub)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)
