"""What git tracks is source: no symlink (a worktree's link to a shared .venv or
node_modules, committed once by mistake, made `python3 -m venv .venv` fail in every fresh
clone), and nothing the setup installs or builds."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INSTALLED = (".venv", "node_modules", "dist/", "public/pyodide/", "public/pysim.zip", ".cache/")


def tracked() -> list[tuple[str, str]]:
    """(mode, path) of every file in git's index."""
    out = subprocess.run(["git", "ls-files", "-s"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return [(line.split()[0], line.split("\t", 1)[1]) for line in out.splitlines()]


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="not a git checkout")
def test_no_symlink_and_nothing_installed_is_tracked() -> None:
    files = tracked()
    assert len(files) > 100  # the index was read
    assert [p for mode, p in files if mode == "120000"] == []
    assert [p for _, p in files if p.startswith(INSTALLED)] == []
