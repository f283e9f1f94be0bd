"""README.md and docs/*.md hold no commit hash, no date and no test tally: those are a
log, they go stale, and the history belongs in CHANGELOG.md and git. Figures measured on
a machine belong in docs/benchmarks.md, written by the bench scripts (--write-docs). And
every source file they name by its path exists (a moved module's old path is caught)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])

# a commit hash: 7-40 hex digits with a letter and a digit among them (a hash of letters
# only, rare, passes: it cannot be told from a word such as "defaced")
HASH = re.compile(r"(?<![\w/.:-])(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}(?![\w/-])")
DATE = re.compile(r"\b20\d\d-[01]\d-[0-3]\d\b")
TALLY = re.compile(r"\b\d+ (?:passed|failed|tests pass)\b")
# hex strings that are not commits: a sha256 prefix the setup prints ("sha256 ebb61241d962…")
ALLOWED = re.compile(r"sha256 [0-9a-f]+")
# a source file named by its path from the repository root
SOURCE = re.compile(r"(?<![\w/.-])((?:pysim|web/src|tests|scripts)/[\w./-]*?\.(?:py|ts|mjs))(?![\w/.-])")


def offences(text: str) -> list[str]:
    """Each hash, date or tally in `text`, with its line number."""
    found = []
    for n, line in enumerate(text.splitlines(), 1):
        line = ALLOWED.sub("", line)
        for pattern in (HASH, DATE, TALLY):
            found += [f"line {n}: {m.group(0)!r}" for m in pattern.finditer(line)]
    return found


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_commit_hash_date_or_tally(doc: Path) -> None:
    bad = offences(doc.read_text(encoding="utf-8"))
    assert not bad, f"{doc.relative_to(ROOT)} holds a log (move it to CHANGELOG.md or drop it): {bad}"


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_source_path_named_exists(doc: Path) -> None:
    named = set(SOURCE.findall(doc.read_text(encoding="utf-8")))
    gone = sorted(p for p in named if not (ROOT / p).exists())
    assert not gone, f"{doc.relative_to(ROOT)} names files that do not exist (moved or removed?): {gone}"


def test_the_patterns_catch_a_log() -> None:
    log = "at f3db861 on 2026-12-16: 357 passed\nsha256 ebb61241d962 matches\nk = 10000, 1e-6, 4205"
    assert offences(log) == ["line 1: 'f3db861'", "line 1: '2026-12-16'", "line 1: '357 passed'"]
