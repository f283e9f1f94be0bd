"""docs/architecture.md is the module map: it names every module of pysim and web/src by
its path from the repository root (`pysim/engine/physics.py`, `web/src/client.ts`), and
only modules that exist. Add the line when you add, move or remove a file."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "architecture.md"
# a module path as the map writes it; a folder (`pysim/optim/`) or a glob is not a module
MODULE = re.compile(r"(?<![\w/.-])((?:pysim|web/src)/[\w./-]*?\.(?:py|ts))(?![\w/.-])")


def named_in_doc() -> set[str]:
    """Every pysim/**.py and web/src/**.ts path the doc mentions, anywhere in its text."""
    return set(MODULE.findall(DOC.read_text(encoding="utf-8")))


def modules_in_tree() -> set[str]:
    """Every module of the tree: pysim/**.py and web/src/**.ts (no caches, no build output)."""
    found = set()
    for top, ext in (("pysim", "py"), ("web/src", "ts")):
        for path in (ROOT / top).rglob(f"*.{ext}"):
            rel = path.relative_to(ROOT)
            if any(part == "__pycache__" or part.endswith(".egg-info") for part in rel.parts):
                continue
            found.add(rel.as_posix())
    return found


def test_the_map_names_only_modules_that_exist() -> None:
    missing = sorted(named_in_doc() - modules_in_tree())
    assert not missing, f"docs/architecture.md names modules that do not exist: {missing}"


def test_the_map_names_every_module() -> None:
    left_out = sorted(modules_in_tree() - named_in_doc())
    assert not left_out, f"docs/architecture.md leaves out these modules (add a line each): {left_out}"


def test_the_parser_sees_the_map() -> None:
    # guards the regex itself: a map that the pattern cannot read would pass the two above
    # only if the tree were empty
    named = named_in_doc()
    assert "pysim/__init__.py" in named
    assert "web/src/main.ts" in named
    assert len(named) >= 100
