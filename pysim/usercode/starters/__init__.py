"""The code cell's starters: one copy, read by the page (describe's `code.starters`),
the CLI (`python -m pysim simulate --drive pysim/usercode/starters/drive.py`) and the tests.
Each works as written."""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent
STARTERS = {"drive": HERE / "drive.py", "fitness": HERE / "fitness.py"}


def text(entry: str) -> str:
    """The starter code for an entry point ("drive" or "fitness")."""
    return STARTERS[entry].read_text(encoding="utf-8")
